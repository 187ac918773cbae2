"""The renderer's per-instance frame statistics equal a full-image scan, exactly.

Simulated perception reads pixel counts, boxes and the first floor row from
``SimPrivileged.stats`` instead of scanning every pixel of a new frame; benchmark records
must not change, so the evidence computed from the statistics must equal the evidence
computed by scanning the instance image (the path stand-in renderers still take), field by
field, on frames of real ``dev`` episodes (a room, a region and a scene episode).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Action, Observation
from sapnav_bt.perception.sim.evidence import WorldIndexCache, compute_evidence
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import load_episodes
from sapnav_bt.sim.raster import FLOOR_ID

EPISODES = Path(__file__).resolve().parents[2] / "results" / "dev" / "episodes.jsonl"
IDS = ("house-100-room-000", "house-101-region-000", "house-102-scene-000")


def _frames(width: int, height: int, n: int = 40) -> list[Observation]:
    """``n`` observations per episode along a fixed, seeded walk (turns and moves)."""
    cfg = SapNavConfig.from_dict({"camera": {"width": width, "height": height}})
    eps = {e.episode_id: e for e in load_episodes(EPISODES)}
    env = SimEnv(cfg)
    rng = np.random.default_rng(7)
    out: list[Observation] = []
    for eid in IDS:
        out.append(env.reset(eps[eid]))
        for _ in range(n - 1):
            a = rng.choice([Action.MOVE_FORWARD, Action.MOVE_FORWARD, Action.TURN_LEFT])
            out.append(env.step(Action(int(a))))
            if env.done:
                break
    return out


@pytest.fixture(scope="module")
def frames() -> list[Observation]:
    if not EPISODES.exists():
        pytest.skip("results/dev/episodes.jsonl not present")
    return _frames(320, 240)


def _box(inst: np.ndarray, iid: int) -> tuple[int, int, int, int]:
    m = inst == iid
    rows = np.flatnonzero(m.any(axis=1))
    cols = np.flatnonzero(m.any(axis=0))
    return int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1


def test_stats_equal_a_full_scan(frames: list[Observation]) -> None:
    for obs in frames:
        priv = obs.privileged
        stats = priv.stats
        assert stats is not None
        inst = priv.instance
        ref = np.bincount(inst.ravel(), minlength=stats.pixels.size)
        assert ref.size == stats.pixels.size
        np.testing.assert_array_equal(stats.pixels, ref)
        for iid in np.flatnonzero(ref).tolist():
            assert stats.box(iid) == _box(inst, iid)
        rows = np.flatnonzero((inst == FLOOR_ID).any(axis=1))
        assert stats.floor_row == (int(rows[0]) if rows.size else inst.shape[0])
        # the runs rebuild the instance image exactly and are maximal
        rebuilt = np.full(inst.shape, -1, dtype=np.int64)
        for u, r0, r1, i in zip(
            stats.run_u.tolist(),
            stats.run_r0.tolist(),
            stats.run_r1.tolist(),
            stats.run_id.tolist(),
            strict=True,
        ):
            assert r1 > r0 and (rebuilt[r0:r1, u] == -1).all()
            rebuilt[r0:r1, u] = i
        np.testing.assert_array_equal(rebuilt, inst)
        same_col = stats.run_u[1:] == stats.run_u[:-1]
        assert not (same_col & (stats.run_id[1:] == stats.run_id[:-1])).any()


def test_evidence_from_stats_equals_the_scan(frames: list[Observation]) -> None:
    worlds = WorldIndexCache()
    for obs in frames:
        fast = compute_evidence(obs, worlds=worlds)
        priv = dataclasses.replace(obs.privileged, stats=None)
        slow = compute_evidence(dataclasses.replace(obs, privileged=priv), worlds=worlds)
        for f in dataclasses.fields(fast):
            if f.name in ("world", "stats", "_boxes", "_mean_depth"):
                continue
            a, b = getattr(fast, f.name), getattr(slow, f.name)
            if isinstance(a, np.ndarray):
                assert a.dtype == b.dtype, f.name
                np.testing.assert_array_equal(a, b, err_msg=f.name)
            else:
                assert a == b, f.name
        np.testing.assert_array_equal(fast.mean_depth, slow.mean_depth)
        for iid in fast.iids.tolist():
            assert fast.box(iid) == slow.box(iid)


def test_scene_logits_from_runs_equal_the_scan(frames: list[Observation]) -> None:
    from sapnav_bt.perception.sim import EvidenceCache, SimSceneEncoder

    fast_enc = SimSceneEncoder(cache=EvidenceCache())
    slow_enc = SimSceneEncoder(cache=EvidenceCache())
    for obs in frames:
        priv = dataclasses.replace(obs.privileged, stats=None)
        slow = slow_enc.clean_logits(dataclasses.replace(obs, privileged=priv))
        fast = fast_enc.clean_logits(obs)
        assert fast.dtype == slow.dtype
        np.testing.assert_array_equal(fast, slow)


def test_image_text_scores_unchanged(frames: list[Observation]) -> None:
    from sapnav_bt.perception.sim import EvidenceCache, SimImageTextScorer

    fast_its = SimImageTextScorer(cache=EvidenceCache())
    slow_its = SimImageTextScorer(cache=EvidenceCache())
    texts = ("the bed", "a chair in the kitchen", "kitchen island", "the lamp in the bedroom")
    for obs in frames:
        priv = dataclasses.replace(obs.privileged, stats=None)
        slow_obs = dataclasses.replace(obs, privileged=priv)
        for t in texts:
            assert fast_its.clean_score(obs, t) == slow_its.clean_score(slow_obs, t)
