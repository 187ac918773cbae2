"""What the camera can see of an object: surface samples ray-cast against the raster.

The world is a raster of floor-standing columns (:mod:`.raster`), so an object's visible
surface is its top face where it is the top of a column and its side faces where the
neighbouring column is lower than its layer.  :func:`surface_samples` puts points on those
faces (each standing for an area), :func:`segments_clear` ray-casts 3-D segments from camera
points to them against the column tops, and :func:`visible_pixels` turns the clear samples
into an estimate of how many pixels of the object the camera at a point would show when facing
it.  The episode generator's view points (``episodes.view_points_for``) and the house loader's
"cannot be seen from anywhere" check are built on it; tests/sim/test_visibility.py checks it
against renders by :mod:`.render`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..core.config import CameraConfig
from .house import House, HouseObject
from .raster import WorldRaster, object_cells, rasterize_cached

F64 = npt.NDArray[np.float64]


def segments_clear(
    raster: WorldRaster,
    x0: F64,
    y0: F64,
    z0: float,
    sx: F64,
    sy: F64,
    sz: F64,
    step: float | None = None,
) -> npt.NDArray[np.bool_]:
    """Which 3-D segments from camera points to surface points are clear (one per pair).

    Segment ``i`` runs from ``(x0[i], y0[i], z0)`` to ``(sx[i], sy[i], sz[i])``.  The world is
    floor-standing columns, so a segment is blocked where, at some sample along it, its height
    is below the column top of the cell under it.  Samples are ``step`` apart (one cell by
    default: a column is at least a cell wide, so only a corner can be skipped) and stop short
    of the surface point, which lies just outside its face (see :func:`all_surface_samples`).
    Segments found blocked are dropped as the march goes on.
    """
    spec = raster.spec
    st = spec.resolution if step is None else step
    # both ends inside the grid keep every sample between them inside (no per-sample clip)
    lo_x, lo_y = spec.origin_x + 1e-6, spec.origin_y + 1e-6
    hi_x = spec.origin_x + spec.cols * spec.resolution - 1e-6
    hi_y = spec.origin_y + spec.rows * spec.resolution - 1e-6
    x0, sx = np.clip(x0, lo_x, hi_x), np.clip(sx, lo_x, hi_x)
    y0, sy = np.clip(y0, lo_y, hi_y), np.clip(sy, lo_y, hi_y)
    dx, dy, dz = sx - x0, sy - y0, sz - z0
    length = np.hypot(dx, dy)
    inv_len = 1.0 / np.maximum(length, 1e-9)
    n = max(2, math.ceil(float(length.max(initial=0.0)) / st))
    clear = np.ones(x0.shape, dtype=bool)
    cols = spec.cols
    top = raster.top.ravel()
    ov = raster.overhang
    o_floor = ov.floor.ravel() if ov is not None else None
    o_top = ov.top.ravel() if ov is not None else None
    inv_res = 1.0 / spec.resolution
    # in cell units from the grid origin: a sample's cell is the floor of its coordinates
    gx, gy = (x0 - spec.origin_x) * inv_res, (y0 - spec.origin_y) * inv_res
    gdx, gdy = dx * inv_res, dy * inv_res
    live = np.arange(x0.size)
    lgx, lgy, lgdx, lgdy, ldz, linv = gx, gy, gdx, gdy, dz, inv_len
    # samples every ``st`` metres along each segment, from the first step to just short of
    # its end; a segment leaves the march when it is blocked or reaches its end
    for k in range(1, n):
        t = (k * st) * linv
        going = t < 1.0 - 1e-9
        if not going.all():
            live, t = live[going], t[going]
            if live.size == 0:
                break
            lgx, lgy, lgdx, lgdy, ldz, linv = (
                lgx[going],
                lgy[going],
                lgdx[going],
                lgdy[going],
                ldz[going],
                linv[going],
            )
        flat = (lgy + lgdy * t).astype(np.int64) * cols + (lgx + lgdx * t).astype(np.int64)
        z = z0 + ldz * t
        ok = top.take(flat) <= z
        if o_floor is not None and o_top is not None:
            # under a slab is open, the slab solid; a slab is thin, so test the height span
            # since the previous sample, not the sample alone
            za = z - ldz * (st * linv)
            ok &= ~(
                (o_floor.take(flat) <= np.maximum(z, za)) & (np.minimum(z, za) < o_top.take(flat))
            )
        if not ok.all():
            clear[live[~ok]] = False
            live, lgx, lgy, lgdx, lgdy, ldz, linv = (
                live[ok],
                lgx[ok],
                lgy[ok],
                lgdx[ok],
                lgdy[ok],
                ldz[ok],
                linv[ok],
            )
            if live.size == 0:
                break
    return clear


SIDE_SAMPLE_M = 0.15
"""Vertical spacing of the surface samples on an object's side faces (m)."""
MAX_SURFACE_SAMPLES = 24
"""At most this many surface samples per object are ray-cast (evenly strided, weighted by the
area they stand for): bounds the cost of a view point search for a large bed or sofa."""
MIN_VIEW_PIXELS = 30.0
"""A lattice point is a view point when the camera there would see at least this many pixels of
the object (estimated from the visible surface samples at the default 640×480, 79° camera;
scaled by ``fx·fy`` for another camera): about a 5 × 6 pixel patch, enough for a detector."""
_FACE_EPS = 1e-3


