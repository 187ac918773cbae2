"""Fast-marching path planner on the agent's maps (explored, navigable, obstacle layers).

Why fast marching: one wave from the goal (or from every goal at once) gives a cost-to-go field
whose steepest descent is a near-shortest path from *any* start, so replanning every step
toward the same goal only needs a descent, not a new search.  The planner therefore caches
the field per goal while the caller's ``map_version`` is unchanged.

Traversability (speed of the wave, in metres of cost per metre):

* explored, navigable, non-obstacle cells: speed 1 (``navigable`` is trusted as the caller's
  notion of where the agent's centre may be, i.e. already inflated by the agent radius);
* unexplored, non-obstacle cells farther than ``agent_radius`` from every known obstacle:
  speed ``1 / unknown_cost`` (crossing unknown space is allowed but costs more);
* everything else (explored non-navigable cells, obstacles and their margins): masked.

Cost follows the explored area, not the whole map: the field is computed only inside a window
(the explored bounding box, start and goal, plus ``window_margin_m``), and within a narrow
band of travel time sized from the start-goal distance (widened to the whole window when the
start is not reached); the band's wave runs first only up to a bound on the start's cost and
is completed when a query needs more (the same values either way: ``Planner``'s
``bound_factor``).  The path is the 8-neighbour steepest descent from the start, then
shortened by line-of-sight shortcuts that never raise the path's cost.

``PlannerConfig.coarse_corridor`` (off by default) trades exactness for speed on cold plans:
coarse waves pick a corridor and the fine wave runs only inside it (``Planner._corridor``).
"""

from __future__ import annotations

import hashlib
import itertools
import logging
import math
import time
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np
import numpy.typing as npt
import skfmm
from scipy import ndimage

from ..core.config import PlannerConfig
from ..core.errors import InputError, PlanningError
from ..core.grid import GridSpec

log = logging.getLogger(__name__)

BoolArray = npt.NDArray[np.bool_]
F64Array = npt.NDArray[np.float64]
XY = tuple[float, float]
GoalLike = XY | BoolArray

_SQRT2 = math.sqrt(2.0)
# 8-neighbourhood: (d_row, d_col, step length in cells)
_NBRS: tuple[tuple[int, int, float], ...] = (
    (-1, 0, 1.0),
    (1, 0, 1.0),
    (0, -1, 1.0),
    (0, 1, 1.0),
    (-1, -1, _SQRT2),
    (-1, 1, _SQRT2),
    (1, -1, _SQRT2),
    (1, 1, _SQRT2),
)


_UNIT_SAMPLES: dict[int, F64Array] = {}


def _unit_samples(k: int) -> F64Array:
    """``np.linspace(0.0, 1.0, k)`` (``k >= 2``), bit for bit, cached per ``k`` (read-only).

    ``_visible`` runs ~20 times per plan and ``linspace``'s Python-level set-up was a quarter
    of its cost; this is the same arithmetic (``arange(k) * (1 / (k - 1))``, last sample set
    to exactly 1).
    """
    t = _UNIT_SAMPLES.get(k)
    if t is None:
        t = np.arange(k, dtype=np.float64)
        t *= 1.0 / (k - 1)
        t[-1] = 1.0
        t.flags.writeable = False
        if len(_UNIT_SAMPLES) < 4096:
            _UNIT_SAMPLES[k] = t
    return t


@dataclass(frozen=True)
class Path:
    """A planned path.

    ``waypoints`` run from the start (the agent's own position first) to the goal region;
    ``length_m`` is their polyline length; ``reached_goal_region`` is False when the goal
    region itself was untraversable and the path ends at the nearest traversable cells
    instead (within the planner's ``goal_snap_m``); ``cost`` is the travel cost (metres,
    unexplored metres weighted by ``unknown_cost``).
    """

    waypoints: list[XY]
    length_m: float
    reached_goal_region: bool
    cost: float
    goal_index: int = 0
    """For :meth:`Planner.plan_to_any`: which goal the path leads to (0 otherwise)."""

    @property
    def end(self) -> XY:
        """The last waypoint."""
        return self.waypoints[-1]

    def point_at(self, s: float) -> XY:
        """The point ``s`` metres along the path (clamped to its ends)."""
        pts = self.waypoints
        if s <= 0.0 or len(pts) == 1:
            return pts[0]
        for (x0, y0), (x1, y1) in itertools.pairwise(pts):
            seg = math.hypot(x1 - x0, y1 - y0)
            if s <= seg and seg > 0.0:
                t = s / seg
                return (x0 + t * (x1 - x0), y0 + t * (y1 - y0))
            s -= seg
        return pts[-1]


@dataclass(eq=False)
class _Field:
    """A cost-to-go field on one window of the grid (cached per goal and map version)."""

    r0: int
    c0: int
    cost: F64Array  # travel cost to the goal region; inf where unreached or masked
    slowness: F64Array  # cost per metre of each cell; inf where not traversable
    seeds: BoolArray  # goal cells the wave started from (cost 0)
    seed_labels: npt.NDArray[np.int32]  # for several goals: 1 + index of the goal per seed
    in_goal_region: bool  # False when the seeds were snapped next to an untraversable goal
    narrow: float  # travel-time band the wave was limited to (0 = whole window)
    next_cell: dict[int, int] = field(default_factory=dict)  # memoised descent steps
    res: float = 0.0  # cell size (m), to complete a partial field
    traversable: BoolArray | None = None  # where the wave may go (to complete a partial field)
    # A *partial* field holds only the first part of the wave (travel cost <= ``bound`` on a
    # crop of the window), a prefix of the full wave's computation: its finite values are
    # the full field's, bit for bit.  ``unsure`` marks the traversable cells it leaves at inf
    # (beyond the bound, or unreachable: the full wave would tell); a query that reads one
    # completes the field first (``Planner._complete``).  None once complete.
    unsure: BoolArray | None = None
    bound: float = 0.0  # the partial wave's band (0 when complete)
    unsure_near: BoolArray | None = None  # ``unsure`` grown by one cell, made on first use


