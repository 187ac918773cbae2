"""VLFM-style value map: image–text scores painted over the camera's view cone.

Each step the image–text score of the current view (one value per channel) is painted over
the part of the floor the camera sees: the field-of-view cone from the camera, cut along each
image column by that column's largest depth reading (VLFM's cone polygon through the per-column
ray ends).  Every painted cell gets a confidence ``c = cos²((θ / (hfov/2)) · π/2)``, ``θ`` the
cell's angle off the optical axis, so what is seen head-on counts more than what is seen at the
image edge.  Old and new values are fused per cell as in VLFM::

    v = (c_old·v_old + c_new·v_new) / (c_old + c_new)
    c = (c_old² + c_new²) / (c_old + c_new)

and a new value is ignored where ``c_new < confidence_floor`` and ``c_new < c_old``.

Why it is fast (VLFM spends 23–27 ms here at 640×480): the per-column maximum is taken on a
few sampled columns, and all per-cell work happens inside the cone's bounding window on the
shared ``MapStack`` grid; no full-resolution back-projection, no full-map pass.  Frontier
values are medians over a small disk around each frontier point.

The layers live on the shared ``MapStack``: ``"value"`` (float32, rows × cols × channels, a
channel axis even when ``channels == 1``) and ``"value_conf"`` (float32, rows × cols).
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ..core.config import ValueMapConfig
from ..core.errors import InputError, ObservationError
from ..core.types import Intrinsics, Pose
from .grid_maps import MapStack

log = logging.getLogger(__name__)

F32 = npt.NDArray[np.float32]

VALUE_LAYER = "value"
CONF_LAYER = "value_conf"


class ValueMap:
    """Confidence-weighted value map (VLFM) on the shared ``MapStack``.

    ``column_stride``: every ``column_stride``-th image column (plus the last one) bounds the
    cone; 4 keeps the cone's outline within a few centimetres of the full-resolution one.
    ``row_stride``: rows read per sampled column when taking the column's maximum depth.
    ``hit_tolerance``: depth readings within this of ``max_depth`` count as "nothing seen"
    and extend the cone to ``max_depth`` (they are clipped to it in any case).
    """

    def __init__(
        self,
        maps: MapStack,
        intrinsics: Intrinsics,
        max_depth: float,
        config: ValueMapConfig,
        channels: int = 1,
        *,
        column_stride: int = 4,
        row_stride: int = 2,
    ) -> None:
        if channels < 1:
            raise InputError(f"must be >= 1, got {channels}", field="channels")
        if column_stride < 1 or row_stride < 1:
            raise InputError("strides must be >= 1", field="column_stride/row_stride")
        if not max_depth > 0.0:
            raise InputError(f"must be > 0, got {max_depth}", field="max_depth")
        self.maps = maps
        self.intrinsics = intrinsics
        self.max_depth = float(max_depth)
        self.config = config
        self.channels = channels
        self.row_stride = row_stride
        if VALUE_LAYER not in maps:
            maps.add_layer(VALUE_LAYER, np.float32, 0.0, channels=channels)
        elif maps[VALUE_LAYER].shape[2:] != (channels,):
            raise InputError(
                f"layer exists with shape {maps[VALUE_LAYER].shape}, not {channels} channel(s)",
                field="channels",
            )
        if CONF_LAYER not in maps:
            maps.add_layer(CONF_LAYER, np.float32, 0.0)
        w = intrinsics.width
        cols = np.arange(column_stride // 2, w, column_stride)
        if cols[-1] != w - 1:
            cols = np.append(cols, w - 1)
        if cols[0] != 0:
            cols = np.insert(cols, 0, 0)
        self._cols = cols.astype(np.intp)
        # tan of each sampled column's ray off the axis, positive to the left
        self._tan = ((intrinsics.cx - cols) / intrinsics.fx).astype(np.float64)
        # tan at the outer edges of the image (pixel edges, not centres)
        self._tan_edge = (intrinsics.cx + 0.5) / intrinsics.fx
        self._half_fov = intrinsics.hfov / 2.0

    # -- update ------------------------------------------------------------------------
    def update(
        self, score: float | npt.ArrayLike, depth: npt.NDArray[np.floating], pose: Pose
    ) -> None:
        """Paint ``score`` (a float, or one value per channel) over the view cone of ``pose``."""
        values = np.asarray(score, dtype=np.float32).reshape(-1)
        if values.size == 1 and self.channels > 1:
            values = np.full(self.channels, values[0], dtype=np.float32)
        if values.size != self.channels:
            raise InputError(f"expected {self.channels} value(s), got {values.size}", field="score")
        if not np.isfinite(values).all():
            raise InputError("non-finite score", field="score")
        h, w = self.intrinsics.height, self.intrinsics.width
        if depth.shape != (h, w):
            raise ObservationError(
                f"expected shape {(h, w)} from the camera intrinsics, got {depth.shape}",
                field="depth",
            )
        # per sampled column: the largest reading, clipped to the sensor range
        col_depth = depth[:: self.row_stride, self._cols].max(axis=0).astype(np.float64)
        np.clip(col_depth, 0.0, self.max_depth, out=col_depth)
        reach = float(col_depth.max())
        if reach <= 0.0:
            return
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        # ray ends in the world: forward d, left d·tan
        fwd = col_depth
        left = col_depth * self._tan
        ex = pose.x + c * fwd - s * left
        ey = pose.y + s * fwd + c * left
        pad = 2.0 * self.maps.spec.resolution + reach * float(np.abs(np.diff(self._tan)).max())
        x0 = min(pose.x, float(ex.min())) - pad
        x1 = max(pose.x, float(ex.max())) + pad
        y0 = min(pose.y, float(ey.min())) - pad
        y1 = max(pose.y, float(ey.max())) + pad
        self.maps.ensure_covers(x0, y0, x1, y1)
        spec = self.maps.spec
        rs, cs = self.maps.window(x0, y0, x1, y1)
        if rs.stop <= rs.start or cs.stop <= cs.start:
            return
        res = spec.resolution
        dx = (spec.origin_x + (np.arange(cs.start, cs.stop) + 0.5) * res - pose.x)[None, :]
        dy = (spec.origin_y + (np.arange(rs.start, rs.stop) + 0.5) * res - pose.y)[:, None]
        f = c * dx + s * dy  # forward, rows × cols
        lt = c * dy - s * dx  # left
        with np.errstate(divide="ignore", invalid="ignore"):
            t = lt / f
        inside = (f > 0.0) & (np.abs(t) <= self._tan_edge)
        if not inside.any():
            return
        ri, ci = np.nonzero(inside)
        fi = f[ri, ci]
        ti = t[ri, ci]
        # the cone's depth along this cell's bearing: interpolate between sampled columns
        # (np.interp wants increasing abscissae; tan decreases with the column index)
        lim = np.interp(-ti, -self._tan, col_depth)
        keep = fi <= lim
        ri, ci, ti = ri[keep], ci[keep], ti[keep]
        if ri.size == 0:
            return
        theta = np.arctan(ti)
        c_new = np.cos(np.minimum(np.abs(theta) / self._half_fov, 1.0) * (math.pi / 2.0)) ** 2
        self._fuse(rs, cs, ri, ci, c_new.astype(np.float32), values)

    def _fuse(
        self,
        rs: slice,
        cs: slice,
        ri: npt.NDArray[np.intp],
        ci: npt.NDArray[np.intp],
        c_new: F32,
        values: F32,
    ) -> None:
        """VLFM's confidence-weighted fusion on the listed window cells."""
        conf_w = self.maps[CONF_LAYER][rs, cs]
        val_w = self.maps[VALUE_LAYER][rs, cs]
        c_old = conf_w[ri, ci]
        floor = np.float32(self.config.confidence_floor)
        use = (c_new > 0.0) & ~((c_new < floor) & (c_new < c_old))
        ri, ci, c_new, c_old = ri[use], ci[use], c_new[use], c_old[use]
        if ri.size == 0:
            return
        total = c_old + c_new
        w_old = (c_old / total)[:, None]
        v_old = val_w[ri, ci]
        val_w[ri, ci] = w_old * v_old + (1.0 - w_old) * values[None, :]
        conf_w[ri, ci] = (c_old * c_old + c_new * c_new) / total

    # -- queries -----------------------------------------------------------------------
    def value_at(self, x: float, y: float, channel: int = 0) -> float:
        """The value of the cell holding ``(x, y)`` (0 off the grid)."""
        r, c = self.maps.spec.cell_of(x, y)
        spec = self.maps.spec
        if not (0 <= r < spec.rows and 0 <= c < spec.cols):
            return 0.0
        return float(self.maps[VALUE_LAYER][r, c, channel])

    def confidence_at(self, x: float, y: float) -> float:
        """The confidence of the cell holding ``(x, y)`` (0 off the grid)."""
        r, c = self.maps.spec.cell_of(x, y)
        spec = self.maps.spec
        if not (0 <= r < spec.rows and 0 <= c < spec.cols):
            return 0.0
        return float(self.maps[CONF_LAYER][r, c])

    def frontier_value(self, x: float, y: float, channel: int = 0) -> float:
        """Median value of the cells with confidence > 0 within ``frontier_value_radius``.

        VLFM scores a frontier by the median of the value map around its waypoint, which
        is robust to single painted outliers; 0 when nothing around it has been seen.
        """
        rad = self.config.frontier_value_radius
        rs, cs = self.maps.window(x - rad, y - rad, x + rad, y + rad)
        if rs.stop <= rs.start or cs.stop <= cs.start:
            return 0.0
        spec = self.maps.spec
        res = spec.resolution
        dx = spec.origin_x + (np.arange(cs.start, cs.stop) + 0.5) * res - x
        dy = spec.origin_y + (np.arange(rs.start, rs.stop) + 0.5) * res - y
        disk = dx[None, :] ** 2 + dy[:, None] ** 2 <= rad * rad
        sel = disk & (self.maps[CONF_LAYER][rs, cs] > 0.0)
        if not sel.any():
            return 0.0
        return float(np.median(self.maps[VALUE_LAYER][rs, cs, channel][sel]))

    def best_frontier(
        self,
        frontiers: Sequence[tuple[int, tuple[float, float]]],
        previous_id: int | None,
        channel: int = 0,
    ) -> int | None:
        """The id of the frontier to pursue, with VLFM's hysteresis.

        ``frontiers`` are ``(id, (x, y))`` waypoints.  The highest-valued frontier wins
        (the first listed on ties), except that the previous choice is kept while it is
        still listed and no frontier beats it by more than ``hysteresis``; this stops the
        agent from oscillating between two frontiers of nearly equal value.  ``None`` when
        there are no frontiers.
        """
        if not frontiers:
            return None
        scores = [self.frontier_value(x, y, channel) for _, (x, y) in frontiers]
        best = int(np.argmax(scores))
        if previous_id is not None:
            for (fid, _), val in zip(frontiers, scores, strict=True):
                if fid == previous_id:
                    if scores[best] - val <= self.config.hysteresis:
                        return previous_id
                    break
        return frontiers[best][0]
