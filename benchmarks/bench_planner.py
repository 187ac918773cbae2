"""Benchmark ``Planner.plan``: cold (new goal → new fast-marching field) and warm (cached).

Usage: ``python benchmarks/bench_planner.py [--repeats N] [--seed S] [--corridor]``, and the
interleaved A/B against an older checkout: ``git archive <commit> | tar -x -C /tmp/old`` then
``python benchmarks/bench_planner.py --base /tmp/old [--repeats N] [--rounds R]``.  Pinned to
one core.  The map is 20 × 15 m at 5 cm (400 × 300 cells): a 4 × 3 block of 5 × 5 m rooms with
0.1 m walls, 0.9 m doors between neighbours and random furniture boxes; ``navigable`` is the
explored free space with more than the agent radius of clearance.  Scenarios:

* cold, fully explored: random start/goal pairs, a new goal every call (worst case window);
* cold, partly explored: only the left half of the house explored (goal may be in unknown);
* cold, plan_to_any: 20 random goals at once (frontier selection);
* warm: the agent walks along the first path, replanning to the same goal every step with
  an unchanged ``map_version`` (descent + shortcutting only).

``--corridor`` adds the cold rows with ``mapping.planner.coarse_corridor`` on (approximate).
``--base`` times, call by call in rotating order, the old checkout's planner, today's (exact:
its plans are checked equal to the old ones) and today's with ``coarse_corridor``, on the same
cold inputs (never cached), and prints the medians, their ratios and the load average.
"""

from __future__ import annotations

import argparse
import logging
import os
import sys
import time
import types
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from scipy import ndimage

from sapnav_bt.core.config import PlannerConfig
from sapnav_bt.core.errors import PlanningError
from sapnav_bt.core.grid import GridSpec
from sapnav_bt.mapping.planner import Planner

log = logging.getLogger("bench_planner")
Bool = npt.NDArray[np.bool_]
RADIUS = 0.18


def house_grid(seed: int) -> tuple[GridSpec, Bool]:
    """Obstacle cells of a 20 × 15 m house of 12 rooms with doors and furniture."""
    spec = GridSpec.covering(0.0, 0.0, 20.0, 15.0, 0.05)
    obstacle = np.zeros(spec.shape, dtype=bool)
    rng = np.random.default_rng(seed)

    def fill(x0: float, y0: float, x1: float, y1: float, value: bool = True) -> None:
        r0, c0 = spec.cell_of(x0, y0)
        r1, c1 = spec.cell_of(x1, y1)
        obstacle[max(r0, 0) : max(r1, 0), max(c0, 0) : max(c1, 0)] = value

    for x in np.arange(0.0, 20.01, 5.0):  # vertical walls
        fill(x - 0.05, 0.0, x + 0.05, 15.0)
    for y in np.arange(0.0, 15.01, 5.0):  # horizontal walls
        fill(0.0, y - 0.05, 20.0, y + 0.05)
    for i in range(4):
        for j in range(3):
            x0, y0 = 5.0 * i, 5.0 * j
            if i < 3:  # door east
                dy = y0 + rng.uniform(0.8, 3.3)
                fill(x0 + 4.9, dy, x0 + 5.1, dy + 0.9, False)
            if j < 2:  # door north
                dx = x0 + rng.uniform(0.8, 3.3)
                fill(dx, y0 + 4.9, dx + 0.9, y0 + 5.1, False)
            for _ in range(int(rng.integers(2, 5))):  # furniture, not blocking doors fully
                w, d = rng.uniform(0.4, 1.6), rng.uniform(0.4, 1.0)
                fx = x0 + rng.uniform(0.6, 4.4 - w)
                fy = y0 + rng.uniform(0.6, 4.4 - d)
                fill(fx, fy, fx + w, fy + d)
    return spec, obstacle


def navigable_of(spec: GridSpec, obstacle: Bool, explored: Bool) -> Bool:
    """Explored non-obstacle cells with more than the agent radius of clearance."""
    clearance = ndimage.distance_transform_edt(~obstacle) * spec.resolution
    out: Bool = explored & ~obstacle & (clearance > RADIUS)
    return out