class Planner:
    """Plans paths with the fast marching method on the agent's maps.

    ``config`` gives ``unknown_cost``; ``agent_radius`` (metres) is the clearance kept from
    known obstacles in unexplored space.  Keywords (defaults chosen for 5 cm maps):

    * ``window_margin_m``: margin around the explored box, start and goals (2 m);
    * ``start_snap_m``: a start in an untraversable cell restarts from the nearest
      traversable cell within this distance (0.3 m);
    * ``goal_snap_m``: an untraversable goal region is replaced by the nearest traversable
      cells within this distance, with ``reached_goal_region=False`` (0.5 m);
    * ``cache_size``: cost fields kept (4);
    * ``fmm_order``: scikit-fmm's finite-difference order (1: faster, accurate enough for
      descent and shortcut paths);
    * ``narrow_factor``: the first wave is limited to ``narrow_factor`` times the straight
      line's cost (unknown or blocked samples weighted by ``unknown_cost``) + 1 m of travel
      cost, then redone on the whole window if the start was not reached (1.5).
    * ``bound_factor``, ``bound_margin_m``: a speed-up that changes no result.  The wave is
      first run only up to ``bound_factor`` x the straight line's cost (blocked samples
      counted as known space) + ``bound_margin_m`` of travel cost (when that is below the
      band above), on the
      part of the window that cost can reach.  That is the first part of the same
      computation, so every value it yields is the full wave's, bit for bit; a query that
      needs a value beyond it (a start or a descent step past the bound, a start the first
      part does not reach) runs the full wave first (1.4, 1.0 m; ``bound_factor=0`` turns
      it off).
    """

    def __init__(
        self,
        config: PlannerConfig,
        agent_radius: float,
        *,
        window_margin_m: float = 2.0,
        start_snap_m: float = 0.3,
        goal_snap_m: float = 0.5,
        cache_size: int = 4,
        fmm_order: int = 1,
        narrow_factor: float = 1.5,
        bound_factor: float = 1.4,
        bound_margin_m: float = 1.0,
    ) -> None:
        if not agent_radius >= 0.0:
            raise InputError(f"must be >= 0, got {agent_radius}", field="agent_radius")
        if fmm_order not in (1, 2):
            raise InputError(f"must be 1 or 2, got {fmm_order}", field="fmm_order")
        if cache_size < 0:
            raise InputError(f"must be >= 0, got {cache_size}", field="cache_size")
        if not (bound_factor >= 0.0 and bound_margin_m >= 0.0):
            raise InputError(
                f"must be >= 0, got {bound_factor}, {bound_margin_m}",
                field="bound_factor, bound_margin_m",
            )
        self.config = config
        self.agent_radius = float(agent_radius)
        self.window_margin_m = float(window_margin_m)
        self.start_snap_m = float(start_snap_m)
        self.goal_snap_m = float(goal_snap_m)
        self.cache_size = int(cache_size)
        self.fmm_order = int(fmm_order)
        self.narrow_factor = float(narrow_factor)
        self.bound_factor = float(bound_factor)
        self.bound_margin_m = float(bound_margin_m)
        self._cache: OrderedDict[tuple[object, ...], _Field] = OrderedDict()
        self._kernels: dict[float, npt.NDArray[np.uint8]] = {}
        self.cache_hits = 0
        self.cache_misses = 0
        self.fmm_runs = 0
        self.completions = 0  # partial fields that a query had to complete
        self.corridor_fields = 0  # coarse_corridor: cold fields computed in a corridor
        self.corridor_fallbacks = 0  # coarse_corridor: cold fields left to the exact wave

    # -- public API ----------------------------------------------------------------------
    def plan(
        self,
        spec: GridSpec,
        navigable: BoolArray,
        explored: BoolArray,
        obstacle: BoolArray,
        start: XY,
        goal: GoalLike,
        goal_tolerance: float = 0.0,
        map_version: int | None = None,
    ) -> Path:
        """A path from ``start`` to ``goal``: a world point, or a bool mask of goal cells.

        With a point, the goal region is every cell within ``goal_tolerance`` metres of it
        (at least the goal's own cell); with a mask, its true cells (the tolerance is
        ignored).  Pass ``map_version`` (any counter the caller bumps whenever the layers
        change) to reuse the cost field across calls; ``None`` never caches.
        Raises ``PlanningError`` when no path exists.
        """
        self._check_layers(spec, navigable, explored, obstacle)
        if isinstance(goal, np.ndarray):
            mask = np.asarray(goal, dtype=bool)
            if mask.shape != spec.shape:
                raise InputError(
                    f"goal mask has shape {mask.shape}, grid has {spec.shape}", field="goal"
                )
            if not mask.any():
                raise PlanningError("goal mask is empty: no goal cell to plan to")
            digest = hashlib.blake2b(np.packbits(mask).tobytes(), digest_size=16).digest()
            key: tuple[object, ...] = ("mask", digest)
            return self._plan(
                spec, navigable, explored, obstacle, start, key, [], mask, 0.0, map_version
            )
        gx, gy = float(goal[0]), float(goal[1])
        key = ("points", ((round(gx, 6), round(gy, 6)),), round(goal_tolerance, 6))
        return self._plan(
            spec,
            navigable,
            explored,
            obstacle,
            start,
            key,
            [(gx, gy)],
            None,
            goal_tolerance,
            map_version,
        )

    def plan_to_any(
        self,
        spec: GridSpec,
        navigable: BoolArray,
        explored: BoolArray,
        obstacle: BoolArray,
        start: XY,
        goals: Sequence[XY],
        goal_tolerance: float = 0.0,
        map_version: int | None = None,
    ) -> Path:
        """A path to whichever of ``goals`` is cheapest to reach (one wave from all goals).

        ``Path.goal_index`` says which goal was chosen.  Raises ``PlanningError`` when none
        is reachable.
        """
        self._check_layers(spec, navigable, explored, obstacle)
        if len(goals) == 0:
            raise PlanningError("plan_to_any: no goals given")
        pts = [(float(g[0]), float(g[1])) for g in goals]
        key = (
            "points",
            tuple((round(x, 6), round(y, 6)) for x, y in pts),
            round(goal_tolerance, 6),
        )
        return self._plan(
            spec, navigable, explored, obstacle, start, key, pts, None, goal_tolerance, map_version
        )

    def clear_cache(self) -> None:
        """Forget every cached cost field."""
        self._cache.clear()

    # -- planning ------------------------------------------------------------------------
    def _plan(
        self,
        spec: GridSpec,
        navigable: BoolArray,
        explored: BoolArray,
        obstacle: BoolArray,
        start: XY,
        goal_key: tuple[object, ...],
        goal_pts: list[XY],
        goal_mask: BoolArray | None,
        tolerance: float,
        map_version: int | None,
    ) -> Path:
        sx, sy = float(start[0]), float(start[1])
        goal_desc = self._describe_goal(goal_pts, goal_mask, tolerance)
        srow, scol = spec.cell_of(sx, sy)
        if not (0 <= srow < spec.rows and 0 <= scol < spec.cols):
            raise PlanningError(
                f"start ({sx:.2f}, {sy:.2f}) lies off the map (extent {spec.extent}); "
                f"grow the map to cover the agent before planning to {goal_desc}"
            )
        key = None
        fld: _Field | None = None
        if map_version is not None and self.cache_size > 0:
            key = (map_version, spec, self.agent_radius, *goal_key)
            fld = self._cache.get(key)
            if fld is not None and self._start_cell(fld, spec, sx, sy) is None:
                fld = None  # the start left the cached window / band: recompute
            if fld is not None:
                self._cache.move_to_end(key)
                self.cache_hits += 1
        if fld is None:
            self.cache_misses += 1
            fld = self._compute(
                spec,
                navigable,
                explored,
                obstacle,
                (sx, sy),
                goal_pts,
                goal_mask,
                tolerance,
                goal_desc,
            )
            if key is not None:
                self._cache[key] = fld
                while len(self._cache) > self.cache_size:
                    self._cache.popitem(last=False)
        start_cell = self._start_cell(fld, spec, sx, sy)
        if start_cell is None:  # _compute guarantees reachability; defensive
            raise PlanningError(f"no path from ({sx:.2f}, {sy:.2f}) to {goal_desc}")
        return self._extract(fld, spec, (sx, sy), start_cell, goal_pts, goal_mask)

    def _compute(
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
    ) -> _Field:
        """The cost field, widening the window once when the wave was cut off by its edge."""
        t0 = time.perf_counter()
        res = spec.resolution
        sx, sy = start
        srow, scol = spec.cell_of(sx, sy)
        # window: explored box ∪ start ∪ goal region, plus margin, clipped to the grid
        rs, cs = [srow], [scol]
        rows_any = np.flatnonzero(explored.any(axis=1))
        if rows_any.size:
            cols_any = np.flatnonzero(explored.any(axis=0))
            rs += [int(rows_any[0]), int(rows_any[-1])]
            cs += [int(cols_any[0]), int(cols_any[-1])]
        if goal_mask is not None:
            gr = np.flatnonzero(goal_mask.any(axis=1))
            gc = np.flatnonzero(goal_mask.any(axis=0))
            rs += [int(gr[0]), int(gr[-1])]
            cs += [int(gc[0]), int(gc[-1])]
        reach = math.ceil(max(tolerance, 0.0) / res) + 1
        for gx, gy in goal_pts:
            gr_, gc_ = spec.cell_of(gx, gy)
            rs += [gr_ - reach, gr_ + reach]
            cs += [gc_ - reach, gc_ + reach]
        base = max(self.window_margin_m, self.goal_snap_m + res)
        why = ""
        for margin in (base, 3.0 * base):
            m = math.ceil(margin / res)
            r0, r1 = max(min(rs) - m, 0), min(max(rs) + m + 1, spec.rows)
            c0, c1 = max(min(cs) - m, 0), min(max(cs) + m + 1, spec.cols)
            if r0 >= r1 or c0 >= c1:
                raise PlanningError(f"{goal_desc} lies off the map (extent {spec.extent})")
            if self.config.coarse_corridor and margin == base:
                fld = self._corridor(
                    spec,
                    navigable,
                    explored,
                    obstacle,
                    start,
                    goal_pts,
                    goal_mask,
                    tolerance,
                    (r0, r1, c0, c1),
                )
                if fld is not None:
                    self.corridor_fields += 1
                    log.debug(
                        "corridor cost field %dx%d in %.1f ms",
                        *fld.cost.shape,
                        (time.perf_counter() - t0) * 1e3,
                    )
                    return fld
                self.corridor_fallbacks += 1
            fld, why, cut_off = self._wave(
                spec,
                navigable,
                explored,
                obstacle,
                start,
                goal_pts,
                goal_mask,
                tolerance,
                goal_desc,
                (r0, r1, c0, c1),
            )
            if fld is not None:
                log.debug(
                    "cost field %dx%d (band %.1f) in %.1f ms",
                    r1 - r0,
                    c1 - c0,
                    fld.narrow,
                    (time.perf_counter() - t0) * 1e3,
                )
                return fld
            if not cut_off:
                break
            log.debug("wave cut off by the planning window; widening it")
        raise PlanningError(f"no path from ({sx:.2f}, {sy:.2f}) to {goal_desc}: {why}")

    def _wave(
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
        finite = np.isfinite(line)
        line_slow = float(np.where(finite, line, self.config.unknown_cost).mean())
        narrow = self.narrow_factor * line_slow * d_min + 1.0
        fld: _Field | None = None
        for band in (narrow, 0.0):
            fld = None
            if band == narrow:
                # the straight line's cost with blocked samples as known space: walls on
                # the way mean a detour, not unknown space
                line_free = float(np.where(finite, line, 1.0).mean())
                bound = self.bound_factor * line_free * d_min + self.bound_margin_m
                if self.bound_factor > 0.0 and bound < narrow:
                    fld = self._partial(
                        (r0, c0), slowness, traversable, seeds, labels, in_region, res, band, bound
                    )
            if fld is None:
                cost = self._fmm(
                    np.where(seeds, -1.0, 1.0),
                    np.where(traversable, 1.0 / slowness, 1.0),
                    ~traversable,
                    res,
                    band,
                )
                cost[seeds] = 0.0
                fld = _Field(
                    r0,
                    c0,
                    cost,
                    slowness,
                    seeds,
                    labels,
                    in_region,
                    band,
                    res=res,
                    traversable=traversable,
                )
            if self._start_cell(fld, spec, sx, sy) is not None:
                break
            self._complete(fld)  # what follows reads the whole band
            if not np.isinf(fld.cost[traversable]).any():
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

    def _corridor(
        self,
        spec: GridSpec,
        navigable: BoolArray,
        explored: BoolArray,
        obstacle: BoolArray,
        start: XY,
        goal_pts: list[XY],
        goal_mask: BoolArray | None,
        tolerance: float,
        bounds: tuple[int, int, int, int],
    ) -> _Field | None:
        """An approximate cost field in a corridor (``PlannerConfig.coarse_corridor``).

        Two waves on a coarse grid (cells ``corridor_factor`` map cells wide; a coarse cell
        is traversable when any of its cells is, at the lowest cost among them, so the
        coarse grid keeps every passage and tends to underestimate), one from the goal and
        one from the start, give the coarse path and the other near-optimal routes; the fine
        wave then runs only in a corridor: within ``corridor_width_m`` of the coarse path
        plus the parts of those routes that go round something else.  It touches a few
        thousand cells instead of the window; its values are the exact field's where the
        corridor holds the cells they depend on, and larger elsewhere.  Returns None (the
        caller runs the exact wave) when the goal region and its snapping distance hold no
        traversable cell, the coarse or the corridor wave misses the start, or the
        corridor's cost to the start exceeds the coarse estimate by more than
        ``corridor_slack`` (+ two coarse cells): a passage only the coarse grid has, or a
        corridor that forced a detour.
        """
        cfg = self.config
        res = spec.resolution
        f = cfg.corridor_factor
        r0, r1, c0, c1 = bounds
        win = (slice(r0, r1), slice(c0, c1))
        nav, exp, obs = navigable[win], explored[win], obstacle[win]
        rows, cols = nav.shape
        near = cv2.dilate(obs.view(np.uint8), self._kernel(res)) > 0
        known = exp & nav & ~obs
        unknown = ~exp & ~obs & ~near
        trav = known | unknown
        region, labels = self._goal_region(
            spec, (r0, c0), (rows, cols), goal_pts, goal_mask, tolerance
        )
        seeds = region & trav
        in_region = bool(seeds.any())
        if not in_region:
            seeds, labels = self._snap_goal(region, labels, trav, res)
            if not seeds.any():
                return None
        # the coarse wave
        nr, nc = -(-rows // f), -(-cols // f)

        block = np.ones((f, f), np.uint8)

        def pool(a: BoolArray) -> BoolArray:
            # any() over each f x f block: a dilation anchored at the block's corner
            grown = cv2.dilate(a.view(np.uint8), block, anchor=(0, 0))
            pooled: BoolArray = grown[::f, ::f] > 0
            return pooled

        trav_c, known_c, seeds_c = pool(trav), pool(known), pool(seeds)
        slow_c = np.where(known_c, 1.0, cfg.unknown_cost)
        speed_c = np.where(trav_c, 1.0 / slow_c, 1.0)
        cres = res * f
        srow, scol = spec.cell_of(*start)
        sr, sc = (srow - r0) // f, (scol - c0) // f
        # The coarse wave is needed up to the start's cost plus the routes' slack: first try
        # a band from the straight line's cost (unknown blocks at unknown_cost, blocked ones
        # as known: a detour), as the exact wave's bound does; the whole window if short.
        seed_r, seed_c = np.nonzero(seeds_c)
        near_seed = int(np.argmin((seed_r - sr) ** 2 + (seed_c - sc) ** 2))
        gr, gc = int(seed_r[near_seed]), int(seed_c[near_seed])
        n_s = max(abs(gr - sr), abs(gc - sc)) + 1
        lr = np.linspace(sr, gr, n_s).round().astype(np.int64)
        lc = np.linspace(sc, gc, n_s).round().astype(np.int64)
        line = float(np.where(trav_c[lr, lc] & ~known_c[lr, lc], cfg.unknown_cost, 1.0).mean())
        reach = self.bound_factor * line * math.hypot(gr - sr, gc - sc) * cres
        band = (1.0 + cfg.corridor_routes) * (reach + self.bound_margin_m) + 2.0 * cres
        # A route no longer than the band keeps every point y within it of both ends:
        # |y - goal| + |y - start| <= band (speeds are at most 1), so the banded wave runs
        # only inside that ellipse; a start it misses, or reaches too dearly, reruns unbanded.
        to_goal = cv2.distanceTransform(
            (~seeds_c).view(np.uint8), cv2.DIST_L2, cv2.DIST_MASK_PRECISE
        )
        yy, xx = np.ogrid[0:nr, 0:nc]
        ends = (to_goal + np.hypot(yy - sr, xx - sc)) * cres
        outside = ends > band + 2.0 * cres
        for wave_band in (band, 0.0):
            blocked = ~trav_c | outside if wave_band else ~trav_c
            coarse = self._fmm(np.where(seeds_c, -1.0, 1.0), speed_c, blocked, cres, wave_band)
            coarse[seeds_c] = 0.0
            estimate = float(coarse[sr, sc])
            slack = (1.0 + cfg.corridor_routes) * estimate + 2.0 * cres
            if slack <= wave_band:
                break
        if not math.isfinite(estimate):
            # a start in an obstacle's margin: the nearest reached coarse cell within the
            # start snapping distance, as the fine start snaps
            n = math.ceil(self.start_snap_m / cres)
            ra, ca = max(sr - n, 0), max(sc - n, 0)
            around = np.isfinite(coarse[ra : sr + n + 1, ca : sc + n + 1])
            if not around.any():
                return None
            rr, cc = np.nonzero(around)
            k = int(np.argmin((rr + ra - sr) ** 2 + (cc + ca - sc) ** 2))
            sr, sc = int(rr[k]) + ra, int(cc[k]) + ca
            estimate = float(coarse[sr, sc])
            slack = (1.0 + cfg.corridor_routes) * estimate + 2.0 * cres
        guide = _Field(0, 0, coarse, slow_c, seeds_c, labels[:0, :0], True, 0.0)
        path = self._descend(guide, sr * nc + sc)
        # Near-optimal coarse routes: cells whose detour (goal field + start field) is
        # within ``corridor_routes`` of the best.  A part of them outside the main path's
        # corridor that closes a loop around something (another door, the other side of a
        # table) holds routes of their own, which the coarse wave may have misjudged by a few
        # per cent: the whole part (grown by a coarse cell) joins the corridor.  Parts that
        # close no loop (the flanks of the main route in open space) add nothing the fine
        # wave needs.
        at_start = np.zeros_like(seeds_c)
        at_start[sr, sc] = True
        # (only where the goal field leaves room for it: elsewhere no detour is within slack)
        back = self._fmm(
            np.where(at_start, -1.0, 1.0), speed_c, ~trav_c | (coarse > slack), cres, slack
        )
        back[sr, sc] = 0.0
        mark = np.zeros((nr, nc), dtype=np.uint8)
        mark.ravel()[np.asarray(path, dtype=np.int64)] = 1
        k = math.ceil(cfg.corridor_width_m / cres)
        disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (2 * k + 1, 2 * k + 1))
        main: BoolArray = cv2.dilate(mark, disc) > 0
        others = (coarse + back <= slack) & ~main
        n, comp = cv2.connectedComponents(others.view(np.uint8), connectivity=8)
        if n > 1:
            # holes of the corridor's traversable part (it may cover small obstacles)
            open_main = main & trav_c
            holes = self._holes(open_main)
            sizes = np.bincount(comp.ravel(), minlength=n)
            extra = np.zeros_like(main)
            routes = 0
            for lab in np.argsort(-sizes[1:])[: 2 * cfg.corridor_max_routes] + 1:
                part = comp == lab
                if routes < cfg.corridor_max_routes and self._holes(open_main | part) > holes:
                    extra |= part
                    routes += 1
            if routes:
                main |= cv2.dilate(extra.view(np.uint8), np.ones((3, 3), np.uint8)) > 0
        mr = np.flatnonzero(main.any(axis=1))
        mc = np.flatnonzero(main.any(axis=0))
        ra, rb, ca, cb = int(mr[0]), int(mr[-1]) + 1, int(mc[0]), int(mc[-1]) + 1
        a, b, c, d = ra * f, min(rb * f, rows), ca * f, min(cb * f, cols)
        inside = np.repeat(np.repeat(main[ra:rb, ca:cb], f, 0), f, 1)
        t = trav[a:b, c:d] & inside[: b - a, : d - c]
        s_f = seeds[a:b, c:d] & t
        if not s_f.any():
            return None
        slowness = np.full(t.shape, np.inf)
        slowness[known[a:b, c:d]] = 1.0
        slowness[unknown[a:b, c:d]] = cfg.unknown_cost
        # the fine wave up to what the check below accepts, plus a metre for the next steps'
        # starts (the field is reused while the agent walks; a start beyond it replans)
        accept = (1.0 + cfg.corridor_slack) * estimate + 2.0 * cres
        band = accept + self.bound_margin_m
        cost = self._fmm(np.where(s_f, -1.0, 1.0), np.where(t, 1.0 / slowness, 1.0), ~t, res, band)
        cost[s_f] = 0.0
        fld = _Field(r0 + a, c0 + c, cost, slowness, s_f, labels[a:b, c:d], in_region, 0.0, res=res)
        cell = self._start_cell(fld, spec, *start)
        if cell is None:
            return None
        if float(cost.flat[cell]) > accept:
            log.debug(
                "corridor cost %.2f vs coarse %.2f: exact wave instead", cost.flat[cell], estimate
            )
            return None
        return fld

    @staticmethod
    def _holes(region: BoolArray) -> int:
        """How many bounded holes ``region`` has (4-connected parts of its complement)."""
        outside = np.zeros((region.shape[0] + 2, region.shape[1] + 2), np.uint8)
        outside[1:-1, 1:-1] = ~region
        outside[0, :] = outside[-1, :] = outside[:, 0] = outside[:, -1] = 1
        n, _ = cv2.connectedComponents(outside, connectivity=4)
        return int(n) - 2  # minus the region itself (label 0) and the outside

    def _partial(
        self,
        origin: tuple[int, int],
        slowness: F64Array,
        traversable: BoolArray,
        seeds: BoolArray,
        labels: npt.NDArray[np.int32],
        in_region: bool,
        res: float,
        band: float,
        bound: float,
    ) -> _Field | None:
        """The first part of the ``band`` wave: travel cost up to ``bound`` (a partial field).

        scikit-fmm freezes cells in order of travel cost and stops at the first one above
        its band, so the wave with band ``bound`` is the start of the wave with the larger
        band, step for step, and leaves out only what comes later.  It runs on a crop of the
        window: the seeds' box plus ``bound`` (no cell farther than that from every seed costs
        less, speeds being at most 1).  Cells outside the crop take part in the wave only
        through a frozen cell on the crop's edge, so when the wave froze none there the crop
        ran the same steps as the whole window; otherwise this returns None (the caller
        computes the full field).
        """
        rows, cols = traversable.shape
        seed_r, seed_c = np.nonzero(seeds)
        m = math.ceil(bound / res) + 2
        a, b = max(int(seed_r.min()) - m, 0), min(int(seed_r.max()) + m + 1, rows)
        c, d = max(int(seed_c.min()) - m, 0), min(int(seed_c.max()) + m + 1, cols)
        trav = traversable[a:b, c:d]
        sub = self._fmm(
            np.where(seeds[a:b, c:d], -1.0, 1.0),
            np.where(trav, 1.0 / slowness[a:b, c:d], 1.0),
            ~trav,
            res,
            bound,
        )
        fin = np.isfinite(sub)
        if (
            (a > 0 and fin[0].any())
            or (b < rows and fin[-1].any())
            or (c > 0 and fin[:, 0].any())
            or (d < cols and fin[:, -1].any())
        ):
            log.debug("bounded wave reached its crop's edge; computing the full field")
            return None
        cost = np.full((rows, cols), np.inf)
        cost[a:b, c:d] = sub
        cost[seeds] = 0.0
        r0, c0 = origin
        return _Field(
            r0,
            c0,
            cost,
            slowness,
            seeds,
            labels,
            in_region,
            band,
            res=res,
            traversable=traversable,
            unsure=traversable & np.isinf(cost),
            bound=bound,
        )

    def _complete(self, fld: _Field) -> None:
        """Replace a partial field's values by the full wave's (no-op on a complete field).

        The inputs are rebuilt from the field exactly as ``_wave`` built them, so the values
        are those the full wave would have given in the first place.
        """
        if fld.unsure is None:
            return
        trav = fld.traversable
        assert trav is not None
        cost = self._fmm(
            np.where(fld.seeds, -1.0, 1.0),
            np.where(trav, 1.0 / fld.slowness, 1.0),
            ~trav,
            fld.res,
            fld.narrow,
        )
        cost[fld.seeds] = 0.0
        fld.cost = cost
        fld.unsure = None
        fld.unsure_near = None
        fld.bound = 0.0
        fld.next_cell.clear()
        self.completions += 1
        log.debug("partial cost field completed (band %.1f)", fld.narrow)

    @staticmethod
    def _reads_unsure(fld: _Field, cells: Sequence[int]) -> bool:
        """Whether a descent through ``cells`` read a value a partial field does not hold.

        The descent reads the 8 neighbours of every cell it passes (slopes, corner checks);
        each must be a cell the partial wave froze or one no wave reaches (untraversable).
        """
        if fld.unsure is None:
            return False
        if fld.unsure_near is None:  # unsure cells grown by one cell (8-neighbourhood)
            grown = cv2.dilate(fld.unsure.view(np.uint8), np.ones((3, 3), np.uint8))
            fld.unsure_near = grown.view(np.bool_)
        return bool(fld.unsure_near.ravel()[np.asarray(cells, dtype=np.int64)].any())

    def _fmm(
        self, phi: F64Array, speed: F64Array, mask: BoolArray, res: float, narrow: float
    ) -> F64Array:
        """Travel cost from the zero contour of ``phi``; inf where unreached or masked."""
        self.fmm_runs += 1
        out = np.full(phi.shape, np.inf)
        try:
            t = skfmm.travel_time(
                np.ma.MaskedArray(phi, mask), speed, dx=res, order=self.fmm_order, narrow=narrow
            )
        except ValueError as exc:  # e.g. no zero contour left unmasked
            log.debug("fast marching failed: %s", exc)
            return out
        data = np.ma.getdata(t)
        ok = ~np.ma.getmaskarray(t) & ~mask
        out[ok] = data[ok]
        return out

    def _kernel(self, res: float) -> npt.NDArray[np.uint8]:
        """Disc of cells whose centres lie within ``agent_radius`` of the centre cell."""
        k = self._kernels.get(res)
        if k is None:
            n = math.floor(self.agent_radius / res + 1e-9)
            yy, xx = np.mgrid[-n : n + 1, -n : n + 1]
            k = (np.hypot(yy, xx) * res <= self.agent_radius + 1e-9).astype(np.uint8)
            self._kernels[res] = k
        return k

    def _goal_region(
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
        boxes: list[tuple[int, float, float, int, int, int, int, int, int]] = []
        for i, (gx, gy) in enumerate(goal_pts):
            gr, gc = spec.cell_of(gx, gy)
            gr -= r0
            gc -= c0
            ra, rb = max(gr - reach, 0), min(gr + reach + 1, rows)
            ca, cb = max(gc - reach, 0), min(gc + reach + 1, cols)
            if ra < rb and ca < cb:
                boxes.append((i, gx, gy, gr, gc, ra, rb, ca, cb))
        if not boxes:
            return region, labels
        # the nearest goal so far per cell, kept only over the goals' boxes
        br, bc = min(bx[5] for bx in boxes), min(bx[7] for bx in boxes)
        best = np.full((max(bx[6] for bx in boxes) - br, max(bx[8] for bx in boxes) - bc), np.inf)
        for i, gx, gy, gr, gc, ra, rb, ca, cb in boxes:
            rr, cc = np.mgrid[ra:rb, ca:cb]
            wx, wy = spec.cell_to_world(rr + r0, cc + c0)
            d = np.hypot(wx - gx, wy - gy)
            inside = d <= tolerance
            own = (rr == gr) & (cc == gc)
            d = np.where(own, 0.0, d)
            near = best[ra - br : rb - br, ca - bc : cb - bc]
            sel = (inside | own) & (d < near)
            near[sel] = d[sel]
            labels[ra:rb, ca:cb][sel] = i + 1
            region[ra:rb, ca:cb] |= sel
        return region, labels

    def _snap_goal(
        self,
        region: BoolArray,
        labels: npt.NDArray[np.int32],
        traversable: BoolArray,
        res: float,
    ) -> tuple[BoolArray, npt.NDArray[np.int32]]:
        """The traversable cells nearest an untraversable goal region (within goal_snap_m)."""
        rr, cc = np.nonzero(region)
        pad = math.ceil(self.goal_snap_m / res) + 1
        ra, rb = max(int(rr.min()) - pad, 0), min(int(rr.max()) + pad + 1, region.shape[0])
        ca, cb = max(int(cc.min()) - pad, 0), min(int(cc.max()) + pad + 1, region.shape[1])
        sub = region[ra:rb, ca:cb]
        dist, (ir, ic) = ndimage.distance_transform_edt(~sub, return_indices=True)
        dist = dist * res
        trav = traversable[ra:rb, ca:cb]
        ok = trav & (dist <= self.goal_snap_m)
        seeds = np.zeros_like(region)
        new_labels = np.zeros_like(labels)
        if ok.any():
            dmin = float(dist[ok].min())
            pick = ok & (dist <= dmin + res)
            seeds[ra:rb, ca:cb] = pick
            lab_sub = labels[ra:rb, ca:cb][ir, ic]
            new_labels[ra:rb, ca:cb] = np.where(pick, lab_sub, 0)
        return seeds, new_labels

    def _start_cell(self, fld: _Field, spec: GridSpec, sx: float, sy: float) -> int | None:
        """Flat window index of the cell the descent starts from, or None if unreachable.

        On a partial field, a start whose answer depends on a value it does not hold
        completes the field first.
        """
        rows, cols = fld.cost.shape
        r, c = spec.cell_of(sx, sy)
        r -= fld.r0
        c -= fld.c0
        inside = 0 <= r < rows and 0 <= c < cols
        if inside and np.isfinite(fld.cost[r, c]):
            return int(r * cols + c)
        if inside and fld.unsure is not None and fld.unsure[r, c]:
            self._complete(fld)
            return self._start_cell(fld, spec, sx, sy)
        res = spec.resolution
        n = math.ceil(self.start_snap_m / res)
        ra, rb = max(r - n, 0), min(r + n + 1, rows)
        ca, cb = max(c - n, 0), min(c + n + 1, cols)
        if ra >= rb or ca >= cb:
            return None
        if fld.unsure is not None and fld.unsure[ra:rb, ca:cb].any():
            self._complete(fld)
            return self._start_cell(fld, spec, sx, sy)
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

    # -- path extraction -----------------------------------------------------------------
    def _descend(self, fld: _Field, start: int) -> list[int]:
        """8-neighbour steepest descent on the cost field down to a seed cell.

        Reads the field through flat memoryviews (Python floats: the same IEEE arithmetic
        as numpy's scalars, so the same steps as indexing the 2-D arrays, only cheaper).
        """
        cost = fld.cost
        rows, cols = cost.shape
        flat = np.ascontiguousarray(cost).reshape(-1).data
        seed = np.ascontiguousarray(fld.seeds).reshape(-1).data
        nbrs = [(dr, dc, d, dr * cols, dr * cols + dc) for dr, dc, d in _NBRS]
        inf = math.inf
        memo = fld.next_cell
        path = [start]
        cur = start
        limit = rows * cols
        while len(path) <= limit:
            nxt = memo.get(cur)
            if nxt is None:
                if seed[cur]:
                    break
                r, c = divmod(cur, cols)
                here = flat[cur]
                best_slope = 0.0
                nxt = -1
                for dr, dc, d, down, off in nbrs:
                    rn, cn = r + dr, c + dc
                    if 0 <= rn < rows and 0 <= cn < cols:
                        # no corner cutting past masked cells
                        if dr and dc and not (flat[cur + down] < inf and flat[cur + dc] < inf):
                            continue
                        slope = (here - flat[cur + off]) / d
                        if slope > best_slope:
                            best_slope = slope
                            nxt = cur + off
                memo[cur] = nxt
            if nxt < 0:
                break
            path.append(nxt)
            cur = nxt
        return path

    def _extract(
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
        if self._reads_unsure(fld, cells):
            self._complete(fld)  # the start cell was a frozen one: its index stays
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

    def _shortcut(self, fld: _Field, spec: GridSpec, pts: F64Array, cum: F64Array) -> list[int]:
        """Greedy line-of-sight simplification that never raises the path's cost.

        From each kept point, the farthest later point (found by binary search) whose straight
        segment crosses only traversable cells at no more cost than the descended polyline.
        """
        n = len(pts)
        keep = [0]
        i = 0
        while i < n - 1:
            if self._visible(fld, spec, pts, cum, i, n - 1):
                keep.append(n - 1)
                break
            lo, hi = i + 1, n - 1  # lo visible, hi not
            while hi - lo > 1:
                mid = (lo + hi) // 2
                if self._visible(fld, spec, pts, cum, i, mid):
                    lo = mid
                else:
                    hi = mid
            keep.append(lo)
            i = lo
        return keep

    def _visible(
        self, fld: _Field, spec: GridSpec, pts: F64Array, cum: F64Array, i: int, j: int
    ) -> bool:
        if j == i + 1:
            return True
        (x0, y0), (x1, y1) = pts[i], pts[j]
        length = math.hypot(x1 - x0, y1 - y0)
        res = spec.resolution
        k = max(math.ceil(length / (0.5 * res)), 1) + 1
        t = _unit_samples(k)
        xs = x0 + t * (x1 - x0)
        ys = y0 + t * (y1 - y0)
        cols = np.floor((xs - spec.origin_x) / res).astype(np.int64) - fld.c0
        rows = np.floor((ys - spec.origin_y) / res).astype(np.int64) - fld.r0
        h, w = fld.slowness.shape
        # samples are monotone along the segment (every rounding step is), so the extreme
        # rows and columns are those of the end samples
        ra, rb, ca, cb = int(rows[0]), int(rows[-1]), int(cols[0]), int(cols[-1])
        if min(ra, rb) < 0 or min(ca, cb) < 0 or max(ra, rb) >= h or max(ca, cb) >= w:
            return False
        # flat indices into the (contiguous) slowness: the same cells as 2-D indexing
        flat = fld.slowness.reshape(-1)
        at = rows * w + cols
        # np.mean's own arithmetic (pairwise add.reduce, then one division), without its
        # Python-level wrapper; slowness is >= 1 or inf, never NaN, so a finite mean means
        # every sample is finite
        mean = float(np.add.reduce(flat.take(at))) / k
        if not math.isfinite(mean):
            return False
        # samples are < 1 cell apart, so a diagonal jump between consecutive sample cells
        # crosses one of the two cells beside the corner: require both (conservative cover).
        # Beside a straight step those cells are the samples' own (finite, see above), so
        # every step can be checked alike: (row k+1, col k) and (row k, col k+1)
        dc = np.diff(cols)
        beside = np.add.reduce(flat.take(at[1:] - dc)) + np.add.reduce(flat.take(at[:-1] + dc))
        if not math.isfinite(float(beside)):
            return False
        seg_cost = length * mean
        return bool(seg_cost <= float(cum[j] - cum[i]) * (1.0 + 1e-3) + 1e-9)

    # -- helpers -------------------------------------------------------------------------
    @staticmethod
    def _check_layers(
        spec: GridSpec, navigable: BoolArray, explored: BoolArray, obstacle: BoolArray
    ) -> None:
        for name, arr in (("navigable", navigable), ("explored", explored), ("obstacle", obstacle)):
            if not isinstance(arr, np.ndarray):
                raise InputError(f"expected a numpy array, got {type(arr).__name__}", field=name)
            if arr.shape != spec.shape:
                raise InputError(
                    f"shape {arr.shape} differs from the grid's {spec.shape}", field=name
                )
            if arr.dtype != np.bool_:
                raise InputError(f"expected dtype bool, got {arr.dtype}", field=name)

    @staticmethod
    def _describe_goal(goal_pts: list[XY], goal_mask: BoolArray | None, tolerance: float) -> str:
        if goal_mask is not None:
            return f"goal mask of {int(goal_mask.sum())} cells"
        tol = f" (tolerance {tolerance:.2f} m)" if tolerance > 0 else ""
        if len(goal_pts) == 1:
            return f"goal ({goal_pts[0][0]:.2f}, {goal_pts[0][1]:.2f}){tol}"
        shown = ", ".join(f"({x:.2f}, {y:.2f})" for x, y in goal_pts[:4])
        more = f" and {len(goal_pts) - 4} more" if len(goal_pts) > 4 else ""
        return f"any of {len(goal_pts)} goals [{shown}{more}]{tol}"
