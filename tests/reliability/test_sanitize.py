"""Run-time observation sanitisation (sapnav_bt/core/sanitize.py) and its habitat hook.

Proves: NaN / inf / negative depth become 0 with counts logged, a pose jump is warned about,
the inputs are not modified, and what cannot be repaired (wrong dtype, shape, empty image,
non-Pose) still raises ObservationError naming the field; hypothesis checks that any array
of any dtype / shape gives either a valid Observation or an ObservationError.
"""

from __future__ import annotations

import logging
from typing import Any

import _tally  # tests/_tally.py, loaded by the root conftest
import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from sapnav_bt.core.errors import ObservationError
from sapnav_bt.core.sanitize import SanitizeReport, sanitize_observation
from sapnav_bt.core.types import Intrinsics, Observation, Pose
from sapnav_bt.envs.habitat import ObservationConverter

H, W = 6, 8
P0 = Pose(x=0.0, y=0.0)


def _rgb() -> np.ndarray:
    return np.zeros((H, W, 3), np.uint8)


def test_nan_inf_negative_depth_become_zero(caplog: pytest.LogCaptureFixture) -> None:
    depth = np.full((H, W), 2.0, np.float32)
    depth[0, 0] = np.nan
    depth[0, 1] = np.inf
    depth[0, 2] = -np.inf
    depth[1, :3] = -0.5
    before = depth.copy()
    caplog.set_level(logging.INFO, logger="sapnav_bt.core.sanitize")
    rgb, out, rep = sanitize_observation(_rgb(), depth, P0)
    assert rep == SanitizeReport(nan_depth=1, inf_depth=2, negative_depth=3)
    assert rep.depth_fixed == 6 and not rep.clean and "1 NaN, 2 inf, 3 negative" in rep.describe()
    assert out.dtype == np.float32 and np.isfinite(out).all() and float(out.min()) == 0.0
    assert int((out == 0).sum()) == 6 and float(out[2, 2]) == 2.0
    np.testing.assert_array_equal(depth, before)  # input untouched
    assert "1 NaN, 2 inf, 3 negative" in caplog.text
    Observation(rgb=rgb, depth=out, pose=P0)  # now valid


def test_clean_frame_passes_through() -> None:
    depth = np.ones((H, W), np.float32)
    rgb = _rgb()
    r, d, rep = sanitize_observation(rgb, depth, P0, Pose(x=0.25, y=0.0), 1.0)
    assert r is rgb and d is depth and rep.clean and rep.describe() == "clean"


def test_pose_jump_is_warned_and_kept(caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.WARNING)
    _, _, rep = sanitize_observation(
        _rgb(), np.ones((H, W), np.float32), Pose(x=3.0, y=4.0), P0, max_jump_m=1.0
    )
    assert rep.pose_jump_m == pytest.approx(5.0)
    assert any(
        r.levelno == logging.WARNING and "pose jumped 5.00 m" in r.getMessage()
        for r in caplog.records
    )


@pytest.mark.parametrize(
    ("rgb", "depth", "pose", "field"),
    [
        (np.zeros((0, 0, 3), np.uint8), np.zeros((0, 0), np.float32), P0, "depth"),  # empty
        (np.zeros((H, W, 3), np.float32), np.ones((H, W), np.float32), P0, "rgb"),
        (np.zeros((H, W), np.uint8), np.ones((H, W), np.float32), P0, "rgb"),
        ([[0]], np.ones((H, W), np.float32), P0, "rgb"),
        (np.zeros((H, W, 3), np.uint8), np.ones((H, W), np.float64), P0, "depth"),
        (np.zeros((H, W, 3), np.uint8), np.full((H, W), np.nan, np.float64), P0, "depth"),
        (np.zeros((H, W, 3), np.uint8), np.ones((H, W, 1), np.float32), P0, "depth"),
        (np.zeros((H, W, 3), np.uint8), np.ones((H, W + 1), np.float32), P0, "depth"),
        (np.zeros((H, W, 3), np.uint8), None, P0, "depth"),
        (np.zeros((H, W, 3), np.uint8), np.ones((H, W), np.float32), (0.0, 0.0), "pose"),
    ],
)
def test_unrepairable_frames_raise_naming_the_field(
    rgb: Any, depth: Any, pose: Any, field: str
) -> None:
    with pytest.raises(ObservationError) as err:
        sanitize_observation(rgb, depth, pose)
    assert err.value.field == field


