"""Tests of the column renderer on small hand-built houses with analytic answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sapnav_bt.core.config import CameraConfig
from sapnav_bt.core.errors import SapNavError, SimulationError
from sapnav_bt.core.types import Pose
from sapnav_bt.sim.house import Area, Door, House, HouseObject, Room, Wall
from sapnav_bt.sim.raster import CEILING_ID, FLOOR_ID, WorldRaster, rasterize
from sapnav_bt.sim.render import Renderer, RenderOutput

CAM = CameraConfig(width=161, height=121)  # odd sizes: a pixel sits exactly on the axis


def _obj(
    oid: str,
    cat: str,
    room: str,
    x: float,
    y: float,
    w: float,
    d: float,
    top: float,
    colour: str,
    *,
    bottom: float = 0.0,
    on: str | None = None,
    wall_mounted: bool = False,
) -> HouseObject:
    return HouseObject(
        id=oid,
        category=cat,
        room=room,
        x=x,
        y=y,
        width=w,
        depth=d,
        top=top,
        bottom=bottom,
        colour=colour,
        material="wood",
        size="medium",
        shape="square",
        on=on,
        wall_mounted=wall_mounted,
    )


def make_house() -> House:
    """A 6×4 m living room joined by a door to a 4×4 m bedroom, with a few objects."""
    rooms = [
        Room(
            id="living",
            areas=[Area(type="living room", rects=[(0.0, 0.0, 6.0, 4.0)])],
            floor_colour=(180, 150, 110),
            wall_colour=(210, 220, 200),
        ),
        Room(
            id="bed",
            areas=[Area(type="bedroom", rects=[(6.0, 0.0, 10.0, 4.0)])],
            floor_colour=(120, 140, 170),
            wall_colour=(230, 200, 200),
        ),
    ]
    walls = [
        Wall(id="w_south", x0=0, y0=0, x1=10, y1=0),
        Wall(id="w_north", x0=0, y0=4, x1=10, y1=4),
        Wall(id="w_west", x0=0, y0=0, x1=0, y1=4),
        Wall(id="w_east", x0=10, y0=0, x1=10, y1=4),
        Wall(id="w_mid", x0=6, y0=0, x1=6, y1=4),
    ]
    doors = [Door(id="door1", x=6.0, y=2.0, axis="y", width=0.9, rooms=("living", "bed"))]
    objects = [
        _obj("box_red", "box", "living", 2.0, 1.0, 0.5, 0.5, 0.5, "red"),
        _obj("box_blue", "box", "living", 2.0, 3.0, 0.5, 0.5, 0.5, "blue"),
        _obj("ns1", "nightstand", "bed", 8.0, 3.0, 0.5, 0.5, 0.6, "brown"),
        _obj("lamp1", "lamp", "bed", 8.0, 3.0, 0.2, 0.2, 1.2, "yellow", bottom=0.6, on="ns1"),
        _obj(
            "pic1",
            "picture",
            "bed",
            9.95,
            2.0,
            0.8,
            0.1,
            1.8,
            "green",
            bottom=1.2,
            wall_mounted=True,
        ),
    ]
    return House(rooms=rooms, walls=walls, doors=doors, objects=objects)


@pytest.fixture(scope="module")
def raster() -> WorldRaster:
    return rasterize(make_house())


@pytest.fixture(scope="module")
def renderer(raster: WorldRaster) -> Renderer:
    return Renderer(raster, CAM)


def _name(raster: WorldRaster, iid: int) -> str:
    return raster.instances[int(iid)].name


def _row_at(height: float, dist: float) -> int:
    """Image row whose pixel ray is at ``height`` at z-depth ``dist``."""
    intr = CAM.intrinsics
    return round(intr.cy - intr.fy * (height - CAM.height_m) / dist)


def test_shapes_dtypes_and_determinism(renderer: Renderer) -> None:
    pose = Pose(x=3.0, y=2.0, yaw=0.3)
    a = renderer.render(pose)
    b = renderer.render(pose)
    assert isinstance(a, RenderOutput)
    assert a.rgb.shape == (121, 161, 3) and a.rgb.dtype == np.uint8
    assert a.rgb.flags["C_CONTIGUOUS"]
    assert a.depth.shape == (121, 161) and a.depth.dtype == np.float32
    assert a.depth_raw.dtype == np.float32 and a.instance.dtype == np.int32
    for f in ("rgb", "depth", "depth_raw", "instance"):
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f))


def test_depth_to_wall_is_analytic(renderer: Renderer, raster: WorldRaster) -> None:
    # the west wall's face is at x = 0.05; the camera stands 2 m from it, facing it
    out = renderer.render(Pose(x=2.05, y=2.0, yaw=math.pi))
    cy, cx = 60, 80
    assert _name(raster, out.instance[cy, cx]) == "w_west"
    assert out.depth_raw[cy, cx] == pytest.approx(2.0, abs=0.01)
    # z-depth is constant along a wall parallel to the image plane, at every column
    row = out.depth_raw[cy]
    on_wall = np.array([_name(raster, i) == "w_west" for i in out.instance[cy]])
    assert on_wall.sum() > 100
    np.testing.assert_allclose(row[on_wall], 2.0, atol=0.01)


def test_floor_ceiling_and_nothing(renderer: Renderer) -> None:
    out = renderer.render(Pose(x=3.0, y=2.0, yaw=0.0))
    assert (out.instance[-1] == FLOOR_ID).all()
    assert (out.instance[0, 40:120] == CEILING_ID).all()
    intr = CAM.intrinsics
    v = 120
    expected = CAM.height_m * intr.fy / (v - intr.cy)
    assert out.depth_raw[v, 80] == pytest.approx(expected, rel=1e-4)
    # outside the house, looking away: nothing within render_range near the horizon
    far = Renderer(renderer.raster, CAM, render_range=3.0).render(Pose(x=-0.4, y=2, yaw=math.pi))
    assert (far.instance[60] == 0).all()
    assert np.isinf(far.depth_raw[60]).all()
    assert (far.depth[60] == CAM.max_depth).all()


def test_objects_doors_and_clipping(renderer: Renderer, raster: WorldRaster) -> None:
    # facing the red box (its +x face at x = 2.25) from 1.75 m
    out = renderer.render(Pose(x=4.0, y=1.0, yaw=math.pi))
    v = _row_at(0.25, 1.75)
    assert _name(raster, out.instance[v, 80]) == "box_red"
    assert out.depth_raw[v, 80] == pytest.approx(1.75, abs=0.01)
    # looking through the door: the jambs show the door id, the far wall is clipped to 5 m
    out = renderer.render(Pose(x=4.0, y=2.0, yaw=0.0))
    names = {_name(raster, i) for i in np.unique(out.instance)}
    assert "door1" in names
    assert _name(raster, out.instance[60, 80]) == "w_east"
    assert out.depth_raw[60, 80] == pytest.approx(5.95, abs=0.01)
    assert out.depth[60, 80] == CAM.max_depth
    # right in front of a wall: clipped to min_depth
    near = renderer.render(Pose(x=0.35, y=2.0, yaw=math.pi))
    assert near.depth_raw[60, 80] == pytest.approx(0.3, abs=0.01)
    assert near.depth[60, 80] == CAM.min_depth
    for o in (out, near):
        assert o.depth.min() >= CAM.min_depth and o.depth.max() <= CAM.max_depth


def test_stacked_and_wall_mounted(renderer: Renderer, raster: WorldRaster) -> None:
    # lamp (0.2 m, up to 1.2 m) on a nightstand (0.5 m, up to 0.6 m) at (8, 3); from y = 1.5
    out = renderer.render(Pose(x=8.0, y=1.5, yaw=math.pi / 2))
    assert _name(raster, out.instance[_row_at(0.3, 1.25), 80]) == "ns1"
    assert _name(raster, out.instance[_row_at(1.0, 1.4), 80]) == "lamp1"
    assert out.depth_raw[_row_at(1.0, 1.4), 80] == pytest.approx(1.4, abs=0.01)
    # picture flush with the east wall (face at x = 9.95), between 1.2 m and 1.8 m
    out = renderer.render(Pose(x=8.0, y=2.0, yaw=0.0))
    assert _name(raster, out.instance[_row_at(1.5, 1.95), 80]) == "pic1"
    assert _name(raster, out.instance[_row_at(0.9, 1.95), 80]) == "w_east"
    assert _name(raster, out.instance[_row_at(2.0, 1.95), 80]) == "w_east"


def test_back_projection_lands_on_surfaces(renderer: Renderer, raster: WorldRaster) -> None:
    intr = CAM.intrinsics
    fx, fy, cx, cy = intr.fx, intr.fy, intr.cx, intr.cy
    wall_h = raster.house.wall_height
    checked = 0
    for pose in (
        Pose(x=3.0, y=2.0, yaw=0.4),
        Pose(x=7.0, y=1.0, yaw=2.0),
        Pose(x=1.0, y=0.6, yaw=0.6),
    ):
        out = renderer.render(pose)
        fwd = np.array([math.cos(pose.yaw), math.sin(pose.yaw)])
        left = np.array([-math.sin(pose.yaw), math.cos(pose.yaw)])
        for v in range(0, 121, 6):
            for u in range(0, 161, 6):
                d = float(out.depth_raw[v, u])
                if not math.isfinite(d):
                    continue
                xy = np.array([pose.x, pose.y]) + d * fwd + d * ((cx - u) / fx) * left
                z = CAM.height_m + d * ((cy - v) / fy)
                checked += 1
                if abs(z) < 0.02 or abs(z - wall_h) < 0.02:
                    continue
                r, c = raster.spec.cell_of(float(xy[0]), float(xy[1]))
                tops = raster.top[max(r - 1, 0) : r + 2, max(c - 1, 0) : c + 2]
                assert tops.max() >= z - 0.02, (pose, u, v, d, z)
                # and it is on a surface, not buried inside a column: free space is adjacent
                assert tops.min() <= z + 0.02, (pose, u, v, d, z)
    assert checked > 500


def test_rgb_distinguishes_objects_and_rooms(renderer: Renderer, raster: WorldRaster) -> None:
    out = renderer.render(Pose(x=4.0, y=2.0, yaw=math.pi))
    red = out.instance == raster.object_iid["box_red"]
    blue = out.instance == raster.object_iid["box_blue"]
    assert red.sum() > 50 and blue.sum() > 50
    mr = out.rgb[red].mean(axis=0)
    mb = out.rgb[blue].mean(axis=0)
    assert mr[0] > mr[2] + 40 and mb[2] > mb[0] + 40
    floor = out.rgb[out.instance == FLOOR_ID]
    assert len(np.unique(floor.reshape(-1, 3), axis=0)) > 1  # tiles make motion visible


def test_non_finite_pose_raises(renderer: Renderer) -> None:
    bad = Pose.model_construct(x=float("nan"), y=1.0, yaw=0.0)
    with pytest.raises(SimulationError):
        renderer.render(bad)
    assert issubclass(SimulationError, SapNavError)


def test_full_resolution_smoke(raster: WorldRaster) -> None:
    out = Renderer(raster, CameraConfig()).render(Pose(x=7.0, y=1.0, yaw=0.8))
    assert out.rgb.shape == (480, 640, 3)
    assert np.isfinite(out.depth).all()
    assert {raster.object_iid["lamp1"], raster.object_iid["ns1"]} <= set(np.unique(out.instance))
