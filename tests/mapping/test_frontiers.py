"""extract_frontiers on hand-made layers (exact answers) and on a rendered house."""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from sapnav_bt.core.config import CameraConfig, ObstacleMapConfig
from sapnav_bt.core.types import Pose
from sapnav_bt.mapping.frontiers import Frontier, FrontierTracker, extract_frontiers
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.mapping.obstacle_map import ObstacleMap
from sapnav_bt.sim.house import Area, Door, House, Room, Wall
from sapnav_bt.sim.raster import rasterize
from sapnav_bt.sim.render import Renderer

CAM = CameraConfig()


def layered(size_m: float = 10.0) -> MapStack:
    maps = MapStack(initial_size_m=size_m)
    for name in ("obstacle", "explored", "navigable", "free_seen"):
        maps.add_layer(name, np.bool_, False)
    return maps


def test_rectangle_of_explored_space_has_its_open_sides_as_frontiers() -> None:
    maps = layered()
    maps["explored"][50:100, 60:140] = True
    maps["navigable"][50:100, 60:140] = True
    maps["obstacle"][49:101, 59] = True  # a wall closes the west side
    maps["navigable"][:, 59:63] = False  # ... and is not navigable near it
    fr = extract_frontiers(maps, min_cells=6)
    cells = np.zeros(maps.spec.shape, bool)
    for f in fr:
        assert isinstance(f, Frontier)
        cells[f.cells] = True
        r, c = maps.spec.cell_of(*f.waypoint)
        assert maps["navigable"][r, c]
        assert f.size == len(f.cells[0])
    # north, south and east borders, nothing inside, nothing on the walled side
    assert cells[50, 80] and cells[99, 80] and cells[75, 139]
    assert not cells[51:99, 63:139].any()
    assert not cells[:, :63].any()
    # the three open sides are one connected frontier, its length about 50 + 77 + 50 cells
    assert len(fr) == 1
    assert fr[0].length_m > 2.5


def test_small_groups_are_dropped_and_waypoint_is_the_middle() -> None:
    maps = layered()
    maps["explored"][100:160, 100:110] = True
    maps["navigable"][100:160, 100:110] = True
    maps["obstacle"][99, 99:111] = True
    maps["obstacle"][160, 99:111] = True
    maps["obstacle"][99:161, 110] = True
    maps["navigable"][100:160, 99:100] = False
    # the open west edge (column 100, rows 100..159) is the only frontier
    fr = extract_frontiers(maps, min_cells=6)
    assert len(fr) == 1
    r, c = maps.spec.cell_of(*fr[0].waypoint)
    assert c == 100 and abs(r - 129.5) <= 1.0
    assert fr[0].length_m == pytest.approx(60 * 0.05, abs=0.1)
    assert extract_frontiers(maps, min_cells=61) == []


def test_no_explored_space_no_frontiers() -> None:
    assert extract_frontiers(layered(), min_cells=1) == []


def test_ids_are_stable_when_a_frontier_recedes_and_survive_growth() -> None:
    maps = layered()
    tracker = FrontierTracker()
    maps["explored"][50:100, 50:100] = True
    maps["navigable"][50:100, 50:100] = True
    maps["explored"][150:170, 50:100] = True  # a second, separate area
    maps["navigable"][150:170, 50:100] = True
    first = {f.size: f.id for f in tracker.extract(maps, 6)}
    assert len(first) == 2
    ids0 = sorted(first.values())
    # explore a little further east, grow the grid, and look again
    maps["explored"][50:100, 100:104] = True
    maps["navigable"][50:100, 100:104] = True
    maps.ensure_covers(-20.0, -20.0, 20.0, 20.0)
    second = tracker.extract(maps, 6)
    assert sorted(f.id for f in second) == ids0
    # a brand-new frontier gets a fresh id
    maps["explored"][10:20, 300:320] = True
    maps["navigable"][10:20, 300:320] = True
    third = tracker.extract(maps, 6)
    assert len(third) == 3
    assert len({f.id for f in third} - set(ids0)) == 1


def _two_rooms() -> House:
    rooms = [
        Room(id="a", areas=[Area(type="bedroom", rects=[(0.0, 0.0, 4.0, 4.0)])]),
        Room(id="b", areas=[Area(type="office", rects=[(4.0, 0.0, 8.0, 4.0)])]),
    ]
    walls = [
        Wall(id="s", x0=0, y0=0, x1=8, y1=0),
        Wall(id="n", x0=0, y0=4, x1=8, y1=4),
        Wall(id="w", x0=0, y0=0, x1=0, y1=4),
        Wall(id="e", x0=8, y0=0, x1=8, y1=4),
        Wall(id="m", x0=4, y0=0, x1=4, y1=4),
    ]
    doors = [Door(id="d", x=4.0, y=2.0, axis="y", width=1.0, rooms=("a", "b"))]
    return House(rooms=rooms, walls=walls, doors=doors)


def test_rendered_room_has_a_frontier_at_the_door() -> None:
    ren = Renderer(rasterize(_two_rooms()), CAM)
    maps = MapStack(centre=(2.0, 2.0))
    om = ObstacleMap(
        maps,
        CAM.intrinsics,
        CAM.height_m,
        CAM.min_depth,
        CAM.max_depth,
        0.18,
        ObstacleMapConfig(),
    )
    for k in range(12):
        pose = Pose(x=1.5, y=1.2, yaw=k * math.pi / 6)
        om.update(ren.render(pose).depth, pose)
    fr = extract_frontiers(maps, 6)
    assert fr
    # every frontier is in the next room or the doorway, seen through the door
    for f in fr:
        assert f.waypoint[0] > 3.8
    t = time.perf_counter()
    extract_frontiers(maps, 6)
    assert time.perf_counter() - t < 0.05
