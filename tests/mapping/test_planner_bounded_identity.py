"""The bounded first wave (partial cost fields) leaves every plan as it was, bit for bit.

``Planner`` now runs the fast-marching wave first only up to a travel cost bound on a crop of
the window and completes it when a query needs more (``_partial``, ``_complete``,
``_reads_unsure``).  Benchmark records are compared record for record, so this must not change
a single path.  The planner's ``_wave``, ``_start_cell``, ``_extract``, ``_descend`` (since
rewritten over flat memoryviews) and ``_goal_region`` (whose nearest-goal table now covers only
the goals' boxes) as they were before are kept here verbatim as the reference; plans on the
benchmark's house maps and on generated houses (fully explored and seen only near the start,
so that goals lie in unknown space), cold, to several goals at once, and warm (the agent
walking along the path and away from it under one map version, which makes queries complete
partial fields) are compared with today's planner, and the partial fields' values with the
full fields'.
"""

from __future__ import annotations

import importlib.util
import logging
import math
from pathlib import Path as FilePath
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt
import pytest

from sapnav_bt.core.config import PlannerConfig
from sapnav_bt.core.errors import PlanningError
from sapnav_bt.core.grid import GridSpec
from sapnav_bt.mapping.planner import _NBRS, XY, BoolArray, Path, Planner, _Field

ROOT = FilePath(__file__).resolve().parents[2]
RADIUS = 0.18
log = logging.getLogger(__name__)


