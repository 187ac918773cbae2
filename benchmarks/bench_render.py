"""Benchmark ``Renderer.render``: median and p90 over random poses, pinned to one core.

Usage: ``python benchmarks/bench_render.py [--width W --height H] [--repeats N]
[--largest-of N] [--furnishing classic|dense|both]``.  Without ``--width/--height`` it times
640×480 and 320×240.  Uses a generated house (seed 0; with ``--largest-of N`` the largest
floor area among seeds 0..N-1) when ``sapnav_bt.sim.generator.generate_house`` exists,
otherwise a hand-built four-room house.  ``--furnishing both`` times the same seed furnished
``classic`` and ``dense`` (GeneratorConfig.furnishing) one after the other.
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


def build_house(seed: int = 0, furnishing: str | None = None) -> tuple[House, str]:
    """A generated house of ``seed`` if the generator exists, else the hand-built one."""
    try:
        gen = importlib.import_module("sapnav_bt.sim.generator")
        if furnishing is None:
            return gen.generate_house(seed), f"generated (seed {seed})"
        house = gen.generate_house(seed, gen.GeneratorConfig(furnishing=furnishing))
        return house, f"generated (seed {seed}, {furnishing}, {len(house.objects)} objects)"
    except (ImportError, AttributeError):
        return _hand_built(), "hand-built (4 rooms)"


def largest_seed(n: int) -> int:
    """The seed in ``0..n-1`` whose classic house has the largest floor area."""
    gen = importlib.import_module("sapnav_bt.sim.generator")
    cfg = gen.GeneratorConfig(furnishing="classic")
    return max(range(n), key=lambda s: gen.generate_house(s, cfg).floor_area_m2)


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
    ap.add_argument("--largest-of", type=int, default=0, help="largest house of seeds 0..N-1")
    ap.add_argument("--furnishing", choices=["classic", "dense", "both"], default=None)
    args = ap.parse_args()
    pinned = "no"
    if hasattr(os, "sched_setaffinity"):
        cpu = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        pinned = f"cpu {cpu}"
    seed = largest_seed(args.largest_of) if args.largest_of else 0
    modes: list[str | None] = (
        ["classic", "dense"] if args.furnishing == "both" else [args.furnishing]
    )
    sizes = [(640, 480), (320, 240)]
    if args.width and args.height:
        sizes = [(args.width, args.height)]
    if args.furnishing == "both":
        _interleaved(seed, sizes, args.repeats, pinned)
        return
    for mode in modes:
        house, kind = build_house(seed, mode)
        raster = rasterize(house)
        print(
            f"house: {kind}, {house.floor_area_m2:.0f} m², grid {raster.spec.rows}x"
            f"{raster.spec.cols}, pinned: {pinned}, poses: {args.repeats}\n"
        )
        print("| resolution | median (ms) | p90 (ms) |")
        print("|---|---|---|")
        for w, h in sizes:
            med, p90 = time_renderer(raster, w, h, args.repeats)
            print(f"| {w}x{h} | {med:.2f} | {p90:.2f} |")
        print()


def _interleaved(seed: int, sizes: list[tuple[int, int]], repeats: int, pinned: str) -> None:
    """Classic and dense furnishing of one seed, rendered alternately from the same poses.

    Alternating the two renders pose by pose makes the comparison fair on a loaded machine:
    both see the same load; the paired ratio (dense / classic per pose) is reported too.
    """
    worlds = [build_house(seed, m) for m in ("classic", "dense")]
    rasters = [rasterize(h) for h, _ in worlds]
    free = (rasters[1].top == 0) & (rasters[1].room_index >= 0)  # free in both worlds
    rng = np.random.default_rng(0)
    cells = np.argwhere(free)
    picks = cells[rng.integers(0, len(cells), repeats)]
    xs, ys = rasters[1].spec.cell_to_world(picks[:, 0], picks[:, 1])
    yaws = rng.uniform(-math.pi, math.pi, repeats)
    poses = [
        Pose(x=float(x), y=float(y), yaw=float(t)) for x, y, t in zip(xs, ys, yaws, strict=True)
    ]
    for (house, kind), r in zip(worlds, rasters, strict=True):
        print(f"house: {kind}, {house.floor_area_m2:.0f} m², grid {r.spec.rows}x{r.spec.cols}")
    print(f"pinned: {pinned}, poses: {repeats}, classic and dense rendered alternately\n")
    print(
        "| resolution | classic median / p90 (ms) | dense median / p90 (ms) "
        "| dense / classic (paired median) |"
    )
    print("|---|---|---|---|")
    for w, h in sizes:
        rends = [Renderer(r, CameraConfig(width=w, height=h)) for r in rasters]
        for p in poses[:5]:
            for rd in rends:
                rd.render(p)
        t = np.zeros((2, repeats))
        for i, p in enumerate(poses):
            for k in (0, 1) if i % 2 == 0 else (1, 0):
                t0 = time.perf_counter()
                rends[k].render(p)
                t[k, i] = time.perf_counter() - t0
        ms = t * 1e3
        ratio = float(np.median(ms[1] / ms[0]))
        print(
            f"| {w}x{h} | {np.median(ms[0]):.2f} / {np.percentile(ms[0], 90):.2f} | "
            f"{np.median(ms[1]):.2f} / {np.percentile(ms[1], 90):.2f} | {ratio:.2f} |"
        )


if __name__ == "__main__":
    main()
