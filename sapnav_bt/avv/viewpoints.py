"""AVV viewpoint selection: ring sampling, constraint filtering and 2.5-D visibility scoring.

SAP-Nav (§ "Active Viewpoint Verification", *Viewpoint Selection*): when the sufficiency score
``s`` of the current view is below ``τ``, the agent looks for a better place to look from.

1. **Sampling** — points on concentric rings around ``c``, the coordinatewise median of the
   candidate's footprint ``U(o)``: ``v_ij = c + r_i (cos θ_j, sin θ_j)``, ``θ_j = 2πj / N_θ``,
   radii ``{0.8, 1.2, 1.6, 2.0, 2.4}`` m and ``N_θ = 24`` (:func:`sample_viewpoints`).
2. **Filtering** — keep points in *explored navigable* space whose distance to ``c`` is at
   least ``(h_cam − h_top) / tan(θ_v / 2)``, so a low target stays inside the vertical field
   of view (:func:`min_view_distance`).
3. **Scoring** — the fraction of footprint cells visible from the camera above ``v`` on the
   2.5-D height map: a ray from ``(v, h_cam)`` to ``(f, h_target(f))`` sees ``f`` only when
   every intermediate cell lies below the ray's height profile (:func:`visibility_scores`).
   ``v* = argmax`` of that fraction (:class:`ViewpointSelector`).

This module is agent code: it reads only the agent's own maps (a :class:`MapStack` with the
``explored``, ``navigable``, ``height`` and ``height_known`` layers), never the simulator.
"""

from __future__ import annotations

import logging
import math
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from ..core.config import AVVConfig
from ..core.errors import InputError
from ..core.grid import GridSpec
from ..mapping.grid_maps import MapStack

log = logging.getLogger(__name__)

F64Array = npt.NDArray[np.float64]
F32Array = npt.NDArray[np.float32]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]
XY = tuple[float, float]
PathCost = Callable[[Sequence[XY]], Sequence[float]]
HeightLayers = tuple[GridSpec, npt.NDArray[np.floating], BoolArray]

#: Layer names written by ``mapping.obstacle_map`` / ``mapping.height_map``.
EXPLORED = "explored"
NAVIGABLE = "navigable"
HEIGHT = "height"
HEIGHT_KNOWN = "height_known"

#: Reasons a sampled viewpoint was dropped (``""`` = kept).
REASON_UNEXPLORED = "unexplored"
REASON_NOT_NAVIGABLE = "not navigable"
REASON_TOO_CLOSE = "too close"
REASON_UNREACHABLE = "unreachable"

#: Lowest target point height: a ray ending on the floor would be "blocked" by the floor.
MIN_TARGET_HEIGHT = 0.05

_SQRT2 = math.sqrt(2.0)


def sample_viewpoints(centre: Sequence[float], radii: Sequence[float], n_theta: int) -> F64Array:
    """The paper's ring samples ``v_ij = c + r_i (cos θ_j, sin θ_j)``, ``θ_j = 2πj / N_θ``.

    Returns ``(len(radii) · n_theta, 2)`` world points, ring-major: row ``i · n_theta + j``
    is radius ``radii[i]`` at angle ``θ_j``.
    """
    if n_theta < 1:
        raise InputError(f"must be >= 1, got {n_theta}", field="n_theta")
    c = np.asarray(centre, dtype=np.float64).reshape(2)
    r = np.asarray(radii, dtype=np.float64).reshape(-1)
    theta = 2.0 * np.pi * np.arange(n_theta, dtype=np.float64) / n_theta
    ux, uy = np.cos(theta), np.sin(theta)
    pts = np.empty((r.size, n_theta, 2), dtype=np.float64)
    pts[..., 0] = c[0] + r[:, None] * ux[None, :]
    pts[..., 1] = c[1] + r[:, None] * uy[None, :]
    return pts.reshape(-1, 2)


def min_view_distance(h_cam: float, h_top: float, vfov: float) -> float:
    """Adaptive minimum distance ``max(0, (h_cam − h_top) / tan(θ_v / 2))`` (``vfov`` radians).

    Closer than this, the top of an object lower than the camera falls below the lower edge
    of the vertical field of view (the paper's filter (2)); objects at or above camera height
    impose no minimum.
    """
    if not 0.0 < vfov < math.pi:
        raise InputError(f"must be in (0, π) radians, got {vfov}", field="vfov")
    return max(0.0, (float(h_cam) - float(h_top)) / math.tan(vfov / 2.0))


def vertical_fov(hfov: float, width: int, height: int) -> float:
    """Vertical field of view (radians) of a pinhole camera with horizontal FOV ``hfov``."""
    return 2.0 * math.atan(math.tan(hfov / 2.0) * height / width)


