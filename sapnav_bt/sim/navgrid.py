"""Ground-truth navigability and geodesic distances of a rasterised house (simulator side).

Agents never see this module: it is what the dynamics use for collisions and what the
metrics use for "geodesic distance to the nearest view point" (docs/simulator.md).

* ``free``: floor inside a room with no column taller than ``obstacle_min_height``.
* ``clearance``: metres from a free cell's centre to the nearest non-free cell's edge
  (Euclidean distance transform between cell centres minus half a cell, so that it is exact
  for axis-aligned walls).
* ``navigable``: free cells whose clearance exceeds the agent radius, i.e. cells where the
  agent's disc, centred on the cell centre, touches nothing.

Geodesic distances come from the fast marching method (scikit-fmm) over navigable cells.
The front is initialised with sub-cell accuracy: ``phi`` is the Euclidean distance to the
nearest source minus a small radius ``r0`` near each source, so the zero contour is a small
circle around each source point and ``fmm + r0`` reads ≈ 0 at the source itself.
"""

from __future__ import annotations

import logging
import math
from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
import skfmm
from scipy import ndimage

from ..core.grid import GridSpec
from .raster import WorldRaster

logger = logging.getLogger(__name__)

BoolArray = npt.NDArray[np.bool_]
F32Array = npt.NDArray[np.float32]
F64Array = npt.NDArray[np.float64]

_FIELD_CACHE_SIZE = 8
_SQRT2 = math.sqrt(2.0)


