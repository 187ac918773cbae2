"""ObstacleMap against analytic depth images and simulator renders of hand-built houses."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
import pytest
from scipy import ndimage

from sapnav_bt.core.config import CameraConfig, ObstacleMapConfig
from sapnav_bt.core.errors import InputError, ObservationError
from sapnav_bt.core.types import Pose
from sapnav_bt.mapping.frontiers import extract_frontiers
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.mapping.obstacle_map import ObstacleMap
from sapnav_bt.sim.house import Area, House, Room, Wall
from sapnav_bt.sim.raster import rasterize
from sapnav_bt.sim.render import Renderer

CAM = CameraConfig()
RADIUS = 0.18
RES = 0.05


def make_map(maps: MapStack | None = None, **cfg: float) -> ObstacleMap:
    return ObstacleMap(
        maps if maps is not None else MapStack(),
        CAM.intrinsics,
        CAM.height_m,
        CAM.min_depth,
        CAM.max_depth,
        RADIUS,
        ObstacleMapConfig(**cfg),
    )


def wall_depth(d: float) -> npt.NDArray[np.float32]:
    """A wall parallel to the image plane at z-depth ``d`` behind a flat floor."""
    intr = CAM.intrinsics
    v = np.arange(intr.height, dtype=np.float64)
    down = (v - intr.cy) / intr.fy  # metres down per metre of z-depth
    with np.errstate(divide="ignore"):
        floor_d = np.where(down > 0, CAM.height_m / np.maximum(down, 1e-12), np.inf)
    col = np.clip(np.minimum(floor_d, d), CAM.min_depth, CAM.max_depth)
    return np.repeat(col[:, None], intr.width, axis=1).astype(np.float32)


def world_cells(maps: MapStack, layer: str) -> tuple[npt.NDArray[np.float64], ...]:
    r, c = np.nonzero(maps[layer])
    return maps.spec.cell_to_world(r, c)


def box_house(x1: float, y1: float, open_east: bool = False) -> House:
    """One room ``[0, x1] × [0, y1]`` closed by four walls (east wall absent if ``open_east``)."""
    walls = [
        Wall(id="s", x0=0, y0=0, x1=x1, y1=0),
        Wall(id="n", x0=0, y0=y1, x1=x1, y1=y1),
        Wall(id="w", x0=0, y0=0, x1=0, y1=y1),
    ]
    if not open_east:
        walls.append(Wall(id="e", x0=x1, y0=0, x1=x1, y1=y1))
    room = Room(id="r", areas=[Area(type="bedroom", rects=[(0.0, 0.0, x1, y1)])])
    return House(rooms=[room], walls=walls)


def panorama(om: ObstacleMap, renderer: Renderer, x: float, y: float) -> None:
    for k in range(12):
        pose = Pose(x=x, y=y, yaw=k * math.pi / 6)
        om.update(renderer.render(pose).depth, pose)


# -- analytic scenes -------------------------------------------------------------------------
@pytest.mark.parametrize("yaw", [0.0, math.pi / 2, -2.3])
def test_wall_lands_in_the_right_cells(yaw: float) -> None:
    d = 3.0
    om = make_map()
    pose = Pose(x=0.3, y=-0.2, yaw=yaw)
    om.update(wall_depth(d), pose)
    xs, ys = world_cells(om.maps, "obstacle")
    fwd = (xs - pose.x) * math.cos(yaw) + (ys - pose.y) * math.sin(yaw)
    lat = -(xs - pose.x) * math.sin(yaw) + (ys - pose.y) * math.cos(yaw)
    assert len(xs) > 50
    # every obstacle cell within one cell (plus half-cell centre offset) of the wall plane
    assert np.all(np.abs(fwd - d) <= 1.5 * RES * math.sqrt(2))
    half = d * math.tan(CAM.intrinsics.hfov / 2)
    assert lat.min() < -0.9 * half and lat.max() > 0.9 * half
    # nothing explored behind the wall
    ex, ey = world_cells(om.maps, "explored")
    efwd = (ex - pose.x) * math.cos(yaw) + (ey - pose.y) * math.sin(yaw)
    assert efwd.max() <= d + 2 * RES


def test_navigable_keeps_agent_radius_from_obstacles() -> None:
    om = make_map()
    om.update(wall_depth(2.0), Pose(x=0.0, y=0.0))
    dist = ndimage.distance_transform_edt(~om.obstacle) * RES
    nav = om.navigable
    assert nav.sum() > 100
    assert dist[nav].min() > RADIUS
    # and explored cells well clear of the wall are navigable
    clear = om.explored & (dist > RADIUS + 2 * RES)
    assert nav[clear].all()


def test_close_returns_are_obstacles_and_misses_are_not() -> None:
    om = make_map()
    img = np.full((CAM.height, CAM.width), CAM.min_depth, dtype=np.float32)
    om.update(img, Pose(x=0.0, y=0.0))
    xs, _ = world_cells(om.maps, "obstacle")
    assert len(xs) > 0 and np.all(np.abs(xs - CAM.min_depth) <= 2 * RES)

    om2 = make_map()
    far = wall_depth(100.0)  # floor to max_depth, then nothing within range
    info = om2.update(far, Pose(x=0.0, y=0.0))
    assert not om2.obstacle.any()
    assert info.n_obstacle_points == 0
    ex, ey = world_cells(om2.maps, "explored")
    r = np.hypot(ex, ey)
    assert r.max() == pytest.approx(CAM.max_depth, abs=2 * RES)
    assert om2.free_seen.any()


def test_frontier_near_max_depth_when_nothing_is_in_range() -> None:
    om = make_map()
    om.update(wall_depth(100.0), Pose(x=0.0, y=0.0))
    fr = extract_frontiers(om.maps, min_cells=6)
    assert fr
    best = max(fr, key=lambda f: f.size)
    wx, wy = best.waypoint
    assert CAM.max_depth - 0.4 <= math.hypot(wx, wy) <= CAM.max_depth + RES
    assert abs(math.atan2(wy, wx)) < 0.2
    assert om.navigable[om.maps.spec.cell_of(wx, wy)]


def test_bad_inputs_raise() -> None:
    om = make_map()
    with pytest.raises(ObservationError):
        om.update(np.zeros((10, 10), np.float32), Pose(x=0.0, y=0.0))
    with pytest.raises(InputError):
        ObstacleMap(MapStack(), CAM.intrinsics, 0.88, 5.0, 0.5, RADIUS, ObstacleMapConfig())
    with pytest.raises(KeyError):  # the layers belong to one ObstacleMap per MapStack
        make_map(om.maps)


def test_invalid_pixels_explore_nothing() -> None:
    om = make_map()
    om.update(np.zeros((CAM.height, CAM.width), np.float32), Pose(x=0.0, y=0.0))
    assert not om.obstacle.any()
    # only the agent's own footprint is explored
    assert om.explored.sum() * RES * RES <= math.pi * (RADIUS + RES) ** 2


# -- rendered scenes -------------------------------------------------------------------------
def test_closed_room_panorama_stays_inside_and_covers_it() -> None:
    house = box_house(5.0, 4.0)
    ren = Renderer(rasterize(house), CAM)
    om = make_map()
    panorama(om, ren, 2.0, 1.7)
    xs, ys = world_cells(om.maps, "explored")
    # the walls are 0.1 m thick and centred on the room's edges: nothing beyond them
    tol = 0.05 + RES
    assert xs.min() >= -tol and xs.max() <= 5.0 + tol
    assert ys.min() >= -tol and ys.max() <= 4.0 + tol
    # coverage of the true free area (inside the walls' inner faces)
    spec = om.maps.spec
    r, c = np.nonzero(np.ones(spec.shape, bool))
    cx, cy = spec.cell_to_world(r, c)
    inner = ((cx > 0.05) & (cx < 4.95) & (cy > 0.05) & (cy < 3.95)).reshape(spec.shape)
    cover = (om.explored & inner).sum() / inner.sum()
    assert cover >= 0.8, cover
    # a closed room has no frontier once it has been looked at all round
    assert extract_frontiers(om.maps, min_cells=6) == []


def test_open_corridor_gives_a_frontier_near_max_depth() -> None:
    house = box_house(14.0, 1.6, open_east=True)
    ren = Renderer(rasterize(house), CAM)
    om = make_map()
    pose = Pose(x=0.5, y=0.8, yaw=0.0)
    om.update(ren.render(pose).depth, pose)
    fr = extract_frontiers(om.maps, min_cells=6)
    assert fr
    far = max(fr, key=lambda f: f.waypoint[0])
    assert 0.5 + CAM.max_depth - 0.6 <= far.waypoint[0] <= 0.5 + CAM.max_depth + RES
    assert 0.0 < far.waypoint[1] < 1.6
    # behind the side walls nothing is explored
    _, ys = world_cells(om.maps, "explored")
    assert ys.min() >= -0.1 and ys.max() <= 1.7


def test_map_growth_keeps_world_positions() -> None:
    house = box_house(14.0, 3.0)
    ren = Renderer(rasterize(house), CAM)
    small = make_map(MapStack(centre=(1.0, 1.5), initial_size_m=4.0, grow_margin_m=1.0))
    big = make_map(MapStack(centre=(7.0, 1.5), initial_size_m=30.0))
    grew = []
    before: set[tuple[float, float]] | None = None
    for i in range(20):
        pose = Pose(x=0.8 + 0.6 * i, y=1.5, yaw=0.0 if i % 2 == 0 else math.pi)
        depth = ren.render(pose).depth
        info = small.update(depth, pose)
        big.update(depth, pose)
        grew.append(info.grew)
        if i == 0:
            xs, ys = world_cells(small.maps, "obstacle")
            before = set(zip(np.round(xs, 3), np.round(ys, 3), strict=True))
    assert sum(grew) >= 2
    assert before
    xs, ys = world_cells(small.maps, "obstacle")
    after = set(zip(np.round(xs, 3), np.round(ys, 3), strict=True))
    assert before <= after
    for layer in ("obstacle", "explored", "navigable", "free_seen"):
        a = set(zip(*(np.round(v, 3) for v in world_cells(small.maps, layer)), strict=True))
        b = set(zip(*(np.round(v, 3) for v in world_cells(big.maps, layer)), strict=True))
        assert a == b, layer


def test_update_window_does_not_follow_the_map_size() -> None:
    om = make_map(MapStack(initial_size_m=80.0))
    info = om.update(wall_depth(100.0), Pose(x=0.0, y=0.0, yaw=0.7))
    h = info.rows.stop - info.rows.start
    w = info.cols.stop - info.cols.start
    span = (CAM.max_depth * 1.4 + 1.0) / RES
    assert h < span and w < span
    assert set(info.timings_ms) >= {"project", "navigable", "total"}


def test_small_enclosed_pockets_are_filled_large_or_open_ones_not() -> None:
    om = make_map()  # fill_pockets_m2 = 1.5 -> 600 cells at 5 cm
    exp = np.ones((100, 100), bool)
    obs = np.zeros((100, 100), bool)
    exp[10:20, 10:20] = False  # 100 cells: filled
    exp[40:70, 40:70] = False  # 900 cells: kept
    exp[0:5, 80:90] = False  # touches the window border: may continue outside, kept
    exp[80:90, 10:20] = False  # 100 cells walled by obstacles: still a small pocket
    obs[79, 9:21] = obs[90, 9:21] = obs[79:91, 9] = obs[79:91, 20] = True
    om._fill_pockets(exp, obs)
    assert exp[10:20, 10:20].all()
    assert not exp[40:70, 40:70].any()
    assert not exp[0:5, 80:90].any()
    assert exp[80:90, 10:20].all()
