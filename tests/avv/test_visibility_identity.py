"""``visibility_scores`` (bounded intervals, early exit) equals the dense test it replaced.

The speed-up must not change one score or one choice of ``v*``: the published benchmark
records are only valid while the agent behaves the same.  The previous implementation (every
sample of every ray tested, as of commit 3444758) is kept here verbatim as the reference and
compared bit for bit: on generated height maps (boxes of random heights, some above the
camera, unknown patches, cells of infinite height, viewpoints inside obstacles and on cell
edges, short and long rays, small and subsampled footprints, both readings of unknown cells,
other step sizes, bucket counts and chunk sizes), on the benchmark houses' targets, and
through ``ViewpointSelector.select`` with the reference (and the brute-force "too close"
filter) patched in.  The exactness argument is in ``visibility_scores``' docstring.
"""

from __future__ import annotations

import importlib.util
import math
import threading
from pathlib import Path
from types import ModuleType

import numpy as np
import numpy.typing as npt
import pytest

from sapnav_bt.avv import viewpoints as vp_mod
from sapnav_bt.avv.viewpoints import (
    HEIGHT,
    HEIGHT_KNOWN,
    ViewpointChoice,
    ViewpointSelector,
    near_cells,
    sample_viewpoints,
    subsample_footprint,
    vertical_fov,
    visibility_scores,
)
from sapnav_bt.core.config import AVVConfig
from sapnav_bt.core.errors import InputError
from sapnav_bt.core.grid import GridSpec
from sapnav_bt.mapping.grid_maps import MapStack

ROOT = Path(__file__).resolve().parents[2]
F64Array = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]
HeightLayers = tuple[GridSpec, npt.NDArray[np.floating], BoolArray]
_SQRT2 = math.sqrt(2.0)
H_CAM = 0.88


# -- the reference: the dense test before the speed-up -------------------------------------------
def _ref_subsample_index(r: IntArray, c: IntArray, max_cells: int) -> IntArray:
    """Indices of :func:`subsample_footprint`'s cells (all of them when few enough)."""
    if r.size <= max_cells:
        return np.arange(r.size, dtype=np.int64)
    order = np.lexsort((c, r))
    out: IntArray = order[np.linspace(0, r.size - 1, max_cells).round().astype(np.int64)]
    return out


def _ref_layers_of(maps: MapStack | HeightLayers) -> HeightLayers:
    if isinstance(maps, MapStack):
        return maps.spec, maps[HEIGHT], maps[HEIGHT_KNOWN]
    spec, height, known = maps
    return spec, height, known


