"""S3's field Φ (equation 2): restriction to T, accumulation, per-cell normalisation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sapnav_bt.core.config import QSSRConfig
from sapnav_bt.core.errors import InputError, ObservationError
from sapnav_bt.core.types import Intrinsics, Pose
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.perception.answers import SceneLogits
from sapnav_bt.qssr.field import PHI_COUNT_LAYER, PHI_LAYER, SubRoomField

T = ("bedroom", "kitchen", "living room", "dining room")
INTR = Intrinsics(width=64, height=48, hfov_deg=79.0)


def make_field(stride: int = 2) -> SubRoomField:
    maps = MapStack(resolution=0.1, centre=(0.0, 0.0), initial_size_m=8.0, grow_margin_m=2.0)
    return SubRoomField(maps, INTR, 0.88, 5.0, T, QSSRConfig(field_depth_stride=stride))


def wall(d: float = 2.05) -> np.ndarray:
    return np.full((INTR.height, INTR.width), d, np.float32)


def logits_for(names: tuple[str, ...], grid: np.ndarray) -> SceneLogits:
    return SceneLogits(room_types=names, logits=grid.astype(np.float32))


def softmax(z: np.ndarray) -> np.ndarray:
    e = np.exp(z - z.max())
    out: np.ndarray = e / e.sum()
    return out


def seen_cells(f: SubRoomField) -> tuple[np.ndarray, np.ndarray]:
    r, c = np.nonzero(f.maps[PHI_COUNT_LAYER] > 0)
    return r, c


def test_layers_created_on_the_shared_stack() -> None:
    f = make_field()
    assert f.maps[PHI_LAYER].shape == (*f.maps.spec.shape, len(T))
    assert f.maps[PHI_LAYER].dtype == np.float32
    assert f.maps[PHI_COUNT_LAYER].shape == f.maps.spec.shape
    with pytest.raises(InputError):
        SubRoomField(f.maps, INTR, 0.88, 5.0, T[:2], QSSRConfig())


def test_two_updates_add_and_each_cell_counts_once_per_patch() -> None:
    f = make_field()
    lg = logits_for(T, np.array([[[2.0, 0.0, 0.0, -1.0]]]))  # one patch
    pose = Pose(x=0.0, y=0.0, yaw=0.0)
    touched = f.update(lg, wall(), pose)
    assert touched > 5
    r, c = seen_cells(f)
    assert r.size == touched
    # many pixels fall in each cell, but each cell got the patch's distribution once
    assert np.all(f.maps[PHI_COUNT_LAYER][r, c] == 1.0)
    p = softmax(np.array([2.0, 0.0, 0.0, -1.0]))
    np.testing.assert_allclose(f.maps[PHI_LAYER][r, c], np.tile(p, (r.size, 1)), rtol=1e-5)
    # the hit points are on the wall 2.05 m ahead: x cell of 2.05
    xs, _ = f.maps.spec.cell_to_world(r, c)
    np.testing.assert_allclose(xs, 2.05, atol=0.051)
    first = f.maps[PHI_LAYER][r, c].copy()
    f.update(lg, wall(), pose)
    np.testing.assert_allclose(f.maps[PHI_LAYER][r, c], 2 * first, rtol=1e-5)
    assert np.all(f.maps[PHI_COUNT_LAYER][r, c] == 2.0)
    np.testing.assert_allclose(f.distribution(r, c), np.tile(p, (r.size, 1)), rtol=1e-5)
    assert f.updates == 2


def test_normalisation_per_cell_and_unknown_cells() -> None:
    f = make_field()
    pose = Pose(x=0.0, y=0.0, yaw=0.0)
    f.update(logits_for(T, np.array([[[3.0, 0.0, 0.0, 0.0]]])), wall(), pose)
    f.update(logits_for(T, np.array([[[0.0, 3.0, 0.0, 0.0]]])), wall(), pose)
    r, c = seen_cells(f)
    dist = f.distribution(r, c)
    np.testing.assert_allclose(dist.sum(axis=1), 1.0, rtol=1e-6)
    np.testing.assert_allclose(dist[:, 0], dist[:, 1], rtol=1e-6)  # equal evidence
    far_r, far_c = np.array([0]), np.array([0])
    np.testing.assert_allclose(f.distribution(far_r, far_c), 0.25)
    assert np.isnan(f.distribution(far_r, far_c, unknown="nan")).all()
    off = f.distribution(np.array([-5]), np.array([10**6]))  # off the grid: unknown
    np.testing.assert_allclose(off, 0.25)
    # mean over a footprint ignores unobserved cells
    mixed = f.mean_over(np.append(r, 0), np.append(c, 0))
    np.testing.assert_allclose(mixed, dist.mean(axis=0), rtol=1e-6)
    np.testing.assert_allclose(f.mean_over(far_r, far_c), 0.25)
    am = f.argmax_map()
    assert am.dtype == np.int16 and am[0, 0] == -1 and np.all(am[r, c] >= 0)


def test_restriction_to_vocabulary_by_name() -> None:
    f = make_field()
    # the encoder's label space: a superset of T, in another order
    names = ("dining room", "bowling alley", "bedroom", "living room", "kitchen", "forest")
    z = np.array([1.0, 9.0, 2.0, 0.5, -1.0, 7.0])
    f.update(logits_for(names, z[None, None, :]), wall(), Pose(x=0.0, y=0.0))
    r, c = seen_cells(f)
    expect = softmax(np.array([2.0, -1.0, 0.5, 1.0]))  # T's order, out-of-vocabulary dropped
    np.testing.assert_allclose(f.distribution(r, c)[0], expect, rtol=1e-5)
    with pytest.raises(InputError, match="lack"):
        f.update(logits_for(("bedroom", "kitchen"), np.zeros((1, 1, 2))), wall(), Pose(x=0, y=0))


def test_patches_land_on_their_side_of_the_view() -> None:
    """Image-left patches (world +y when facing +x) and image-right ones stay apart."""
    f = make_field()
    grid = np.zeros((1, 2, 4))
    grid[0, 0, 2] = 4.0  # left patch: living room
    grid[0, 1, 3] = 4.0  # right patch: dining room
    f.update(logits_for(T, grid), wall(), Pose(x=0.0, y=0.0, yaw=0.0))
    r, c = seen_cells(f)
    _, ys = f.maps.spec.cell_to_world(r, c)
    best = f.distribution(r, c).argmax(axis=1)
    assert np.all(best[ys > 0.1] == 2)
    assert np.all(best[ys < -0.1] == 3)


def test_invalid_and_out_of_range_depth_are_skipped() -> None:
    f = make_field()
    lg = logits_for(T, np.zeros((1, 1, 4)))
    assert f.update(lg, np.zeros((48, 64), np.float32), Pose(x=0, y=0)) == 0
    assert f.update(lg, np.full((48, 64), 5.0, np.float32), Pose(x=0, y=0)) == 0  # max range
    assert float(f.maps[PHI_COUNT_LAYER].sum()) == 0.0
    with pytest.raises(ObservationError):
        f.update(lg, np.ones((10, 10), np.float32), Pose(x=0, y=0))


def test_grid_grows_to_hold_far_views() -> None:
    f = make_field()
    shape0 = f.maps.spec.shape
    lg = logits_for(T, np.array([[[0.0, 5.0, 0.0, 0.0]]]))
    f.update(lg, wall(4.0), Pose(x=2.0, y=0.0, yaw=math.pi / 4))
    assert f.maps.spec.shape != shape0
    assert f.maps[PHI_LAYER].shape[:2] == f.maps.spec.shape
    r, c = seen_cells(f)
    assert r.size > 0 and np.all(f.distribution(r, c).argmax(axis=1) == 1)
