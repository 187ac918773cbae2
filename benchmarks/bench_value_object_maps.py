"""Benchmark ``ValueMap.update``, ``ObjectMap.add`` and ``ObjectMap.project`` at 640×480.

Usage: ``python benchmarks/bench_value_object_maps.py [--frames N] [--repeats R]``.

Frames are rendered by the embedded simulator (a generated house, seed 0) from random free
poses; rendering is not timed.  ``ValueMap.update`` is timed on every frame in sequence (one
growing map, as in an episode).  ``ObjectMap.add`` is timed on frames showing at least k
objects, with k = 1, 2, 3 detections built from the rendered instance masks (the largest
visible objects) — box + mask, as a segmenting detector would give.  ``ObjectMap.project``
(AVV's candidate crop) is timed on each frame's largest object projected back into it.  Pinned
to one core.  The targets: value-map
update ≤ 3 ms median (VLFM: 23–27 ms).
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np

from sapnav_bt.core.config import CameraConfig, MappingConfig
from sapnav_bt.core.types import Pose
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.mapping.object_map import ObjectMap
from sapnav_bt.mapping.value_map import ValueMap
from sapnav_bt.perception.answers import Detection
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.sim.raster import WorldRaster, rasterize
from sapnav_bt.sim.render import Renderer


def free_poses(raster: WorldRaster, n: int, seed: int = 0) -> list[Pose]:
    """Random poses on free floor inside rooms."""
    rng = np.random.default_rng(seed)
    free = np.argwhere((raster.top == 0) & (raster.room_index >= 0))
    picks = free[rng.integers(0, len(free), n)]
    xs, ys = raster.spec.cell_to_world(picks[:, 0], picks[:, 1])
    yaws = rng.uniform(-math.pi, math.pi, n)
    return [
        Pose(x=float(x), y=float(y), yaw=float(t)) for x, y, t in zip(xs, ys, yaws, strict=True)
    ]


def detections_of(raster: WorldRaster, instance: np.ndarray, k: int) -> list[Detection]:
    """Box + mask detections of the ``k`` largest visible objects (fewer when not visible)."""
    ids, counts = np.unique(instance, return_counts=True)
    objs = [
        (int(c), int(i))
        for i, c in zip(ids, counts, strict=True)
        if int(i) in raster.instances and raster.instances[int(i)].kind == "object" and c >= 200
    ]
    objs.sort(reverse=True)
    dets = []
    for _, iid in objs[:k]:
        mask = instance == iid
        vs, us = np.nonzero(mask)
        box = (int(us.min()), int(vs.min()), int(us.max()) + 1, int(vs.max()) + 1)
        label = raster.instances[iid].category
        dets.append(Detection(label=label, score=0.8, box=box, mask=mask))
    return dets


def stats(times: list[float]) -> tuple[float, float, int]:
    ms = np.array(times) * 1e3
    return float(np.median(ms)), float(np.percentile(ms, 90)), len(ms)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--frames", type=int, default=150)
    ap.add_argument("--repeats", type=int, default=3, help="timed passes over the frames")
    args = ap.parse_args()
    pinned = "no"
    if hasattr(os, "sched_setaffinity"):
        cpu = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        pinned = f"cpu {cpu}"
    cam = CameraConfig()  # 640×480, hfov 79°, depth 0.5–5 m
    cfg = MappingConfig()
    raster = rasterize(generate_house(0))
    renderer = Renderer(raster, cam)
    poses = free_poses(raster, args.frames)
    frames = [(p, renderer.render(p)) for p in poses]
    k = cam.intrinsics

    vm = ValueMap(MapStack(cfg.resolution), k, cam.max_depth, cfg.values)
    for p, out in frames[:5]:
        vm.update(0.5, out.depth, p)  # warm-up
    vt: list[float] = []
    for rep in range(args.repeats):
        for i, (p, out) in enumerate(frames):
            t0 = time.perf_counter()
            vm.update(0.2 + 0.001 * ((i + rep) % 500), out.depth, p)
            vt.append(time.perf_counter() - t0)

    rows = [("ValueMap.update", *stats(vt))]
    inputs_1: list[tuple[Pose, np.ndarray, list[Detection]]] = []
    for n_det in (1, 2, 3):
        om = ObjectMap(MapStack(cfg.resolution), k, cam.height_m, cam.max_depth, cfg.objects)
        inputs = [
            (p, out.depth, dets)
            for p, out in frames
            if len(dets := detections_of(raster, out.instance, n_det)) == n_det
        ]
        for p, d, dets in inputs[:3]:
            om.add(dets, d, p, 0)  # warm-up
        ot: list[float] = []
        for rep in range(args.repeats):
            for step, (p, d, dets) in enumerate(inputs):
                t0 = time.perf_counter()
                om.add(dets, d, p, rep * len(inputs) + step)
                ot.append(time.perf_counter() - t0)
        if n_det == 1:
            inputs_1 = inputs
        if ot:
            rows.append((f"ObjectMap.add, {n_det} detection(s)", *stats(ot)))
        print_note = f"{len(om)} candidates after {len(ot)} adds"
        rows[-1] = (f"{rows[-1][0]} ({print_note})", *rows[-1][1:])

    # ObjectMap.project (AVV's candidate crop when the detector missed): each frame's largest
    # object as a fresh candidate, projected back into that frame (the visible case: hull
    # fill and depth test run; an occluded or out-of-frame candidate returns earlier)
    pt: list[float] = []
    for p, d, dets in (x for x in inputs_1 if x[2]):
        om = ObjectMap(MapStack(cfg.resolution), k, cam.height_m, cam.max_depth, cfg.objects)
        ids = om.add(dets[:1], d, p, 0)
        if not ids:
            continue
        cand = om.get(ids[0])
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            om.project(cand, d, p)
            pt.append(time.perf_counter() - t0)
    if pt:
        rows.append(("ObjectMap.project, a visible candidate", *stats(pt)))

    print(
        f"640x480, pinned: {pinned}, frames: {len(frames)}, passes: {args.repeats}, "
        f"value map grid at the end: {vm.maps.spec.rows}x{vm.maps.spec.cols}\n"
    )
    print("| operation | median (ms) | p90 (ms) | calls |")
    print("|---|---|---|---|")
    for name, med, p90, n in rows:
        print(f"| {name} | {med:.3f} | {p90:.3f} | {n} |")


if __name__ == "__main__":
    main()