def reference_visibility_scores(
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
    """``visibility_scores`` before the bounded evaluation (verbatim but for names)."""
    spec, height, known = _ref_layers_of(maps)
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
        pick = _ref_subsample_index(fr, fc, max_footprint_cells)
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


def reference_too_close(
    points: npt.NDArray[np.float64], spec: GridSpec, rows: IntArray, cols: IntArray, radius: float
) -> BoolArray:
    """The filter ``near_cells`` replaced: every (point, cell) distance, then the minimum."""
    sx, sy = spec.cell_to_world(rows, cols)
    d = np.hypot(points[:, 0, None] - sx[None, :], points[:, 1, None] - sy[None, :])
    out: BoolArray = d.min(1) < radius
    return out


# -- generated maps ------------------------------------------------------------------------------
def _random_case(rng: np.random.Generator) -> tuple[HeightLayers, dict[str, object]]:
    res = float(rng.choice([0.05, 0.05, 0.1]))
    rows, cols = (int(v) for v in rng.integers(60, 200, 2))
    spec = GridSpec(
        resolution=res,
        origin_x=float(rng.uniform(-3, 3)),
        origin_y=float(rng.uniform(-3, 3)),
        rows=rows,
        cols=cols,
    )
    height = np.zeros(spec.shape, dtype=np.float32)
    known = np.ones(spec.shape, dtype=bool)
    for _ in range(int(rng.integers(0, 40))):
        r0, c0 = int(rng.integers(0, rows)), int(rng.integers(0, cols))
        h, w = (int(v) for v in rng.integers(1, 25, 2))
        height[r0 : r0 + h, c0 : c0 + w] = rng.choice(
            [rng.uniform(0.02, 0.3), rng.uniform(0.3, 0.9), rng.uniform(0.85, 2.5)]
        )
    for _ in range(int(rng.integers(0, 4))):  # unknown patches (their height is not read)
        r0, c0 = int(rng.integers(0, rows)), int(rng.integers(0, cols))
        known[r0 : r0 + int(rng.integers(2, 30)), c0 : c0 + int(rng.integers(2, 30))] = False
        height[~known] = float(rng.uniform(0, 3))
    if rng.random() < 0.2:
        height[int(rng.integers(0, rows)), int(rng.integers(0, cols))] = np.inf
    # the footprint: a box (rows × cols of cells), sometimes larger than 200 cells
    fh, fw = (int(v) for v in rng.integers(1, 40 if rng.random() < 0.3 else 12, 2))
    fr0, fc0 = int(rng.integers(5, rows - fh - 5)), int(rng.integers(5, cols - fw - 5))
    rr, cc = np.mgrid[fr0 : fr0 + fh, fc0 : fc0 + fw]
    fr, fc = rr.ravel().astype(np.int64), cc.ravel().astype(np.int64)
    top = float(rng.choice([rng.uniform(0.1, 0.8), rng.uniform(0.9, 2.2)]))
    height[fr, fc] = rng.uniform(0.05, top, fr.size).astype(np.float32)
    th = np.clip(height[fr, fc].astype(np.float64), 0.05, top)
    cx, cy = spec.cell_to_world(fr, fc)
    centre = (float(np.median(cx)), float(np.median(cy)))
    vps = [sample_viewpoints(centre, AVVConfig().ring_radii, int(rng.choice([8, 24])))]
    # viewpoints anywhere (inside obstacles, off the grid), near the footprint (short rays),
    # and exactly on cell corners
    lo = np.array([spec.origin_x, spec.origin_y])
    hi = lo + np.array([cols, rows]) * res
    vps.append(rng.uniform(lo - 0.5, hi + 0.5, (int(rng.integers(1, 20)), 2)))
    vps.append(np.array(centre) + rng.uniform(-0.4, 0.4, (int(rng.integers(1, 8)), 2)))
    corner = lo + res * rng.integers(0, min(rows, cols), (3, 2)).astype(np.float64)
    vps.append(corner)
    kw: dict[str, object] = {
        "viewpoints": np.concatenate(vps),
        "footprint_rows": fr,
        "footprint_cols": fc,
        "target_heights": th,
        "unknown_blocks": bool(rng.random() < 0.3),
        "step_cells": float(rng.choice([0.5, 0.5, 0.5, 0.25, 1.0])),
        "max_footprint_cells": int(rng.choice([200, 200, 50])),
        "n_buckets": int(rng.choice([8, 8, 1, 3, 16])),
        "chunk_samples": int(rng.choice([1 << 15, 1 << 15, 700])),
    }
    return (spec, height, known), kw


def test_generated_maps_score_exactly_as_the_dense_reference() -> None:
    rng = np.random.default_rng(2026)
    blocked_and_open = [0, 0]
    for _ in range(160):
        layers, kw = _random_case(rng)
        ref = reference_visibility_scores(layers, h_cam=H_CAM, **kw)  # type: ignore[arg-type]
        got = visibility_scores(layers, h_cam=H_CAM, **kw)  # type: ignore[arg-type]
        np.testing.assert_array_equal(got, ref)
        blocked_and_open[0] += int((ref < 1.0).sum())
        blocked_and_open[1] += int((ref > 0.0).sum())
    # the cases exercise both answers, not just open floor or solid walls
    assert min(blocked_and_open) > 500


def test_threads_keep_their_own_scratch_arrays() -> None:
    rng = np.random.default_rng(7)
    cases = [_random_case(rng) for _ in range(6)]
    refs = [reference_visibility_scores(la, h_cam=H_CAM, **kw) for la, kw in cases]  # type: ignore[arg-type]
    results: dict[int, list[F64Array]] = {}

    def work(i: int) -> None:
        order = cases[i % 2 :: 1] + cases[: i % 2]
        results[i] = [visibility_scores(la, h_cam=H_CAM, **kw) for la, kw in order]  # type: ignore[arg-type]

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for i, got in results.items():
        order = refs[i % 2 :: 1] + refs[: i % 2]
        for g, r in zip(got, order, strict=True):
            np.testing.assert_array_equal(g, r)


def test_invalid_inputs_are_refused() -> None:
    rng = np.random.default_rng(1)
    (spec, height, known), kw = _random_case(rng)
    bad = height.copy()
    fr = kw["footprint_rows"]
    assert isinstance(fr, np.ndarray)
    bad[int(fr[0]) + 1, :] = np.nan  # a NaN somewhere in the crop
    with pytest.raises(InputError):
        visibility_scores((spec, bad, known), h_cam=H_CAM, **kw)  # type: ignore[arg-type]
    th = np.asarray(kw["target_heights"], dtype=np.float64).copy()
    th[0] = np.inf
    with pytest.raises(InputError):
        visibility_scores((spec, height, known), h_cam=H_CAM, **{**kw, "target_heights": th})  # type: ignore[arg-type]
    with pytest.raises(InputError):
        visibility_scores((spec, height, known), h_cam=math.nan, **kw)  # type: ignore[arg-type]


def test_near_cells_equals_the_brute_force_filter() -> None:
    rng = np.random.default_rng(11)
    n_close = 0
    for _ in range(400):
        res = float(rng.choice([0.05, 0.1, 0.025]))
        spec = GridSpec(
            resolution=res,
            origin_x=float(rng.uniform(-5, 5)),
            origin_y=float(rng.uniform(-5, 5)),
            rows=200,
            cols=200,
        )
        k = int(rng.integers(1, 300))
        r, c = rng.integers(50, 150, k), rng.integers(50, 150, k)
        cx, cy = spec.cell_to_world(r, c)
        radius = float(rng.uniform(0.01, 0.4))
        n = int(rng.integers(1, 200))
        at = rng.integers(0, k, n)
        ang = rng.uniform(0, 2 * np.pi, n)
        d = np.where(rng.random(n) < 0.3, radius, rng.uniform(0, 2 * radius, n))  # on the edge too
        pts = np.stack([cx[at] + d * np.cos(ang), cy[at] + d * np.sin(ang)], axis=1)
        pts[rng.random(n) < 0.1] = rng.uniform(-20, 20, 2)  # far away / off the grid
        ref = reference_too_close(pts, spec, r, c, radius)
        np.testing.assert_array_equal(near_cells(pts, spec, r, c, radius), ref)
        n_close += int(ref.sum())
    assert n_close > 1000
    assert not near_cells(np.zeros((0, 2)), spec, r, c, 0.2).size


# -- the benchmark houses --------------------------------------------------------------------------
def _bench() -> ModuleType:
    spec = importlib.util.spec_from_file_location(
        "bench_viewpoints", ROOT / "benchmarks" / "bench_viewpoints.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def houses() -> list[tuple[MapStack, list[tuple[IntArray, IntArray, float]]]]:
    b = _bench()
    return [b.house_maps(seed) for seed in (0, 1)]


def _same(a: ViewpointChoice | None, b: ViewpointChoice | None) -> None:
    assert (a is None) == (b is None)
    if a is None or b is None:
        return
    for f in ("best", "best_visibility", "yaw", "best_index", "centre", "min_distance", "reasons"):
        assert getattr(a, f) == getattr(b, f), f
    for f in ("points", "visibility", "kept", "objective"):
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f), err_msg=f)


