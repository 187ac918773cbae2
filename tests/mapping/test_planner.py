"""Tests of the fast-marching planner on hand-built grids (sapnav_bt.mapping.planner)."""

from __future__ import annotations

import itertools
import math

import numpy as np
import numpy.typing as npt
import pytest
from scipy import ndimage

from sapnav_bt.core.config import PlannerConfig
from sapnav_bt.core.errors import PlanningError
from sapnav_bt.core.grid import GridSpec
from sapnav_bt.mapping.planner import Path, Planner

RADIUS = 0.18
RES = 0.05
Bool = npt.NDArray[np.bool_]


def make_spec(size_x: float = 10.0, size_y: float = 10.0) -> GridSpec:
    return GridSpec.covering(0.0, 0.0, size_x, size_y, RES)


def navigable_from(spec: GridSpec, obstacle: Bool, explored: Bool) -> Bool:
    """Explored cells whose centre is farther than the agent radius from every obstacle cell."""
    clearance = ndimage.distance_transform_edt(~obstacle) * spec.resolution
    out: Bool = explored & ~obstacle & (clearance > RADIUS)
    return out


def box(spec: GridSpec, x0: float, y0: float, x1: float, y1: float) -> Bool:
    """Cells whose centres lie in the box."""
    rr, cc = np.mgrid[0 : spec.rows, 0 : spec.cols]
    xs, ys = spec.cell_to_world(rr, cc)
    return (xs >= x0) & (xs < x1) & (ys >= y0) & (ys < y1)


def wall_with_gap(spec: GridSpec) -> Bool:
    """A vertical wall at x ∈ [5.0, 5.1) over the whole height, with a 1 m gap y ∈ [4.5, 5.5)."""
    return box(spec, 5.0, 0.0, 5.1, 10.0) & ~box(spec, 0.0, 4.5, 10.0, 5.5)


def samples(path: Path, step: float = 0.01) -> npt.NDArray[np.float64]:
    pts = np.asarray(path.waypoints)
    out = [pts[:1]]
    for a, b in itertools.pairwise(pts):
        n = max(math.ceil(np.hypot(*(b - a)) / step), 1)
        t = np.linspace(0.0, 1.0, n + 1)[1:, None]
        out.append(a + t * (b - a))
    return np.concatenate(out)


def in_cells(spec: GridSpec, mask: Bool, pts: npt.NDArray[np.float64]) -> Bool:
    r, c = spec.world_to_cell(pts[:, 0], pts[:, 1])
    return mask[r, c]


def fraction_in(spec: GridSpec, mask: Bool, path: Path) -> float:
    return float(in_cells(spec, mask, samples(path)).mean())


@pytest.fixture
def planner() -> Planner:
    return Planner(PlannerConfig(), RADIUS)


def test_path_goes_through_the_gap_and_stays_navigable(planner: Planner) -> None:
    spec = make_spec()
    obstacle = wall_with_gap(spec)
    explored = np.ones(spec.shape, dtype=bool)
    nav = navigable_from(spec, obstacle, explored)
    start, goal = (2.0, 2.0), (8.0, 2.0)
    path = planner.plan(spec, nav, explored, obstacle, start, goal)

    assert path.waypoints[0] == start
    assert path.waypoints[-1] == pytest.approx(goal)
    assert path.reached_goal_region
    pts = samples(path)
    assert in_cells(spec, nav, pts).all(), "path enters non-navigable cells"
    # it crosses the wall's line inside the gap
    crossing = pts[np.argmin(np.abs(pts[:, 0] - 5.05))]
    assert 4.5 + RADIUS - RES <= crossing[1] <= 5.5 - RADIUS + RES
    # analytic shortest: around the inflated wall ends at y = 4.5 + r (a lower bound, since
    # the inflated corners are rounded arcs and the grid boundary is discrete)
    y_c = 4.5 + RADIUS
    analytic = math.hypot(5.0 - 2.0, y_c - 2.0) + 0.1 + math.hypot(8.0 - 5.1, y_c - 2.0)
    assert analytic * 0.99 <= path.length_m <= analytic * 1.05
    assert path.cost == pytest.approx(path.length_m, rel=0.05)
    # simplified: a handful of waypoints, not one per cell
    assert len(path.waypoints) <= 8


