"""``mapping.planner.coarse_corridor`` (approximate cold planning) against the exact planner.

The switch makes a cold plan run a coarse wave first and the fine wave only in a corridor
around the coarse routes.  It is off by default (published results assume the exact planner);
when on, its paths must stay close to the exact planner's on the same maps: length within
2 %, no path sample in an obstacle, an explored non-navigable cell or the agent-radius margin
of a known obstacle in unexplored space, and a path exactly when the exact planner finds one.
Maps: the benchmark's houses (fully and half explored) and generated houses (fully explored
and seen only within a few metres of the middle, so many goals lie in unexplored space).
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path as FilePath
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt
import pytest

from sapnav_bt.core.config import PlannerConfig, SapNavConfig
from sapnav_bt.core.errors import PlanningError
from sapnav_bt.core.grid import GridSpec
from sapnav_bt.mapping.planner import Path, Planner

ROOT = FilePath(__file__).resolve().parents[2]
RADIUS = 0.18
Bool = npt.NDArray[np.bool_]
Layers = tuple[GridSpec, Bool, Bool, Bool]
CORRIDOR = PlannerConfig(coarse_corridor=True)


def _bench() -> Any:
    spec = importlib.util.spec_from_file_location(
        "bench_planner", ROOT / "benchmarks" / "bench_planner.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


B = _bench()


def _maps() -> list[tuple[str, Layers, list[tuple[float, float]], list[tuple[float, float]]]]:
    """``(name, layers, starts, goals)``: starts on the agent's navigable cells, goals on
    the house's free floor (so some are untraversable on the agent's map and snap)."""
    out = []
    for seed in (3, 4, 5):
        spec, obstacle = B.house_grid(seed)
        full = np.ones(spec.shape, dtype=bool)
        half = np.zeros(spec.shape, dtype=bool)
        half[:, : spec.cols // 2] = True
        goals = B.random_cells(
            B.navigable_of(spec, obstacle, full), spec, 16, np.random.default_rng(seed)
        )
        for name, exp in (("full", full), ("half", half)):
            nav = B.navigable_of(spec, obstacle, exp)
            starts = B.random_cells(nav, spec, 16, np.random.default_rng(seed + 50))
            out.append((f"bench-{seed}-{name}", (spec, nav, exp, obstacle), starts, goals))
    for seed, radius in ((100, None), (101, 4.0), (102, None), (103, 6.0)):
        spec, obstacle, explored, nav, free = B.generated_map(seed, radius)
        floor = free & B.navigable_of(spec, ~free, np.ones(spec.shape, dtype=bool))
        goals = B.random_cells(floor, spec, 16, np.random.default_rng(seed))
        starts = B.random_cells(nav, spec, 16, np.random.default_rng(seed + 50))
        out.append((f"house-{seed}-{radius}", (spec, nav, explored, obstacle), starts, goals))
    return out


MAPS = _maps()


def _traversable(spec: GridSpec, nav: Bool, exp: Bool, obs: Bool) -> Bool:
    """Cells the planner may cross: known navigable space, or unexplored space farther than
    the agent radius from every known obstacle."""
    n = math.floor(RADIUS / spec.resolution + 1e-9)
    yy, xx = np.mgrid[-n : n + 1, -n : n + 1]
    disc = (np.hypot(yy, xx) * spec.resolution <= RADIUS + 1e-9).astype(np.uint8)
    near = cv2.dilate(obs.view(np.uint8), disc) > 0
    out: Bool = (exp & nav & ~obs) | (~exp & ~obs & ~near)
    return out


def _blocked_samples(path: Path, spec: GridSpec, trav: Bool) -> int:
    """Path samples (every 1 cm) in untraversable cells, after a snapped start's first hop."""
    pts = np.asarray(path.waypoints)
    r0, c0 = spec.cell_of(*pts[0])
    bad = 0
    for i in range(len(pts) - 1):
        if i == 0 and not trav[r0, c0]:
            continue  # the start was snapped to the nearest traversable cell
        seg = pts[i + 1] - pts[i]
        t = np.linspace(0.0, 1.0, max(math.ceil(float(np.hypot(*seg)) / 0.01), 1) + 1)
        q = pts[i] + t[:, None] * seg
        rows, cols = spec.world_to_cell(q[:, 0], q[:, 1])
        bad += int((~trav[rows, cols]).sum())
    return bad


def _plan(planner: Planner, layers: Layers, s: object, g: object, many: bool) -> Path | str:
    spec, nav, exp, obs = layers
    try:
        if many:
            return planner.plan_to_any(spec, nav, exp, obs, s, g, 0.25)  # type: ignore[arg-type]
        return planner.plan(spec, nav, exp, obs, s, g)  # type: ignore[arg-type]
    except PlanningError as exc:
        return str(exc)


def _close(exact: Path, approx: Path) -> bool:
    if exact.length_m < 1e-9:
        return approx.length_m < 1e-9
    return abs(approx.length_m / exact.length_m - 1.0) <= 0.02


