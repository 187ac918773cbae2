"""Benchmark AVV viewpoint scoring: ``visibility_scores`` and ``ViewpointSelector.select``.

Usage: ``python benchmarks/bench_viewpoints.py [--houses N] [--repeats R] [--seed S]``.
Pinned to one core.  Height maps are the raster column heights of generated houses
(``sapnav_bt.sim``; the benchmark may use the simulator, the agent code never does), capped
at 2.3 m like ``HeightMap``; the whole house counts as explored with known heights;
navigable = free floor with more than the agent radius (0.18 m) of clearance.  Targets are
the house's objects with a footprint of at least 200 cells (subsampled to exactly 200).

* ``visibility_scores``: all 120 ring samples (radii 0.8–2.4 m, N_θ = 24, unfiltered) × 200
  footprint cells, i.e. 24 000 rays;
* ``select``: the full selection (filters, scoring of the kept samples, argmax).
"""

from __future__ import annotations

import argparse
import logging
import math
import os
import time

import numpy as np
from scipy import ndimage

from sapnav_bt.avv.viewpoints import (
    ViewpointSelector,
    sample_viewpoints,
    subsample_footprint,
    vertical_fov,
    visibility_scores,
)
from sapnav_bt.core.config import AVVConfig
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.sim.raster import rasterize

log = logging.getLogger("bench_viewpoints")
H_CAM = 0.88
RADIUS = 0.18


def house_maps(seed: int) -> tuple[MapStack, list[tuple[np.ndarray, np.ndarray, float]]]:
    """Agent-style map layers of one generated house and its large objects' footprints."""
    raster = rasterize(generate_house(seed))
    spec = raster.spec
    maps = MapStack(resolution=spec.resolution)
    maps.spec = spec  # the benchmark builds the layers directly on the raster's grid
    height = np.minimum(raster.top, 2.3).astype(np.float32)
    inside = (raster.room_index >= 0) | (raster.top > 0)
    obstacle = raster.top > 0.10
    clearance = ndimage.distance_transform_edt(~obstacle) * spec.resolution
    maps.add_layer("explored", np.bool_, False)[...] = inside
    maps.add_layer("navigable", np.bool_, False)[...] = inside & ~obstacle & (clearance > RADIUS)
    maps.add_layer("obstacle", np.bool_, False)[...] = obstacle
    maps.add_layer("height", np.float32, 0.0)[...] = height
    maps.add_layer("height_known", np.bool_, False)[...] = inside
    targets = []
    for obj_id, iid in raster.object_iid.items():
        rr, cc = np.nonzero((raster.layer_id == iid).any(axis=2))
        if rr.size >= 200:
            top = float(raster.layer_top[rr, cc].max())
            targets.append((rr.astype(np.int64), cc.astype(np.int64), min(top, 2.3)))
            log.debug("target %s: %d cells, top %.2f m", obj_id, rr.size, top)
    return maps, targets


def stats(ms: list[float]) -> str:
    a = np.asarray(ms)
    return f"{np.median(a):.2f} | {np.percentile(a, 90):.2f} | {a.max():.2f} | {a.size}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--houses", type=int, default=3)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    if hasattr(os, "sched_setaffinity"):
        cpu = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        log.info("pinned to CPU %d", cpu)
    cfg = AVVConfig()
    vfov = vertical_fov(math.radians(79.0), 640, 480)
    sel = ViewpointSelector(cfg, H_CAM, vfov, RADIUS)
    t_vis: list[float] = []
    t_sel: list[float] = []
    n_targets = 0
    for h in range(args.houses):
        maps, targets = house_maps(args.seed + h)
        for fr, fc, top in targets[:8]:
            n_targets += 1
            sr, sc = subsample_footprint(fr, fc, 200)
            fx, fy = maps.spec.cell_to_world(fr, fc)
            vp = sample_viewpoints((float(np.median(fx)), float(np.median(fy))), cfg.ring_radii, 24)
            th = np.clip(maps["height"][sr, sc].astype(np.float64), 0.05, top)
            visibility_scores(maps, vp, sr, sc, H_CAM, th)  # warm-up
            sel.select(maps, fr, fc, top, (0.0, 0.0))
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                visibility_scores(maps, vp, sr, sc, H_CAM, th)
                t1 = time.perf_counter()
                sel.select(maps, fr, fc, top, (0.0, 0.0))
                t2 = time.perf_counter()
                t_vis.append((t1 - t0) * 1e3)
                t_sel.append((t2 - t1) * 1e3)
    log.info("%d targets in %d houses, %d repeats each", n_targets, args.houses, args.repeats)
    log.info("| call | median (ms) | p90 (ms) | max (ms) | n |")
    log.info("|---|---|---|---|---|")
    log.info("| visibility_scores 120 × 200 | %s |", stats(t_vis))
    log.info("| select (filters + kept × 200) | %s |", stats(t_sel))


if __name__ == "__main__":
    main()