def test_straight_path_in_open_space_is_one_segment(planner: Planner) -> None:
    spec = make_spec()
    obstacle = np.zeros(spec.shape, dtype=bool)
    explored = np.ones(spec.shape, dtype=bool)
    nav = navigable_from(spec, obstacle, explored)
    path = planner.plan(spec, nav, explored, obstacle, (1.0, 1.3), (8.7, 6.1))
    assert len(path.waypoints) == 2
    assert path.length_m == pytest.approx(math.hypot(7.7, 4.8), rel=1e-6)


def unknown_scene(spec: GridSpec) -> tuple[Bool, Bool, Bool]:
    """Free floor; explored: a bottom strip but for a block in its middle, and a bridge above.

    The straight line from (1, 0.75) to (9, 0.75) crosses 4 m of unexplored floor (cost 16
    at unknown_cost 3); the known detour over the bridge (y ∈ [2.5, 4)) is about 9.4 m.
    """
    obstacle = np.zeros(spec.shape, dtype=bool)
    explored = box(spec, 0.0, 0.0, 10.0, 2.5) & ~box(spec, 3.0, 0.0, 7.0, 2.5)
    explored |= box(spec, 2.0, 2.5, 8.0, 4.0)
    nav = navigable_from(spec, obstacle, explored)
    return nav, explored, obstacle


def test_high_unknown_cost_prefers_a_known_detour() -> None:
    spec = make_spec()
    nav, explored, obstacle = unknown_scene(spec)
    planner = Planner(PlannerConfig(unknown_cost=3.0), RADIUS)
    path = planner.plan(spec, nav, explored, obstacle, (1.0, 0.75), (9.0, 0.75))
    assert fraction_in(spec, ~explored, path) < 0.02
    assert 9.0 < path.length_m < 10.0
    assert path.cost == pytest.approx(path.length_m, rel=0.05)


def test_unit_unknown_cost_cuts_through_unknown_space() -> None:
    spec = make_spec()
    nav, explored, obstacle = unknown_scene(spec)
    planner = Planner(PlannerConfig(unknown_cost=1.0), RADIUS)
    path = planner.plan(spec, nav, explored, obstacle, (1.0, 0.75), (9.0, 0.75))
    assert path.length_m == pytest.approx(8.0, rel=0.02)
    assert fraction_in(spec, ~explored, path) > 0.4


def test_unknown_space_keeps_clear_of_known_obstacles(planner: Planner) -> None:
    spec = make_spec()
    obstacle = wall_with_gap(spec)
    explored = np.zeros(spec.shape, dtype=bool)  # nothing explored but the obstacles are known
    nav = navigable_from(spec, obstacle, explored)
    path = planner.plan(spec, nav, explored, obstacle, (2.0, 2.0), (8.0, 2.0))
    pts = samples(path)
    clearance = ndimage.distance_transform_edt(~obstacle) * RES
    r, c = spec.world_to_cell(pts[:, 0], pts[:, 1])
    assert (clearance[r, c] > RADIUS).all()


def test_unreachable_goal_raises(planner: Planner) -> None:
    spec = make_spec()
    obstacle = box(spec, 6.0, 6.0, 9.0, 9.0) & ~box(spec, 6.1, 6.1, 8.9, 8.9)  # closed ring
    explored = np.ones(spec.shape, dtype=bool)
    nav = navigable_from(spec, obstacle, explored)
    with pytest.raises(PlanningError, match=r"no path from \(2\.00, 2\.00\) to goal \(7\.50"):
        planner.plan(spec, nav, explored, obstacle, (2.0, 2.0), (7.5, 7.5))
    # the same request with the start inside the ring succeeds
    path = planner.plan(spec, nav, explored, obstacle, (6.8, 6.8), (7.5, 7.5))
    assert path.reached_goal_region