@pytest.mark.parametrize("name", [m[0] for m in MAPS])
def test_corridor_paths_match_the_exact_planner(name: str) -> None:
    _, layers, starts, goals = next(m for m in MAPS if m[0] == name)
    trav = _traversable(*layers)
    exact, approx = Planner(PlannerConfig(), RADIUS), Planner(CORRIDOR, RADIUS)
    ok = 0
    for s, g in zip(starts, goals, strict=True):
        e, a = _plan(exact, layers, s, g, False), _plan(approx, layers, s, g, False)
        assert isinstance(e, str) == isinstance(a, str), (s, g, e, a)
        if isinstance(e, str) or isinstance(a, str):
            assert e == a  # the corridor found nothing: the exact wave's own error
            continue
        ok += 1
        assert _close(e, a), (s, g, e.length_m, a.length_m)
        assert a.reached_goal_region == e.reached_goal_region
        assert a.cost <= e.cost * 1.02 + 1e-9
        assert _blocked_samples(a, layers[0], trav) == 0
        assert _blocked_samples(e, layers[0], trav) == 0  # the check itself is fair
    assert ok >= len(starts) // 2
    # the corridor did the work (not the exact fallback) in most plans
    assert approx.corridor_fields >= 0.75 * ok
    assert approx.corridor_fields + approx.corridor_fallbacks == approx.cache_misses


def test_corridor_plans_to_any_of_several_goals() -> None:
    rng = np.random.default_rng(3)
    checked = 0
    for _, layers, starts, goals in MAPS[::2]:
        exact, approx = Planner(PlannerConfig(), RADIUS), Planner(CORRIDOR, RADIUS)
        trav = _traversable(*layers)
        for s in starts[:4]:
            gs = [goals[int(i)] for i in rng.choice(len(goals), 6, replace=False)]
            e, a = _plan(exact, layers, s, gs, True), _plan(approx, layers, s, gs, True)
            assert isinstance(e, str) == isinstance(a, str)
            if isinstance(e, Path) and isinstance(a, Path):
                assert a.cost <= e.cost * 1.02 + 1e-9
                assert _close(e, a) or a.goal_index != e.goal_index  # another, as cheap, goal
                assert _blocked_samples(a, layers[0], trav) == 0
                checked += 1
    assert checked >= 10


def test_corridor_field_is_reused_while_the_agent_walks() -> None:
    """Warm replans reuse the corridor field; a start outside it computes a new one."""
    _, layers, starts, goals = MAPS[0]
    spec, nav, exp, obs = layers
    approx, exact = Planner(CORRIDOR, RADIUS), Planner(PlannerConfig(), RADIUS)
    s, g = starts[0], goals[0]
    first = approx.plan(spec, nav, exp, obs, s, g, map_version=1)
    misses = approx.cache_misses
    for d in (0.25, 0.5, 1.0, 2.0):
        p = first.point_at(d)
        a = approx.plan(spec, nav, exp, obs, p, g, map_version=1)
        assert _close(exact.plan(spec, nav, exp, obs, p, g), a)
    assert approx.cache_misses == misses
    fld = next(iter(approx._cache.values()))
    assert np.isfinite(fld.cost).sum() < 0.5 * nav.sum()  # a corridor, not the house

    def outside(q: tuple[float, float]) -> bool:
        r, c = spec.cell_of(*q)
        r, c = r - fld.r0, c - fld.c0
        inside = 0 <= r < fld.cost.shape[0] and 0 <= c < fld.cost.shape[1]
        return (
            not inside
            or not np.isfinite(fld.cost[max(r - 8, 0) : r + 9, max(c - 8, 0) : c + 9]).any()
        )

    far = next(q for q in starts if outside(q))
    a = approx.plan(spec, nav, exp, obs, far, g, map_version=1)
    assert approx.cache_misses == misses + 1
    assert _close(exact.plan(spec, nav, exp, obs, far, g), a)


def test_corridor_falls_back_to_the_exact_wave_when_the_coarse_route_is_false() -> None:
    """A wall thinner than the coarse cells looks open to the coarse wave; the corridor wave
    cannot cross it, so the exact wave plans (the same path as the exact planner)."""
    spec = GridSpec.covering(0.0, 0.0, 8.0, 8.0, 0.05)
    exp = np.ones(spec.shape, dtype=bool)
    obs = np.zeros(spec.shape, dtype=bool)
    nav = np.ones(spec.shape, dtype=bool)
    nav[81:86, :] = False  # 5 untraversable rows straddling two coarse rows (4 cells each)
    nav[81:86, 140:156] = True  # the way through, far to the right
    start, goal = (2.0, 3.0), (2.0, 5.5)
    approx = Planner(CORRIDOR, RADIUS)
    a = approx.plan(spec, nav, exp, obs, start, goal)
    e = Planner(PlannerConfig(), RADIUS).plan(spec, nav, exp, obs, start, goal)
    assert approx.corridor_fallbacks == 1 and approx.corridor_fields == 0
    assert a == e
    assert a.length_m > 8.0  # round by the gap


def test_corridor_is_off_by_default() -> None:
    assert PlannerConfig().coarse_corridor is False
    assert SapNavConfig().mapping.planner.coarse_corridor is False
    _, (spec, nav, exp, obs), starts, goals = MAPS[0]
    planner = Planner(PlannerConfig(), RADIUS)
    planner.plan(spec, nav, exp, obs, starts[1], goals[1])
    assert planner.corridor_fields == 0 and planner.corridor_fallbacks == 0
    with pytest.raises(ValueError, match="corridor_factor"):
        PlannerConfig(corridor_factor=1)