def generated_map(
    seed: int, explored_radius: float | None = None
) -> tuple[GridSpec, Bool, Bool, Bool, Bool]:
    """``(spec, obstacle, explored, navigable, free)`` of a generated house (``sim``).

    ``free`` is the simulator's free floor.  With ``explored_radius`` the agent has seen
    only the disc of that radius around a navigable cell near the house's centre: obstacles
    are known there only (unexplored space beyond is traversable at ``unknown_cost``), as on
    the agent's own map; without it the whole house is explored.  ``navigable`` keeps the
    agent's radius plus the default 0.07 m safety margin from known obstacles.
    """
    from sapnav_bt.sim.generator import generate_house
    from sapnav_bt.sim.navgrid import NavGrid
    from sapnav_bt.sim.raster import rasterize_cached

    grid = NavGrid.from_raster(rasterize_cached(generate_house(seed)), agent_radius=RADIUS)
    spec, free = grid.spec, grid.free
    if explored_radius is None:
        explored = np.ones(spec.shape, dtype=bool)
    else:
        cells = np.argwhere(grid.navigable)
        centre = cells.mean(axis=0)
        r, c = cells[int(np.argmin(((cells - centre) ** 2).sum(axis=1)))]
        rr, cc = np.mgrid[0 : spec.rows, 0 : spec.cols]
        explored = np.hypot(rr - r, cc - c) * spec.resolution <= explored_radius
    obstacle = ~free & explored
    clearance = ndimage.distance_transform_edt(~obstacle) * spec.resolution
    navigable = explored & ~obstacle & (clearance > RADIUS + 0.07)
    return spec, obstacle, explored, navigable, free


def random_cells(
    nav: Bool, spec: GridSpec, n: int, rng: np.random.Generator
) -> list[tuple[float, float]]:
    cells = np.argwhere(nav)
    picks = cells[rng.integers(0, len(cells), n)]
    xs, ys = spec.cell_to_world(picks[:, 0], picks[:, 1])
    return [(float(x), float(y)) for x, y in zip(xs, ys, strict=True)]


def timed(fn: Callable[..., object], *args: object, **kwargs: object) -> float | None:
    """Milliseconds one call takes (None when it raised PlanningError)."""
    t0 = time.perf_counter()
    try:
        fn(*args, **kwargs)
    except PlanningError:
        return None
    return (time.perf_counter() - t0) * 1e3


def stats(ms: list[float]) -> str:
    a = np.asarray(ms)
    return f"{np.median(a):.2f} | {np.percentile(a, 90):.2f} | {a.max():.2f} | {len(a)}"


def _outcome(fn: Callable[..., Any], *args: object, **kwargs: object) -> object:
    """A plan's fields (or the error's text), to compare two planners' answers."""
    try:
        p = fn(*args, **kwargs)
    except PlanningError as exc:
        return str(exc)
    return (p.waypoints, p.length_m, p.reached_goal_region, p.cost, p.goal_index)


def _old_planner(base: Path) -> types.ModuleType:
    """``sapnav_bt/mapping/planner.py`` of the checkout at ``base``, beside today's."""
    path = base / "sapnav_bt" / "mapping" / "planner.py"
    mod = types.ModuleType("sapnav_bt.mapping._ab_planner")
    mod.__package__ = "sapnav_bt.mapping"
    mod.__file__ = str(path)
    sys.modules[mod.__name__] = mod
    exec(compile(path.read_text(), str(path), "exec"), mod.__dict__)
    return mod


