"""Interleaved A/B timing of the exact-equal speed-ups against an older checkout.

Usage::

    git archive <old-commit> | tar -x -C /tmp/old      # the "before" tree
    python benchmarks/bench_speed_ab.py --base /tmp/old [--size 640x480] [--repeats 8]

The old modules are loaded from ``--base`` next to the current ones in one process, every
input is timed old-then-new back to back, and the medians and their ratio are printed, so a
loaded or noisy machine slows both sides alike.  Before timing, the outputs are checked to be
equal (evidence fields and boxes, scene logits, image-text scores, rendered frames,
visibility tests).  Frames come from a seeded walk in three ``dev`` episodes.
"""

from __future__ import annotations

import argparse
import dataclasses
import statistics
import sys
import time
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PKG = "sapnav_bt.perception.sim"


def _load(base: Path, rel: str, name: str, swaps: dict[str, str]) -> types.ModuleType:
    """Module ``rel`` of the old tree as ``name`` (relative imports redirected by ``swaps``)."""
    src = (base / rel).read_text()
    for a, b in swaps.items():
        src = src.replace(a, b)
    mod = types.ModuleType(name)
    mod.__package__ = name.rsplit(".", 1)[0]
    mod.__file__ = str(base / rel)
    sys.modules[name] = mod
    exec(compile(src, str(base / rel), "exec"), mod.__dict__)
    return mod


