"""Benchmark the per-step mapping cost: ObstacleMap.update (projection, obstacles, explored,
navigable) + HeightMap.update, and extract_frontiers, at 640×480 on one core.

Runs a trajectory (an initial 12-turn panorama, then a tour of the rooms along geodesic paths
in 0.25 m steps, turning toward each step) in a small (~50 m²) and a large (~250 m²)
generated house, and prints median / p90 per component and the large/small per-step ratio.
Usage: ``python benchmarks/bench_mapping.py [--steps N] [--small-seed S] [--large-seed L]``.
"""

from __future__ import annotations

import argparse
import logging
import math
import os
import time

import numpy as np

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Pose
from sapnav_bt.mapping.frontiers import extract_frontiers
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.mapping.height_map import HeightMap
from sapnav_bt.mapping.obstacle_map import ObstacleMap
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.sim.house import House
from sapnav_bt.sim.navgrid import NavGrid
from sapnav_bt.sim.raster import rasterize
from sapnav_bt.sim.render import Renderer

log = logging.getLogger("bench_mapping")


def trajectory(house: House, grid: NavGrid, steps: int) -> list[Pose]:
    """Panorama at the first room's centre, then room to room along geodesic paths."""
    centres = []
    for room in house.rooms:
        b = room.bounds
        p = grid.nearest_navigable((b[0] + b[2]) / 2, (b[1] + b[3]) / 2, 3.0)
        if p is not None:
            centres.append(p)
    x, y = centres[0]
    poses = [Pose(x=x, y=y, yaw=k * math.pi / 6) for k in range(12)]
    for goal in centres[1:] + centres[:1]:
        path = grid.distance_field([goal]).path(x, y, step=0.25)
        for nx, ny in path[1:]:
            poses.append(Pose(x=nx, y=ny, yaw=math.atan2(ny - y, nx - x)))
            x, y = nx, ny
            if len(poses) >= steps:
                return poses
    return poses


def run(seed: int, steps: int) -> dict[str, np.ndarray]:
    cfg = SapNavConfig()
    cam = cfg.camera
    house = generate_house(seed)
    raster = rasterize(house)
    grid = NavGrid.from_raster(raster, cfg.agent.radius)
    ren = Renderer(raster, cam)
    poses = trajectory(house, grid, steps)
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
    hm = HeightMap(maps, min_depth=cam.min_depth)
    upd, front, total = [], [], []
    for pose in poses:
        depth = ren.render(pose).depth
        t0 = time.perf_counter()
        info = om.update(depth, pose)
        hm.update(info.points, info.window)
        t1 = time.perf_counter()
        extract_frontiers(maps, cfg.mapping.obstacles.frontier_min_cells)
        t2 = time.perf_counter()
        upd.append(t1 - t0)
        front.append(t2 - t1)
        total.append(t2 - t0)
    explored = float(maps["explored"].sum()) * maps.spec.resolution**2
    print(
        f"house seed {seed}: floor {house.floor_area_m2:.0f} m², {len(house.rooms)} rooms, "
        f"{len(poses)} steps, explored {explored:.0f} m², final grid {maps.spec.shape}"
    )
    return {
        k: np.asarray(v) * 1e3
        for k, v in (("update+height", upd), ("frontiers", front), ("step total", total))
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=250)
    ap.add_argument("--small-seed", type=int, default=23, help="52 m² house")
    ap.add_argument("--large-seed", type=int, default=146, help="248 m² house")
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO)
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    results = {}
    for name, seed in (("small", args.small_seed), ("large", args.large_seed)):
        results[name] = run(seed, args.steps)
    for name, res in results.items():
        for comp, ms in res.items():
            late = ms[int(len(ms) * 0.75) :]
            print(
                f"{name:5s} {comp:14s} median {np.median(ms):6.3f} ms  "
                f"p90 {np.percentile(ms, 90):6.3f} ms  (last quarter median "
                f"{np.median(late):6.3f} ms)"
            )
    ratio = np.median(results["large"]["step total"]) / np.median(results["small"]["step total"])
    print(f"per-step cost ratio large/small (median): {ratio:.2f}")


if __name__ == "__main__":
    main()
