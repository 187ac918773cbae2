"""Trace every final spatial "no" on a true target: which room it was judged in, and why.

Usage: ``python benchmarks/trace_spatial_rejections.py [EPISODE_ID...] [--episodes FILE]
[--tree sapnav] [--levels room,region] [--profile realistic]``. Runs each episode (default:
every room and region episode of ``results/dev/episodes.jsonl``) and prints one JSON line per
episode with, for each spatial verdict that blacklists a true target: the stage (room type
or region VQA), its confidence and reason, the candidate's true room, the true rooms the
segmented room ``R_k`` covers (share of its cells), ``C_k``, the true rooms the snapshots
``V_k`` were taken in, and the step. Evaluation-side diagnosis: it reads the simulator's
ground truth.
"""

from __future__ import annotations

import argparse
import json
from collections import Counter
from typing import Any

import numpy as np

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.eval.diagnostics import candidate_truth
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.qssr import service as qs
from sapnav_bt.qssr.query import ROOM_ID_LAYER
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import load_episodes
from sapnav_bt.trees.agent import NavAgent


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("ids", nargs="*")
    p.add_argument("--episodes", default="results/dev/episodes.jsonl")
    p.add_argument("--tree", default="sapnav")
    p.add_argument("--levels", default="room,region")
    p.add_argument("--config", default=None, help="SapNavConfig YAML (dev uses 320x240)")
    p.add_argument("--profile", default="realistic", help="simulated perception profile")
    args = p.parse_args()
    cfg = (
        SapNavConfig.from_yaml(args.config)
        if args.config
        else SapNavConfig.from_dict({"camera": {"width": 320, "height": 240}})
    )
    eps = {e.episode_id: e for e in load_episodes(args.episodes)}
    levels = set(args.levels.split(","))
    ids = args.ids or [i for i, e in eps.items() if e.granularity.value in levels]
    for eid in ids:
        print(json.dumps(trace_episode(eps[eid], cfg, args.tree, args.profile)), flush=True)


def _room_mix(env: SimEnv, self: Any, room_id: int) -> dict[str, float]:
    """The true rooms under a segmented room's cells, as shares."""
    maps = self.world.maps
    if ROOM_ID_LAYER not in maps:
        return {}
    rr, cc = np.nonzero(maps[ROOM_ID_LAYER] == room_id)
    if rr.size == 0:
        return {}
    xs, ys = maps.spec.cell_to_world(rr, cc)
    names = Counter()
    for x, y in zip(xs[::7], ys[::7], strict=True):
        room = env.house.room_at(float(x), float(y))
        names[room.id if room else "none"] += 1
    n = sum(names.values())
    return {k: round(v / n, 2) for k, v in names.most_common(4)}


def trace_episode(
    ep: Any, cfg: SapNavConfig, tree: str, profile: str = "realistic"
) -> dict[str, Any]:
    """Run one episode; every final spatial "no" on a true target, with its context."""
    env = SimEnv(cfg)
    suite = make_sim_suite(profile)
    agent = NavAgent(tree, suite, env.intrinsics, cfg)
    rows: list[dict[str, Any]] = []
    original = qs.QSSR.check
    targets = set(ep.target_ids)
    others: list[tuple[int, str | None, str]] = []

    def check(self: Any, goal: Any, cid: int, r: Any, c: Any, perception: Any) -> Any:
        v = original(self, goal, cid, r, c, perception)
        final_unknown = v.ok is None and self.investigated(cid)
        if v.ok is True or v.suspended or (v.ok is None and not final_unknown):
            return v
        cand = self.world.objects.get(cid)
        truth = candidate_truth(cand) if cand is not None else None
        if truth not in targets:
            others.append((cid, truth, v.stage))
            return v
        obj = next(o for o in env.house.objects if o.id == truth)
        views = self.memory.views_of(v.room_id) if v.room_id in self.memory else []
        snap_rooms = [
            (r_.id if (r_ := env.house.room_at(f.pose.x, f.pose.y)) else None) for f in views
        ]
        rooms = {rm.id: rm.type for rm in env.house.rooms}
        rows.append(
            {
                "step": env.steps,
                "stage": v.stage if v.ok is False else "unknown",
                "confidence": round(v.confidence, 2),
                "reason": v.reason[:160],
                "target_room": (obj.room, rooms.get(obj.room)),
                "goal_room": ep.info.get("room_type") or getattr(ep, "room_type", None),
                "R_k": v.room_id,
                "R_k_true_rooms": _room_mix(env, self, v.room_id),
                "C_k": sorted(self.memory.types_of(v.room_id)) if v.room_id in self.memory else [],
                "snapshot_rooms": snap_rooms,
            }
        )
        return v

    qs.QSSR.check = check  # type: ignore[method-assign]
    try:
        res = run_episode(env, agent, ep)
    finally:
        qs.QSSR.check = original  # type: ignore[method-assign]
    return {
        "episode": ep.episode_id,
        "success": res.success,
        "cause": res.failure_cause,
        "rejections": rows,
        "other_rejections": others,
        "targets": sorted(targets),
    }


if __name__ == "__main__":
    main()