@dataclass(eq=False)
class NavGrid:
    """Navigable space of one house on the raster's grid (ground truth, simulator only)."""

    spec: GridSpec
    free: BoolArray
    navigable: BoolArray
    clearance: F32Array
    agent_radius: float
    _nearest_r: npt.NDArray[np.int64] = field(repr=False)
    _nearest_c: npt.NDArray[np.int64] = field(repr=False)
    _fields: OrderedDict[tuple[tuple[float, float], ...], DistanceField] = field(
        default_factory=OrderedDict, repr=False
    )

    @classmethod
    def from_raster(
        cls,
        raster: WorldRaster,
        agent_radius: float = 0.18,
        obstacle_min_height: float = 0.05,
    ) -> NavGrid:
        """Derive free space, clearance and navigable cells from a world raster."""
        spec = raster.spec
        res = spec.resolution
        free = (raster.room_index >= 0) & (raster.top < obstacle_min_height)
        if raster.overhang is not None:  # a table top on legs: its footprint is an obstacle
            free &= raster.overhang.top < obstacle_min_height
        edt = ndimage.distance_transform_edt(free)
        clearance = np.where(free, np.maximum(edt * res - 0.5 * res, 0.0), 0.0).astype(np.float32)
        navigable = clearance > agent_radius
        if navigable.any():
            _, idx = ndimage.distance_transform_edt(~navigable, return_indices=True)
            near_r = idx[0].astype(np.int64)
            near_c = idx[1].astype(np.int64)
        else:
            near_r = np.full(spec.shape, -1, dtype=np.int64)
            near_c = np.full(spec.shape, -1, dtype=np.int64)
        logger.debug(
            "navgrid %s: %d free, %d navigable cells",
            spec.shape,
            int(free.sum()),
            int(navigable.sum()),
        )
        return cls(
            spec=spec,
            free=free,
            navigable=navigable,
            clearance=clearance,
            agent_radius=float(agent_radius),
            _nearest_r=near_r,
            _nearest_c=near_c,
        )

    # -- point queries ---------------------------------------------------------------------
    def _cells(
        self, xs: F64Array, ys: F64Array
    ) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64], BoolArray]:
        s = self.spec
        cols = np.floor((xs - s.origin_x) / s.resolution).astype(np.int64)
        rows = np.floor((ys - s.origin_y) / s.resolution).astype(np.int64)
        inside = (rows >= 0) & (rows < s.rows) & (cols >= 0) & (cols < s.cols)
        return rows, cols, inside

    def navigable_at(self, xs: npt.ArrayLike, ys: npt.ArrayLike) -> BoolArray:
        """Vectorised :meth:`is_navigable` (False off the grid)."""
        xa = np.asarray(xs, dtype=np.float64)
        ya = np.asarray(ys, dtype=np.float64)
        rows, cols, inside = self._cells(xa, ya)
        out = np.zeros(xa.shape, dtype=bool)
        out[inside] = self.navigable[rows[inside], cols[inside]]
        return out

    def is_navigable(self, x: float, y: float) -> bool:
        """Whether the agent's centre may be at ``(x, y)`` (its cell is navigable)."""
        s = self.spec
        r = math.floor((y - s.origin_y) / s.resolution)
        c = math.floor((x - s.origin_x) / s.resolution)
        return 0 <= r < s.rows and 0 <= c < s.cols and bool(self.navigable[r, c])

    def segment_navigable(self, x0: float, y0: float, x1: float, y1: float) -> bool:
        """Whether the agent can slide straight from ``(x0, y0)`` to ``(x1, y1)``.

        Samples the segment every ≤ resolution/2 (both ends included) and requires every
        sample to be navigable; this is the collision test of a forward move.
        """
        length = math.hypot(x1 - x0, y1 - y0)
        n = max(2, math.ceil(length / (0.5 * self.spec.resolution)) + 1)
        t = np.linspace(0.0, 1.0, n)
        return bool(self.navigable_at(x0 + t * (x1 - x0), y0 + t * (y1 - y0)).all())

    def nearest_navigable(self, x: float, y: float, max_dist: float) -> tuple[float, float] | None:
        """The point itself when navigable, else the centre of the nearest navigable cell.

        "Nearest" is measured from the point's cell (exact to half a cell); ``None`` when that
        cell centre lies farther than ``max_dist`` from ``(x, y)`` or the point is off the grid.
        """
        if self.is_navigable(x, y):
            return (x, y)
        r, c = self.spec.cell_of(x, y)
        if not (0 <= r < self.spec.rows and 0 <= c < self.spec.cols):
            return None
        nr, nc = int(self._nearest_r[r, c]), int(self._nearest_c[r, c])
        if nr < 0:
            return None
        cx, cy = self.spec.cell_to_world(nr, nc)
        px, py = float(cx), float(cy)
        if math.hypot(px - x, py - y) > max_dist:
            return None
        return (px, py)

    # -- geodesics -------------------------------------------------------------------------
    def distance_field(self, sources: Sequence[tuple[float, float]]) -> DistanceField:
        """Geodesic distance (metres) from the nearest of ``sources`` over navigable cells.

        Sources on a non-navigable cell are snapped to the nearest navigable cell within one
        agent radius (plus a cell); sources that cannot be snapped are dropped with a warning.
        The last few fields are cached by their source tuple.
        """
        key = tuple((float(x), float(y)) for x, y in sources)
        cached = self._fields.get(key)
        if cached is not None:
            self._fields.move_to_end(key)
            return cached
        dist, used = self._fmm(key)
        df = DistanceField(self, dist, key, np.asarray(used, dtype=np.float64).reshape(-1, 2))
        self._fields[key] = df
        while len(self._fields) > _FIELD_CACHE_SIZE:
            self._fields.popitem(last=False)
        return df

    def _fmm(
        self, sources: tuple[tuple[float, float], ...]
    ) -> tuple[F64Array, list[tuple[float, float]]]:
        s = self.spec
        res = s.resolution
        r0 = 0.75 * res  # every source's own cell centre lies inside the initial circle
        phi = np.full(s.shape, 3.0 * res, dtype=np.float64)
        snap = self.agent_radius + res
        used: list[tuple[float, float]] = []
        for sx, sy in sources:
            p = self.nearest_navigable(sx, sy, snap)
            if p is None:
                logger.warning("distance source (%.2f, %.2f) is not near navigable space", sx, sy)
                continue
            px, py = p
            used.append(p)
            r, c = s.cell_of(px, py)
            ra, rb = max(r - 2, 0), min(r + 3, s.rows)
            ca, cb = max(c - 2, 0), min(c + 3, s.cols)
            rr, cc = np.mgrid[ra:rb, ca:cb]
            wx, wy = s.cell_to_world(rr, cc)
            local = np.hypot(wx - px, wy - py) - r0
            phi[ra:rb, ca:cb] = np.minimum(phi[ra:rb, ca:cb], local)
        out = np.full(s.shape, np.inf, dtype=np.float64)
        if not used:
            return out, used
        phi[~self.navigable] = 3.0 * res
        if not (phi < 0).any():
            return out, used
        try:
            d = skfmm.distance(np.ma.MaskedArray(phi, ~self.navigable), dx=res)
        except ValueError as exc:  # no zero contour in the unmasked region
            logger.warning("fast marching failed: %s", exc)
            return out, used
        data = np.ma.getdata(d)
        reached = ~np.ma.getmaskarray(d) & self.navigable
        out[reached] = np.maximum(data[reached] + r0, 0.0)
        return out, used