def test_goal_inside_an_obstacle(planner: Planner) -> None:
    spec = make_spec()
    obstacle = box(spec, 4.0, 4.0, 6.0, 6.0)
    explored = np.ones(spec.shape, dtype=bool)
    nav = navigable_from(spec, obstacle, explored)
    with pytest.raises(PlanningError, match="obstacle"):
        planner.plan(spec, nav, explored, obstacle, (1.0, 1.0), (5.0, 5.0))
    # near the edge: snapped to the nearest traversable cells, flagged as not reached
    path = planner.plan(spec, nav, explored, obstacle, (1.0, 1.0), (4.1, 5.0))
    assert not path.reached_goal_region
    assert math.dist(path.end, (4.1, 5.0)) <= planner.goal_snap_m
    assert in_cells(spec, nav, samples(path)).all()


def test_start_inside_obstacle_margin_recovers(planner: Planner) -> None:
    spec = make_spec()
    obstacle = wall_with_gap(spec)
    explored = np.ones(spec.shape, dtype=bool)
    nav = navigable_from(spec, obstacle, explored)
    start = (4.9, 2.0)  # 0.1 m from the wall: inside its 0.18 m margin
    r, c = spec.cell_of(*start)
    assert not nav[r, c]
    path = planner.plan(spec, nav, explored, obstacle, start, (1.0, 8.0))
    assert path.waypoints[0] == start
    second = path.waypoints[1]
    assert math.dist(start, second) <= 0.3
    assert in_cells(spec, nav, samples(Path(path.waypoints[1:], 0.0, True, 0.0))).all()
    # deep inside the wall: nothing traversable within 0.3 m
    obstacle2 = box(spec, 4.0, 0.0, 6.0, 10.0)
    nav2 = navigable_from(spec, obstacle2, explored)
    with pytest.raises(PlanningError, match="inside an obstacle"):
        planner.plan(spec, nav2, explored, obstacle2, (5.0, 2.0), (1.0, 8.0))


def test_goal_tolerance_stops_at_the_region_edge(planner: Planner) -> None:
    spec = make_spec()
    obstacle = np.zeros(spec.shape, dtype=bool)
    explored = np.ones(spec.shape, dtype=bool)
    nav = navigable_from(spec, obstacle, explored)
    path = planner.plan(spec, nav, explored, obstacle, (1.0, 5.0), (8.0, 5.0), goal_tolerance=1.0)
    assert path.reached_goal_region
    assert 0.9 <= math.dist(path.end, (8.0, 5.0)) <= 1.0 + 1e-9
    assert path.length_m == pytest.approx(6.0, abs=0.1)


def test_goal_mask(planner: Planner) -> None:
    spec = make_spec()
    obstacle = wall_with_gap(spec)
    explored = np.ones(spec.shape, dtype=bool)
    nav = navigable_from(spec, obstacle, explored)
    goal = box(spec, 8.0, 8.0, 8.5, 8.5) | box(spec, 1.0, 8.0, 1.5, 8.5)
    path = planner.plan(spec, nav, explored, obstacle, (2.0, 2.0), goal)
    assert path.reached_goal_region
    assert in_cells(spec, goal, np.asarray([path.end])).all()
    assert path.end[0] < 5.0  # the one on this side of the wall
    with pytest.raises(PlanningError, match="empty"):
        planner.plan(spec, nav, explored, obstacle, (2.0, 2.0), np.zeros(spec.shape, bool))


def test_plan_to_any_picks_the_nearest_by_path_not_by_line(planner: Planner) -> None:
    spec = make_spec()
    obstacle = wall_with_gap(spec)
    explored = np.ones(spec.shape, dtype=bool)
    nav = navigable_from(spec, obstacle, explored)
    start = (4.0, 1.0)
    goals = [(6.0, 1.0), (1.0, 6.0), (9.0, 9.0)]  # the first is closest as the crow flies
    path = planner.plan_to_any(spec, nav, explored, obstacle, start, goals)
    assert path.goal_index == 1
    assert path.end == pytest.approx(goals[1])
    single = [planner.plan(spec, nav, explored, obstacle, start, g).cost for g in goals]
    assert path.cost == pytest.approx(min(single), rel=0.02)
    assert int(np.argmin(single)) == 1
    with pytest.raises(PlanningError, match="no goals"):
        planner.plan_to_any(spec, nav, explored, obstacle, start, [])


