"""Benchmark ``Renderer.render``: median and p90 over random poses, pinned to one core.

Usage: ``python benchmarks/bench_render.py [--width W --height H] [--repeats N]``.  Without
``--width/--height`` it times 640×480 and 320×240.  Uses a generated house (seed 0) when
``sapnav_bt.sim.generator.generate_house`` exists, otherwise a hand-built four-room house.
"""

from __future__ import annotations

import argparse
import importlib
import math
import os
import time

import numpy as np

from sapnav_bt.core.config import CameraConfig
from sapnav_bt.core.types import Pose
from sapnav_bt.sim.house import Area, Door, House, HouseObject, Room, Wall
from sapnav_bt.sim.raster import WorldRaster, rasterize
from sapnav_bt.sim.render import Renderer


def _hand_built() -> House:
    """Four 5×4 m rooms in a 2×2 block with doors and a few objects."""
    rooms, walls, doors, objects = [], [], [], []
    kinds = ["living room", "kitchen", "bedroom", "office"]
    for i, kind in enumerate(kinds):
        x0, y0 = 5.0 * (i % 2), 4.0 * (i // 2)
        rooms.append(Room(id=f"r{i}", areas=[Area(type=kind, rects=[(x0, y0, x0 + 5, y0 + 4)])]))
        for j, (dx, dy) in enumerate([(1.2, 1.0), (3.5, 2.8), (2.5, 1.6)]):
            objects.append(
                HouseObject(
                    id=f"o{i}_{j}",
                    category="box",
                    room=f"r{i}",
                    x=x0 + dx,
                    y=y0 + dy,
                    width=0.6,
                    depth=0.5,
                    top=0.4 + 0.3 * j,
                    colour=["red", "blue", "green"][j],
                    material="wood",
                    size="medium",
                    shape="square",
                )
            )
    for k, (a, b, c, d) in enumerate(
        [(0, 0, 10, 0), (0, 8, 10, 8), (0, 0, 0, 8), (10, 0, 10, 8), (5, 0, 5, 8), (0, 4, 10, 4)]
    ):
        walls.append(Wall(id=f"w{k}", x0=a, y0=b, x1=c, y1=d))
    doors += [
        Door(id="d0", x=5.0, y=2.0, axis="y", rooms=("r0", "r1")),
        Door(id="d1", x=5.0, y=6.0, axis="y", rooms=("r2", "r3")),
        Door(id="d2", x=2.5, y=4.0, axis="x", rooms=("r0", "r2")),
        Door(id="d3", x=7.5, y=4.0, axis="x", rooms=("r1", "r3")),
    ]
    return House(rooms=rooms, walls=walls, doors=doors, objects=objects)


def build_house() -> tuple[House, str]:
    """A generated house of seed 0 if the generator exists, else the hand-built one."""
    try:
        gen = importlib.import_module("sapnav_bt.sim.generator")
        return gen.generate_house(0), "generated (seed 0)"
    except (ImportError, AttributeError):
        return _hand_built(), "hand-built (4 rooms)"


def free_poses(raster: WorldRaster, n: int, seed: int = 0) -> list[Pose]:
    """Random poses on free floor inside rooms (no column in the cell)."""
    rng = np.random.default_rng(seed)
    free = np.argwhere((raster.top == 0) & (raster.room_index >= 0))
    picks = free[rng.integers(0, len(free), n)]
    xs, ys = raster.spec.cell_to_world(picks[:, 0], picks[:, 1])
    yaws = rng.uniform(-math.pi, math.pi, n)
    return [
        Pose(x=float(x), y=float(y), yaw=float(t)) for x, y, t in zip(xs, ys, yaws, strict=True)
    ]


def time_renderer(
    raster: WorldRaster, width: int, height: int, repeats: int
) -> tuple[float, float]:
    """Median and p90 render time (ms) over ``repeats`` poses."""
    renderer = Renderer(raster, CameraConfig(width=width, height=height))
    poses = free_poses(raster, repeats)
    for p in poses[:5]:
        renderer.render(p)  # warm up
    times = []
    for p in poses:
        t0 = time.perf_counter()
        renderer.render(p)
        times.append(time.perf_counter() - t0)
    ms = np.array(times) * 1e3
    return float(np.median(ms)), float(np.percentile(ms, 90))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--width", type=int, default=None)
    ap.add_argument("--height", type=int, default=None)
    ap.add_argument("--repeats", type=int, default=200)
    args = ap.parse_args()
    pinned = "no"
    if hasattr(os, "sched_setaffinity"):
        cpu = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        pinned = f"cpu {cpu}"
    house, kind = build_house()
    raster = rasterize(house)
    sizes = [(640, 480), (320, 240)]
    if args.width and args.height:
        sizes = [(args.width, args.height)]
    print(
        f"house: {kind}, grid {raster.spec.rows}x{raster.spec.cols}, pinned: {pinned}, "
        f"poses: {args.repeats}\n"
    )
    print("| resolution | median (ms) | p90 (ms) |")
    print("|---|---|---|")
    for w, h in sizes:
        med, p90 = time_renderer(raster, w, h, args.repeats)
        print(f"| {w}x{h} | {med:.2f} | {p90:.2f} |")


if __name__ == "__main__":
    main()
