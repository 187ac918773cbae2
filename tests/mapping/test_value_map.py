"""ValueMap: cone painting, cos² confidence, VLFM fusion, frontier values and hysteresis."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from sapnav_bt.core.config import ValueMapConfig
from sapnav_bt.core.errors import InputError, ObservationError
from sapnav_bt.core.types import Intrinsics, Pose
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.mapping.value_map import ValueMap

K = Intrinsics(width=160, height=120, hfov_deg=79.0)
MAX_DEPTH = 5.0


def _vm(channels: int = 1) -> ValueMap:
    return ValueMap(MapStack(), K, MAX_DEPTH, ValueMapConfig(), channels=channels)


def _flat(d: float) -> np.ndarray:
    return np.full((K.height, K.width), d, np.float32)


def _cell_centre(vm: ValueMap, x: float, y: float) -> tuple[float, float]:
    r, c = vm.maps.spec.cell_of(x, y)
    wx, wy = vm.maps.spec.cell_to_world(r, c)
    return float(wx), float(wy)


def _expected_conf(pose: Pose, x: float, y: float) -> float:
    theta = math.atan2(y - pose.y, x - pose.x) - pose.yaw
    theta = math.atan2(math.sin(theta), math.cos(theta))
    return math.cos(abs(theta) / (K.hfov / 2) * math.pi / 2) ** 2


def test_score_lands_in_front_not_behind() -> None:
    vm = _vm()
    vm.update(0.7, _flat(3.0), Pose(x=0.0, y=0.0, yaw=0.0))
    assert vm.value_at(2.0, 0.0) == pytest.approx(0.7)
    assert vm.confidence_at(2.0, 0.0) > 0.9
    for x, y in [(-1.0, 0.0), (-0.5, 0.3), (0.5, 2.0), (0.5, -2.0)]:  # behind / outside fov
        assert vm.confidence_at(x, y) == 0.0
        assert vm.value_at(x, y) == 0.0
    # rotated pose: the cone follows the heading
    vm2 = _vm()
    vm2.update(0.4, _flat(3.0), Pose(x=1.0, y=1.0, yaw=math.pi / 2))
    assert vm2.value_at(1.0, 3.0) == pytest.approx(0.4)
    assert vm2.confidence_at(1.0, -0.5) == 0.0
    assert vm2.confidence_at(3.0, 1.0) == 0.0


def test_confidence_peaks_on_axis_and_vanishes_at_fov_edge() -> None:
    vm = _vm()
    pose = Pose(x=0.0, y=0.0, yaw=0.0)
    vm.update(1.0, _flat(MAX_DEPTH), pose)
    r = 3.0
    angles = np.radians(np.arange(0.0, 39.0, 3.0))
    confs = [vm.confidence_at(r * math.cos(a), r * math.sin(a)) for a in angles]
    assert confs[0] > 0.99
    assert all(b <= a + 1e-6 for a, b in itertools.pairwise(confs))
    # near the edge of the 79° fov it is ~0 and beyond it untouched
    edge = math.radians(39.0)
    assert vm.confidence_at(r * math.cos(edge), r * math.sin(edge)) < 0.02
    out = math.radians(42.0)
    assert vm.confidence_at(r * math.cos(out), r * math.sin(out)) == 0.0
    # every painted cell carries the cos² of its own bearing
    for a in np.radians([5.0, 17.0, 29.0]):
        x, y = _cell_centre(vm, r * math.cos(a), r * math.sin(a))
        assert vm.confidence_at(x, y) == pytest.approx(_expected_conf(pose, x, y), abs=1e-4)


def test_fusion_formula_on_one_cell() -> None:
    vm = _vm()
    x, y = _cell_centre(vm, 2.0, 0.1)
    p1 = Pose(x=0.0, y=0.0, yaw=0.0)
    p2 = Pose(x=0.0, y=0.0, yaw=-0.3)
    c1, c2 = _expected_conf(p1, x, y), _expected_conf(p2, x, y)
    assert c2 > vm.config.confidence_floor
    vm.update(0.2, _flat(3.0), p1)
    assert vm.value_at(x, y) == pytest.approx(0.2)
    assert vm.confidence_at(x, y) == pytest.approx(c1, abs=1e-4)
    vm.update(0.9, _flat(3.0), p2)
    v = (c1 * 0.2 + c2 * 0.9) / (c1 + c2)
    c = (c1**2 + c2**2) / (c1 + c2)
    assert vm.value_at(x, y) == pytest.approx(v, abs=1e-4)
    assert vm.confidence_at(x, y) == pytest.approx(c, abs=1e-4)


def test_low_confidence_does_not_overwrite_high_confidence() -> None:
    vm = _vm()
    x, y = _cell_centre(vm, 2.0, 0.0)
    vm.update(0.9, _flat(3.0), Pose(x=0.0, y=0.0, yaw=0.0))
    c_old = vm.confidence_at(x, y)
    side = Pose(x=0.0, y=0.0, yaw=math.radians(31.0))  # cell ~31° off-axis: c ≈ 0.1
    assert _expected_conf(side, x, y) < vm.config.confidence_floor
    vm.update(0.1, _flat(3.0), side)
    assert vm.value_at(x, y) == pytest.approx(0.9)
    assert vm.confidence_at(x, y) == pytest.approx(c_old)
    # ... but a low-confidence value is taken where nothing better was known
    fresh = _vm()
    fresh.update(0.1, _flat(3.0), side)
    assert fresh.value_at(x, y) == pytest.approx(0.1)
    assert 0.0 < fresh.confidence_at(x, y) < fresh.config.confidence_floor


def test_cone_is_cut_by_each_columns_max_depth() -> None:
    vm = _vm()
    depth = _flat(MAX_DEPTH)
    depth[:, : K.width // 2] = 1.0  # a wall 1 m ahead in the left half of the image (+y side)
    depth[K.height // 2 :, : K.width // 2] = 0.8  # nearer readings below don't cut further
    vm.update(0.5, depth, Pose(x=0.0, y=0.0, yaw=0.0))
    assert vm.confidence_at(0.8, 0.3) > 0.0  # before the wall, left
    assert vm.confidence_at(2.0, 0.6) == 0.0  # behind the wall, left
    assert vm.confidence_at(1.2, 0.5) == 0.0
    assert vm.confidence_at(2.0, -0.6) > 0.0  # open, right
    assert vm.confidence_at(4.5, -0.5) > 0.0
    assert vm.confidence_at(5.3, -0.2) == 0.0  # past max depth


def test_multichannel_and_bad_input() -> None:
    vm = _vm(channels=3)
    vm.update(np.array([0.1, 0.5, 0.9]), _flat(3.0), Pose(x=0.0, y=0.0, yaw=0.0))
    assert vm.maps["value"].shape[2] == 3
    assert [vm.value_at(2.0, 0.0, ch) for ch in range(3)] == pytest.approx([0.1, 0.5, 0.9])
    with pytest.raises(InputError):
        vm.update(np.array([0.1, 0.2]), _flat(3.0), Pose(x=0.0, y=0.0))
    with pytest.raises(ObservationError):
        vm.update(0.5, np.ones((10, 10), np.float32), Pose(x=0.0, y=0.0))


def test_map_grows_to_hold_the_cone() -> None:
    vm = _vm()
    vm.update(0.6, _flat(MAX_DEPTH), Pose(x=5.5, y=0.0, yaw=0.0))  # 12 m map: edge at x=6
    assert vm.maps.spec.contains_world(10.0, 0.0)
    assert vm.value_at(10.0, 0.0) == pytest.approx(0.6)


def _patch(vm: ValueMap, x: float, y: float, radius: float, value: float) -> None:
    """Write ``value`` with confidence 1 on every cell within ``radius`` of ``(x, y)``."""
    spec = vm.maps.spec
    rr, cc = np.mgrid[0 : spec.rows, 0 : spec.cols]
    wx, wy = spec.cell_to_world(rr, cc)
    sel = (wx - x) ** 2 + (wy - y) ** 2 <= radius**2
    vm.maps["value"][sel, 0] = value
    vm.maps["value_conf"][sel] = 1.0


def test_frontier_value_is_the_median_within_half_a_metre() -> None:
    vm = _vm()
    assert vm.frontier_value(1.0, 1.0) == 0.0  # nothing seen
    spec = vm.maps.spec
    rr, cc = np.mgrid[0 : spec.rows, 0 : spec.cols]
    wx, wy = spec.cell_to_world(rr, cc)
    rng = np.random.default_rng(0)
    vals = rng.uniform(0.0, 1.0, size=spec.shape).astype(np.float32)
    conf = (rng.uniform(size=spec.shape) > 0.3).astype(np.float32)
    vm.maps["value"][..., 0] = vals
    vm.maps["value_conf"][:] = conf
    near = ((wx - 1.0) ** 2 + (wy - 1.0) ** 2 <= 0.25) & (conf > 0)
    assert vm.frontier_value(1.0, 1.0) == pytest.approx(float(np.median(vals[near])))
    # outliers beyond 0.5 m do not count
    ring = ((wx - 1.0) ** 2 + (wy - 1.0) ** 2 > 0.36) & ((wx - 1.0) ** 2 + (wy - 1.0) ** 2 < 1)
    vm.maps["value"][ring, 0] = 100.0
    assert vm.frontier_value(1.0, 1.0) == pytest.approx(float(np.median(vals[near])))


def test_best_frontier_hysteresis() -> None:
    vm = _vm()
    _patch(vm, 1.0, 1.0, 0.5, 0.50)
    _patch(vm, -2.0, 1.0, 0.5, 0.505)
    _patch(vm, 1.0, -3.0, 0.5, 0.30)
    fr = [(7, (1.0, 1.0)), (8, (-2.0, 1.0)), (9, (1.0, -3.0))]
    assert vm.best_frontier([], None) is None
    assert vm.best_frontier(fr, None) == 8
    assert vm.best_frontier(fr, 7) == 7  # beaten by only 0.005 ≤ 0.01: keep
    assert vm.best_frontier(fr, 9) == 8  # beaten by 0.2: switch
    assert vm.best_frontier(fr, 42) == 8  # previous gone
    assert vm.best_frontier(fr[::2], 8) == 7  # previous gone
    _patch(vm, -2.0, 1.0, 0.5, 0.52)
    assert vm.best_frontier(fr, 7) == 8  # beaten by 0.02 > 0.01: switch