def _bench() -> Any:
    spec = importlib.util.spec_from_file_location(
        "bench_planner", ROOT / "benchmarks" / "bench_planner.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


# -- the reference: the three methods as they were before the bounded wave (verbatim) -------
# fmt: off

def reference_wave(
    self,
    spec: GridSpec,
    navigable: BoolArray,
    explored: BoolArray,
    obstacle: BoolArray,
    start: XY,
    goal_pts: list[XY],
    goal_mask: BoolArray | None,
    tolerance: float,
    goal_desc: str,
    bounds: tuple[int, int, int, int],
) -> tuple[_Field | None, str, bool]:
    """One cost field on one window: ``(field, "", _)`` or ``(None, why, cut_off)``.

    ``cut_off`` says the wave reached a window edge that is not the grid's edge, so a
    wider window might connect the start.
    """
    res = spec.resolution
    sx, sy = start
    srow, scol = spec.cell_of(sx, sy)
    r0, r1, c0, c1 = bounds
    win = (slice(r0, r1), slice(c0, c1))
    nav = navigable[win]
    exp = explored[win]
    obs = obstacle[win]

    # speed / slowness
    known = exp & nav & ~obs
    near = cv2.dilate(obs.view(np.uint8), self._kernel(res)) > 0
    unknown = ~exp & ~obs & ~near
    traversable = known | unknown
    slowness = np.full(nav.shape, np.inf)
    slowness[known] = 1.0
    slowness[unknown] = self.config.unknown_cost

    # goal region and seeds (labels: 1 + goal index, for plan_to_any)
    region, labels = self._goal_region(
        spec, (r0, c0), nav.shape, goal_pts, goal_mask, tolerance
    )
    if not region.any():
        raise PlanningError(f"{goal_desc} lies off the map (extent {spec.extent})")
    seeds = region & traversable
    in_region = bool(seeds.any())
    if not in_region:
        seeds, labels = self._snap_goal(region, labels, traversable, res)
        if not seeds.any():
            raise PlanningError(
                f"no path from ({sx:.2f}, {sy:.2f}) to {goal_desc}: the goal region and "
                f"everything within {self.goal_snap_m:.2f} m of it is an obstacle, its "
                f"{self.agent_radius:.2f} m margin or explored non-navigable space"
            )
        log.debug("goal region untraversable; snapped to %d cells", int(seeds.sum()))

    # the wave, first in a narrow band sized from the start-goal distance
    seed_r, seed_c = np.nonzero(seeds)
    wx, wy = spec.cell_to_world(seed_r + r0, seed_c + c0)
    dist = np.hypot(wx - sx, wy - sy)
    k = int(np.argmin(dist))
    d_min = float(dist[k])
    # band: narrow_factor x the straight line's cost to the nearest seed (+1 m); blocked
    # samples count as unknown.  A wave that misses the start is redone on the window.
    n_s = max(math.ceil(d_min / res), 1) + 1
    lr = np.linspace(srow - r0, seed_r[k], n_s).round().astype(np.int64)
    lc = np.linspace(scol - c0, seed_c[k], n_s).round().astype(np.int64)
    inside = (lr >= 0) & (lr < nav.shape[0]) & (lc >= 0) & (lc < nav.shape[1])
    line = slowness[lr[inside], lc[inside]] if inside.any() else np.ones(1)
    line_slow = float(np.where(np.isfinite(line), line, self.config.unknown_cost).mean())
    narrow = self.narrow_factor * line_slow * d_min + 1.0
    phi = np.where(seeds, -1.0, 1.0)
    speed = np.where(traversable, 1.0 / slowness, 1.0)
    fld: _Field | None = None
    for band in (narrow, 0.0):
        cost = self._fmm(phi, speed, ~traversable, res, band)
        cost[seeds] = 0.0
        fld = _Field(r0, c0, cost, slowness, seeds, labels, in_region, band)
        if self._start_cell(fld, spec, sx, sy) is not None:
            break
        if not np.isinf(cost[traversable]).any():
            break  # the band already covered everything reachable
    assert fld is not None
    if self._start_cell(fld, spec, sx, sy) is not None:
        return fld, "", False
    rr, cc = srow - r0, scol - c0
    n = math.ceil(self.start_snap_m / res)
    if not traversable[max(rr - n, 0) : rr + n + 1, max(cc - n, 0) : cc + n + 1].any():
        why = (
            f"the start is inside an obstacle or its margin and no traversable cell "
            f"lies within {self.start_snap_m:.2f} m"
        )
        return None, why, False
    why = (
        "the start is not connected to the goal through traversable cells "
        f"(known navigable or unexplored) inside the planning window "
        f"x∈[{spec.origin_x + c0 * res:.2f}, {spec.origin_x + c1 * res:.2f}], "
        f"y∈[{spec.origin_y + r0 * res:.2f}, {spec.origin_y + r1 * res:.2f}]"
    )
    reached = np.isfinite(fld.cost)
    cut_off = bool(
        (r0 > 0 and reached[0].any())
        or (r1 < spec.rows and reached[-1].any())
        or (c0 > 0 and reached[:, 0].any())
        or (c1 < spec.cols and reached[:, -1].any())
    )
    return None, why, cut_off



def reference_start_cell(self, fld: _Field, spec: GridSpec, sx: float, sy: float) -> int | None:
    """Flat window index of the cell the descent starts from, or None if unreachable."""
    rows, cols = fld.cost.shape
    r, c = spec.cell_of(sx, sy)
    r -= fld.r0
    c -= fld.c0
    if 0 <= r < rows and 0 <= c < cols and np.isfinite(fld.cost[r, c]):
        return int(r * cols + c)
    res = spec.resolution
    n = math.ceil(self.start_snap_m / res)
    ra, rb = max(r - n, 0), min(r + n + 1, rows)
    ca, cb = max(c - n, 0), min(c + n + 1, cols)
    if ra >= rb or ca >= cb:
        return None
    sub = fld.cost[ra:rb, ca:cb]
    fin = np.isfinite(sub)
    if not fin.any():
        return None
    rr, cc = np.mgrid[ra:rb, ca:cb]
    wx, wy = spec.cell_to_world(rr + fld.r0, cc + fld.c0)
    d = np.hypot(wx - sx, wy - sy)
    d[~fin | (d > self.start_snap_m)] = np.inf
    k = int(np.argmin(d))
    if not np.isfinite(d.flat[k]):
        return None
    return int(rr.flat[k] * cols + cc.flat[k])



def reference_extract(
    self,
    fld: _Field,
    spec: GridSpec,
    start: XY,
    start_cell: int,
    goal_pts: list[XY],
    goal_mask: BoolArray | None,
) -> Path:
    _rows, cols = fld.cost.shape
    cells = self._descend(fld, start_cell)
    flat = np.asarray(cells, dtype=np.int64)
    rr, cc = flat // cols, flat % cols
    xs, ys = spec.cell_to_world(rr + fld.r0, cc + fld.c0)
    pts = np.stack([xs, ys], axis=1)
    sx, sy = start
    sr, sc = spec.cell_of(sx, sy)
    snapped = (sr - fld.r0, sc - fld.c0) != (int(rr[0]), int(cc[0]))
    end_r, end_c = int(rr[-1]), int(cc[-1])
    goal_index = max(int(fld.seed_labels[end_r, end_c]) - 1, 0)
    reached = fld.in_goal_region and bool(fld.seeds[end_r, end_c])
    # exact end point: the goal itself when the path ends in the goal point's own cell
    if goal_mask is None and reached and goal_pts:
        gx, gy = goal_pts[goal_index]
        gr, gc = spec.cell_of(gx, gy)
        if (gr - fld.r0, gc - fld.c0) == (end_r, end_c):
            pts[-1] = (gx, gy)
    if not snapped:
        pts[0] = (sx, sy)
    slow = fld.slowness[rr, cc]
    seg = np.hypot(np.diff(pts[:, 0]), np.diff(pts[:, 1]))
    cum = np.concatenate([[0.0], np.cumsum(seg * 0.5 * (slow[:-1] + slow[1:]))])
    keep = self._shortcut(fld, spec, pts, cum)
    waypoints: list[XY] = [(sx, sy)] if snapped else []
    waypoints += [(float(pts[i, 0]), float(pts[i, 1])) for i in keep]
    if len(waypoints) == 1:
        waypoints.append(waypoints[0])
    arr = np.asarray(waypoints)
    length = float(np.hypot(np.diff(arr[:, 0]), np.diff(arr[:, 1])).sum())
    snap_cost = math.hypot(pts[0, 0] - sx, pts[0, 1] - sy) if snapped else 0.0
    total = float(fld.cost[rr[0], cc[0]]) + snap_cost
    return Path(
        waypoints=waypoints,
        length_m=length,
        reached_goal_region=reached,
        cost=total,
        goal_index=goal_index,
    )



def reference_descend(self, fld: _Field, start: int) -> list[int]:
    """8-neighbour steepest descent on the cost field down to a seed cell."""
    cost = fld.cost
    rows, cols = cost.shape
    seeds = fld.seeds
    memo = fld.next_cell
    path = [start]
    cur = start
    limit = rows * cols
    while len(path) <= limit:
        nxt = memo.get(cur)
        if nxt is None:
            r, c = divmod(cur, cols)
            if seeds[r, c]:
                break
            here = cost[r, c]
            best_slope = 0.0
            nxt = -1
            for dr, dc, d in _NBRS:
                rn, cn = r + dr, c + dc
                if 0 <= rn < rows and 0 <= cn < cols:
                    if dr and dc and not (cost[rn, c] < math.inf and cost[r, cn] < math.inf):
                        continue  # no corner cutting past masked cells
                    slope = (here - cost[rn, cn]) / d
                    if slope > best_slope:
                        best_slope = slope
                        nxt = rn * cols + cn
            memo[cur] = nxt
        if nxt < 0:
            break
        path.append(nxt)
        cur = nxt
    return path



def reference_goal_region(
    self,
    spec: GridSpec,
    origin: tuple[int, int],
    shape: tuple[int, int],
    goal_pts: list[XY],
    goal_mask: BoolArray | None,
    tolerance: float,
) -> tuple[BoolArray, npt.NDArray[np.int32]]:
    r0, c0 = origin
    rows, cols = shape
    region = np.zeros(shape, dtype=bool)
    labels = np.zeros(shape, dtype=np.int32)
    if goal_mask is not None:
        region[:] = goal_mask[r0 : r0 + rows, c0 : c0 + cols]
        labels[region] = 1
        return region, labels
    res = spec.resolution
    reach = math.ceil(max(tolerance, 0.0) / res) + 1
    best = np.full(shape, np.inf)
    for i, (gx, gy) in enumerate(goal_pts):
        gr, gc = spec.cell_of(gx, gy)
        gr -= r0
        gc -= c0
        ra, rb = max(gr - reach, 0), min(gr + reach + 1, rows)
        ca, cb = max(gc - reach, 0), min(gc + reach + 1, cols)
        if ra >= rb or ca >= cb:
            continue
        rr, cc = np.mgrid[ra:rb, ca:cb]
        wx, wy = spec.cell_to_world(rr + r0, cc + c0)
        d = np.hypot(wx - gx, wy - gy)
        inside = d <= tolerance
        own = (rr == gr) & (cc == gc)
        d = np.where(own, 0.0, d)
        sel = (inside | own) & (d < best[ra:rb, ca:cb])
        best[ra:rb, ca:cb][sel] = d[sel]
        labels[ra:rb, ca:cb][sel] = i + 1
        region[ra:rb, ca:cb] |= sel
    return region, labels


# fmt: on


def _reference(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(Planner, "_wave", reference_wave)
    monkeypatch.setattr(Planner, "_start_cell", reference_start_cell)
    monkeypatch.setattr(Planner, "_extract", reference_extract)
    monkeypatch.setattr(Planner, "_descend", reference_descend)
    monkeypatch.setattr(Planner, "_goal_region", reference_goal_region)


Layers = tuple[GridSpec, BoolArray, BoolArray, BoolArray]


def _maps() -> list[tuple[str, Layers, list[XY]]]:
    """Layers and candidate cells: two benchmark houses and two generated houses."""
    b = _bench()
    out: list[tuple[str, Layers, list[XY]]] = []
    for seed in (3, 4):
        spec, obstacle = b.house_grid(seed)
        full = np.ones(spec.shape, dtype=bool)
        half = np.zeros(spec.shape, dtype=bool)
        half[:, : spec.cols // 2] = True
        cells = b.random_cells(
            b.navigable_of(spec, obstacle, full), spec, 400, np.random.default_rng(seed)
        )
        for name, exp in (("full", full), ("half", half)):
            out.append(
                (
                    f"bench-{seed}-{name}",
                    (spec, b.navigable_of(spec, obstacle, exp), exp, obstacle),
                    cells,
                )
            )
    for seed, radius in ((100, None), (101, 4.0)):
        spec, obstacle, explored, nav, free = b.generated_map(seed, radius)
        free_nav = free & (b.navigable_of(spec, ~free, np.ones(spec.shape, dtype=bool)))
        cells = b.random_cells(free_nav, spec, 400, np.random.default_rng(seed))
        out.append((f"house-{seed}-{radius}", (spec, nav, explored, obstacle), cells))
    return out


MAPS = _maps()


def _outcome(fn: Any, *args: Any, **kwargs: Any) -> object:
    try:
        p: Path = fn(*args, **kwargs)
    except PlanningError as exc:
        return f"PlanningError: {exc}"
    return (p.waypoints, p.length_m, p.reached_goal_region, p.cost, p.goal_index)


def _session(
    planner: Planner, layers: Layers, cells: list[XY], rng: np.random.Generator
) -> list[object]:
    """Cold plans, plans to several goals, and warm replans walking toward and away."""
    spec, nav, exp, obs = layers
    out: list[object] = []
    version = 0
    for k in range(10):
        s, g = cells[rng.integers(len(cells))], cells[rng.integers(len(cells))]
        version += 1
        out.append(_outcome(planner.plan, spec, nav, exp, obs, s, g, map_version=version))
        first = out[-1]
        if k % 3 == 0 and isinstance(first, tuple):
            # warm: along the path, then back past the start and sideways (same version)
            path = Path(first[0], first[1], first[2], first[3], first[4])
            probes = [path.point_at(d) for d in (0.25, 0.5, 1.0, 2.0)]
            sx, sy = s
            probes += [(sx + dx, sy + dy) for dx, dy in ((-0.5, 0.0), (0.0, 0.6), (1.0, -1.0))]
            probes += [cells[rng.integers(len(cells))] for _ in range(2)]
            for p in probes:
                out.append(_outcome(planner.plan, spec, nav, exp, obs, p, g, map_version=version))
    for _ in range(3):
        version += 1
        s = cells[rng.integers(len(cells))]
        goals = [cells[rng.integers(len(cells))] for _ in range(12)]
        out.append(
            _outcome(planner.plan_to_any, spec, nav, exp, obs, s, goals, 0.25, map_version=version)
        )
    return out


@pytest.mark.parametrize("name", [m[0] for m in MAPS])
def test_plans_match_the_reference_planner(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    _, layers, cells = next(m for m in MAPS if m[0] == name)
    planner = Planner(PlannerConfig(), RADIUS)
    now = _session(planner, layers, cells, np.random.default_rng(7))
    with monkeypatch.context() as m:
        _reference(m)
        before = _session(Planner(PlannerConfig(), RADIUS), layers, cells, np.random.default_rng(7))
    assert now == before
    assert sum(isinstance(o, tuple) for o in now) >= len(now) // 2
    # the bounded wave was used, and some warm queries needed the full field
    assert planner.cache_misses > 0 and planner.fmm_runs >= planner.cache_misses


def _probe(fld: _Field, spec: GridSpec, lo: float, hi: float) -> XY:
    """A traversable cell of ``fld`` whose cost lies in ``(lo, hi)``, as a world point."""
    assert fld.traversable is not None
    cells = np.argwhere((fld.cost > lo) & (fld.cost < hi) & fld.traversable)
    r, c = cells[len(cells) // 2]
    x, y = spec.cell_to_world(r + fld.r0, c + fld.c0)
    return float(x), float(y)


def test_warm_queries_that_need_the_full_field_complete_it(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Under one map version: a start just inside the bound (its descent reads unsure
    neighbours) completes the partial field; so does, on a fresh partial field, a start
    beyond the bound but inside the band.  Both give the reference planner's plans."""
    _, (spec, nav, exp, obs), cells = MAPS[0]

    def blocked(a: XY, b: XY) -> int:  # straight-line samples off the navigable cells
        t = np.linspace(0.0, 1.0, 60)[:, None]
        q = np.asarray(a) + t * (np.asarray(b) - np.asarray(a))
        rows, cols = spec.world_to_cell(q[:, 0], q[:, 1])
        return int((~nav[rows, cols]).sum())

    # a start 1.5-3 m from the goal behind a wall: the band (blocked line samples at
    # unknown_cost) is much wider than the bound (blocked samples as known space)
    goal, near = next(
        (g, q)
        for g in cells[:50]
        for q in cells
        if 1.5 < math.hypot(q[0] - g[0], q[1] - g[1]) < 3.0 and blocked(g, q) >= 15
    )
    planner = Planner(PlannerConfig(), RADIUS)
    out = [_outcome(planner.plan, spec, nav, exp, obs, near, goal, map_version=1)]
    fld = next(iter(planner._cache.values()))
    assert fld.unsure is not None and fld.bound < fld.narrow - 2.0
    bound, band = fld.bound, fld.narrow
    edge = _probe(fld, spec, bound - 0.04, bound)
    out.append(_outcome(planner.plan, spec, nav, exp, obs, edge, goal, map_version=1))
    assert planner.completions == 1 and fld.unsure is None  # by the descent
    beyond = _probe(fld, spec, bound + 0.5, band - 0.5)
    out.append(_outcome(planner.plan, spec, nav, exp, obs, near, goal, map_version=2))
    out.append(_outcome(planner.plan, spec, nav, exp, obs, beyond, goal, map_version=2))
    assert planner.completions == 2 and planner.cache_misses == 2  # by the start
    with monkeypatch.context() as m:
        _reference(m)
        ref = Planner(PlannerConfig(), RADIUS)
        before = [
            _outcome(ref.plan, spec, nav, exp, obs, start, goal, map_version=version)
            for start, version in ((near, 1), (edge, 1), (near, 2), (beyond, 2))
        ]
    assert out == before
    assert all(isinstance(o, tuple) for o in out)


def test_partial_fields_hold_the_full_fields_values() -> None:
    """A partial field's finite values are the full wave's; completed, it is the full field."""
    checked = 0
    for _, (spec, nav, exp, obs), cells in MAPS:
        rng = np.random.default_rng(11)
        for _ in range(4):
            s, g = cells[rng.integers(len(cells))], cells[rng.integers(len(cells))]
            full = Planner(PlannerConfig(), RADIUS, bound_factor=0.0)
            bounded = Planner(PlannerConfig(), RADIUS)
            try:
                full.plan(spec, nav, exp, obs, s, g, map_version=0)
            except PlanningError:
                continue
            bounded.plan(spec, nav, exp, obs, s, g, map_version=0)
            ref = next(iter(full._cache.values()))
            fld = next(iter(bounded._cache.values()))
            assert (fld.r0, fld.c0, fld.narrow) == (ref.r0, ref.c0, ref.narrow)
            if fld.unsure is not None:
                fin = np.isfinite(fld.cost)
                assert fin.sum() <= np.isfinite(ref.cost).sum()
                assert fld.cost[fin].tobytes() == ref.cost[fin].tobytes()
                assert np.array_equal(fld.unsure, fld.traversable & ~fin)
                bounded._complete(fld)
                checked += 1
            assert fld.unsure is None
            assert fld.cost.tobytes() == ref.cost.tobytes()
    assert checked >= 8


def test_bound_factor_zero_runs_the_full_wave() -> None:
    _, (spec, nav, exp, obs), cells = MAPS[0]
    planner = Planner(PlannerConfig(), RADIUS, bound_factor=0.0)
    planner.plan(spec, nav, exp, obs, cells[0], cells[1], map_version=0)
    fld = next(iter(planner._cache.values()))
    assert fld.unsure is None and planner.completions == 0
    with pytest.raises(ValueError, match="bound_factor"):
        Planner(PlannerConfig(), RADIUS, bound_factor=-1.0)