def test_cost_field_cache(planner: Planner) -> None:
    spec = make_spec()
    obstacle = wall_with_gap(spec)
    explored = np.ones(spec.shape, dtype=bool)
    nav = navigable_from(spec, obstacle, explored)
    goal = (8.0, 2.0)
    p1 = planner.plan(spec, nav, explored, obstacle, (2.0, 2.0), goal, map_version=7)
    runs = planner.fmm_runs
    # same goal, same version, the agent moved: reuse
    p2 = planner.plan(spec, nav, explored, obstacle, (2.5, 2.4), goal, map_version=7)
    assert planner.fmm_runs == runs
    assert planner.cache_hits == 1
    assert p2.length_m < p1.length_m
    # a new version: recompute, and see the change (the gap is now closed → longer way round)
    obstacle2 = obstacle | box(spec, 5.0, 4.5, 5.1, 5.5)
    obstacle2 &= ~box(spec, 0.0, 8.5, 10.0, 9.5)
    nav2 = navigable_from(spec, obstacle2, explored)
    p3 = planner.plan(spec, nav2, explored, obstacle2, (2.5, 2.4), goal, map_version=8)
    assert planner.fmm_runs > runs
    assert p3.length_m > p2.length_m + 5.0
    # a different goal under the same version is a different field
    runs = planner.fmm_runs
    planner.plan(spec, nav2, explored, obstacle2, (2.5, 2.4), (8.0, 3.0), map_version=8)
    assert planner.fmm_runs > runs
    # no version → never cached
    hits = planner.cache_hits
    planner.plan(spec, nav2, explored, obstacle2, (2.5, 2.4), goal)
    planner.plan(spec, nav2, explored, obstacle2, (2.5, 2.4), goal)
    assert planner.cache_hits == hits


def test_window_follows_the_explored_area() -> None:
    """On a big mostly-unexplored map the wave only covers explored box + margin."""
    spec = GridSpec.covering(-50.0, -50.0, 50.0, 50.0, RES)  # 2000 × 2000 cells
    obstacle = np.zeros(spec.shape, dtype=bool)
    explored = box(spec, -2.0, -2.0, 2.0, 2.0)
    nav = navigable_from(spec, obstacle, explored)
    planner = Planner(PlannerConfig(), RADIUS, narrow_factor=1e6)  # band = whole window
    planner.plan(spec, nav, explored, obstacle, (0.0, 0.0), (1.5, 1.0), map_version=0)
    fld = next(iter(planner._cache.values()))
    assert fld.cost.shape[0] * fld.cost.shape[1] < 200 * 200


def test_bad_layers_rejected(planner: Planner) -> None:
    spec = make_spec()
    ok = np.ones(spec.shape, dtype=bool)
    with pytest.raises(ValueError, match="navigable"):
        planner.plan(spec, ok[:-1], ok, ~ok, (1.0, 1.0), (2.0, 2.0))
    with pytest.raises(ValueError, match="dtype"):
        planner.plan(spec, ok, ok.astype(np.uint8), ~ok, (1.0, 1.0), (2.0, 2.0))
    with pytest.raises(PlanningError, match="off the map"):
        planner.plan(spec, ok, ok, ~ok, (-5.0, 1.0), (2.0, 2.0))


def test_path_point_at() -> None:
    path = Path([(0.0, 0.0), (1.0, 0.0), (1.0, 2.0)], 3.0, True, 3.0)
    assert path.point_at(-1.0) == (0.0, 0.0)
    assert path.point_at(0.5) == pytest.approx((0.5, 0.0))
    assert path.point_at(2.0) == pytest.approx((1.0, 1.0))
    assert path.point_at(10.0) == (1.0, 2.0)
