"""DoorTracker: fitting door segments from rendered door frames, voting, confirmation."""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
import pytest

from sapnav_bt.core.config import CameraConfig, QSSRConfig
from sapnav_bt.core.types import Pose
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.perception.answers import Detection
from sapnav_bt.qssr.doors import Door, DoorTracker

sim_gen = pytest.importorskip("sapnav_bt.sim.generator")
from sapnav_bt.sim.house import Door as SimDoor  # noqa: E402
from sapnav_bt.sim.house import House  # noqa: E402
from sapnav_bt.sim.raster import WorldRaster, rasterize_cached  # noqa: E402
from sapnav_bt.sim.render import Renderer  # noqa: E402

CAM = CameraConfig()


@pytest.fixture(scope="module")
def world() -> tuple[House, WorldRaster, Renderer]:
    house = sim_gen.generate_house(3)
    raster = rasterize_cached(house, 0.05)
    return house, raster, Renderer(raster, CAM)


def tracker(**kw: object) -> DoorTracker:
    cfg = QSSRConfig.model_validate(kw)
    return DoorTracker(MapStack(), CAM.intrinsics, CAM.height_m, CAM.max_depth, cfg)


def view(door: SimDoor, side: float, dist: float, lat: float, dyaw: float) -> Pose:
    """A pose ``dist`` in front of the door on ``side``, shifted along the wall, facing it."""
    d = door
    nx, ny = d.normal
    ax, ay = (1.0, 0.0) if d.axis == "x" else (0.0, 1.0)
    px = d.x + side * nx * dist + lat * ax
    py = d.y + side * ny * dist + lat * ay
    yaw = math.atan2(d.y - py, d.x - px) + dyaw
    return Pose(x=px, y=py, yaw=yaw)


def detect(
    raster: WorldRaster, renderer: Renderer, door: SimDoor, pose: Pose, filled: bool = False
) -> tuple[list[Detection], npt.NDArray[np.float32]]:
    """A perfect ``door`` detection (the frame's instance mask) and the depth image.

    ``filled``: one mask spanning both jambs and the opening between them (pixels that see
    through the doorway, i.e. lie behind the door plane), as some detectors return.
    """
    out = renderer.render(pose)
    iid = raster.door_iid[door.id]
    mask: npt.NDArray[np.bool_] = out.instance == iid
    if not mask.any():
        return [], out.depth
    vs, us = np.nonzero(mask)
    box = (int(us.min()), int(vs.min()), int(us.max()) + 1, int(vs.max()) + 1)
    if filled:
        h, w = mask.shape
        uu = np.mgrid[0:h, 0:w][1]
        intr = CAM.intrinsics
        dep = out.depth.astype(np.float64)
        left = (intr.cx - uu) / intr.fx
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        x = pose.x + c * dep - s * dep * left
        y = pose.y + s * dep + c * dep * left
        n = np.asarray(door.normal)
        cam_side = np.sign((pose.x - door.x) * n[0] + (pose.y - door.y) * n[1])
        behind = cam_side * ((x - door.x) * n[0] + (y - door.y) * n[1]) < 0
        inbox = np.zeros_like(mask)
        inbox[box[1] : box[3], box[0] : box[2]] = True
        mask = mask | (inbox & behind)
    return [Detection(label="door", score=0.9, box=box, mask=mask)], out.depth


def errors(
    obs_centre: tuple[float, float], obs_dir: tuple[float, float], door: SimDoor
) -> tuple[float, float]:
    ax, ay = (1.0, 0.0) if door.axis == "x" else (0.0, 1.0)
    dc = math.dist(obs_centre, (door.x, door.y))
    ang = math.degrees(math.acos(min(1.0, abs(obs_dir[0] * ax + obs_dir[1] * ay))))
    return dc, ang


@pytest.mark.parametrize("filled", [False, True])
def test_fit_from_rendered_door_frame(
    world: tuple[House, WorldRaster, Renderer], filled: bool
) -> None:
    house, raster, renderer = world
    tr = tracker()
    n_fit = 0
    for door in house.doors:
        for side, dist, lat, dyaw in (
            (1, 1.8, 0.0, 0.0),
            (-1, 2.2, 0.4, 0.15),
            (1, 1.6, -0.3, -0.1),
        ):
            pose = view(door, side, dist, lat, dyaw)
            dets, depth = detect(raster, renderer, door, pose, filled)
            if not dets:
                continue
            obs = tr.fit(dets[0], depth, pose, 0)
            if obs is None:
                continue  # truncated by the image border, or occluded
            n_fit += 1
            dc, ang = errors(obs.centre, obs.direction, door)
            assert dc <= 0.15 and ang <= 10.0, (door.id, side, dist, dc, ang)
            assert 0.5 <= obs.width <= 2.0
            assert obs.width == pytest.approx(door.width, abs=0.25)
            # the normal points to the camera's side of the wall
            to_cam = (pose.x - obs.centre[0], pose.y - obs.centre[1])
            assert obs.normal[0] * to_cam[0] + obs.normal[1] * to_cam[1] > 0
            assert abs(obs.normal[0] * obs.direction[0] + obs.normal[1] * obs.direction[1]) < 1e-6
    assert n_fit >= 8