def ab(base: Path, n: int, rounds: int, seed: int) -> None:
    """Interleaved A/B of cold plans: old checkout, today's exact planner, coarse_corridor."""
    old = _old_planner(base)
    spec, obstacle = house_grid(seed)
    full = np.ones(spec.shape, dtype=bool)
    nav_full = navigable_of(spec, obstacle, full)
    half = np.zeros(spec.shape, dtype=bool)
    half[:, : spec.cols // 2] = True
    nav_half = navigable_of(spec, obstacle, half)
    rng = np.random.default_rng(seed)
    cfg = PlannerConfig()
    corridor = PlannerConfig(coarse_corridor=True)
    print(f"load average before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print("| scenario (cold) | old median / p90 | exact median / p90 | ×old/exact |", end="")
    print(" coarse_corridor median / p90 | ×old/corridor | exact plans = old | n |")
    print("|---|---|---|---|---|---|---|---|")
    best: list[tuple[str, list[float]]] = []
    for name, nav, exp, many in (
        ("fully explored", nav_full, full, False),
        ("half explored", nav_half, half, False),
        ("plan_to_any, 20 goals", nav_full, full, True),
    ):
        starts = random_cells(nav, spec, n, rng)
        goals = [random_cells(nav_full, spec, 20 if many else 1, rng) for _ in range(n)]
        planners = [old.Planner(cfg, RADIUS), Planner(cfg, RADIUS), Planner(corridor, RADIUS)]
        times: list[list[float]] = [[], [], []]
        same = 0
        for r in range(rounds):
            for k, (s, g) in enumerate(zip(starts, goals, strict=True)):
                out: list[object] = [None, None, None]
                for j in range(3):
                    i = (j + k + r) % 3  # rotate the order
                    p = planners[i]
                    fn = p.plan_to_any if many else p.plan
                    t0 = time.perf_counter()
                    out[i] = _outcome(fn, spec, nav, exp, obstacle, s, g if many else g[0])
                    times[i].append((time.perf_counter() - t0) * 1e3)
                same += out[0] == out[1]
        m = [float(np.median(t)) for t in times]
        p90 = [float(np.percentile(t, 90)) for t in times]
        # the fastest of the rounds per input, then the median: less hit by other work
        b = [float(np.median(np.asarray(t).reshape(rounds, n).min(axis=0))) for t in times]
        print(
            f"| {name} | {m[0]:.2f} / {p90[0]:.2f} | {m[1]:.2f} / {p90[1]:.2f} | "
            f"×{m[0] / m[1]:.2f} | {m[2]:.2f} / {p90[2]:.2f} | ×{m[0] / m[2]:.2f} | "
            f"{same}/{n * rounds} | {n * rounds} |"
        )
        best.append((name, b))
    print("\nmedian over inputs of the fastest round (ms): old | exact | coarse_corridor")
    for name, b in best:
        ratios = f"(×{b[0] / b[1]:.2f}) | {b[2]:.2f} (×{b[0] / b[2]:.2f})"
        print(f"  {name}: {b[0]:.2f} | {b[1]:.2f} {ratios}")
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=100)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--corridor", action="store_true", help="also time coarse_corridor")
    ap.add_argument("--base", type=Path, default=None, help="A/B against this old checkout")
    ap.add_argument("--rounds", type=int, default=3, help="--base: passes over the inputs")
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING)
    pinned = "no"
    if hasattr(os, "sched_setaffinity"):
        cpu = min(os.sched_getaffinity(0))
        os.sched_setaffinity(0, {cpu})
        pinned = f"cpu {cpu}"
    if args.base is not None:
        print(f"map 300x400 cells (20 x 15 m at 5 cm), pinned: {pinned}")
        ab(args.base, args.repeats, args.rounds, args.seed)
        return
    spec, obstacle = house_grid(args.seed)
    full = np.ones(spec.shape, dtype=bool)
    nav_full = navigable_of(spec, obstacle, full)
    half = np.zeros(spec.shape, dtype=bool)
    half[:, : spec.cols // 2] = True
    nav_half = navigable_of(spec, obstacle, half)
    rng = np.random.default_rng(args.seed)
    cfg = PlannerConfig()
    n = args.repeats
    print(f"map {spec.rows}x{spec.cols} cells (20 x 15 m at 5 cm), pinned: {pinned}, n={n}\n")
    print("| scenario | median (ms) | p90 (ms) | max (ms) | n ok |")
    print("|---|---|---|---|---|")

    cold = [
        ("cold, fully explored", nav_full, full, cfg),
        ("cold, half explored", nav_half, half, cfg),
    ]
    if args.corridor:
        corridor = PlannerConfig(coarse_corridor=True)
        cold += [(f"{name}, coarse_corridor", nv, ex, corridor) for name, nv, ex, _ in cold]
    for name, nav, exp, config in cold:
        planner = Planner(config, RADIUS)
        starts = random_cells(nav, spec, n, rng)
        goals = random_cells(nav_full, spec, n, rng)
        ms = []
        for k, (s, g) in enumerate(zip(starts, goals, strict=True)):
            t = timed(planner.plan, spec, nav, exp, obstacle, s, g, map_version=k)
            if t is not None:
                ms.append(t)
        print(f"| {name} | {stats(ms)} |")

    planner = Planner(cfg, RADIUS)
    ms = []
    for k in range(n):
        s = random_cells(nav_full, spec, 1, rng)[0]
        gs = random_cells(nav_full, spec, 20, rng)
        t = timed(planner.plan_to_any, spec, nav_full, full, obstacle, s, gs, map_version=k)
        if t is not None:
            ms.append(t)
    print(f"| cold, plan_to_any (20 goals) | {stats(ms)} |")

    # warm: walk along paths, replanning to the same goal with the map unchanged
    planner = Planner(cfg, RADIUS)
    ms = []
    lengths = []
    trips = 0
    while len(ms) < 5 * n and trips < 50:
        trips += 1
        s, g = random_cells(nav_full, spec, 2, rng)
        try:
            path = planner.plan(spec, nav_full, full, obstacle, s, g, map_version=10_000 + trips)
        except PlanningError:
            continue
        lengths.append(path.length_m)
        d = 0.25
        while d < path.length_m:
            p = path.point_at(d)
            t = timed(
                planner.plan, spec, nav_full, full, obstacle, p, g, map_version=10_000 + trips
            )
            if t is not None:
                ms.append(t)
            d += 0.25
    print(f"| warm (cached field, agent walking) | {stats(ms)} |")
    print(
        f"\nwarm: {planner.cache_hits} hits / {planner.cache_misses} misses, "
        f"mean trip {np.mean(lengths):.1f} m; cold FMM is bounded by a travel-cost band of "
        f"{planner.narrow_factor} x unknown_cost x distance + 1 m"
    )


if __name__ == "__main__":
    main()