@dataclass(eq=False)
class DistanceField:
    """Geodesic distance from a set of sources over one :class:`NavGrid` (inf = unreachable)."""

    grid: NavGrid
    dist: F64Array
    sources: tuple[tuple[float, float], ...]
    snapped: F64Array  # (N, 2) the navigable points the front started from

    def values(self, xs: npt.ArrayLike, ys: npt.ArrayLike) -> F64Array:
        """Vectorised :meth:`value`."""
        xa = np.atleast_1d(np.asarray(xs, dtype=np.float64))
        ya = np.atleast_1d(np.asarray(ys, dtype=np.float64))
        g = self.grid
        s = g.spec
        rows, cols, inside = g._cells(xa, ya)
        out = np.full(xa.shape, np.inf, dtype=np.float64)
        nav = np.zeros(xa.shape, dtype=bool)
        nav[inside] = g.navigable[rows[inside], cols[inside]]
        if nav.any():
            out[nav] = self._bilinear(xa[nav], ya[nav])
            if len(self.snapped):
                # Interpolating the cone under-resolves its apex; within two cells of a
                # source the Euclidean distance is the geodesic one.
                xn, yn = xa[nav], ya[nav]
                eu = np.hypot(
                    xn[:, None] - self.snapped[None, :, 0], yn[:, None] - self.snapped[None, :, 1]
                ).min(axis=1)
                near = (eu < 2.0 * s.resolution) & np.isfinite(out[nav])
                out[nav] = np.where(near, eu, out[nav])
        for i in np.flatnonzero(~nav & inside):
            p = g.nearest_navigable(float(xa[i]), float(ya[i]), g.agent_radius)
            if p is not None:
                rr, cc = s.cell_of(*p)
                out[i] = self.dist[rr, cc] + math.hypot(p[0] - xa[i], p[1] - ya[i])
        return out

    def _bilinear(self, xa: F64Array, ya: F64Array) -> F64Array:
        s = self.grid.spec
        u = (xa - s.origin_x) / s.resolution - 0.5
        v = (ya - s.origin_y) / s.resolution - 0.5
        c0 = np.floor(u).astype(np.int64)
        r0 = np.floor(v).astype(np.int64)
        fu = u - c0
        fv = v - r0
        num = np.zeros(xa.shape, dtype=np.float64)
        den = np.zeros(xa.shape, dtype=np.float64)
        for dr, dc, w in (
            (0, 0, (1 - fu) * (1 - fv)),
            (0, 1, fu * (1 - fv)),
            (1, 0, (1 - fu) * fv),
            (1, 1, fu * fv),
        ):
            rr = np.clip(r0 + dr, 0, s.rows - 1)
            cc = np.clip(c0 + dc, 0, s.cols - 1)
            val = self.dist[rr, cc]
            ok = np.isfinite(val) & (w > 0)
            num += np.where(ok, w * np.where(ok, val, 0.0), 0.0)
            den += np.where(ok, w, 0.0)
        with np.errstate(invalid="ignore", divide="ignore"):
            res = np.where(den > 1e-12, num / np.maximum(den, 1e-12), np.inf)
        # the containing cell decides reachability
        rr, cc = np.floor(v + 0.5).astype(np.int64), np.floor(u + 0.5).astype(np.int64)
        rr = np.clip(rr, 0, s.rows - 1)
        cc = np.clip(cc, 0, s.cols - 1)
        return np.where(np.isfinite(self.dist[rr, cc]), res, np.inf)

    def value(self, x: float, y: float) -> float:
        """Geodesic metres from ``(x, y)`` to the nearest source (inf if unreachable).

        Bilinear over the neighbouring reachable cells; a point on a non-navigable cell uses
        the nearest navigable cell within one agent radius plus the Euclidean offset to it.
        """
        g = self.grid
        s = g.spec
        res = s.resolution
        r = math.floor((y - s.origin_y) / res)
        c = math.floor((x - s.origin_x) / res)
        if not (0 <= r < s.rows and 0 <= c < s.cols and g.navigable[r, c]):
            return float(self.values(x, y)[0])  # the rare off-grid / near-wall case
        dist = self.dist
        if not math.isfinite(dist[r, c]):
            return math.inf
        for sx, sy in self.snapped.tolist():
            eu = math.hypot(x - sx, y - sy)
            if eu < 2.0 * res:
                return eu
        # scalar twin of _bilinear (a per-step query: avoid numpy call overhead)
        u = (x - s.origin_x) / res - 0.5
        v = (y - s.origin_y) / res - 0.5
        c0, r0 = math.floor(u), math.floor(v)
        fu, fv = u - c0, v - r0
        num = den = 0.0
        for dr, dc, w in (
            (0, 0, (1 - fu) * (1 - fv)),
            (0, 1, fu * (1 - fv)),
            (1, 0, (1 - fu) * fv),
            (1, 1, fu * fv),
        ):
            rr = min(max(r0 + dr, 0), s.rows - 1)
            cc = min(max(c0 + dc, 0), s.cols - 1)
            val = float(dist[rr, cc])
            if w > 0 and math.isfinite(val):
                num += w * val
                den += w
        return num / den if den > 1e-12 else math.inf

    def descend(self, x: float, y: float, lookahead: float = 0.25) -> tuple[float, float] | None:
        """A waypoint downhill within ``lookahead`` metres, reachable by a straight move.

        Picks the lowest-valued navigable cell within the lookahead disc whose straight
        segment from ``(x, y)`` is navigable; ``None`` when already at a source, when the
        point is unreachable, or when nothing nearby is lower.
        """
        here = self.value(x, y)
        if not math.isfinite(here):
            return None
        s = self.grid.spec
        if here <= 0.5 * s.resolution:
            return None
        k = max(1, math.ceil(lookahead / s.resolution))
        r, c = s.cell_of(x, y)
        ra, rb = max(r - k, 0), min(r + k + 1, s.rows)
        ca, cb = max(c - k, 0), min(c + k + 1, s.cols)
        rr, cc = np.mgrid[ra:rb, ca:cb]
        wx, wy = s.cell_to_world(rr, cc)
        vals = self.dist[ra:rb, ca:cb]
        ok = np.isfinite(vals) & (np.hypot(wx - x, wy - y) <= lookahead) & (vals < here)
        if not ok.any():
            return None
        flat = np.flatnonzero(ok)
        order = flat[np.argsort(vals.ravel()[flat], kind="stable")]
        for i in order[:16]:
            px, py = float(wx.ravel()[i]), float(wy.ravel()[i])
            if self.grid.segment_navigable(x, y, px, py):
                return (px, py)
        return None

    def path(self, x: float, y: float, step: float = 0.05) -> list[tuple[float, float]]:
        """Steepest-descent polyline from ``(x, y)`` to the nearest source (empty if unreachable).

        Follows the negative gradient of the interpolated field in steps of ``step`` metres;
        where the gradient step would not decrease the distance (near walls, saddles) it
        falls back to :meth:`descend`.  Ends at the source point nearest the last vertex.
        """
        d = self.value(x, y)
        if not math.isfinite(d):
            return []
        pts: list[tuple[float, float]] = [(x, y)]
        h = 0.5 * self.grid.spec.resolution
        px, py = x, y
        max_iter = int(4.0 * d / step) + 200
        for _ in range(max_iter):
            if d <= step:
                break
            vals = self.values(
                np.array([px + h, px - h, px, px]), np.array([py, py, py + h, py - h])
            )
            gx, gy = (vals[0] - vals[1]) / (2 * h), (vals[2] - vals[3]) / (2 * h)
            moved = False
            norm = math.hypot(gx, gy) if math.isfinite(gx) and math.isfinite(gy) else 0.0
            if norm > 1e-9:
                nx, ny = px - step * gx / norm, py - step * gy / norm
                nd = self.value(nx, ny)
                if nd < d and self.grid.is_navigable(nx, ny):
                    px, py, d, moved = nx, ny, nd, True
            if not moved:
                wp = self.descend(px, py, lookahead=max(step, 2 * h))
                if wp is None:
                    break
                px, py = wp
                d = self.value(px, py)
            pts.append((px, py))
        if self.sources:
            sx, sy = min(self.sources, key=lambda q: math.hypot(q[0] - px, q[1] - py))
            if math.hypot(sx - px, sy - py) <= max(2 * step, self.grid.agent_radius):
                pts.append((sx, sy))
        return pts
