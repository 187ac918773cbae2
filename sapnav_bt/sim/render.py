"""Column renderer of the embedded simulator: RGB, metric z-depth and instance ids.

The world is a raster of floor-standing columns (``WorldRaster``), so every image column is a
ray in the floor plane.  The renderer samples that ray at fixed z-depth steps, gathers the
column top under each sample, projects each top to an image row and keeps the running minimum
along the ray: pixel row ``v`` first hits the first sample whose running-minimum row is ``<=
v``.  The first hits of every pixel are found at once by scattering the *steps* of the
running minimum (the samples where it drops to a new integer row) into a rows × columns table
and taking a cumulative minimum over rows.  Each hit is then refined exactly: the ray enters
the hit cell at ``t_enter`` (ray–square intersection); a pixel whose ray is at or below the
column top there sees the side face at ``t_enter``, otherwise it sees the top face.  Pixels
without a column hit see the floor (below the horizon) or the ceiling plane (above it).

Everything that depends only on the intrinsics is precomputed; a render only rotates,
translates and gathers.  Marching is done in chunks of samples and stops per column once every
row of that column is resolved (a full-height wall ends a column), so cost follows what is
visible rather than ``render_range``.  Memory is bounded by a few ``samples × width`` buffers.

Tables whose top is a slab on legs (``WorldRaster.overhang``) are drawn by a second renderer
over the slab columns; a pixel takes that render where it is nearer and hits the slab (or what
rests on it) at or above the slab's underside, so what stands under a table shows through.  A
ray that passes under one slab and would meet another slab behind it sees the first pass
instead (one slab deep).  Houses without slabs render exactly as before, at the same cost.

Depth follows Habitat: z-depth (distance along the optical axis) clipped with ``np.clip`` to
``[min_depth, max_depth]``; ``depth_raw`` is unclipped (``inf`` where nothing was hit within
``render_range``).  A ``Renderer`` keeps scratch buffers and is not thread-safe.
"""

from __future__ import annotations

import dataclasses
import logging
import math
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from ..core.config import CameraConfig
from ..core.errors import SimulationError
from ..core.types import Pose
from .raster import CEILING_ID, FLOOR_ID, MAX_LAYERS, WorldRaster

logger = logging.getLogger(__name__)

F32 = npt.NDArray[np.float32]
I32 = npt.NDArray[np.int32]
I64 = npt.NDArray[np.int64]
U8 = npt.NDArray[np.uint8]
B = npt.NDArray[np.bool_]

#: brightness of side faces crossed at x-lines, at y-lines, and of top faces
SHADE_X_FACE = 1.0
SHADE_Y_FACE = 0.82
SHADE_TOP_FACE = 1.1
#: darkening where the instance id changes (object outlines)
EDGE_FACTOR = 0.6
#: distance attenuation ``1 / (1 + k d)``
ATTENUATION = 0.04
#: floor tiles (metres) and the brightness of the darker tiles
TILE_M = 0.5
TILE_DARK = 0.92
#: colour of pixels that see nothing within ``render_range``
NOTHING_COLOUR = (96, 100, 110)
CEILING_COLOUR = (232, 232, 228)
_LEVELS = 64
_MAX_SHADE = 1.15
_MIN_SHADE = 0.12
_Q = (_MIN_SHADE / _MAX_SHADE) ** (1.0 / (_LEVELS - 1))  # brightness ratio between levels
_EDGE_LEVELS = round(math.log(EDGE_FACTOR) / math.log(_Q))
_CHUNK = 64
_NO_HIT_Q = np.float32(-1.0e6)
_ACCUMULATE_MAX_PIXELS = 1 << 17  # key tables up to 1 MiB: one minimum.accumulate (see below)


def _brightness(level: npt.NDArray[np.int64]) -> npt.NDArray[np.float64]:
    """Brightness of a shade level: log-spaced so that a factor is a level offset."""
    return np.asarray(_MAX_SHADE * _Q ** (_LEVELS - 1 - level.astype(np.float64)))


def _level(shade: npt.NDArray[np.float64]) -> npt.NDArray[np.int64]:
    """The shade level nearest a brightness, kept high enough for edges to darken it."""
    lv = _LEVELS - 1 - np.round(np.log(np.maximum(shade, 1e-6) / _MAX_SHADE) / math.log(_Q))
    return np.clip(lv, _EDGE_LEVELS, _LEVELS - 1).astype(np.int64)