def test_bad_max_jump_is_a_value_error() -> None:
    with pytest.raises(ValueError, match="max_jump_m"):
        sanitize_observation(_rgb(), np.ones((H, W), np.float32), P0, None, 0.0)


def test_habitat_converter_sanitises_when_asked(caplog: pytest.LogCaptureFixture) -> None:
    caplog.set_level(logging.INFO)
    conv = ObservationConverter(Intrinsics(width=W, height=H), True, sanitize=True)
    d = np.full((H, W, 1), 0.5, np.float32)
    d[1, 1, 0] = np.nan
    obs = conv.convert({"rgb": _rgb(), "depth": d}, 3, Pose(x=2.0, y=0.0), P0)
    assert float(obs.depth[1, 1]) == 0.0 and np.isfinite(obs.depth).all()
    assert "pose jumped 2.00 m" in caplog.text and "1 NaN" in caplog.text
    strict = ObservationConverter(Intrinsics(width=W, height=H), True)
    with pytest.raises(ObservationError):
        strict.convert({"rgb": _rgb(), "depth": d}, 3, P0)


_DTYPES = st.sampled_from(
    [np.uint8, np.int16, np.int64, np.float16, np.float32, np.float64, np.bool_, np.complex64]
)
_SHAPES = hnp.array_shapes(min_dims=0, max_dims=4, min_side=0, max_side=5)
_FLOATS = st.floats(allow_nan=True, allow_infinity=True, width=32)


def _arrays(dtype: Any) -> st.SearchStrategy[np.ndarray]:
    kind, size = np.dtype(dtype).kind, np.dtype(dtype).itemsize
    # floats drawn at the array's own width (float16 cannot hold every float32)
    elements = (
        st.floats(allow_nan=True, allow_infinity=True, width=8 * size) if kind == "f" else None
    )
    return hnp.arrays(dtype, _SHAPES, elements=elements)


@settings(max_examples=100, deadline=None, suppress_health_check=list(HealthCheck))
@given(
    rgb=_DTYPES.flatmap(_arrays),
    depth=st.one_of(
        _DTYPES.flatmap(_arrays),
        st.tuples(st.integers(1, 5), st.integers(1, 5)).flatmap(
            lambda s: hnp.arrays(np.float32, s, elements=_FLOATS)
        ),
    ),
    jump=st.floats(0.0, 20.0),
)
def test_fuzz_sanitize_raises_only_observation_error(
    rgb: np.ndarray, depth: np.ndarray, jump: float
) -> None:
    _tally.add("bad input", "sensor frames")
    try:
        r, d, rep = sanitize_observation(rgb, depth, Pose(x=jump, y=0.0), P0, 1.0)
    except ObservationError as exc:
        assert exc.field in ("rgb", "depth")
        return
    obs = Observation(rgb=r, depth=d, pose=P0)  # whatever passes builds a valid Observation
    assert np.isfinite(obs.depth).all() and float(obs.depth.min()) >= 0.0
    assert (rep.pose_jump_m is not None) == (jump > 1.0)


@settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
@given(
    shape=st.tuples(st.integers(1, 6), st.integers(1, 6)),
    data=st.data(),
)
def test_fuzz_sanitize_matching_frames_always_succeed(shape: tuple[int, int], data: Any) -> None:
    _tally.add("bad input", "sensor frames")
    depth = data.draw(hnp.arrays(np.float32, shape, elements=_FLOATS))
    rgb = np.zeros((*shape, 3), np.uint8)
    _, d, rep = sanitize_observation(rgb, depth, P0)
    finite_ok = np.isfinite(depth) & (depth >= 0)
    assert rep.depth_fixed == int((~finite_ok).sum())
    np.testing.assert_array_equal(d[finite_ok], depth[finite_ok])  # never invents data
    assert (d[~finite_ok] == 0).all()