def test_benchmark_targets_score_and_select_exactly_as_before(
    houses: list[tuple[MapStack, list[tuple[IntArray, IntArray, float]]]],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    cfg = AVVConfig()
    vfov = vertical_fov(math.radians(79.0), 640, 480)
    sel = ViewpointSelector(cfg, H_CAM, vfov, 0.18)
    rng = np.random.default_rng(3)
    calls: list[tuple[MapStack, IntArray, IntArray, float, tuple[float, float]]] = []
    n_targets = 0
    for maps, targets in houses:
        for fr, fc, top in targets[:8]:
            n_targets += 1
            sr, sc = subsample_footprint(fr, fc, 200)
            fx, fy = maps.spec.cell_to_world(fr, fc)
            pts = sample_viewpoints(
                (float(np.median(fx)), float(np.median(fy))), cfg.ring_radii, 24
            )
            th = np.clip(maps[HEIGHT][sr, sc].astype(np.float64), 0.05, top)
            layers = (maps.spec, maps[HEIGHT], maps[HEIGHT_KNOWN])
            np.testing.assert_array_equal(
                visibility_scores(layers, pts, sr, sc, H_CAM, th),
                reference_visibility_scores(layers, pts, sr, sc, H_CAM, th),
            )
            for _ in range(2):
                agent = (float(rng.uniform(-5, 5)), float(rng.uniform(-5, 5)))
                calls.append((maps, fr, fc, top * float(rng.uniform(0.5, 1.0)), agent))
    assert n_targets >= 10
    new = [sel.select(m, fr, fc, top, agent) for m, fr, fc, top, agent in calls]
    monkeypatch.setattr(vp_mod, "visibility_scores", reference_visibility_scores)
    monkeypatch.setattr(vp_mod, "near_cells", reference_too_close)
    old = [sel.select(m, fr, fc, top, agent) for m, fr, fc, top, agent in calls]
    for a, b in zip(new, old, strict=True):
        _same(a, b)
    assert sum(c is not None and c.best_visibility > 0 for c in new) >= len(calls) // 2
