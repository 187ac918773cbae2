"""ObstacleMap: obstacles, seen floor, explored area and navigable space from depth, per step.

VLFM's obstacle map, rebuilt to cost what the sensor sees rather than what the map holds.
Each step the depth image is back-projected at a pixel stride (:class:`DepthProjector`), and
every write goes into the view's bounding *window* of the shared :class:`MapStack`:

* ``obstacle`` — points whose height lies in the obstacle band (and clipped close returns,
  which are real obstacles nearer than the sensor's minimum range) mark their cell, for ever;
* ``free_seen`` — floor returns (below the band) mark the floor as seen;
* ``explored`` — the field-of-view sector (radius ``explored_radius`` or ``max_depth``), cut
  per image column at the nearest obstacle return, is filled as one polygon (camera apex plus
  one ray end per sampled column), so nothing behind a wall is ever explored; the agent's own
  footprint is explored too, and small unexplored pockets enclosed by explored space are filled
  (VLFM's ``fill_small_holes``);
* ``navigable`` — explored-or-seen-floor cells farther than ``agent_radius`` from every
  obstacle, recomputed only in the window plus an ``agent_radius`` margin.

Nothing here depends on the map's size except the (rare, amortised) growth of the grid.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field

import cv2
import numpy as np
import numpy.typing as npt

from ..core.config import ObstacleMapConfig
from ..core.errors import InputError
from ..core.types import Intrinsics, Pose
from .grid_maps import MapStack
from .projection import DepthProjector, ProjectedPoints

log = logging.getLogger(__name__)

BoolArray = npt.NDArray[np.bool_]

OBSTACLE = "obstacle"
FREE_SEEN = "free_seen"
EXPLORED = "explored"
NAVIGABLE = "navigable"

_SHIFT = 4  # cv2.fillPoly fixed-point bits: vertices at 1/16 cell precision
_SCALE = float(1 << _SHIFT)


@dataclass(frozen=True)
class UpdateInfo:
    """What one :meth:`ObstacleMap.update` touched.

    ``rows, cols``: the view window (slices of the map at the time of the update) holding
    every cell written to ``obstacle``, ``free_seen`` and ``explored``; ``nav_rows, nav_cols``:
    the larger window where ``navigable`` was recomputed; ``points``: the step's projected
    points (hand them to :meth:`HeightMap.update` so the projection runs once); ``grew``: the
    grid grew this step (slices from earlier steps are stale); ``timings_ms``: per phase.
    """

    rows: slice
    cols: slice
    nav_rows: slice
    nav_cols: slice
    points: ProjectedPoints
    grew: bool
    n_obstacle_points: int
    timings_ms: dict[str, float] = field(default_factory=dict)

    @property
    def window(self) -> tuple[slice, slice]:
        """The view window as ``(rows, cols)``."""
        return (self.rows, self.cols)


class ObstacleMap:
    """Obstacle, seen-floor, explored and navigable layers of a :class:`MapStack`.

    ``camera_height``, ``min_depth`` and ``max_depth`` describe the depth camera (its optical
    axis is horizontal); ``agent_radius`` sets the clearance of ``navigable``.  The layers
    ``obstacle``, ``free_seen``, ``explored`` and ``navigable`` (all bool) are created on
    ``maps`` and owned by this object.
    """

    def __init__(
        self,
        maps: MapStack,
        intrinsics: Intrinsics,
        camera_height: float,
        min_depth: float,
        max_depth: float,
        agent_radius: float,
        config: ObstacleMapConfig | None = None,
    ) -> None:
        cfg = config if config is not None else ObstacleMapConfig()
        if not (max_depth > min_depth >= 0.0):
            raise InputError(
                f"need 0 <= min_depth < max_depth, got {min_depth}, {max_depth}", field="depth"
            )
        if agent_radius <= 0.0:
            raise InputError(f"must be > 0, got {agent_radius}", field="agent_radius")
        if cfg.obstacle_max_height <= cfg.obstacle_min_height:
            raise InputError(
                "obstacle_max_height must exceed obstacle_min_height",
                field="obstacles.obstacle_max_height",
            )
        self.maps = maps
        self.config = cfg
        self.intrinsics = intrinsics
        self.camera_height = float(camera_height)
        self.min_depth = float(min_depth)
        self.max_depth = float(max_depth)
        self.agent_radius = float(agent_radius)
        self.explored_radius = float(cfg.explored_radius or max_depth)
        self.projector = DepthProjector(
            intrinsics, camera_height, min_depth, max_depth, stride=cfg.depth_stride
        )
        self._close_tol = 1e-3
        stride = cfg.depth_stride
        # one horizontal ray per sampled image column: world dir = forward + lateral * left
        us = np.arange(stride // 2, intrinsics.width, stride, dtype=np.float64)
        self._n_cols = len(us)
        self._col_left = (intrinsics.cx - us) / intrinsics.fx
        # the largest z-depth t along each column ray that stays within the explored radius
        self._col_tmax = np.minimum(
            self.max_depth, self.explored_radius / np.sqrt(1.0 + self._col_left**2)
        )
        res = maps.spec.resolution
        self._r_cells = math.ceil(self.agent_radius / res - 1e-9)
        self._kernel = self._disk_kernel(self.agent_radius / res)
        self._pocket_cells = int(cfg.fill_pockets_m2 / (res * res))
        self._pad_m = self.agent_radius + 2.0 * res
        maps.add_layer(OBSTACLE, np.bool_, False)
        maps.add_layer(FREE_SEEN, np.bool_, False)
        maps.add_layer(EXPLORED, np.bool_, False)
        maps.add_layer(NAVIGABLE, np.bool_, False)

    @staticmethod
    def _disk_kernel(radius_cells: float) -> npt.NDArray[np.uint8]:
        """Cells whose centre lies within ``radius_cells`` of the centre cell's centre."""
        r = math.floor(radius_cells + 1e-9)
        yy, xx = np.mgrid[-r : r + 1, -r : r + 1]
        disk = xx * xx + yy * yy <= radius_cells * radius_cells + 1e-9
        return np.asarray(disk, dtype=np.uint8)

    # -- layers ---------------------------------------------------------------------------
    @property
    def obstacle(self) -> BoolArray:
        """Cells where an obstacle point ever fell."""
        return self.maps[OBSTACLE]

    @property
    def explored(self) -> BoolArray:
        """Cells inside some view cone before the first obstacle along their ray."""
        return self.maps[EXPLORED]

    @property
    def free_seen(self) -> BoolArray:
        """Cells where the floor was seen."""
        return self.maps[FREE_SEEN]

    @property
    def navigable(self) -> BoolArray:
        """Explored or seen-floor cells farther than ``agent_radius`` from every obstacle."""
        return self.maps[NAVIGABLE]

    # -- update ---------------------------------------------------------------------------
    def update(self, depth: npt.NDArray[np.float32], pose: Pose) -> UpdateInfo:
        """Integrate one depth image taken at ``pose``; return the window it touched."""
        t0 = time.perf_counter()
        pts = self.projector.project(depth, pose)
        t1 = time.perf_counter()
        cfg = self.config
        z = pts.z
        close = pts.depth <= self.min_depth + self._close_tol
        in_band = (z >= cfg.obstacle_min_height) & (z <= cfg.obstacle_max_height)
        # a clipped close return lies somewhere between the camera and its projected point:
        # it is an obstacle if that stretch of its ray crosses the obstacle band
        lo = np.minimum(z, self.camera_height)
        hi = np.maximum(z, self.camera_height)
        close_obs = close & (hi >= cfg.obstacle_min_height) & (lo <= cfg.obstacle_max_height)
        obs = pts.hit & (in_band | close_obs)
        floor = pts.hit & ~close & (z < cfg.obstacle_min_height)

        # per column: z-depth of the nearest obstacle return (the ray's end), capped at the
        # explored radius; a column without any reading explores nothing
        col = (pts.u // cfg.depth_stride).astype(np.intp)
        t_end = self._col_tmax.copy()
        if obs.any():
            near = np.full(self._n_cols, np.inf, dtype=np.float32)  # same dtype: fast path
            np.minimum.at(near, col[obs], pts.depth[obs])
            np.minimum(t_end, near, out=t_end)
        seen = np.zeros(self._n_cols, dtype=bool)
        seen[col] = True
        t_end[~seen] = 0.0
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        ex = pose.x + t_end * (c - s * self._col_left)
        ey = pose.y + t_end * (s + c * self._col_left)

        # the view's bounding box: the cone polygon and every point we write
        used = obs | floor
        pad = self._pad_m
        x_min = min(float(ex.min()), pose.x) - pad
        x_max = max(float(ex.max()), pose.x) + pad
        y_min = min(float(ey.min()), pose.y) - pad
        y_max = max(float(ey.max()), pose.y) + pad
        if used.any():
            xu, yu = pts.x[used], pts.y[used]
            x_min = min(x_min, float(xu.min()) - pad)
            x_max = max(x_max, float(xu.max()) + pad)
            y_min = min(y_min, float(yu.min()) - pad)
            y_max = max(y_max, float(yu.max()) + pad)
        res = self.maps.spec.resolution
        m = 2.0 * (self._r_cells + 1) * res  # room for the navigable margin and its input
        grew = self.maps.ensure_covers(x_min - m, y_min - m, x_max + m, y_max + m)
        spec = self.maps.spec
        rows, cols = self.maps.window(x_min, y_min, x_max, y_max)
        r0, c0 = rows.start, cols.start
        t2 = time.perf_counter()

        obstacle = self.maps[OBSTACLE]
        free_seen = self.maps[FREE_SEEN]
        explored = self.maps[EXPLORED]
        win_obs = obstacle[rows, cols]
        win_free = free_seen[rows, cols]
        h, w = win_obs.shape
        n_obs = int(obs.sum())
        if n_obs:
            rr, cc = spec.world_to_cell(pts.x[obs], pts.y[obs])
            win_obs[rr - r0, cc - c0] = True
        if floor.any():
            rr, cc = spec.world_to_cell(pts.x[floor], pts.y[floor])
            win_free[rr - r0, cc - c0] = True
        t3 = time.perf_counter()

        # explored: the cone cut at the first obstacle of each column, as one polygon
        ox = spec.origin_x + (c0 + 0.5) * res
        oy = spec.origin_y + (r0 + 0.5) * res
        poly = np.empty((self._n_cols + 1, 2), dtype=np.float64)
        poly[0] = (pose.x, pose.y)
        poly[1:, 0] = ex
        poly[1:, 1] = ey
        poly[:, 0] -= ox
        poly[:, 1] -= oy
        poly *= _SCALE / res
        cone = np.zeros((h, w), dtype=np.uint8)
        cv2.fillPoly(cone, [np.rint(poly).astype(np.int32)], 1, lineType=cv2.LINE_8, shift=_SHIFT)
        cam_c = (round((pose.x - ox) / res * _SCALE), round((pose.y - oy) / res * _SCALE))
        cv2.circle(cone, cam_c, round(self.agent_radius / res * _SCALE), 1, -1, cv2.LINE_8, _SHIFT)
        win_exp = explored[rows, cols]
        win_exp |= cone.view(np.bool_)
        t4 = time.perf_counter()
        if self._pocket_cells > 0:
            self._fill_pockets(win_exp, win_obs)
        t5 = time.perf_counter()
        nav_rows, nav_cols = self._update_navigable(rows, cols)
        t6 = time.perf_counter()
        timings = {
            "project": (t1 - t0) * 1e3,
            "classify": (t2 - t1) * 1e3,
            "points": (t3 - t2) * 1e3,
            "cone": (t4 - t3) * 1e3,
            "pockets": (t5 - t4) * 1e3,
            "navigable": (t6 - t5) * 1e3,
            "total": (t6 - t0) * 1e3,
        }
        return UpdateInfo(
            rows=rows,
            cols=cols,
            nav_rows=nav_rows,
            nav_cols=nav_cols,
            points=pts,
            grew=grew,
            n_obstacle_points=n_obs,
            timings_ms=timings,
        )

    def _fill_pockets(self, win_exp: BoolArray, win_obs: BoolArray) -> None:
        """Mark small unknown pockets enclosed (inside the window) by explored space explored.

        A pocket is a 4-connected component of cells neither explored nor obstacle; one that
        touches the window's border may continue outside it and is left alone.
        """
        unknown = ~(win_exp | win_obs)
        n, labels, stats, _ = cv2.connectedComponentsWithStats(
            unknown.view(np.uint8), connectivity=4, ltype=cv2.CV_32S
        )
        if n <= 1:
            return
        h, w = unknown.shape
        x, y = stats[:, cv2.CC_STAT_LEFT], stats[:, cv2.CC_STAT_TOP]
        bw, bh = stats[:, cv2.CC_STAT_WIDTH], stats[:, cv2.CC_STAT_HEIGHT]
        inner = (x > 0) & (y > 0) & (x + bw < w) & (y + bh < h)
        small = inner & (stats[:, cv2.CC_STAT_AREA] < self._pocket_cells)
        small[0] = False
        if small.any():
            win_exp |= small[labels]

    def mark_collision(self, pose: Pose, ahead: float, half_width: float) -> int:
        """Mark a blocked forward move: obstacle cells across the heading, ``ahead`` metres in
        front of ``pose``, ``half_width`` metres to either side (0: one cell).

        Depth can miss what stops the body: a door jamb brushed at the side of the footprint,
        an edge closer than the camera's minimum depth. Without a mark the planner sends the
        agent into the same spot again (one dev episode bumped a jamb 350 times). This is the
        collision map of Chaplot et al.'s SemExp / Active Neural SLAM: a short line in front
        of the agent, widened by the caller on repeated collisions at the same place. The
        marks are ordinary obstacle cells (never cleared, like every obstacle here), and
        ``navigable`` is recomputed around them. Returns the number of cells marked.
        """
        spec = self.maps.spec
        res = spec.resolution
        n = max(math.ceil(2.0 * half_width / res), 0) + 1
        t = np.linspace(-half_width, half_width, n) if n > 1 else np.zeros(1)
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        xs = pose.x + ahead * c - t * s
        ys = pose.y + ahead * s + t * c
        x0, x1, y0, y1 = float(xs.min()), float(xs.max()), float(ys.min()), float(ys.max())
        m = 2.0 * (self._r_cells + 1) * res  # room for the navigable margin, as in update()
        self.maps.ensure_covers(x0 - m, y0 - m, x1 + m, y1 + m)
        spec = self.maps.spec
        rows, cols = self.maps.window(x0, y0, x1, y1)
        rr, cc = spec.world_to_cell(xs, ys)
        obstacle = self.maps[OBSTACLE]
        fresh = int((~obstacle[rr, cc]).sum())
        obstacle[rr, cc] = True
        self._update_navigable(rows, cols)
        return fresh

    def _update_navigable(self, rows: slice, cols: slice) -> tuple[slice, slice]:
        """Recompute ``navigable`` in the window grown by the agent radius; return that window."""
        spec = self.maps.spec
        m = self._r_cells
        nr = slice(max(rows.start - m, 0), min(rows.stop + m, spec.rows))
        nc = slice(max(cols.start - m, 0), min(cols.stop + m, spec.cols))
        ir = slice(max(nr.start - m, 0), min(nr.stop + m, spec.rows))
        ic = slice(max(nc.start - m, 0), min(nc.stop + m, spec.cols))
        obst = self.maps[OBSTACLE][ir, ic].view(np.uint8)
        near = cv2.dilate(obst, self._kernel).view(np.bool_)
        a, b = nr.start - ir.start, nc.start - ic.start
        near = near[a : a + (nr.stop - nr.start), b : b + (nc.stop - nc.start)]
        known = self.maps[EXPLORED][nr, nc] | self.maps[FREE_SEEN][nr, nc]
        self.maps[NAVIGABLE][nr, nc] = known & ~near
        return nr, nc