@dataclass(frozen=True)
class SurfaceSamples:
    """Points on the exposed surface of one object in the raster (top and side faces).

    ``x``, ``y``, ``z`` are the points (just outside their face), ``nx``, ``ny``, ``nz`` the
    outward unit normals and ``area`` the surface (m²) each point stands for.
    """

    x: npt.NDArray[np.float64]
    y: npt.NDArray[np.float64]
    z: npt.NDArray[np.float64]
    nx: npt.NDArray[np.float64]
    ny: npt.NDArray[np.float64]
    nz: npt.NDArray[np.float64]
    area: npt.NDArray[np.float64]

    @property
    def size(self) -> int:
        """Number of samples."""
        return int(self.x.size)


def _instance_window(raster: WorldRaster, iid: int) -> tuple[int, int, int, int]:
    """Cell window ``(r0, c0, r1, c1)`` (exclusive ends) that holds instance ``iid``: an
    object's footprint box plus a cell, the whole grid for anything else."""
    info = raster.instances.get(iid)
    rows, cols = raster.spec.rows, raster.spec.cols
    if info is None or info.kind != "object":
        return 0, 0, rows, cols
    rr, cc = object_cells(raster.spec, raster.house.object(info.name))
    return (
        max(int(rr.min()) - 1, 0),
        max(int(cc.min()) - 1, 0),
        min(int(rr.max()) + 2, rows),
        min(int(cc.max()) + 2, cols),
    )


def all_surface_samples(raster: WorldRaster, iid: int) -> SurfaceSamples:
    """The exposed surface of instance ``iid``: its top face where it is the top of a column,
    and its side faces where the neighbouring column is lower than its layer.

    A layer of a cell is ``[previous layer top, layer top]``; columns are solid from the floor,
    so a face is exposed exactly where nothing stands in front of it in the raster.  An object
    whose every layer is covered (inside a closed box, a wall-mounted object off its wall that
    never reached the raster) has no samples.  A slab table's top and what rests on it are
    sampled in the overhang columns, above the slab's underside.
    """
    win = _instance_window(raster, iid)
    parts = [_exposed(raster, raster.layer_top, raster.layer_id, raster.top, None, iid, win)]
    ov = raster.overhang
    if ov is not None and math.isfinite(float(ov.lift[iid]) if iid < ov.lift.size else math.inf):
        parts.append(_exposed(raster, ov.layer_top, ov.layer_id, ov.top, ov.floor, iid, win))
    parts = [p for p in parts if p.size]
    if len(parts) == 1:
        return parts[0]
    if not parts:
        e = np.zeros(0, dtype=np.float64)
        return SurfaceSamples(e, e, e, e, e, e, e)
    return SurfaceSamples(
        *(
            np.concatenate([getattr(p, f) for p in parts])
            for f in ("x", "y", "z", "nx", "ny", "nz", "area")
        )
    )


