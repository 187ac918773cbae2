"""Benchmark QSSR S1: RoomSegmenter.update (and DoorTracker.observe) per step, on one core.

Builds a realistic explored map online: an agent's ObstacleMap is fed rendered depth along a
room-to-room tour (12-turn panorama, then geodesic paths in 0.25 m steps) of a generated
~150 m² house; perfect ``door`` detections (the rendered door-frame masks) go to the
DoorTracker, whose doors go to the RoomSegmenter every step.  Reports median / p90 of
``update()`` amortised over the tour under the default recompute policy (full pass on door
changes, every 5 steps, or when the agent is uncovered; incremental otherwise), the median of
full and of incremental steps, and the final rooms against the house's rooms.
Usage: ``python benchmarks/bench_segmentation.py [--steps N] [--seed S] [--area A]``.
"""

from __future__ import annotations

import argparse
import importlib.util
import logging
import os
import time
from pathlib import Path

import numpy as np

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.mapping.obstacle_map import ObstacleMap
from sapnav_bt.perception.answers import Detection
from sapnav_bt.qssr.doors import DoorTracker
from sapnav_bt.qssr.segmentation import RoomSegmenter
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.sim.navgrid import NavGrid
from sapnav_bt.sim.raster import rasterize
from sapnav_bt.sim.render import Renderer

log = logging.getLogger("bench_segmentation")

_spec = importlib.util.spec_from_file_location(
    "bench_mapping", Path(__file__).with_name("bench_mapping.py")
)
assert _spec is not None and _spec.loader is not None
_bench_mapping = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(_bench_mapping)
trajectory = _bench_mapping.trajectory


def pick_seed(area: float, tries: int = 40) -> int:
    """The seed among the first ``tries`` whose house floor area is closest to ``area``."""
    best, best_err = 0, float("inf")
    for seed in range(tries):
        err = abs(generate_house(seed).floor_area_m2 - area)
        if err < best_err:
            best, best_err = seed, err
    return best


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=300)
    ap.add_argument("--seed", type=int, default=None, help="house seed (default: ~--area m²)")
    ap.add_argument("--area", type=float, default=150.0)
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    seed = args.seed if args.seed is not None else pick_seed(args.area)
    cfg = SapNavConfig()
    cam = cfg.camera
    house = generate_house(seed)
    raster = rasterize(house)
    grid = NavGrid.from_raster(raster, cfg.agent.radius)
    ren = Renderer(raster, cam)
    poses = trajectory(house, grid, args.steps)
    maps = MapStack(
        resolution=cfg.mapping.resolution,
        centre=poses[0].xy,
        initial_size_m=cfg.mapping.initial_size_m,
        grow_margin_m=cfg.mapping.grow_margin_m,
    )
    om = ObstacleMap(
        maps,
        cam.intrinsics,
        cam.height_m,
        cam.min_depth,
        cam.max_depth,
        cfg.agent.radius,
        cfg.mapping.obstacles,
    )
    tracker = DoorTracker(maps, cam.intrinsics, cam.height_m, cam.max_depth, cfg.qssr)
    seg = RoomSegmenter(maps, cfg.qssr, clearance_m=cfg.agent.radius)
    door_iids = set(raster.door_iid.values())
    t_seg: list[float] = []
    t_door: list[float] = []
    full: list[bool] = []
    entered = 0
    for step, pose in enumerate(poses):
        out = ren.render(pose)
        om.update(out.depth, pose)
        dets = []
        for iid in np.intersect1d(np.unique(out.instance), list(door_iids)).tolist():
            mask = out.instance == iid
            vs, us = np.nonzero(mask)
            box = (int(us.min()), int(vs.min()), int(us.max()) + 1, int(vs.max()) + 1)
            dets.append(Detection(label="door", score=0.9, box=box, mask=mask))
        t0 = time.perf_counter()
        tracker.observe(dets, out.depth, pose, step)
        t1 = time.perf_counter()
        up = seg.update(tracker.doors(), pose.xy, step)
        t2 = time.perf_counter()
        t_door.append(t1 - t0)
        t_seg.append(t2 - t1)
        full.append(up.full_recompute)
        entered += up.entered is not None
    ms = np.asarray(t_seg) * 1e3
    fl = np.asarray(full)
    explored = float(maps["explored"].sum()) * maps.spec.resolution**2
    print(
        f"house seed {seed}: floor {house.floor_area_m2:.0f} m², {len(house.rooms)} rooms, "
        f"{len(house.doors)} doors; {len(poses)} steps, explored {explored:.0f} m², "
        f"grid {maps.spec.shape}"
    )
    print(
        f"RoomSegmenter.update  median {np.median(ms):6.3f} ms  p90 "
        f"{np.percentile(ms, 90):6.3f} ms  mean {ms.mean():6.3f} ms  max {ms.max():6.3f} ms"
    )
    print(
        f"  full passes {int(fl.sum())}/{len(fl)}: median {np.median(ms[fl]):6.3f} ms; "
        f"incremental median {np.median(ms[~fl]) if (~fl).any() else float('nan'):6.3f} ms"
    )
    dm = np.asarray(t_door) * 1e3
    print(
        f"DoorTracker.observe   median {np.median(dm):6.3f} ms  p90 {np.percentile(dm, 90):6.3f} ms"
    )
    print(
        f"confirmed doors {len(tracker.doors())}, rooms {len(seg.rooms())}, "
        f"entered events {entered}"
    )
    for r in seg.rooms():
        print(
            f"  room {r.id}: {r.area_m2:5.1f} m², entry door "
            f"{None if r.entry_door is None else r.entry_door.id}, first seen {r.first_seen}"
        )


if __name__ == "__main__":
    main()