def subsample_footprint(
    rows: npt.ArrayLike, cols: npt.ArrayLike, max_cells: int
) -> tuple[IntArray, IntArray]:
    """At most ``max_cells`` footprint cells, evenly spread over the row-major cell order.

    Deterministic (no RNG): the same footprint always gives the same subset, and the subset
    follows the footprint's shape because it is taken at even strides of the sorted cells.
    """
    r = np.asarray(rows, dtype=np.int64).reshape(-1)
    c = np.asarray(cols, dtype=np.int64).reshape(-1)
    pick = _subsample_index(r, c, max_cells)
    return r[pick], c[pick]


def _subsample_index(r: IntArray, c: IntArray, max_cells: int) -> IntArray:
    """Indices of :func:`subsample_footprint`'s cells (all of them when few enough)."""
    if r.size <= max_cells:
        return np.arange(r.size, dtype=np.int64)
    order = np.lexsort((c, r))
    out: IntArray = order[np.linspace(0, r.size - 1, max_cells).round().astype(np.int64)]
    return out


def near_cells(
    points: npt.ArrayLike, spec: GridSpec, rows: npt.ArrayLike, cols: npt.ArrayLike, radius: float
) -> BoolArray:
    """Which world points lie closer than ``radius`` to the centre of one of the cells.

    The distance is ``np.hypot(x − cx, y − cy)`` with the centres from
    :meth:`GridSpec.cell_to_world`, so the answer is the one of the brute-force test over
    every (point, cell) pair, ``hypot(...).min(axis=1) < radius``, point for point.  Only
    the pairs that can be that close are computed: a cell more than ``ceil(radius / res) + 2``
    cells from a point's own cell along either axis is farther than ``radius`` (a distance
    is at least its larger coordinate difference), so the cells are marked on a small grid
    around them and each point looks at the window around its own cell.  This is why the
    viewpoint filter "within the agent radius of the footprint" no longer computes 120 × 800
    distances (about 1–3 ms) per selection.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    r = np.asarray(rows, dtype=np.int64).reshape(-1)
    c = np.asarray(cols, dtype=np.int64).reshape(-1)
    out = np.zeros(pts.shape[0], dtype=bool)
    if pts.shape[0] == 0 or r.size == 0 or not radius > 0.0:
        return out
    w = math.ceil(radius / spec.resolution) + 2
    pr, pc = spec.world_to_cell(pts[:, 0], pts[:, 1])
    lo_r, lo_c = int(r.min()) - w, int(c.min()) - w
    hi_r, hi_c = int(r.max()) + w, int(c.max()) + w
    near = np.flatnonzero((pr >= lo_r) & (pr <= hi_r) & (pc >= lo_c) & (pc <= hi_c))
    if near.size == 0:
        return out
    # the marked cells on a grid padded by w more, so every window stays inside it
    base_r, base_c = lo_r - w, lo_c - w
    mask = np.zeros((hi_r - lo_r + 1 + 2 * w, hi_c - lo_c + 1 + 2 * w), dtype=bool)
    mask[r - base_r, c - base_c] = True
    off = np.arange(-w, w + 1, dtype=np.int64)
    wr = (pr[near] - base_r)[:, None, None] + off[None, :, None]
    wc = (pc[near] - base_c)[:, None, None] + off[None, None, :]
    hit_p, hit_r, hit_c = np.nonzero(mask[wr, wc])
    if hit_p.size == 0:
        return out
    pi = near[hit_p]
    cx, cy = spec.cell_to_world(wr[hit_p, hit_r, 0] + base_r, wc[hit_p, 0, hit_c] + base_c)
    close = np.hypot(pts[pi, 0] - cx, pts[pi, 1] - cy) < radius
    out[pi[close]] = True
    return out


def _layers_of(maps: MapStack | HeightLayers) -> HeightLayers:
    if isinstance(maps, MapStack):
        return maps.spec, maps[HEIGHT], maps[HEIGHT_KNOWN]
    spec, height, known = maps
    return spec, height, known


def visibility_scores(
    maps: MapStack | HeightLayers,
    viewpoints: npt.ArrayLike,
    footprint_rows: npt.ArrayLike,
    footprint_cols: npt.ArrayLike,
    h_cam: float,
    target_heights: npt.ArrayLike,
    *,
    unknown_blocks: bool = False,
    step_cells: float = 0.5,
    max_footprint_cells: int = 200,
    n_buckets: int = 8,
    chunk_samples: int = 1 << 15,
) -> F64Array:
    """Fraction of footprint cells visible from the camera above each viewpoint.

    ``maps`` is a :class:`MapStack` (layers ``height``, ``height_known``) or a tuple
    ``(spec, height, height_known)``; ``viewpoints`` ``(N, 2)`` world points;
    ``footprint_rows/cols`` the ``M`` footprint cells; ``target_heights`` ``(M,)`` the height
    of the target point on each footprint cell (metres).  Returns ``(N,)`` values in [0, 1]
    (0 for an empty footprint).  ``h_cam`` and the target heights must be finite and the
    height layer free of NaN (the agent's height map is, by construction); otherwise
    :class:`InputError`.

    The paper's ``vis(v, f)``: a ray from ``(v, h_cam)`` to ``(centre of f, h_target(f))`` is
    sampled at ``≤ step_cells`` cell steps; ``f`` is visible when every *intermediate* sample
    lies strictly above the height map.  Samples in any footprint cell (the object does not
    occlude itself) or in the viewpoint's own cell are not tested.  Cells of unknown height
    (``height_known`` False, or off the grid) never block by default — the height map is
    built from what was seen, and an unseen cell is as likely free as not; pass
    ``unknown_blocks=True`` for the pessimistic reading.

    **The samples.** Rays are grouped into ``n_buckets`` length classes, each with a fixed
    sample count ``K`` (its longest ray at ``step_cells``; shorter rays get proportionally
    finer steps instead of padding); sample ``k`` of a ray lies at ``t = k / K``
    (``k = 1 … K − 1``) and blocks when ``(h_k − h_cam) · (K / k) ≥ h_target − h_cam``, all
    in float32 on a crop of the map (the slope form of "below the ray").  Footprints over
    ``max_footprint_cells`` are subsampled deterministically (:func:`subsample_footprint`).

    **How they are tested** — exactly: the same samples and the same float32 arithmetic,
    so the same answer bit for bit as testing every sample (``tests/avv`` keeps that dense
    version as the reference and compares them).  A ray is blocked when *any* of its samples
    blocks, so samples that provably cannot block are skipped, and a ray stops being tested
    once blocked.  Each ray's samples are split into intervals of ``L`` (8 at half-cell
    steps, :func:`_interval_length`); every sample of an interval lies within ``_REACH`` = 2
    cells (per axis) of the cell of the interval's midpoint.  With ``D`` the highest cell
    in that 5 × 5 window, no sample of the interval has a slope above
    ``max(D · K / a, D · K / b)`` (``a``, ``b``: its first and last sample; float32
    multiplication is monotone), so an interval whose bound is below the target's slope is
    skipped.  On the agent's maps most rays of a selection keep no interval at all (open
    floor between viewpoint and object).  The others are tested one interval per ray per
    round (``_SINGLE_PASSES`` = 2 rounds, each time the last interval left that may block:
    nearest the target, where self-occlusion happens), then all intervals left of the rays
    still open.  Rays of at most ``2 · L`` samples are tested
    whole.  Work is done in chunks of about ``chunk_samples`` samples, in scratch arrays
    kept between calls (:class:`_Scratch`).
    """
    spec, height, known = _layers_of(maps)
    vp = np.asarray(viewpoints, dtype=np.float64).reshape(-1, 2)
    fr = np.asarray(footprint_rows, dtype=np.int64).reshape(-1)
    fc = np.asarray(footprint_cols, dtype=np.int64).reshape(-1)
    th = np.asarray(target_heights, dtype=np.float64).reshape(-1)
    if not (fr.size == fc.size == th.size):
        raise InputError(
            f"footprint rows/cols/heights differ in length ({fr.size}, {fc.size}, {th.size})",
            field="footprint",
        )
    if height.shape != spec.shape or known.shape != spec.shape:
        raise InputError("height layers do not match the grid", field="height")
    if not math.isfinite(h_cam):
        raise InputError(f"must be finite, got {h_cam}", field="h_cam")
    if not np.isfinite(th).all():
        raise InputError("target heights must be finite", field="target_heights")
    n = vp.shape[0]
    if n == 0 or fr.size == 0:
        return np.zeros(n, dtype=np.float64)
    all_r, all_c = fr, fc
    if fr.size > max_footprint_cells:
        pick = _subsample_index(fr, fc, max_footprint_cells)
        fr, fc, th = fr[pick], fc[pick], th[pick]
    m = fr.size
    res = spec.resolution

    # Continuous cell coordinates (col = x axis, row = y axis) of the ray ends.
    vcol = (vp[:, 0] - spec.origin_x) / res
    vrow = (vp[:, 1] - spec.origin_y) / res
    fcol = fc.astype(np.float64) + 0.5
    frow = fr.astype(np.float64) + 0.5

    # Crop of the map covering every ray (1-cell margin), off-grid cells = unknown.
    r0 = math.floor(min(float(vrow.min()), float(frow.min()))) - 1
    c0 = math.floor(min(float(vcol.min()), float(fcol.min()))) - 1
    r1 = math.ceil(max(float(vrow.max()), float(frow.max()))) + 2
    c1 = math.ceil(max(float(vcol.max()), float(fcol.max()))) + 2
    hh, ww = r1 - r0, c1 - c0
    unknown_val = np.float32(np.inf if unknown_blocks else -np.inf)
    rel = np.full((hh, ww), unknown_val, dtype=np.float32)
    gr0, gc0 = max(r0, 0), max(c0, 0)
    gr1, gc1 = min(r1, spec.rows), min(c1, spec.cols)
    if gr1 > gr0 and gc1 > gc0:
        win_h = np.asarray(height[gr0:gr1, gc0:gc1], dtype=np.float32)
        win_k = np.asarray(known[gr0:gr1, gc0:gc1], dtype=bool)
        rel[gr0 - r0 : gr1 - r0, gc0 - c0 : gc1 - c0] = np.where(
            win_k, win_h - np.float32(h_cam), unknown_val
        )
    if np.isnan(rel).any():
        raise InputError("the height map holds NaN", field="height")
    # The object never occludes itself: every (full) footprint cell is transparent.
    in_crop = (all_r >= r0) & (all_r < r1) & (all_c >= c0) & (all_c < c1)
    rel[all_r[in_crop] - r0, all_c[in_crop] - c0] = -np.inf

    # Rays, local coordinates, flattened viewpoint-major: ray index = i * M + j.
    lvc = (vcol - c0).astype(np.float32)
    lvr = (vrow - r0).astype(np.float32)
    dx = ((fcol - c0)[None, :] - lvc[:, None].astype(np.float64)).astype(np.float32).ravel()
    dy = ((frow - r0)[None, :] - lvr[:, None].astype(np.float64)).astype(np.float32).ravel()
    dist = np.hypot(dx, dy)
    n_samples = np.maximum(np.ceil(dist / step_cells).astype(np.int64), 1)
    # a stable sort has one answer; on 16-bit keys numpy's is a radix sort (several times
    # faster than on int64 for these 24 000 rays)
    keys = n_samples.astype(np.int16) if int(n_samples.max()) < (1 << 15) else n_samples
    order = np.argsort(keys, kind="stable")
    view = order // m
    vflat = np.floor(lvr).astype(np.int64) * ww + np.floor(lvc).astype(np.int64)
    rays = _Rays(
        rel.reshape(-1),
        np.float32(ww),
        dx[order],
        dy[order],
        lvc[view],
        lvr[view],
        (th - h_cam).astype(np.float32)[order - view * m],
        vflat[view],
        chunk_samples,
        _interval_length(step_cells),
    )
    n_sorted = n_samples[order]
    dist_sorted = dist[order]
    plan: list[tuple[int, int, int, int]] = []  # buckets tested interval by interval
    s1 = 0
    for size in _split_sizes(order.size, max(1, min(n_buckets, order.size))):
        s0, s1 = s1, s1 + size
        k_tot = int(n_sorted[s1 - 1])
        if k_tot <= 1:
            continue  # rays inside one step have no intermediate samples
        # samples that can still lie in the viewpoint's cell: t · d < √2 cells
        d_min = float(dist_sorted[s0])
        kv = min(k_tot - 1, math.ceil(_SQRT2 * k_tot / max(d_min, 1e-6)) + 1)
        if k_tot - 1 <= 2 * rays.L:
            rays.test_whole(s0, s1, k_tot, kv)
        else:
            plan.append((s0, s1, k_tot, kv))
    if plan:
        rays.test_intervals(_dilate(rel, _REACH).reshape(-1), plan)
    blocked = np.empty(n * m, dtype=bool)
    blocked[order] = rays.blocked
    vis = (~blocked).reshape(n, m)
    out: F64Array = vis.mean(axis=1, dtype=np.float64)
    return out


#: How far (cells, per axis) the samples of an interval may lie from the cell of its
#: midpoint: the bound reads the highest cell of the 5 × 5 window.  With the default half-
#: cell steps an interval holds 8 samples (they span 3.5 cells, none is more than 1.75 from
#: the midpoint); a larger reach means fewer bounds to compute but looser ones, and 2 was the
#: fastest on the benchmark.
_REACH = 2
#: Rounds that test one interval per ray (the last one left that may block) before all the
#: rest are tested together: most blocked rays stop there.
_SINGLE_PASSES = 2


def _interval_length(step_cells: float) -> int:
    """Samples per interval: the most whose span ``(L − 1) · step`` stays below ``2 · _REACH``.

    Consecutive samples of a ray are at most ``step_cells`` apart (a bucket's ``K`` is at
    least the ray's own ``ceil(length / step)``), so every sample of an interval is less
    than ``_REACH`` from its midpoint, with 0.001 cells to spare for float32 rounding.
    """
    return 1 + max(0, math.floor((2 * _REACH - 1e-3) / step_cells))


def _split_sizes(total: int, parts: int) -> list[int]:
    """Sizes of ``np.array_split(range(total), parts)``: the first ``total % parts`` one more."""
    q, rem = divmod(total, parts)
    return [q + 1] * rem + [q] * (parts - rem)


def _dilate(a: F32Array, r: int) -> F32Array:
    """Maximum of ``a`` over the ``(2r + 1)²`` window around each cell (outside: −inf)."""
    h, w = a.shape
    pad = np.full((h, w + 2 * r), -np.inf, dtype=a.dtype)
    pad[:, r : r + w] = a
    rows = pad[:, :w].copy()
    for s in range(1, 2 * r + 1):
        np.maximum(rows, pad[:, s : s + w], out=rows)
    pad = np.full((h + 2 * r, w), -np.inf, dtype=a.dtype)
    pad[r : r + h] = rows
    out = pad[:h].copy()
    for s in range(1, 2 * r + 1):
        np.maximum(out, pad[s : s + h], out=out)
    return out


class _Scratch(threading.local):
    """Scratch arrays of :func:`visibility_scores`, kept between calls (one set per thread).

    Why: the chunked tests need a dozen arrays of up to ``chunk_samples`` elements per
    chunk.  Fresh ones each time made the C library hand memory back to the system and
    fault it in again, several hundred page faults per call — up to a third of the time
    on the development machine.  Arrays only grow (a few MB per thread for the benchmark's
    24 000 rays); a view of the requested size is handed out, so two names never share
    memory, and no call reads what an earlier one left in them.
    """

    def __init__(self) -> None:
        self.arrays: dict[str, npt.NDArray[np.generic]] = {}

    def get(self, name: str, shape: tuple[int, ...], dtype: type[np.generic]) -> npt.NDArray[Any]:
        """A scratch array ``name`` of ``shape`` (contents undefined)."""
        size = math.prod(shape)
        a = self.arrays.get(name)
        if a is None or a.size < size or a.dtype != dtype:
            a = np.empty(max(size, 1024), dtype=dtype)
            self.arrays[name] = a
        return a[:size].reshape(shape)


_SCRATCH = _Scratch()


class _Rays:
    """The rays of one :func:`visibility_scores` call, in bucket order, and their tests.

    Arrays are per ray (sorted so that a bucket is a contiguous slice): ``dx, dy`` the ray
    vector, ``vc, vr`` its start (local cell coordinates), ``dz = h_target − h_cam``,
    ``vflat`` the flat index of the viewpoint's cell, and — for rays tested by intervals —
    ``K`` (the bucket's sample count) and ``kv`` (samples up to ``kv`` may lie in the
    viewpoint's own cell); ``blocked`` collects the answer.
    """

    def __init__(
        self,
        flat_map: F32Array,
        fw: np.float32,
        dx: F32Array,
        dy: F32Array,
        vc: F32Array,
        vr: F32Array,
        dz: F32Array,
        vflat: IntArray,
        chunk_samples: int,
        interval: int,
    ) -> None:
        self.flat_map = flat_map
        self.fw = fw
        self.dx, self.dy, self.vc, self.vr, self.dz, self.vflat = dx, dy, vc, vr, dz, vflat
        self.K = np.zeros(dx.size, dtype=np.float32)
        self.kv = np.zeros(dx.size, dtype=np.float32)
        self.blocked = np.zeros(dx.size, dtype=bool)
        self.chunk = max(1, int(chunk_samples))
        self.L = interval
        self.ws = _SCRATCH

    def _cells(
        self,
        shape: tuple[int, int],
        t: F32Array,
        dx: F32Array,
        dy: F32Array,
        vc: F32Array,
        vr: F32Array,
    ) -> IntArray:
        """Flat crop index of the samples at ``t`` (broadcast to ``shape``) along the rays.

        The float32 sampling of the dense test: ``floor(t·dx + vc)``, ``floor(t·dy + vr)``.
        """
        ws = self.ws
        x = ws.get("x", shape, np.float32)
        y = ws.get("y", shape, np.float32)
        np.multiply(t, dx, out=x)
        x += vc
        np.multiply(t, dy, out=y)
        y += vr
        np.floor(x, out=x)
        np.floor(y, out=y)
        y *= self.fw
        y += x
        flat = ws.get("flat", shape, np.intp)
        np.copyto(flat, y, casting="unsafe")
        return flat

    def test_whole(self, s0: int, s1: int, k_tot: int, kv: int) -> None:
        """Test every sample of the rays ``s0:s1`` (one bucket of ``k_tot`` samples)."""
        k = np.arange(1, k_tot, dtype=np.float32)
        t = (k / np.float32(k_tot))[:, None]
        inv_t = np.float32(k_tot) / k[:, None]
        width = max(1, min(s1 - s0, self.chunk // (k_tot - 1)))
        for a in range(s0, s1, width):
            b = min(s1, a + width)
            shape = (k_tot - 1, b - a)
            flat = self._cells(shape, t, self.dx[a:b], self.dy[a:b], self.vc[a:b], self.vr[a:b])
            gg = self.ws.get("gg", flat.shape, np.float32)
            np.take(self.flat_map, flat, out=gg, mode="clip")
            own = flat[:kv] == self.vflat[a:b][None, :]
            if own.any():
                gg[:kv][own] = -np.inf
            gg *= inv_t
            self.blocked[a:b] = gg.max(axis=0) >= self.dz[a:b]

    def test_intervals(self, dil: F32Array, plan: list[tuple[int, int, int, int]]) -> None:
        """Test the buckets ``(s0, s1, K, kv)`` of ``plan`` interval by interval.

        ``dil`` is the crop's maximum over each cell's ``_REACH`` window.  Every interval is
        bounded first (:meth:`_bound`); of those that may block, each ray's last (nearest
        the target, where self-occlusion happens) is tested, ``_SINGLE_PASSES`` times, and
        then all that are left of the rays still unblocked.
        """
        ws = self.ws
        ni_max = max(-(-(k_tot - 1) // self.L) for _, _, k_tot, _ in plan)
        top = ws.get("top", (ni_max, self.blocked.size), np.float32)
        top.fill(-1.0)
        for s0, s1, k_tot, kv in plan:
            self._bound(dil, top, s0, s1, k_tot, kv)
        may = np.greater_equal(top, 0, out=ws.get("may", top.shape, np.bool_))
        cols = np.flatnonzero(may.any(axis=0))
        if cols.size == 0:
            return
        # from here on only the rays that may be blocked: (ni_max, len(cols)), compacted
        # again after each single pass (two buffers in turn: take cannot write in place);
        # not worth a copy when most rays are left
        buf = ["top_a", "top_b"]
        if 2 * cols.size < top.shape[1]:
            top = np.take(top, cols, axis=1, out=ws.get(buf[0], (ni_max, cols.size), np.float32))
        else:
            cols = np.arange(top.shape[1])
        rank = np.arange(1, ni_max + 1, dtype=np.int8 if ni_max < 127 else np.int32)[:, None]
        for last_only in [True] * _SINGLE_PASSES + [False]:
            todo = np.greater_equal(top, 0, out=ws.get("todo", top.shape, np.bool_))
            todo &= ~self.blocked[cols]
            if last_only:
                ranked = ws.get("rank", top.shape, rank.dtype.type)
                np.multiply(todo.view(np.int8), rank, out=ranked)
                best = ranked.max(axis=0)
                sel = np.flatnonzero(best)
                row = best[sel].astype(np.int64) - 1
                np.put(top, row * cols.size + sel, -1.0)  # done: top[row, sel], but faster
            else:
                flat = np.flatnonzero(todo)
                # row = flat // n exactly: (flat + ½) / n is never within rounding of an integer
                row = np.floor((flat + 0.5) / cols.size).astype(np.int64)
                sel = flat - row * cols.size
            if sel.size == 0:
                break
            pos = cols[sel]
            # first sample of the interval; the last interval is shifted back to end at K − 1
            # (it overlaps its neighbour: testing a sample twice changes nothing)
            base = np.minimum((row * self.L + 1).astype(np.float32), self.K[pos] - self.L)
            near = base <= self.kv[pos]  # may hold samples in the viewpoint's own cell
            self._test(pos[near], base[near], True)
            self._test(pos[~near], base[~near], False)
            if last_only:  # keep the rays that are still open and have intervals left
                todo = np.greater_equal(top, 0, out=ws.get("todo", top.shape, np.bool_))
                keep = np.flatnonzero(~self.blocked[cols] & todo.any(axis=0))
                cols = cols[keep]
                buf.reverse()
                top = np.take(
                    top, keep, axis=1, out=ws.get(buf[0], (ni_max, keep.size), np.float32)
                )

    def _bound(self, dil: F32Array, top: F32Array, s0: int, s1: int, k_tot: int, kv: int) -> None:
        """Bound the intervals of the rays ``s0:s1`` into ``top[:, s0:s1]``.

        Row ``i`` is interval ``i`` (samples ``L·i + 1 … L·i + L``, the last one ending at
        ``K − 1``); the value is the highest slope any of its samples can have, minus the
        target's: ``≥ 0`` means it may block.
        """
        size = s1 - s0
        self.K[s0:s1] = k_tot
        self.kv[s0:s1] = kv
        nrow = k_tot - 1
        ni = -(-nrow // self.L)
        a = np.arange(ni, dtype=np.int64) * self.L + 1
        b = np.minimum(a + self.L - 1, nrow)
        tm = ((a + b).astype(np.float32) / np.float32(2 * k_tot))[:, None]
        inv_a = (np.float32(k_tot) / a.astype(np.float32))[:, None]
        inv_b = (np.float32(k_tot) / b.astype(np.float32))[:, None]
        width = max(1, min(size, self.chunk // ni))
        for c in range(s0, s1, width):
            d = min(s1, c + width)
            sl = slice(c, d)
            flat = self._cells((ni, d - c), tm, self.dx[sl], self.dy[sl], self.vc[sl], self.vr[sl])
            g = self.ws.get("gg", flat.shape, np.float32)
            np.take(dil, flat, out=g, mode="clip")
            tp = top[:ni, sl]
            np.multiply(g, inv_a, out=tp)
            g *= inv_b
            np.maximum(tp, g, out=tp)
            tp -= self.dz[sl]

    def _test(self, pos: IntArray, base: F32Array, own_cell: bool) -> None:
        """Test intervals: the samples ``base … base + L − 1`` of rays ``pos``."""
        ws = self.ws
        off = np.arange(self.L, dtype=np.float32)[:, None]
        width = max(1, self.chunk // self.L)
        for s in range(0, pos.size, width):
            rr = pos[s : s + width]
            shape = (self.L, rr.size)
            kk = ws.get("k", shape, np.float32)
            np.add(base[s : s + width], off, out=kk)
            K = self.K.take(rr)
            t = ws.get("t", shape, np.float32)
            np.divide(kk, K, out=t)  # = k / K of the bucket, as the dense test has it
            flat = self._cells(
                shape, t, self.dx.take(rr), self.dy.take(rr), self.vc.take(rr), self.vr.take(rr)
            )
            gg = ws.get("gg", shape, np.float32)
            np.take(self.flat_map, flat, out=gg, mode="clip")
            if own_cell:
                own = ws.get("own", shape, np.bool_)
                early = ws.get("early", shape, np.bool_)
                np.equal(flat, self.vflat.take(rr), out=own)
                np.less_equal(kk, self.kv.take(rr), out=early)
                own &= early
                np.copyto(gg, np.float32(-np.inf), where=own)
            np.divide(K, kk, out=t)  # = K / k
            gg *= t
            hit = gg.max(axis=0) >= self.dz.take(rr)
            self.blocked[rr[hit]] = True


@dataclass(frozen=True)
class ViewpointChoice:
    """The chosen viewpoint ``v*`` and every candidate (for visualisation and logging).

    ``points`` ``(N, 2)`` are all ring samples; ``visibility`` their scores (NaN where
    dropped before scoring); ``kept`` which passed every filter; ``reasons`` why each was
    dropped (``""`` when kept; ``"unexplored"``, ``"not navigable"``, ``"too close"`` or
    ``"unreachable"``); ``path_costs`` the path lengths when a path cost was given (NaN where
    not queried); ``objective`` the value maximised (visibility, or visibility − λ·path).
    """

    best: XY
    best_visibility: float
    yaw: float
    best_index: int
    centre: XY
    min_distance: float
    points: F64Array
    visibility: F64Array
    kept: BoolArray
    reasons: tuple[str, ...]
    path_costs: F64Array | None
    objective: F64Array

    @property
    def n_kept(self) -> int:
        """How many candidates passed the filters."""
        return int(self.kept.sum())


class ViewpointSelector:
    """The paper's viewpoint selection (sample → filter → score → argmax) on the agent maps.

    ``camera_height`` (m) and ``vfov`` (radians, vertical field of view) define the camera;
    ``agent_radius`` keeps the agent's body off the target itself: a viewpoint within
    ``agent_radius`` (+ half a cell) of a footprint cell is "too close" even when the map
    marks it navigable (low targets such as rugs are not obstacles).  Keywords:
    ``unknown_blocks`` (see :func:`visibility_scores`), ``max_footprint_cells`` (200),
    ``tie_tolerance`` (visibilities within it count as tied, default 1e-9).
    """

    def __init__(
        self,
        config: AVVConfig,
        camera_height: float,
        vfov: float,
        agent_radius: float,
        *,
        unknown_blocks: bool = False,
        max_footprint_cells: int = 200,
        tie_tolerance: float = 1e-9,
    ) -> None:
        if not camera_height > 0.0:
            raise InputError(f"must be > 0, got {camera_height}", field="camera_height")
        if not 0.0 < vfov < math.pi:
            raise InputError(f"must be in (0, π) radians, got {vfov}", field="vfov")
        if not agent_radius >= 0.0:
            raise InputError(f"must be >= 0, got {agent_radius}", field="agent_radius")
        if max_footprint_cells < 1:
            raise InputError(f"must be >= 1, got {max_footprint_cells}", field="max_footprint")
        self.config = config
        self.camera_height = float(camera_height)
        self.vfov = float(vfov)
        self.agent_radius = float(agent_radius)
        self.unknown_blocks = bool(unknown_blocks)
        self.max_footprint_cells = int(max_footprint_cells)
        self.tie_tolerance = float(tie_tolerance)

    def select(
        self,
        maps: MapStack,
        footprint_rows: npt.ArrayLike,
        footprint_cols: npt.ArrayLike,
        top_height: float,
        agent_xy: XY,
        path_cost: PathCost | None = None,
    ) -> ViewpointChoice | None:
        """Choose ``v*`` for a candidate with footprint cells ``(rows, cols)`` on ``maps``.

        ``top_height`` is the candidate's estimated top ``h_top``; the target point on each
        footprint cell is the height map's value there clipped to
        ``[0.05, top_height]``.  ``path_cost(points)`` (optional) returns the path length
        from the agent to each point (``inf`` when unreachable); when given it is called
        once on every kept candidate, unreachable ones are dropped ("unreachable") and ties
        in visibility go to the shortest path; without it ties go to the candidate nearest
        ``agent_xy`` (Euclidean).  With ``config.motion_cost_lambda > 0`` (an extension,
        off by default) ``v*`` maximises ``visibility − λ · path length`` and ``path_cost``
        is required.  Returns None when the footprint is empty or no candidate survives.
        """
        cfg = self.config
        lam = float(cfg.motion_cost_lambda)
        if lam > 0.0 and path_cost is None:
            raise InputError("motion_cost_lambda > 0 needs a path_cost", field="path_cost")
        spec = maps.spec
        fr = np.asarray(footprint_rows, dtype=np.int64).reshape(-1)
        fc = np.asarray(footprint_cols, dtype=np.int64).reshape(-1)
        if fr.size != fc.size:
            raise InputError("footprint rows and cols differ in length", field="footprint")
        ok = spec.contains(fr, fc)
        fr, fc = fr[ok], fc[ok]
        if fr.size == 0:
            log.debug("viewpoint selection: empty footprint")
            return None
        fx, fy = spec.cell_to_world(fr, fc)
        centre = (float(np.median(fx)), float(np.median(fy)))
        pts = sample_viewpoints(centre, cfg.ring_radii, cfg.n_theta)
        n = pts.shape[0]
        d_min = min_view_distance(self.camera_height, top_height, self.vfov)

        # -- filters (first failing reason wins) ---------------------------------------
        reasons = np.full(n, "", dtype=object)
        vr, vc = spec.world_to_cell(pts[:, 0], pts[:, 1])
        inside = spec.contains(vr, vc)
        rr, cc = np.where(inside, vr, 0), np.where(inside, vc, 0)
        explored = inside & maps[EXPLORED][rr, cc]
        navigable = maps[NAVIGABLE][rr, cc]
        dist_c = np.hypot(pts[:, 0] - centre[0], pts[:, 1] - centre[1])
        sub_r, sub_c = subsample_footprint(fr, fc, 4 * self.max_footprint_cells)
        near_fp = near_cells(pts, spec, sub_r, sub_c, self.agent_radius + spec.resolution / 2)
        too_close = (dist_c < d_min - 1e-9) | near_fp
        reasons[~explored] = REASON_UNEXPLORED
        reasons[explored & ~navigable] = REASON_NOT_NAVIGABLE
        reasons[explored & navigable & too_close] = REASON_TOO_CLOSE
        kept = reasons == ""

        # -- visibility of the kept candidates -----------------------------------------
        visibility = np.full(n, np.nan, dtype=np.float64)
        if kept.any():
            heights = np.asarray(maps[HEIGHT][fr, fc], dtype=np.float64)
            target = np.clip(heights, MIN_TARGET_HEIGHT, max(MIN_TARGET_HEIGHT, top_height))
            # the full footprint goes in: all of it is transparent, a subsample is scored
            visibility[kept] = visibility_scores(
                (spec, maps[HEIGHT], maps[HEIGHT_KNOWN]),
                pts[kept],
                fr,
                fc,
                self.camera_height,
                target,
                unknown_blocks=self.unknown_blocks,
                max_footprint_cells=self.max_footprint_cells,
            )

        # -- path costs -----------------------------------------------------------------
        costs: F64Array | None = None
        if path_cost is not None and kept.any():
            costs = np.full(n, np.nan, dtype=np.float64)
            kidx = np.flatnonzero(kept)
            got = np.asarray(
                path_cost([(float(pts[i, 0]), float(pts[i, 1])) for i in kidx]),
                dtype=np.float64,
            ).reshape(-1)
            if got.size != kidx.size:
                raise InputError(
                    f"path_cost returned {got.size} values for {kidx.size} points",
                    field="path_cost",
                )
            costs[kidx] = got
            bad = kidx[~np.isfinite(got)]
            reasons[bad] = REASON_UNREACHABLE
            kept[bad] = False

        objective = np.full(n, -np.inf, dtype=np.float64)
        if not kept.any():
            log.debug("viewpoint selection: no candidate of %d survives the filters", n)
            return None
        if lam > 0.0:
            assert costs is not None
            objective[kept] = visibility[kept] - lam * costs[kept]
        else:
            objective[kept] = visibility[kept]
        top = float(objective[kept].max())
        ties = np.flatnonzero(kept & (objective >= top - self.tie_tolerance))
        if costs is not None:
            tie_key = costs[ties]
        else:
            tie_key = np.hypot(pts[ties, 0] - agent_xy[0], pts[ties, 1] - agent_xy[1])
        best = int(ties[int(np.argmin(tie_key))])
        bx, by = float(pts[best, 0]), float(pts[best, 1])
        yaw = math.atan2(centre[1] - by, centre[0] - bx)
        log.debug(
            "viewpoint selection: %d/%d kept, v*=(%.2f, %.2f) vis=%.2f",
            int(kept.sum()),
            n,
            bx,
            by,
            visibility[best],
        )
        return ViewpointChoice(
            best=(bx, by),
            best_visibility=float(visibility[best]),
            yaw=yaw,
            best_index=best,
            centre=centre,
            min_distance=d_min,
            points=pts,
            visibility=visibility,
            kept=kept,
            reasons=tuple(str(r) for r in reasons),
            path_costs=costs,
            objective=objective,
        )