def _exposed(
    raster: WorldRaster,
    layer_top: npt.NDArray[np.float32],
    layer_id: npt.NDArray[np.int32],
    col_top: npt.NDArray[np.float32],
    floor: npt.NDArray[np.float32] | None,
    iid: int,
    window: tuple[int, int, int, int],
) -> SurfaceSamples:
    """:func:`all_surface_samples` over one set of columns, within ``window``; with ``floor``
    (the overhang's slab undersides) nothing below a cell's floor is exposed."""
    r0, c0, r1, c1 = window
    lt = layer_top[r0:r1, c0:c1]
    lid = layer_id[r0:r1, c0:c1]
    own = (lid == iid) & (col_top[r0:r1, c0:c1] > 0)[:, :, None]
    prev = np.concatenate([np.zeros((*lt.shape[:2], 1), lt.dtype), lt[:, :, :-1]], axis=2)
    own &= lt > prev + 1e-6
    rr, cc, kk = np.nonzero(own)
    zb_all, zt_all = prev[rr, cc, kk], lt[rr, cc, kk]
    if floor is not None:
        zb_all = np.maximum(zb_all, floor[r0:r1, c0:c1][rr, cc])
    res = raster.spec.resolution
    xs_l: list[npt.NDArray[np.float64]] = []
    ys_l: list[npt.NDArray[np.float64]] = []
    zs_l: list[npt.NDArray[np.float64]] = []
    nn_l: list[tuple[float, float, float, int]] = []
    ar_l: list[npt.NDArray[np.float64]] = []
    if rr.size:
        zb = zb_all.astype(np.float64)
        zt = zt_all.astype(np.float64)
        cx, cy = raster.spec.cell_to_world(rr + r0, cc + c0)
        is_top = zt >= col_top[r0:r1, c0:c1][rr, cc] - 1e-6
        if is_top.any():
            xs_l.append(cx[is_top])
            ys_l.append(cy[is_top])
            zs_l.append(zt[is_top] + _FACE_EPS)
            nn_l.append((0.0, 0.0, 1.0, int(is_top.sum())))
            ar_l.append(np.full(int(is_top.sum()), res * res))
        # the window's column tops with a one-cell border (zero beyond the grid)
        pad = np.zeros((r1 - r0 + 2, c1 - c0 + 2), dtype=np.float64)
        gr0, gc0 = max(r0 - 1, 0), max(c0 - 1, 0)
        gr1, gc1 = min(r1 + 1, raster.spec.rows), min(c1 + 1, raster.spec.cols)
        pad[gr0 - r0 + 1 : gr1 - r0 + 1, gc0 - c0 + 1 : gc1 - c0 + 1] = col_top[gr0:gr1, gc0:gc1]
        for dr, dc in ((0, 1), (0, -1), (1, 0), (-1, 0)):
            nt = pad[rr + 1 + dr, cc + 1 + dc]
            lo = np.maximum(zb, nt)
            exposed = zt - lo > 1e-6
            if not exposed.any():
                continue
            lo_e, hi_e = lo[exposed], zt[exposed]
            ex = cx[exposed] + dc * (res / 2.0 + _FACE_EPS)
            ey = cy[exposed] + dr * (res / 2.0 + _FACE_EPS)
            n_parts = np.maximum(1, np.ceil((hi_e - lo_e) / SIDE_SAMPLE_M)).astype(np.int64)
            idx = np.repeat(np.arange(lo_e.size), n_parts)
            first = np.repeat(np.cumsum(n_parts) - n_parts, n_parts)
            j = np.arange(idx.size) - first
            hgt = (hi_e - lo_e)[idx] / n_parts[idx]
            xs_l.append(ex[idx])
            ys_l.append(ey[idx])
            zs_l.append(lo_e[idx] + (j + 0.5) * hgt)
            nn_l.append((float(dc), float(dr), 0.0, int(idx.size)))
            ar_l.append(hgt * res)
    if not xs_l:
        e = np.zeros(0, dtype=np.float64)
        return SurfaceSamples(e, e, e, e, e, e, e)
    normals = np.concatenate([np.tile([[a, b, c]], (m, 1)) for a, b, c, m in nn_l])
    return SurfaceSamples(
        x=np.concatenate(xs_l),
        y=np.concatenate(ys_l),
        z=np.concatenate(zs_l),
        nx=normals[:, 0],
        ny=normals[:, 1],
        nz=normals[:, 2],
        area=np.concatenate(ar_l),
    )


def surface_samples(raster: WorldRaster, iid: int, limit: int | None = None) -> SurfaceSamples:
    """:func:`all_surface_samples`, at most ``limit`` of them (``MAX_SURFACE_SAMPLES`` by
    default), evenly strided, the kept ones carrying the whole area."""
    return _strided(
        all_surface_samples(raster, iid), MAX_SURFACE_SAMPLES if limit is None else limit
    )


def _strided(s: SurfaceSamples, limit: int) -> SurfaceSamples:
    """At most ``limit`` samples, evenly strided; the kept ones carry the whole area."""
    if s.size <= limit:
        return s
    keep = np.linspace(0, s.size - 1, limit).round().astype(np.int64)
    scale = float(s.area.sum()) / float(s.area[keep].sum())
    return SurfaceSamples(
        s.x[keep], s.y[keep], s.z[keep], s.nx[keep], s.ny[keep], s.nz[keep], s.area[keep] * scale
    )


