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
from collections.abc import Callable, Sequence
from dataclasses import dataclass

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
    (0 for an empty footprint).

    The paper's ``vis(v, f)``: a ray from ``(v, h_cam)`` to ``(centre of f, h_target(f))`` is
    sampled at ``≤ step_cells`` cell steps; ``f`` is visible when every *intermediate* sample
    lies strictly above the height map.  Samples in any footprint cell (the object does not
    occlude itself) or in the viewpoint's own cell are not tested.  Cells of unknown height
    (``height_known`` False, or off the grid) never block by default — the height map is
    built from what was seen, and an unseen cell is as likely free as not; pass
    ``unknown_blocks=True`` for the pessimistic reading.

    All ``N × M`` rays are tested in one vectorised computation: rays are grouped into
    ``n_buckets`` length classes, each with a fixed sample count ``K`` (its longest ray at
    ``step_cells``; shorter rays get proportionally finer steps instead of padding), heights
    are gathered with fancy indexing on a crop of the map around the rays, and the test is
    done in slope form ``max_k (h_k − h_cam) / t_k ≥ h_target − h_cam`` (one reduction per
    ray).  Work is processed in chunks of about ``chunk_samples`` samples so intermediate
    arrays stay in cache.  Footprints over ``max_footprint_cells`` are subsampled
    deterministically (:func:`subsample_footprint`).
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
    # The object never occludes itself: every (full) footprint cell is transparent.
    in_crop = (all_r >= r0) & (all_r < r1) & (all_c >= c0) & (all_c < c1)
    rel[all_r[in_crop] - r0, all_c[in_crop] - c0] = -np.inf
    flat_map = rel.reshape(-1)

    # Rays, local coordinates, flattened viewpoint-major: ray index = i * M + j.
    lvc = (vcol - c0).astype(np.float32)
    lvr = (vrow - r0).astype(np.float32)
    dx = ((fcol - c0)[None, :] - lvc[:, None].astype(np.float64)).astype(np.float32)
    dy = ((frow - r0)[None, :] - lvr[:, None].astype(np.float64)).astype(np.float32)
    dist = np.hypot(dx, dy).reshape(-1)
    dz = np.broadcast_to((th - h_cam).astype(np.float32)[None, :], (n, m)).reshape(-1)
    dx = dx.reshape(-1)
    dy = dy.reshape(-1)
    ray_vc = np.repeat(lvc, m)
    ray_vr = np.repeat(lvr, m)
    vflat = (np.floor(lvr).astype(np.int64) * ww + np.floor(lvc).astype(np.int64)).repeat(m)
    n_samples = np.maximum(np.ceil(dist / step_cells).astype(np.int64), 1)

    blocked = np.zeros(n * m, dtype=bool)
    # a stable sort has one answer; on 16-bit keys numpy's is a radix sort (several times
    # faster than on int64 for these 24 000 rays)
    keys = n_samples.astype(np.int16) if int(n_samples.max()) < (1 << 15) else n_samples
    order = np.argsort(keys, kind="stable")
    fw = np.float32(ww)
    for bucket in np.array_split(order, max(1, min(n_buckets, order.size))):
        if bucket.size == 0:
            continue
        k_tot = int(n_samples[bucket[-1]])
        if k_tot <= 1:
            continue  # rays inside one step have no intermediate samples
        k = np.arange(1, k_tot, dtype=np.float32)
        t = (k / np.float32(k_tot))[:, None]  # (K-1, 1): samples along axis 0
        inv_t = np.float32(k_tot) / k[:, None]
        d_min = float(dist[bucket[0]])
        # samples that can still lie in the viewpoint's cell: t · d < √2 cells
        kv = min(k_tot - 1, math.ceil(_SQRT2 * k_tot / max(d_min, 1e-6)) + 1)
        width = max(1, min(bucket.size, chunk_samples // (k_tot - 1)))
        xs = np.empty((k_tot - 1, width), dtype=np.float32)
        ys = np.empty_like(xs)
        g = np.empty_like(xs)
        for s in range(0, bucket.size, width):
            idx = bucket[s : s + width]
            w = idx.size
            x, y, gg = xs[:, :w], ys[:, :w], g[:, :w]
            # (K-1, w) layout: every operation below is a row-wise SIMD loop
            np.multiply(t, dx[idx][None, :], out=x)
            x += ray_vc[idx][None, :]
            np.multiply(t, dy[idx][None, :], out=y)
            y += ray_vr[idx][None, :]
            np.floor(x, out=x)
            np.floor(y, out=y)
            y *= fw
            y += x
            flat = y.astype(np.intp)
            np.take(flat_map, flat, out=gg, mode="clip")
            own = flat[:kv] == vflat[idx][None, :]
            if own.any():
                gg[:kv][own] = -np.inf
            gg *= inv_t
            blocked[idx] = gg.max(axis=0) >= dz[idx]
    vis = (~blocked).reshape(n, m)
    out: F64Array = vis.mean(axis=1, dtype=np.float64)
    return out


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
        sx, sy = spec.cell_to_world(sub_r, sub_c)
        near_fp = np.hypot(pts[:, 0, None] - sx[None, :], pts[:, 1, None] - sy[None, :]).min(1)
        too_close = (dist_c < d_min - 1e-9) | (near_fp < self.agent_radius + spec.resolution / 2)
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
