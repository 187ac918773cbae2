"""GridSpec conversions are consistent and growth keeps the lattice."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from sapnav_bt.core import GridSpec, InputError

coords = st.floats(min_value=-50, max_value=50, allow_nan=False)


@settings(max_examples=200, deadline=None)
@given(coords, coords)
def test_world_to_cell_and_back_lands_in_the_same_cell(x: float, y: float) -> None:
    g = GridSpec(resolution=0.05, origin_x=-60, origin_y=-60, rows=2400, cols=2400)
    r, c = g.world_to_cell(x, y)
    cx, cy = g.cell_to_world(r, c)
    assert abs(cx - x) <= 0.025 + 1e-9 and abs(cy - y) <= 0.025 + 1e-9
    assert g.cell_of(x, y) == (int(r), int(c))


def test_rows_follow_y_and_cols_follow_x() -> None:
    g = GridSpec(resolution=0.5, origin_x=0, origin_y=0, rows=4, cols=6)
    assert g.cell_of(2.6, 0.1) == (0, 5)
    assert g.cell_of(0.1, 1.6) == (3, 0)
    assert g.shape == (4, 6)
    assert g.extent == (0, 0, 3.0, 2.0)
    assert g.contains_world(2.9, 1.9) and not g.contains_world(3.1, 0)


def test_grow_keeps_lattice_and_offset() -> None:
    g = GridSpec(resolution=0.05, origin_x=0, origin_y=0, rows=20, cols=20)
    assert g.grown_to_include(0.1, 0.1, 0.9, 0.9) is g
    big = g.grown_to_include(-1.0, -0.5, 2.0, 1.0)
    assert big.extent[0] <= -1.0 and big.extent[1] <= -0.5
    assert big.extent[2] >= 2.0 and big.extent[3] >= 1.0
    dr, dc = g.offset_in(big)
    assert (dr, dc) == (10, 20)
    arr = np.zeros(big.shape)
    arr[dr : dr + g.rows, dc : dc + g.cols] = 1
    x, y = g.cell_to_world(np.array([0]), np.array([0]))
    r, c = big.world_to_cell(x, y)
    assert arr[r[0], c[0]] == 1 and (r[0], c[0]) == (dr, dc)


def test_covering_and_errors() -> None:
    g = GridSpec.covering(-1.02, 0.0, 1.0, 2.0, 0.05)
    assert g.extent[0] <= -1.02 and g.extent[2] >= 1.0
    with pytest.raises(InputError):
        GridSpec.covering(1, 1, 0, 2)
    with pytest.raises(ValueError):
        GridSpec(resolution=0, rows=1, cols=1)