@dataclass(frozen=True)
class _Keys:
    """The per-pixel key table of one render and the attributes of every key."""

    table: I64
    a: F32
    b: F32
    inst: I32
    colour: I64
    n_keys: int
    rows: I64
    cols: I64


@dataclass(frozen=True)
class FrameStats:
    """Per-instance pixel statistics of one rendered frame, exact and computed from the runs.

    ``pixels[i]`` is the number of pixels whose instance id is ``i`` (length: the raster's
    instance count, or more when a sentinel id is larger) and ``floor_row`` the first image
    row holding a floor pixel (the height when none); :meth:`box` gives an instance's
    bounding box.
    ``run_u``, ``run_r0``, ``run_r1`` and ``run_id`` are the vertical runs themselves: in
    column ``run_u[k]``, rows ``run_r0[k] .. run_r1[k] - 1`` show instance ``run_id[k]``
    (maximal runs: they tile the image exactly, sorted by column then row, and two runs that
    follow each other in a column show different instances).  Equal to a full-image
    ``np.bincount`` / mask scan of ``RenderOutput.instance``, but read off the few vertical
    runs of the key table instead of every pixel, so that simulated perception does not pay a
    full-image pass per new frame.
    """

    pixels: I64
    floor_row: int
    run_u: I64
    run_r0: I64
    run_r1: I64
    run_id: I64

    def box(self, iid: int) -> tuple[int, int, int, int] | None:
        """Bounding box ``(x0, y0, x1, y1)`` (exclusive ends) of ``iid``'s pixels, from its
        runs (``None`` when it is not in the frame)."""
        sel = np.flatnonzero(self.run_id == iid)
        if sel.size == 0:
            return None
        x0 = int(self.run_u[sel[0]])  # runs are sorted by column
        x1 = int(self.run_u[sel[-1]]) + 1
        return x0, int(self.run_r0[sel].min()), x1, int(self.run_r1[sel].max())


@dataclass(frozen=True)
class RenderOutput:
    """One rendered frame.

    ``rgb`` uint8 H×W×3; ``depth`` float32 H×W metric z-depth clipped to the camera's
    ``[min_depth, max_depth]``; ``depth_raw`` the unclipped z-depth (``inf`` where nothing was
    hit); ``instance`` int32 H×W raster instance ids (1 floor, 2 ceiling, 0 nothing);
    ``stats`` the per-instance pixel counts and boxes of ``instance`` (see :class:`FrameStats`).
    """

    rgb: U8
    depth: F32
    depth_raw: F32
    instance: I32
    stats: FrameStats | None = None


