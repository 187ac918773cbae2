"""HeightMap: object tops from rendered views, floor known at 0, no NaN or inf."""

from __future__ import annotations

import math

import numpy as np

from sapnav_bt.core.config import CameraConfig, ObstacleMapConfig
from sapnav_bt.core.types import Pose
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.mapping.height_map import HeightMap
from sapnav_bt.mapping.obstacle_map import ObstacleMap
from sapnav_bt.sim.house import Area, House, HouseObject, Room, Wall
from sapnav_bt.sim.raster import rasterize
from sapnav_bt.sim.render import Renderer

CAM = CameraConfig()


def _house() -> House:
    room = Room(id="r", areas=[Area(type="living room", rects=[(0.0, 0.0, 8.0, 6.0)])])
    walls = [
        Wall(id="s", x0=0, y0=0, x1=8, y1=0),
        Wall(id="n", x0=0, y0=6, x1=8, y1=6),
        Wall(id="w", x0=0, y0=0, x1=0, y1=6),
        Wall(id="e", x0=8, y0=0, x1=8, y1=6),
    ]
    objs = [
        HouseObject(
            id="table",
            category="dining table",
            room="r",
            x=4.5,
            y=3.0,
            width=0.8,
            depth=0.8,
            top=0.75,
            colour="brown",
            material="wood",
            size="medium",
            shape="square",
        ),
        HouseObject(
            id="shelf",
            category="bookshelf",
            room="r",
            x=4.5,
            y=1.2,
            width=0.6,
            depth=0.4,
            top=1.6,
            colour="white",
            material="wood",
            size="large",
            shape="square",
        ),
    ]
    return House(rooms=[room], walls=walls, objects=objs)


def _setup() -> tuple[ObstacleMap, HeightMap, Renderer]:
    maps = MapStack(centre=(4.0, 3.0))
    om = ObstacleMap(
        maps,
        CAM.intrinsics,
        CAM.height_m,
        CAM.min_depth,
        CAM.max_depth,
        0.18,
        ObstacleMapConfig(),
    )
    hm = HeightMap(maps, min_depth=CAM.min_depth)
    return om, hm, Renderer(rasterize(_house()), CAM)


def _footprint_max(hm: HeightMap, x0: float, y0: float, x1: float, y1: float) -> float:
    rows, cols = hm.maps.window(x0, y0, x1, y1)
    return float(hm.height[rows, cols].max())


def test_object_tops_within_5cm_from_a_distance() -> None:
    om, hm, ren = _setup()
    pose = Pose(x=1.5, y=2.2, yaw=0.0)  # ~3 m from the objects
    info = om.update(ren.render(pose).depth, pose)
    used = hm.update(info.points, info.window)
    assert used > 1000
    assert abs(_footprint_max(hm, 4.1, 2.6, 4.9, 3.4) - 0.75) <= 0.05
    assert abs(_footprint_max(hm, 4.2, 1.0, 4.8, 1.4) - 1.6) <= 0.05
    h = hm.height
    assert np.isfinite(h).all() and h.dtype == np.float32
    assert (h[~hm.known] == 0.0).all()


def test_floor_is_known_at_zero_and_ceiling_is_ignored() -> None:
    om, hm, ren = _setup()
    for k in range(12):
        pose = Pose(x=2.0, y=4.5, yaw=k * math.pi / 6)
        info = om.update(ren.render(pose).depth, pose)
        hm.update(info.points, info.window)
    rows, cols = hm.maps.window(4.0, 4.2, 6.5, 5.5)  # open floor, 2-4.5 m away
    patch = hm.height[rows, cols][hm.known[rows, cols]]
    assert patch.size > 50
    assert float(np.median(patch)) < 0.02
    assert float(hm.height.max()) <= hm.max_height + 1e-6


def test_heights_survive_growth_and_keep_maxima() -> None:
    om, hm, ren = _setup()
    pose = Pose(x=1.5, y=2.2, yaw=0.0)
    info = om.update(ren.render(pose).depth, pose)
    hm.update(info.points, info.window)
    before = _footprint_max(hm, 4.1, 2.6, 4.9, 3.4)
    hm.maps.ensure_covers(-30.0, -30.0, 30.0, 30.0)
    assert _footprint_max(hm, 4.1, 2.6, 4.9, 3.4) == before
    pose = Pose(x=7.0, y=3.0, yaw=math.pi)  # look back from the other side
    info = om.update(ren.render(pose).depth, pose)
    hm.update(info.points, info.window)
    assert abs(_footprint_max(hm, 4.1, 2.6, 4.9, 3.4) - 0.75) <= 0.05
