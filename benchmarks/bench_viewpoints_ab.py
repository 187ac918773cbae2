"""Interleaved A/B timing of AVV viewpoint scoring against an older checkout.

Usage::

    git archive <old-commit> | tar -x -C /tmp/old      # the "before" tree
    python benchmarks/bench_viewpoints_ab.py --base /tmp/old [--houses 3] [--repeats 10]

The old ``sapnav_bt/avv/viewpoints.py`` is loaded from ``--base`` next to the current one in
one process (pinned to one core) and the inputs of ``bench_viewpoints.py`` are used: per
target, ``visibility_scores`` on all 120 ring samples × 200 footprint cells and the full
``ViewpointSelector.select``.  Before timing, the outputs are checked to be equal (every
score bit for bit, every field of the selection).  Each input is then timed old and new
back to back, in alternating order, so a loaded machine slows both sides alike; medians of
wall-clock and of thread CPU time are printed with the load average (CPU time leaves out the
time the process waited for the core, which on a shared machine is most of the noise).
"""

from __future__ import annotations

import argparse
import importlib.util
import logging
import math
import os
import statistics
import sys
import time
import types
from collections.abc import Callable
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
log = logging.getLogger("bench_viewpoints_ab")
REL = "sapnav_bt/avv/viewpoints.py"
SWAPS = {"from ..core.": "from sapnav_bt.core.", "from ..mapping.": "from sapnav_bt.mapping."}


def load_old(base: Path) -> types.ModuleType:
    """The old viewpoints module from the tree at ``base`` (relative imports made absolute)."""
    src = (base / REL).read_text()
    for a, b in SWAPS.items():
        src = src.replace(a, b)
    name = "old_viewpoints"
    mod = types.ModuleType(name)
    mod.__file__ = str(base / REL)
    sys.modules[name] = mod
    exec(compile(src, str(base / REL), "exec"), mod.__dict__)
    return mod


def _bench_module() -> types.ModuleType:
    spec = importlib.util.spec_from_file_location(
        "bench_viewpoints", ROOT / "benchmarks" / "bench_viewpoints.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def _same_choice(a: object, b: object) -> bool:
    if a is None or b is None:
        return a is b
    for f in ("best", "best_visibility", "yaw", "best_index", "centre", "min_distance", "reasons"):
        if getattr(a, f) != getattr(b, f):
            return False
    for f in ("points", "visibility", "kept", "objective"):
        if not np.array_equal(getattr(a, f), getattr(b, f), equal_nan=True):
            return False
    return True


def time_pairs(
    pairs: list[tuple[Callable[[], object], Callable[[], object]]], repeats: int
) -> dict[str, list[float]]:
    """Wall and CPU milliseconds of each (old, new) pair, ``repeats`` times, order alternating."""
    out: dict[str, list[float]] = {"old_wall": [], "new_wall": [], "old_cpu": [], "new_cpu": []}
    for r in range(repeats):
        for old, new in pairs:
            sides = (("old", old), ("new", new)) if r % 2 == 0 else (("new", new), ("old", old))
            for side, fn in sides:
                w0, c0 = time.perf_counter(), time.thread_time()
                fn()
                c1, w1 = time.thread_time(), time.perf_counter()
                out[f"{side}_wall"].append((w1 - w0) * 1e3)
                out[f"{side}_cpu"].append((c1 - c0) * 1e3)
    return out


def report(label: str, t: dict[str, list[float]]) -> None:
    """One markdown row: medians old → new (wall, CPU) and the ratios."""
    med = {k: statistics.median(v) for k, v in t.items()}
    log.info(
        "| %s | %.2f → %.2f (×%.2f) | %.2f → %.2f (×%.2f) | %d | %.1f |",
        label,
        med["old_wall"],
        med["new_wall"],
        med["old_wall"] / med["new_wall"],
        med["old_cpu"],
        med["new_cpu"],
        med["old_cpu"] / med["new_cpu"],
        len(t["old_wall"]),
        os.getloadavg()[0],
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--base", required=True, type=Path)
    ap.add_argument("--houses", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=10)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    if hasattr(os, "sched_setaffinity"):
        cpu = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        log.info("pinned to CPU %d; load average %.1f %.1f %.1f", cpu, *os.getloadavg())
    from sapnav_bt.avv import viewpoints as new_mod
    from sapnav_bt.core.config import AVVConfig

    old_mod = load_old(args.base)
    bench = _bench_module()
    cfg = AVVConfig()
    vfov = new_mod.vertical_fov(math.radians(79.0), 640, 480)
    sel_new = new_mod.ViewpointSelector(cfg, bench.H_CAM, vfov, bench.RADIUS)
    sel_old = old_mod.ViewpointSelector(cfg, bench.H_CAM, vfov, bench.RADIUS)
    vis_pairs: list[tuple[Callable[[], object], Callable[[], object]]] = []
    sel_pairs: list[tuple[Callable[[], object], Callable[[], object]]] = []
    n_targets = 0
    for h in range(args.houses):
        maps, targets = bench.house_maps(args.seed + h)
        for fr, fc, top in targets[:8]:
            n_targets += 1
            sr, sc = new_mod.subsample_footprint(fr, fc, 200)
            fx, fy = maps.spec.cell_to_world(fr, fc)
            vp = new_mod.sample_viewpoints(
                (float(np.median(fx)), float(np.median(fy))), cfg.ring_radii, 24
            )
            th = np.clip(maps["height"][sr, sc].astype(np.float64), 0.05, top)
            a = old_mod.visibility_scores(maps, vp, sr, sc, bench.H_CAM, th)
            b = new_mod.visibility_scores(maps, vp, sr, sc, bench.H_CAM, th)
            if not np.array_equal(a, b):
                raise SystemExit(f"visibility_scores differ on house {h}")
            ca = sel_old.select(maps, fr, fc, top, (0.0, 0.0))
            cb = sel_new.select(maps, fr, fc, top, (0.0, 0.0))
            if not _same_choice(ca, cb):
                raise SystemExit(f"select() differs on house {h}")

            def v_old(m=maps, v=vp, r=sr, c=sc, t=th) -> object:
                return old_mod.visibility_scores(m, v, r, c, bench.H_CAM, t)

            def v_new(m=maps, v=vp, r=sr, c=sc, t=th) -> object:
                return new_mod.visibility_scores(m, v, r, c, bench.H_CAM, t)

            def s_old(m=maps, r=fr, c=fc, t=top) -> object:
                return sel_old.select(m, r, c, t, (0.0, 0.0))

            def s_new(m=maps, r=fr, c=fc, t=top) -> object:
                return sel_new.select(m, r, c, t, (0.0, 0.0))

            vis_pairs.append((v_old, v_new))
            sel_pairs.append((s_old, s_new))
    log.info(
        "%d targets in %d houses: outputs equal (scores and selections)", n_targets, args.houses
    )
    log.info("| call | wall ms, median old → new | CPU ms, median old → new | n | load |")
    log.info("|---|---|---|---|---|")
    report("visibility_scores 120 × 200", time_pairs(vis_pairs, args.repeats))
    report("select (filters + kept × 200)", time_pairs(sel_pairs, args.repeats))


if __name__ == "__main__":
    main()
