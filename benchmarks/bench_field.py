"""Benchmark SubRoomField.update (S3, paper equation 2) at 640×480 on one core.

Each step back-projects a synthetic room view (floor up to a wall 1.5–4.5 m ahead, no return
past 5 m in some columns) with a ``SceneLogits`` of a 3 × 4 patch grid over the 14 indoor
room types, from poses that wander around a 10 m × 10 m area (so the shared map grows a few
times, as in an episode).  Prints median / p90 / max per update in milliseconds.
Usage: ``python benchmarks/bench_field.py [--steps N] [--stride S] [--cpu C]``.
"""

from __future__ import annotations

import argparse
import logging
import math
import os
import time

import numpy as np

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Intrinsics, Pose
from sapnav_bt.core.vocabulary import load_vocabulary
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.perception.answers import SceneLogits
from sapnav_bt.qssr.field import SubRoomField

log = logging.getLogger("bench_field")


def synthetic_depth(
    intr: Intrinsics, cam_h: float, wall: float, max_depth: float, rng: np.random.Generator
) -> np.ndarray:
    """Z-depth of a floor plane and a wall ``wall`` m ahead; some columns see nothing."""
    v = np.arange(intr.height, dtype=np.float64)[:, None]
    down = (v - intr.cy) / intr.fy  # per metre of z-depth
    with np.errstate(divide="ignore"):
        floor = np.where(down > 0, cam_h / down, np.inf)
    depth = np.minimum(floor, wall) * np.ones((1, intr.width))
    open_cols = rng.random(intr.width) < 0.1
    depth[:, open_cols] = floor
    depth[depth >= max_depth] = max_depth
    return depth.astype(np.float32)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--steps", type=int, default=500)
    ap.add_argument("--stride", type=int, default=None, help="field_depth_stride override")
    ap.add_argument("--cpu", type=int, default=0, help="core to pin to")
    args = ap.parse_args()
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {args.cpu})
    cfg = SapNavConfig()
    qcfg = (
        cfg.qssr
        if args.stride is None
        else cfg.qssr.model_copy(update={"field_depth_stride": args.stride})
    )
    cam = cfg.camera
    intr = cam.intrinsics
    types = load_vocabulary().room_types
    rng = np.random.default_rng(0)
    maps = MapStack(
        resolution=cfg.mapping.resolution,
        initial_size_m=cfg.mapping.initial_size_m,
        grow_margin_m=cfg.mapping.grow_margin_m,
    )
    field = SubRoomField(maps, intr, cam.height_m, cam.max_depth, types, qcfg)
    depths = [
        synthetic_depth(intr, cam.height_m, w, cam.max_depth, rng) for w in np.linspace(1.5, 4.5, 8)
    ]
    logits = [
        SceneLogits(room_types=types, logits=rng.normal(size=(3, 4, len(types))).astype(np.float32))
        for _ in range(8)
    ]
    times = []
    x, y, yaw = 0.0, 0.0, 0.0
    for k in range(args.steps + 10):
        yaw += math.radians(30) if rng.random() < 0.5 else 0.0
        x = float(np.clip(x + 0.25 * math.cos(yaw), -5, 5))
        y = float(np.clip(y + 0.25 * math.sin(yaw), -5, 5))
        pose = Pose(x=x, y=y, yaw=yaw)
        t0 = time.perf_counter()
        field.update(logits[k % 8], depths[k % 8], pose)
        dt = time.perf_counter() - t0
        if k >= 10:  # warm-up: lookup tables, first growth
            times.append(dt * 1e3)
    t = np.array(times)
    log.info(
        "SubRoomField.update 640x480, 3x4 patches x %d types, stride %d, %d samples/view: "
        "median %.3f ms, p90 %.3f ms, max %.3f ms (%d steps, map %s)",
        len(types),
        qcfg.field_depth_stride,
        field.projector.u.size,
        float(np.median(t)),
        float(np.percentile(t, 90)),
        float(t.max()),
        t.size,
        maps.spec.shape,
    )


if __name__ == "__main__":
    main()
