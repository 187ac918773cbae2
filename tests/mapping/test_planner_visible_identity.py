"""``Planner._visible`` (line-of-sight test of the shortcutting) equals its previous version.

The speed-up (cached ``linspace`` samples, end-sample bounds, the finiteness test folded into
the mean) must not change a single plan: benchmark records are compared record for record.
The previous implementation is kept here as the reference; every call the planner makes on
the benchmark's house maps (cold and half-explored plans) is checked against it, and whole
plans with the reference patched in are compared with today's.
"""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest

from sapnav_bt.core.config import PlannerConfig
from sapnav_bt.core.errors import PlanningError
from sapnav_bt.core.grid import GridSpec
from sapnav_bt.mapping import planner as planner_mod
from sapnav_bt.mapping.planner import Planner

ROOT = Path(__file__).resolve().parents[2]


def _bench() -> object:
    spec = importlib.util.spec_from_file_location(
        "bench_planner", ROOT / "benchmarks" / "bench_planner.py"
    )
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def reference_visible(
    self: Planner, fld: object, spec: GridSpec, pts: np.ndarray, cum: np.ndarray, i: int, j: int
) -> bool:
    """``Planner._visible`` before the speed-up (verbatim)."""
    if j == i + 1:
        return True
    (x0, y0), (x1, y1) = pts[i], pts[j]
    length = math.hypot(x1 - x0, y1 - y0)
    res = spec.resolution
    k = max(math.ceil(length / (0.5 * res)), 1) + 1
    t = np.linspace(0.0, 1.0, k)
    xs = x0 + t * (x1 - x0)
    ys = y0 + t * (y1 - y0)
    cols = np.floor((xs - spec.origin_x) / res).astype(np.int64) - fld.c0  # type: ignore[attr-defined]
    rows = np.floor((ys - spec.origin_y) / res).astype(np.int64) - fld.r0  # type: ignore[attr-defined]
    h, w = fld.slowness.shape  # type: ignore[attr-defined]
    if rows.min() < 0 or cols.min() < 0 or rows.max() >= h or cols.max() >= w:
        return False
    slow = fld.slowness[rows, cols]  # type: ignore[attr-defined]
    if not np.isfinite(slow).all():
        return False
    diag = (rows[1:] != rows[:-1]) & (cols[1:] != cols[:-1])
    if diag.any():
        side_a = fld.slowness[rows[1:][diag], cols[:-1][diag]]  # type: ignore[attr-defined]
        side_b = fld.slowness[rows[:-1][diag], cols[1:][diag]]  # type: ignore[attr-defined]
        if not (np.isfinite(side_a).all() and np.isfinite(side_b).all()):
            return False
    seg_cost = length * float(slow.mean())
    return bool(seg_cost <= float(cum[j] - cum[i]) * (1.0 + 1e-3) + 1e-9)


def _plans(monkeypatch: pytest.MonkeyPatch | None, check_calls: bool) -> list[object]:
    b = _bench()
    spec, obstacle = b.house_grid(3)  # type: ignore[attr-defined]
    full = np.ones(spec.shape, dtype=bool)
    half = np.zeros(spec.shape, dtype=bool)
    half[:, : spec.cols // 2] = True
    rng = np.random.default_rng(5)
    calls = [0]
    if check_calls:
        new = Planner._visible

        def both(self: Planner, *args: object) -> bool:
            got = new(self, *args)  # type: ignore[arg-type]
            assert got == reference_visible(self, *args)  # type: ignore[arg-type]
            calls[0] += 1
            return got

        assert monkeypatch is not None
        monkeypatch.setattr(Planner, "_visible", both)
    elif monkeypatch is not None:
        monkeypatch.setattr(Planner, "_visible", reference_visible)
    out: list[object] = []
    for exp in (full, half):
        nav = b.navigable_of(spec, obstacle, exp)  # type: ignore[attr-defined]
        planner = Planner(PlannerConfig(), b.RADIUS)  # type: ignore[attr-defined]
        starts = b.random_cells(nav, spec, 12, rng)  # type: ignore[attr-defined]
        goals = b.random_cells(b.navigable_of(spec, obstacle, full), spec, 12, rng)  # type: ignore[attr-defined]
        for k, (s, g) in enumerate(zip(starts, goals, strict=True)):
            try:
                out.append(planner.plan(spec, nav, exp, obstacle, s, g, map_version=k))
            except PlanningError as exc:
                out.append(str(exc))
    if check_calls:
        assert calls[0] > 100
    return out


def test_every_visibility_call_matches_the_reference(monkeypatch: pytest.MonkeyPatch) -> None:
    _plans(monkeypatch, check_calls=True)


def test_plans_match_the_reference_planner(monkeypatch: pytest.MonkeyPatch) -> None:
    now = _plans(None, check_calls=False)
    with monkeypatch.context() as m:
        before = _plans(m, check_calls=False)
    assert now == before


def test_unit_samples_are_linspace() -> None:
    for k in (2, 3, 7, 100, 401, 1999):
        assert planner_mod._unit_samples(k).tobytes() == np.linspace(0.0, 1.0, k).tobytes()