def visible_pixels(
    raster: WorldRaster,
    xx: npt.NDArray[np.float64],
    yy: npt.NDArray[np.float64],
    samples: SurfaceSamples,
    camera: CameraConfig | None = None,
) -> npt.NDArray[np.float64]:
    """Estimated pixels of a surface the camera at each ``(xx[i], yy[i])`` sees (facing it).

    Each surface sample that is in front of its face, within the camera's vertical field of
    view (the camera does not pitch) and on a clear line of sight counts ``fx·fy · area ·
    cos(incidence) / distance²`` pixels.
    """
    cam = camera if camera is not None else CameraConfig()
    intr = cam.intrinsics
    h = float(cam.height_m)
    dx = samples.x[None, :] - xx[:, None]
    dy = samples.y[None, :] - yy[:, None]
    dz = samples.z[None, :] - h
    d2 = dx * dx + dy * dy + dz * dz
    dist = np.sqrt(np.maximum(d2, 1e-12))
    cos = -(dx * samples.nx + dy * samples.ny + dz * samples.nz) / dist
    horiz = np.hypot(dx, dy)
    half_v = math.atan2(intr.height / 2.0, intr.fy)
    in_fov = np.abs(np.arctan2(dz, horiz)) <= half_v
    cand = (cos > 1e-3) & in_fov
    if not cand.any():
        return np.zeros(xx.shape, dtype=np.float64)
    pi, si = np.nonzero(cand)
    clear = segments_clear(raster, xx[pi], yy[pi], h, samples.x[si], samples.y[si], samples.z[si])
    pi, si = pi[clear], si[clear]
    w = cos[pi, si] * samples.area[si] / np.maximum(d2[pi, si], 1e-6)
    pix = np.asarray(
        np.bincount(pi, weights=w, minlength=xx.size) * (intr.fx * intr.fy), dtype=np.float64
    )
    return pix


def _wall_gap(house: House, obj: HouseObject) -> tuple[float, str]:
    """How far a wall-mounted object's centre lies from the face of its nearest wall (m)."""
    best, name = math.inf, "none"
    for w in house.walls:
        ex, ey = w.x1 - w.x0, w.y1 - w.y0
        t = min(1.0, max(0.0, ((obj.x - w.x0) * ex + (obj.y - w.y0) * ey) / (ex * ex + ey * ey)))
        d = math.hypot(obj.x - (w.x0 + t * ex), obj.y - (w.y0 + t * ey)) - w.thickness / 2.0
        if d < best:
            best, name = max(d, 0.0), w.id
    return best, name


def unseeable_objects(house: House, raster: WorldRaster | None = None) -> list[tuple[str, str]]:
    """Objects no camera could ever see, with why: ``[(object id, reason)]``.

    Only what is certain is reported: an object with no exposed surface in the raster at all
    (a wall-mounted object off its wall never reaches the raster; an object inside a closed
    box, or buried in a bigger one, is covered on every side).  An object with an exposed face
    that no view point happens to see (a clock above a tall wardrobe) is not reported: whether
    it is seen depends on the camera.  Objects marked ``hidden`` (decoys) are skipped.
    """
    r = raster if raster is not None else rasterize_cached(house)
    # an object topping some column shows its top face: only the others need a closer look
    tops = {int(v) for v in np.unique(r.layer_id[:, :, -1][r.top > 0])}
    if r.overhang is not None:
        tops |= {int(v) for v in np.unique(r.overhang.layer_id[:, :, -1][r.overhang.top > 0])}
    out: list[tuple[str, str]] = []
    for o in house.objects:
        if o.hidden:
            continue
        iid = r.object_iid[o.id]
        if iid in tops or all_surface_samples(r, iid).size:
            continue
        if o.wall_mounted and not (r.layer_id == iid).any():
            gap, wall = _wall_gap(house, o)
            why = (
                f"wall-mounted {o.id} in room {o.room} is {gap:.2f} m off its wall "
                f"(nearest: {wall}); it must overlap a wall's cells"
            )
        else:
            rr, cc = object_cells(r.spec, o)
            owners = {int(v) for v in np.unique(r.layer_id[rr, cc])} - {iid, 0}
            names = sorted(r.instances[v].name for v in owners if v in r.instances)
            why = (
                f"{o.id} in room {o.room} is covered on every side (inside a closed box?) "
                f"by {', '.join(names) or 'other objects'}; move it, or mark it hidden: true"
            )
        out.append((o.id, why))
    return out