def _ab(
    label: str,
    old: Callable[[Any], object],
    new: Callable[[Any], object],
    items: list[Any],
    repeats: int,
) -> None:
    t_old: list[float] = []
    t_new: list[float] = []
    for _ in range(repeats):
        for it in items:
            t0 = time.perf_counter()
            old(it)
            t1 = time.perf_counter()
            new(it)
            t2 = time.perf_counter()
            t_old.append(t1 - t0)
            t_new.append(t2 - t1)
    mo, mn = statistics.median(t_old) * 1e3, statistics.median(t_new) * 1e3
    print(f"| {label} | {mo:.3f} | {mn:.3f} | ×{mo / mn:.2f} | {len(t_old)} |")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", required=True, type=Path)
    ap.add_argument("--size", default="640x480")
    ap.add_argument("--frames", type=int, default=12, help="frames per episode")
    ap.add_argument("--repeats", type=int, default=8)
    args = ap.parse_args()
    w, h = (int(v) for v in args.size.split("x"))
    sys.path.insert(0, str(ROOT / "tests" / "perception"))
    sys.path.insert(0, str(ROOT / "tests" / "mapping"))
    from test_frame_stats import _frames  # type: ignore[import-not-found]

    import sapnav_bt.perception.sim.evidence as new_ev
    import sapnav_bt.perception.sim.scene as new_sc
    from sapnav_bt.core.config import CameraConfig
    from sapnav_bt.qssr import segmentation as new_seg
    from sapnav_bt.sim import render as new_r

    base = args.base.resolve()
    ev_sw = {"from .evidence import": "from ._ab_evidence import"}
    old_ev = _load(base, "sapnav_bt/perception/sim/evidence.py", f"{PKG}._ab_evidence", {})
    _load(base, "sapnav_bt/perception/sim/vlm.py", f"{PKG}._ab_vlm", ev_sw)
    old_sc = _load(
        base,
        "sapnav_bt/perception/sim/scene.py",
        f"{PKG}._ab_scene",
        {**ev_sw, "from .vlm import": "from ._ab_vlm import"},
    )
    old_r = _load(base, "sapnav_bt/sim/render.py", "sapnav_bt.sim._ab_render", {})
    old_seg = _load(base, "sapnav_bt/qssr/segmentation.py", "sapnav_bt.qssr._ab_segmentation", {})
    old_pl = _load(base, "sapnav_bt/mapping/planner.py", "sapnav_bt.mapping._ab_planner", {})

    frames = _frames(w, h, args.frames)
    texts = ("the bed", "a chair in the kitchen", "kitchen island", "box")
    wo, wn = old_ev.WorldIndexCache(), new_ev.WorldIndexCache()
    for o in frames:  # equal outputs first
        a, b = old_ev.compute_evidence(o, worlds=wo), new_ev.compute_evidence(o, worlds=wn)
        for f in dataclasses.fields(a):
            if f.name not in ("world", "_boxes"):
                x, y = getattr(a, f.name), getattr(b, f.name)
                assert (
                    (np.array_equal(x, y) and x.dtype == y.dtype)
                    if isinstance(x, np.ndarray)
                    else x == y
                ), f.name
        assert all(a.box(i) == b.box(i) for i in a.iids.tolist())
    eo, en = old_sc.SimSceneEncoder(), new_sc.SimSceneEncoder()
    so, sn = old_sc.SimImageTextScorer(), new_sc.SimImageTextScorer()
    for o in frames:
        assert np.array_equal(eo.clean_logits(o), en.clean_logits(o))
        assert all(so.clean_score(o, t) == sn.clean_score(o, t) for t in texts)
    raster = frames[0].privileged.raster
    poses = [o.privileged.true_pose for o in frames if o.privileged.raster is raster]
    cam = CameraConfig(width=w, height=h)
    ro, rn = old_r.Renderer(raster, cam), new_r.Renderer(raster, cam)
    for p in poses:
        fo, fn = ro.render(p), rn.render(p)
        for k in ("rgb", "depth", "depth_raw", "instance"):
            assert np.array_equal(getattr(fo, k), getattr(fn, k)), k
    print(f"outputs equal on {len(frames)} frames at {w}×{h}; timings old vs new, interleaved\n")
    print("| call | old median ms | new median ms | speed-up | n |\n|---|---:|---:|---:|---:|")

    def cold(obj: Any, fn: Callable[[Any], object]) -> Callable[[Any], object]:
        def run(o: Any) -> object:
            obj.cache.clear()
            return fn(o)

        return run

    r = args.repeats
    _ab(
        "evidence of a new frame (compute_evidence)",
        lambda o: old_ev.compute_evidence(o, worlds=wo),
        lambda o: new_ev.compute_evidence(o, worlds=wn),
        frames,
        r,
    )
    _ab(
        "scene encoder, new frame (incl. evidence)",
        cold(eo, eo.clean_logits),
        cold(en, en.clean_logits),
        frames,
        r,
    )
    _ab(
        "image-text score ×2 texts, new frame (incl. evidence)",
        cold(so, lambda o: [so.clean_score(o, t) for t in texts[:2]]),
        cold(sn, lambda o: [sn.clean_score(o, t) for t in texts[:2]]),
        frames,
        r,
    )
    _ab("render (incl. frame statistics)", ro.render, rn.render, poses, max(1, r // 2))

    # planner line-of-sight tests, recorded from the benchmark houses' plans
    import test_planner_visible_identity as pv  # type: ignore[import-not-found]

    from sapnav_bt.mapping.planner import Planner

    calls: list[tuple[Any, tuple[Any, ...]]] = []
    new_vis = Planner._visible

    def rec(self: Planner, *a: Any) -> bool:
        calls.append((self, a))
        return new_vis(self, *a)

    Planner._visible = rec  # type: ignore[method-assign]
    pv._plans(None, check_calls=False)
    Planner._visible = new_vis  # type: ignore[method-assign]
    assert all(old_pl.Planner._visible(s, *a) == new_vis(s, *a) for s, a in calls)
    _ab(
        "planner _visible (one line-of-sight test)",
        lambda c: old_pl.Planner._visible(c[0], *c[1]),
        lambda c: new_vis(c[0], *c[1]),
        calls,
        3,
    )

    rng = np.random.default_rng(0)
    grows = []
    for _ in range(20):
        hh, ww = (int(v) for v in rng.integers(100, 400, 2))
        allowed = rng.random((hh, ww)) < 0.8
        lab = np.zeros((hh, ww), np.int32)
        for _ in range(5):
            y, x = int(rng.integers(0, hh)), int(rng.integers(0, ww))
            lab[max(y - 10, 0) : y + 10, max(x - 10, 0) : x + 10] = int(rng.integers(1, 20))
        lab[~allowed] = 0
        grows.append((lab, allowed, int(rng.integers(1, 12))))
    assert all(np.array_equal(old_seg._grow(*g), new_seg._grow(*g)) for g in grows)
    _ab(
        "QSSR _grow (random label maps 100–400 cells)",
        lambda g: old_seg._grow(*g),
        lambda g: new_seg._grow(*g),
        grows,
        r,
    )


if __name__ == "__main__":
    main()