class Renderer:
    """Render a ``WorldRaster`` from a camera ``camera.height_m`` above the floor.

    ``render_range`` is how far rays march (metres); beyond it pixels see nothing.
    """

    def __init__(
        self, raster: WorldRaster, camera: CameraConfig, render_range: float = 12.0
    ) -> None:
        if not (math.isfinite(render_range) and render_range > 0.0):
            raise SimulationError(f"render_range must be a positive number, got {render_range}")
        self.raster = raster
        self.camera = camera
        self.render_range = float(render_range)
        intr = camera.intrinsics
        self.width, self.height = intr.width, intr.height
        self.fx, self.fy, self.cx, self.cy = intr.fx, intr.fy, intr.cx, intr.cy
        self.h_cam = float(camera.height_m)
        spec = raster.spec
        self.res = float(spec.resolution)
        self._ox, self._oy = float(spec.origin_x), float(spec.origin_y)
        self._rows, self._cols = spec.rows, spec.cols
        self._pc = spec.cols + 2  # padded grid: a zero border stands for "outside the grid"
        self._pr = spec.rows + 2
        wall_h = float(raster.house.wall_height)
        self.wall_height = wall_h

        # -- per-cell tables on the padded grid (flat) ----------------------------------
        top = raster.top.astype(np.float32)
        q = np.full((self._pr, self._pc), _NO_HIT_Q, dtype=np.float32)
        q[1:-1, 1:-1] = np.where(top > 0, top - self.h_cam, _NO_HIT_Q)
        self._q = q.ravel()
        ptop = np.zeros((self._pr, self._pc), dtype=np.float32)
        ptop[1:-1, 1:-1] = top
        self._ptop = ptop.ravel()
        pid0 = np.zeros((self._pr, self._pc), dtype=np.int32)
        pid0[1:-1, 1:-1] = np.where(top > 0, raster.layer_id[:, :, 0], 0)
        self._pid0 = pid0.ravel()
        multi = np.zeros((self._pr, self._pc), dtype=bool)
        multi[1:-1, 1:-1] = (raster.n_layers > 1) & (top > 0)
        self._pmulti = multi.ravel()
        proom = np.full((self._pr, self._pc), -1, dtype=np.int16)
        proom[1:-1, 1:-1] = raster.room_index
        self._proom = proom.ravel()
        self._layer_top = raster.layer_top.reshape(-1, MAX_LAYERS)
        self._layer_id = raster.layer_id.reshape(-1, MAX_LAYERS)

        # -- colour table: instances, floor tiles (default + per room), walls, ceiling, nothing
        n_ids = int(raster.instance_colours.shape[0])
        n_rooms = int(raster.room_floor_colours.shape[0])
        inst_c = raster.instance_colours.astype(np.float32)
        floors = np.concatenate(
            [inst_c[FLOOR_ID : FLOOR_ID + 1], raster.room_floor_colours.astype(np.float32)]
        ).reshape(-1, 3)
        floor_pairs = np.stack([floors, floors * TILE_DARK], axis=1).reshape(-1, 3)
        self._floor_base = n_ids
        self._wall_base = n_ids + 2 * (n_rooms + 1)
        self._ceiling_c = self._wall_base + n_rooms
        self._nothing_c = self._ceiling_c + 1
        table = np.concatenate(
            [
                inst_c,
                floor_pairs,
                raster.room_wall_colours.astype(np.float32).reshape(-1, 3),
                np.array([CEILING_COLOUR, NOTHING_COLOUR], dtype=np.float32),
            ]
        )
        levels = _brightness(np.arange(_LEVELS)).astype(np.float32)
        lut = np.clip(table[:, None, :] * levels[None, :, None] + 0.5, 0, 255).astype(np.uint8)
        lut[self._nothing_c] = np.array(NOTHING_COLOUR, dtype=np.uint8)  # unshaded
        lut4 = np.zeros((lut.shape[0] * _LEVELS, 4), dtype=np.uint8)
        lut4[:, :3] = lut.reshape(-1, 3)
        self._lut = lut4.view(np.uint32).ravel()  # one RGBA word per (colour, level)
        is_wall = np.zeros(n_ids, dtype=bool)
        for iid, info in raster.instances.items():
            if info.kind == "wall" and iid < n_ids:
                is_wall[iid] = True
        self._is_wall = is_wall
        # floor colour per padded cell: the room's tile pair, chequered in TILE_M squares
        k_tile = max(1, round(TILE_M / self.res))
        rr, cc = np.mgrid[0 : self._pr, 0 : self._pc]
        tile = ((rr // k_tile) + (cc // k_tile)) & 1
        proom_i = proom.astype(np.int64)
        floor_c = (self._floor_base + 2 * (proom_i + 1) + tile) * _LEVELS
        self._floor_colour = floor_c.astype(np.int64).ravel()

        # -- intrinsics-only precomputation ----------------------------------------------
        W, H = self.width, self.height
        u = np.arange(W, dtype=np.float64)
        self._a = ((self.cx - u) / self.fx).astype(np.float64)  # lateral (left) per unit z
        self._step = self.res / 2.0
        n = max(1, math.ceil(self.render_range / self._step))
        self._n = n
        d = self._step * np.arange(1, n + 1, dtype=np.float64)
        self._d = d.astype(np.float32)
        self._d_col = self._d[:, None]
        self._neg_fy_over_d = (-self.fy / d).astype(np.float32)[:, None]
        v = np.arange(H, dtype=np.float64)
        slope = (self.cy - v) / self.fy  # pixel-ray height gain per metre of z-depth
        self._slope = slope.astype(np.float32)[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            plane = np.where(
                slope > 0,
                (wall_h - self.h_cam) / slope,
                np.where(slope < 0, -self.h_cam / slope, np.inf),
            )
            inv = np.where(slope != 0, 1.0 / np.where(slope != 0, slope, 1.0), 1.0e9)
        self._inv_slope = inv.astype(np.float32)[:, None]
        self._below = int(np.searchsorted(-slope, 0.0, side="right"))  # first row with slope<0
        self._floor_d = plane[self._below :].astype(np.float32)[:, None]
        self._floor_level = _level(1.0 / (1.0 + ATTENUATION * plane[self._below :]))[:, None]
        # rows where the planes are beyond render_range: "nothing" from here to the floor row
        rr_ = self.render_range
        self._row_nothing = min(H, math.floor(self.cy - self.fy * (wall_h - self.h_cam) / rr_) + 1)
        row_floor = math.ceil(self.cy + self.fy * self.h_cam / rr_)
        self._row_floor = min(H, max(self._row_nothing, row_floor))
        # ceiling row per sample distance, for "column resolved" tests
        self._ceil_row = (self.cy - self.fy * (wall_h - self.h_cam) / d).astype(np.float32)
        # scratch buffers
        self._buf_a = np.empty((_CHUNK, W), dtype=np.float32)
        self._buf_b = np.empty((_CHUNK, W), dtype=np.float32)
        self._table = np.empty((H + 1, W), dtype=np.int64)
        self._vcol = np.arange(W, dtype=np.int64)
        # slab tops on legs: a second renderer over the overhang columns (see module doc)
        self._over: Renderer | None = None
        self._lift = np.zeros(0, dtype=np.float32)
        self._over_xy = np.zeros((0, 2), dtype=np.float64)
        self._half_fov = math.pi
        ov = raster.overhang
        if ov is not None:
            sub = dataclasses.replace(
                raster, layer_top=ov.layer_top, layer_id=ov.layer_id, top=ov.top, overhang=None
            )
            self._over = Renderer(sub, camera, render_range)
            lift = np.full(max(n_ids, ov.lift.size), np.inf, dtype=np.float32)
            lift[: ov.lift.size] = ov.lift
            self._lift = lift
            orr, occ = np.nonzero(ov.top > 0)
            ox_, oy_ = spec.cell_to_world(orr, occ)
            self._over_xy = np.stack([ox_, oy_], axis=1)
            self._half_fov = math.atan2(self.width / 2.0, self.fx)
        logger.debug(
            "Renderer %dx%d, %d samples of %.3f m up to %.1f m",
            W,
            H,
            n,
            self._step,
            self.render_range,
        )

    # ------------------------------------------------------------------------------------
    def _march(
        self, px: float, py: float, dx: npt.NDArray[np.float64], dy: npt.NDArray[np.float64]
    ) -> tuple[I64, I64, I64, I64]:
        """March all columns; return the steps ``(sample j, column u, row c, prev cell)``.

        Each step is a sample where a column's running-minimum image row drops to a new
        integer row ``c`` (every row ``>= c`` not claimed earlier is hit there).  Columns stop
        once every row is resolved by a hit or by a nearer ceiling.
        """
        W, H = self.width, self.height
        res = self.res
        gx = (px - self._ox) / res + 1.0
        gy = (py - self._oy) / res + 1.0
        sx_all = (dx / res).astype(np.float32)
        sy_all = (dy / res).astype(np.float32)
        run = np.full(W, np.float32(H), dtype=np.float32)
        cols = self._vcol
        out_u: list[I64] = []
        out_c: list[I64] = []
        out_cell: list[I64] = []
        out_prev: list[I64] = []
        cam_cell = min(max(int(gy), 0), self._pr - 1) * self._pc + min(
            max(int(gx), 0), self._pc - 1
        )
        last_cell = np.full(W, cam_cell, dtype=np.int64)
        pc = self._pc
        hi_x, hi_y = float(self._pc - 1), float(self._pr - 1)
        for j0 in range(0, self._n, _CHUNK):
            j1 = min(self._n, j0 + _CHUNK)
            m = j1 - j0
            k = cols.size
            dcol = self._d_col[j0:j1]
            a = self._buf_a[:m, :k]
            b = self._buf_b[:m, :k]
            np.multiply(dcol, sx_all[cols] if k < W else sx_all, out=a)
            a += np.float32(gx)
            np.clip(a, 0.0, hi_x, out=a)
            ci = a.astype(np.int32)
            np.multiply(dcol, sy_all[cols] if k < W else sy_all, out=b)
            b += np.float32(gy)
            np.clip(b, 0.0, hi_y, out=b)
            flat = b.astype(np.int32)
            flat *= pc
            flat += ci
            qv = self._q.take(flat)
            np.multiply(qv, self._neg_fy_over_d[j0:j1], out=a)
            a += np.float32(self.cy)
            a[0] = np.minimum(a[0], run[cols] if k < W else run)
            np.minimum.accumulate(a, axis=0, out=a)
            np.ceil(a, out=a)
            np.clip(a, 0.0, np.float32(H), out=a)
            prev = b
            prev[0] = run[cols] if k < W else run
            prev[1:] = a[:-1]
            step = a < prev
            sj, su = np.nonzero(step)
            if sj.size:
                cells = flat[sj, su].astype(np.int64)
                prevc = np.where(sj > 0, flat[np.maximum(sj - 1, 0), su], 0).astype(np.int64)
                first = sj == 0
                if first.any():
                    prevc[first] = last_cell[cols[su[first]]]
                out_u.append(cols[su])
                out_c.append(a[sj, su].astype(np.int64))
                out_cell.append(cells)
                out_prev.append(prevc)
            run_k = a[-1]
            last_cell[cols] = flat[-1]
            run[cols] = run_k
            # a column is resolved once its running-min row is at or above the ceiling row
            if j1 < self._n:
                live = (run_k > 0) & (run_k - 1 > self._ceil_row[j1 - 1])
                if not live.all():
                    cols = cols[live]
                    if cols.size == 0:
                        break
        if not out_u:
            e = np.zeros(0, dtype=np.int64)
            return e, e, e, e
        us = np.concatenate(out_u)
        cs = np.concatenate(out_c)
        cells = np.concatenate(out_cell)
        prevs = np.concatenate(out_prev)
        return us, cs, cells, prevs

    # ------------------------------------------------------------------------------------
    def render(self, pose: Pose) -> RenderOutput:
        """Render RGB, depth and instance ids seen from ``pose``."""
        out = self._render_columns(pose)
        if self._over is None or not self._overhang_in_view(pose):
            return out
        up = self._over._render_columns(pose)
        with np.errstate(invalid="ignore", over="ignore"):
            z_hit = self.h_cam + self._slope * up.depth_raw
            use = (
                np.isfinite(up.depth_raw)
                & (z_hit >= self._lift[up.instance] - 1e-3)
                & (up.depth_raw <= out.depth_raw)
            )
        inst = np.where(use, up.instance, out.instance).astype(np.int32)
        return RenderOutput(
            rgb=np.where(use[:, :, None], up.rgb, out.rgb),
            depth=np.where(use, up.depth, out.depth).astype(np.float32),
            depth_raw=np.where(use, up.depth_raw, out.depth_raw).astype(np.float32),
            instance=inst,
            stats=self._image_stats(inst),
        )

    def _overhang_in_view(self, pose: Pose) -> bool:
        """Whether any overhang cell lies within the horizontal field of view and the render
        range (with a cell of margin): otherwise the second pass would change nothing."""
        d = self._over_xy - np.array([pose.x, pose.y])
        dist = np.hypot(d[:, 0], d[:, 1])
        bearing = np.arctan2(d[:, 1], d[:, 0]) - float(pose.yaw)
        off = np.abs((bearing + math.pi) % (2.0 * math.pi) - math.pi)
        margin = np.arctan2(self.res, np.maximum(dist, 1e-6))
        near = dist <= self.res * 1.5
        return bool(
            np.any(
                near | ((dist <= self.render_range + self.res) & (off <= self._half_fov + margin))
            )
        )

    def _image_stats(self, inst: I32) -> FrameStats:
        """:class:`FrameStats` read off a whole instance image (for composed frames)."""
        H = self.height
        start = np.ones(inst.shape, dtype=bool)
        start[1:] = inst[1:] != inst[:-1]
        uu, rr = np.nonzero(start.T)  # sorted by column, then row
        end = np.empty_like(rr)
        end[:-1] = rr[1:]
        end[-1] = H
        last = np.ones(rr.size, dtype=bool)
        last[:-1] = uu[1:] != uu[:-1]
        end[last] = H
        ids = inst[rr, uu].astype(np.int64)
        n = max(int(self.raster.instance_colours.shape[0]), int(ids.max()) + 1)
        pixels = np.bincount(inst.ravel().astype(np.int64), minlength=n).astype(np.int64)
        on_floor = rr[ids == FLOOR_ID]
        return FrameStats(
            pixels=pixels,
            floor_row=int(on_floor.min()) if on_floor.size else H,
            run_u=uu.astype(np.int64),
            run_r0=rr.astype(np.int64),
            run_r1=end.astype(np.int64),
            run_id=ids,
        )

    def _render_columns(self, pose: Pose) -> RenderOutput:
        """Render the floor-standing columns of this renderer's raster."""
        px, py, yaw = float(pose.x), float(pose.y), float(pose.yaw)
        if not (math.isfinite(px) and math.isfinite(py) and math.isfinite(yaw)):
            raise SimulationError(f"cannot render from a non-finite pose ({px}, {py}, {yaw})")
        H = self.height
        c, s = math.cos(yaw), math.sin(yaw)
        dx = c - self._a * s  # world x per metre of z-depth, per column
        dy = s + self._a * c
        us, cs, cells, prevs = self._march(px, py, dx, dy)
        keys = self._step_keys(px, py, dx, dy, us, cs, cells, prevs)
        key = keys.table
        depth = keys.a.take(key)
        tmp = keys.b.take(key)
        tmp *= self._inv_slope
        depth += tmp
        inst = keys.inst.take(key)
        cidx = keys.colour.take(key)  # colour * _LEVELS + shade level, per key

        # floor colours (room + tiles) per pixel, from the analytic floor hit point
        b0 = self._below
        if b0 < H:
            res = self.res
            fd = self._floor_d
            tmp_c = fd * (dx / res).astype(np.float32)[None, :]
            tmp_c += np.float32((px - self._ox) / res + 1.0)
            np.clip(tmp_c, 0.0, float(self._pc - 1), out=tmp_c)
            fcell = tmp_c.astype(np.int64)
            tmp_r = np.multiply(fd, (dy / res).astype(np.float32)[None, :], out=tmp_c)
            tmp_r += np.float32((py - self._oy) / res + 1.0)
            np.clip(tmp_r, 0.0, float(self._pr - 1), out=tmp_r)
            frow = tmp_r.astype(np.int64)
            frow *= self._pc
            fcell += frow
            fidx = self._floor_colour.take(fcell)
            fidx += self._floor_level
            np.copyto(cidx[b0:], fidx, where=inst[b0:] == FLOOR_ID)

        # dark outlines where the instance changes (levels are log-spaced: subtract)
        edge = np.zeros(inst.shape, dtype=bool)
        np.not_equal(inst[:, 1:], inst[:, :-1], out=edge[:, 1:])
        edge[1:] |= inst[1:] != inst[:-1]
        np.subtract(cidx, _EDGE_LEVELS, out=cidx, where=edge)
        rgba = self._lut.take(cidx).view(np.uint8).reshape(H, self.width, 4)
        rgb = np.asarray(cv2.cvtColor(rgba, cv2.COLOR_RGBA2RGB), dtype=np.uint8)

        depth_clipped = np.clip(depth, self.camera.min_depth, self.camera.max_depth).astype(
            np.float32, copy=False
        )
        stats = self._frame_stats(keys)
        return RenderOutput(
            rgb=rgb, depth=depth_clipped, depth_raw=depth, instance=inst, stats=stats
        )

    def _frame_stats(self, keys: _Keys) -> FrameStats:
        """Pixel counts, maximal runs and first floor row per instance, from the key table.

        Down each column the key table is non-increasing (a running minimum), so it is a few
        vertical runs.  Every candidate start (a scattered part, or a sentinel's first row)
        that still holds its own key after the running minimum starts a run; the run ends
        where the column's next run starts.  Counting run lengths per instance is exact and
        touches a few thousand runs instead of every pixel.
        """
        H, W = self.height, self.width
        table = keys.table  # (H, W) view of the scratch table
        # a part starting at row H (below the image) reads the table's spare last row
        full = self._table.reshape(-1)
        live = full[keys.rows * W + keys.cols] == np.arange(keys.rows.size)
        live &= keys.rows < H
        k = np.flatnonzero(live)
        r, u = keys.rows[k], keys.cols[k]
        # sentinels: "ceiling" from row 0, "nothing" from _row_nothing, floor from _row_floor
        n_parts = keys.n_keys - 3
        starts = [(0, n_parts + 2), (self._row_nothing, n_parts + 1), (self._row_floor, n_parts)]
        sr: list[I64] = [r]
        su: list[I64] = [u]
        sk: list[I64] = [k]
        for row0, key in starts:
            if row0 < H:
                hold = np.flatnonzero(table[row0] == key)
                sr.append(np.full(hold.size, row0, dtype=np.int64))
                su.append(hold.astype(np.int64))
                sk.append(np.full(hold.size, key, dtype=np.int64))
        rr = np.concatenate(sr)
        uu = np.concatenate(su)
        kk = np.concatenate(sk)
        order = np.argsort(uu * (H + 1) + rr)  # unique keys: any sort gives this order
        rr, uu, kk = rr[order], uu[order], kk[order]
        end = np.empty_like(rr)
        end[:-1] = rr[1:]
        end[-1] = H
        last = np.ones(rr.size, dtype=bool)
        last[:-1] = uu[1:] != uu[:-1]
        end[last] = H
        ids = keys.inst[kk].astype(np.int64)
        # merge runs of one instance that follow each other down a column (successive parts
        # of one object's top face, say): maximal runs of the instance image
        first = np.ones(rr.size, dtype=bool)
        first[1:] = (uu[1:] != uu[:-1]) | (ids[1:] != ids[:-1])
        head = np.flatnonzero(first)
        tail = np.append(head[1:] - 1, rr.size - 1)
        rr, uu, ids, end = rr[head], uu[head], ids[head], end[tail]
        length = end - rr
        n = max(int(self.raster.instance_colours.shape[0]), int(ids.max()) + 1)
        pixels = np.bincount(ids, weights=length, minlength=n).astype(np.int64)
        on_floor = rr[ids == FLOOR_ID]
        floor_row = int(on_floor.min()) if on_floor.size else H
        return FrameStats(
            pixels=pixels,
            floor_row=floor_row,
            run_u=uu,
            run_r0=rr,
            run_r1=end,
            run_id=ids,
        )

    def _step_keys(
        self,
        px: float,
        py: float,
        dx: npt.NDArray[np.float64],
        dy: npt.NDArray[np.float64],
        us: I64,
        cs: I64,
        cells: I64,
        prevs: I64,
    ) -> _Keys:
        """Refine every step exactly and build the per-pixel key table.

        Each step owns a vertical run of pixels in its column, split into parts that start at
        known rows: the top face (from the step's row), the side face of each column layer
        (from the row where the pixel ray at ``t_enter`` drops below that layer's top) and
        the floor (from the row where the floor plane is nearer than ``t_enter``).  Parts get
        keys that decrease down the image and with distance, are scattered with a minimum,
        and a cumulative minimum down each column gives every pixel its part.  Every part is
        an affine function of the row: ``depth = a + b / slope(v)``.
        """
        H, W = self.height, self.width
        L = MAX_LAYERS
        P = L + 2
        S = int(us.size)
        pc = self._pc
        res = self.res
        h = self.h_cam
        r1, c1 = np.divmod(cells, pc)
        r0, c0 = np.divmod(prevs, pc)
        dxs = dx[us]
        dys = dy[us]
        dxs = np.where(np.abs(dxs) < 1e-9, 1e-9, dxs)
        dys = np.where(np.abs(dys) < 1e-9, 1e-9, dys)
        x0 = self._ox + (c1 - 1) * res
        y0 = self._oy + (r1 - 1) * res
        tx = (np.where(dxs > 0, x0, x0 + res) - px) / dxs
        ty = (np.where(dys > 0, y0, y0 + res) - py) / dys
        # a diagonal move between samples passes one cell the samples skipped
        mid = np.where(tx < ty, r0 * pc + c1, r1 * pc + c0)
        ptop = self._ptop
        top_hit = ptop[cells]
        top_mid = ptop[mid]
        use_mid = (r0 != r1) & (c0 != c1) & (top_mid > 0) & (top_mid >= top_hit)
        hit = np.where(use_mid, mid, cells)
        t_enter = np.maximum(np.where(use_mid, np.minimum(tx, ty), np.maximum(tx, ty)), 0.0)
        xface = np.where(use_mid, tx < ty, tx >= ty)
        top_prev = ptop[prevs]
        top_cur = ptop[hit]
        prev_tall = (top_prev > 0) & (top_prev >= top_cur - 1e-6) & (top_cur < h)
        hr, hc = np.divmod(hit, pc)
        ucell = (hr - 1) * self._cols + (hc - 1)
        ltop = self._layer_top[ucell].astype(np.float64)  # (S, L)
        lid = self._layer_id[ucell]

        # start rows of the parts: floor, side layers 0..L-1, top face
        rows = np.empty((S, P), dtype=np.int64)
        with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
            inv_te = 1.0 / t_enter
            rows_f = np.ceil(self.cy + self.fy * h * inv_te)
            side = np.ceil(self.cy - self.fy * (ltop - h) * inv_te[:, None])
        rows[:, 0] = np.clip(np.nan_to_num(rows_f, nan=H, posinf=H, neginf=0), 0, H)
        side = np.clip(np.nan_to_num(side, nan=H, posinf=H, neginf=0), 0, H)
        side[prev_tall] = H
        rows[:, 1 : L + 1] = side
        rows[:, L + 1] = cs
        base = (np.arange(S, dtype=np.int64) * P)[:, None]
        key = base + np.arange(P, dtype=np.int64)[None, :]

        n_keys = S * P + 3
        kf, kn, kc = S * P, S * P + 1, S * P + 2
        table = self._table
        table[: self._row_nothing] = kc
        table[self._row_nothing : self._row_floor] = kn
        table[self._row_floor :] = kf
        flat = table.reshape(-1)
        np.minimum.at(flat, (rows * W + us[:, None]).ravel(), key.ravel())
        # running minimum down each column (integers: both ways give the same table).  One
        # accumulate is about twice as fast while the table stays in cache (320×240); on
        # larger frames it falls out of cache and the row loop is several times faster.
        if H * W <= _ACCUMULATE_MAX_PIXELS:
            np.minimum.accumulate(table[:H], axis=0, out=table[:H])
        else:
            for v in range(1, H):
                np.minimum(table[v], table[v - 1], out=table[v])

        # attributes per key
        a = np.zeros((S, P), dtype=np.float32)
        a[:, 1 : L + 1] = t_enter[:, None]
        b = np.zeros((S, P), dtype=np.float32)
        b[:, 0] = -h
        b[:, L + 1] = ltop[:, L - 1] - h
        inst = np.empty((S, P), dtype=np.int32)
        inst[:, 0] = FLOOR_ID
        inst[:, 1 : L + 1] = lid
        inst[:, L + 1] = lid[:, L - 1]
        room = self._proom[prevs].astype(np.int64)
        cam_room = self._room_at(px, py)
        room = np.where(room >= 0, room, cam_room)
        colour = inst.astype(np.int32)
        wall = self._is_wall[inst] & (room >= 0)[:, None]
        colour = np.where(wall, (self._wall_base + room)[:, None], colour).astype(np.int32)
        shade = np.empty((S, P), dtype=np.float64)
        shade[:, 0] = 1.0
        shade[:, 1 : L + 1] = np.where(xface, SHADE_X_FACE, SHADE_Y_FACE)[:, None]
        shade[:, L + 1] = SHADE_TOP_FACE
        shade /= (1.0 + ATTENUATION * t_enter)[:, None]
        colour = colour.astype(np.int64) * _LEVELS + _level(shade)
        wh = self.wall_height
        sentinel_c = [
            FLOOR_ID * _LEVELS,
            self._nothing_c * _LEVELS,
            self._ceiling_c * _LEVELS + int(_level(np.array(1.0))),
        ]
        return _Keys(
            table=table[:H],
            a=np.concatenate([a.ravel(), np.array([0.0, np.inf, 0.0], dtype=np.float32)]),
            b=np.concatenate([b.ravel(), np.array([-h, 0.0, wh - h], dtype=np.float32)]),
            inst=np.concatenate([inst.ravel(), np.array([FLOOR_ID, 0, CEILING_ID], np.int32)]),
            colour=np.concatenate([colour.ravel(), np.array(sentinel_c, dtype=np.int64)]),
            n_keys=n_keys,
            rows=rows.ravel(),
            cols=np.repeat(us, P),
        )

    def _room_at(self, x: float, y: float) -> int:
        """Room index under a world point (-1 outside rooms or the grid)."""
        r, c = self.raster.spec.cell_of(x, y)
        if 0 <= r < self._rows and 0 <= c < self._cols:
            return int(self.raster.room_index[r, c])
        return -1