def test_door_confirmed_after_min_votes_and_cut_segment(
    world: tuple[House, WorldRaster, Renderer],
) -> None:
    house, raster, renderer = world
    door = house.doors[0]
    tr = tracker(door_window=10, door_min_votes=3)
    poses = [
        view(door, 1, 1.8, 0.0, 0.0),
        view(door, 1, 2.0, 0.2, 0.1),
        view(door, 1, 1.7, -0.2, 0.0),
    ]
    for step, pose in enumerate(poses):
        dets, depth = detect(raster, renderer, door, pose)
        obs = tr.observe(dets, depth, pose, step)
        assert len(obs) == 1
        if step < 2:
            assert tr.doors() == []
            assert len(tr.doors(confirmed_only=False)) == 1
    (d,) = tr.doors()
    assert d.confirmed and d.votes == 3 and d.first_step == 0 and d.last_step == 2
    dc, ang = errors(d.centre, d.direction, door)
    assert dc <= 0.15 and ang <= 10.0
    (x0, y0), (x1, y1) = d.cut_segment(0.15)
    assert math.dist((x0, y0), (x1, y1)) == pytest.approx(d.width + 0.3)
    assert ((x0 + x1) / 2, (y0 + y1) / 2) == pytest.approx(d.centre)
    # the id is stable: seen again much later, still the same confirmed door
    pose = view(door, -1, 1.8, 0.0, 0.0)
    dets, depth = detect(raster, renderer, door, pose)
    tr.observe(dets, depth, pose, 100)
    (d2,) = tr.doors()
    assert d2.id == d.id and d2.votes == 4 and d2.confirmed


def test_single_view_is_not_confirmed_and_decays(
    world: tuple[House, WorldRaster, Renderer],
) -> None:
    house, raster, renderer = world
    door = house.doors[0]
    tr = tracker(door_window=5, door_min_votes=3)
    pose = view(door, 1, 1.8, 0.0, 0.0)
    dets, depth = detect(raster, renderer, door, pose)
    tr.observe(dets, depth, pose, 0)
    tr.observe(dets, depth, pose, 0)  # the same frame twice is one vote
    tr.observe(dets, depth, pose, 3)
    assert tr.doors() == []
    # two votes at steps 0 and 3, a third at 7: step 0 fell out of the window (3..7)
    tr.observe([], depth, pose, 6)
    tr.observe(dets, depth, pose, 7)
    assert tr.doors() == []
    assert tr.doors(confirmed_only=False)[0].votes == 2
    tr.observe([], depth, pose, 20)
    assert tr.doors(confirmed_only=False) == []  # decayed


def test_low_score_and_other_labels_ignored(world: tuple[House, WorldRaster, Renderer]) -> None:
    house, raster, renderer = world
    door = house.doors[0]
    tr = tracker(door_min_votes=1)
    pose = view(door, 1, 1.8, 0.0, 0.0)
    dets, depth = detect(raster, renderer, door, pose)
    weak = dets[0].model_copy(update={"score": 0.1})
    other = dets[0].model_copy(update={"label": "window"})
    assert tr.observe([weak, other], depth, pose, 0) == []
    assert tr.doors() == []


def test_two_doors_stay_apart_and_duplicates_merge(
    world: tuple[House, WorldRaster, Renderer],
) -> None:
    house, raster, renderer = world
    tr = tracker(door_min_votes=2)
    doors = house.doors[:2]
    step = 0
    for door in doors:
        seen = 0
        for side, dist, lat in ((1, 1.8, 0.0), (-1, 1.9, 0.2), (1, 2.0, 0.3), (-1, 1.6, 0.0)):
            pose = view(door, side, dist, lat, 0.0)
            dets, depth = detect(raster, renderer, door, pose)
            seen += len(tr.observe(dets, depth, pose, step))
            step += 1
        assert seen >= 2
    got = tr.doors()
    assert len(got) == 2
    assert len({d.id for d in got}) == 2


def test_cut_segment_geometry() -> None:
    d = Door(5, (1.0, 2.0), (0.0, 1.0), 0.9, (1.0, 0.0), 3, 0, 2, True)
    (x0, y0), (x1, y1) = d.cut_segment(0.15)
    assert (x0, y0) == pytest.approx((1.0, 2.0 - 0.6))
    assert (x1, y1) == pytest.approx((1.0, 2.0 + 0.6))
