"""ObjectMap: detections → clustered 3-D candidates, merging, stable ids, grid growth."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from sapnav_bt.core.config import CameraConfig, ObjectMapConfig
from sapnav_bt.core.types import Intrinsics, Pose
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.mapping.object_map import ObjectMap, largest_cluster
from sapnav_bt.perception.answers import Detection

K = Intrinsics(width=640, height=480, hfov_deg=79.0)  # the real camera: erosion is ~1 cm
CAM_H = 0.88
MAX_DEPTH = 5.0
RES = 0.05


@dataclass
class Panel:
    """A camera-facing rectangle in the camera frame: at ``depth``, ``left`` and ``z`` ranges."""

    depth: float
    left: tuple[float, float]
    z: tuple[float, float]


def render(panels: list[Panel], wall: float = 4.0) -> tuple[np.ndarray, list[np.ndarray]]:
    """Analytic z-depth of camera-facing panels in front of a wall, over a floor; panel masks."""
    vs, us = np.mgrid[0 : K.height, 0 : K.width]
    a = (K.cx - us) / K.fx  # left per metre of depth
    b = (K.cy - vs) / K.fy  # up per metre of depth
    depth = np.full(vs.shape, wall, np.float64)
    with np.errstate(divide="ignore"):
        floor = np.where(b < 0, CAM_H / -b, np.inf)
    depth = np.minimum(depth, floor)
    owner = np.full(vs.shape, -1)
    for i, p in enumerate(panels):
        left, z = p.depth * a, CAM_H + p.depth * b
        hit = (left >= p.left[0]) & (left <= p.left[1]) & (z >= p.z[0]) & (z <= p.z[1])
        hit &= p.depth < depth
        depth[hit] = p.depth
        owner[hit] = i
    depth = np.clip(depth, 0.5, MAX_DEPTH).astype(np.float32)
    return depth, [owner == i for i in range(len(panels))]


def box_of(mask: np.ndarray) -> tuple[int, int, int, int]:
    vs, us = np.nonzero(mask)
    return (int(us.min()), int(vs.min()), int(us.max()) + 1, int(vs.max()) + 1)


def world_of(pose: Pose, fwd: float, left: float) -> tuple[float, float]:
    c, s = math.cos(pose.yaw), math.sin(pose.yaw)
    return pose.x + c * fwd - s * left, pose.y + s * fwd + c * left


def _om(**kw: object) -> ObjectMap:
    cfg = ObjectMapConfig(**kw)  # type: ignore[arg-type]
    return ObjectMap(MapStack(resolution=RES), K, CAM_H, MAX_DEPTH, cfg)


def test_box_detection_gives_centre_and_top_height() -> None:
    om = _om()
    pose = Pose(x=1.0, y=2.0, yaw=0.5)
    depth, (mask,) = render([Panel(2.0, (-0.3, 0.3), (0.0, 0.7))])
    det = Detection(label="chair", score=0.8, box=box_of(mask))  # box only, no mask
    ids = om.add([det], depth, pose, step=3)
    assert ids == [0]
    cand = om.get(0)
    ex, ey = world_of(pose, 2.0, 0.0)
    assert abs(cand.centre[0] - ex) <= RES + 1e-9
    assert abs(cand.centre[1] - ey) <= RES + 1e-9
    assert cand.top_height == pytest.approx(0.7, abs=0.05)
    assert cand.label == "chair" and cand.n_detections == 1
    assert cand.first_seen == cand.last_seen == 3
    assert cand.max_score == cand.mean_score == pytest.approx(0.8)
    # footprint cells lie on the panel's floor trace
    wx, wy = om.maps.spec.cell_to_world(cand.rows, cand.cols)
    d_line = np.abs(-(wx - pose.x) * math.sin(pose.yaw) + (wy - pose.y) * math.cos(pose.yaw))
    assert float(d_line.max()) <= 0.3 + RES
    # closest point is on the panel, nearest the query
    qx, qy = world_of(pose, 0.0, 3.0)
    px, py = cand.closest_point(qx, qy)
    assert math.hypot(px - ex, py - ey) == pytest.approx(0.3, abs=2 * RES)
    assert cand.views[0].step == 3 and cand.views[0].observation is None


def test_mask_outliers_on_far_wall_are_removed() -> None:
    om = _om()
    pose = Pose(x=0.0, y=0.0, yaw=0.0)
    depth, (mask,) = render([Panel(1.5, (-0.25, 0.25), (0.2, 0.8))], wall=4.0)
    leaky = mask.copy()
    x0, y0, x1, _ = box_of(mask)
    leaky[max(0, y0 - 12) : y0, x0:x1] = True  # a strip of wall above the object
    leaky[:, x1 : x1 + 6] |= np.roll(mask, 6, axis=1)[:, x1 : x1 + 6]  # and beside it
    assert (depth[leaky & ~mask] > 3.0).sum() > 100
    ids = om.add(
        [Detection(label="lamp", score=0.6, box=box_of(leaky), mask=leaky)], depth, pose, 0
    )
    cand = om.get(ids[0])
    assert float(cand.points[:, 0].max()) < 1.6  # nothing from the wall at 4 m
    assert cand.centre[0] == pytest.approx(1.5, abs=RES)
    assert cand.top_height == pytest.approx(0.8, abs=0.05)


def test_two_views_of_one_object_merge_with_a_stable_id() -> None:
    om = _om()
    obs = []
    # the same panel (world x = 2.5, y ∈ [-0.3, 0.3], z ∈ [0, 0.6]) from two poses
    for pose in (Pose(x=0.0, y=0.0, yaw=0.0), Pose(x=0.8, y=0.4, yaw=0.0)):
        panel = Panel(2.5 - pose.x, (-0.3 - pose.y, 0.3 - pose.y), (0.0, 0.6))
        obs.append((pose, *render([panel])))
    (p1, d1, (m1,)), (p2, d2, (m2,)) = obs
    first = om.add([Detection(label="sofa", score=0.5, box=box_of(m1), mask=m1)], d1, p1, 1)
    second = om.add([Detection(label="sofa", score=0.9, box=box_of(m2), mask=m2)], d2, p2, 2)
    assert first == second == [0]
    assert len(om) == 1
    cand = om.get(0)
    assert cand.n_detections == 2
    assert (cand.first_seen, cand.last_seen) == (1, 2)
    assert cand.max_score == pytest.approx(0.9)
    assert cand.mean_score == pytest.approx(0.7)
    assert [v.step for v in cand.views] == [2, 1]  # ranked by score × area
    assert cand.centre[0] == pytest.approx(2.5, abs=RES)
    assert cand.centre[1] == pytest.approx(0.0, abs=RES)
    # another label at the same place is another candidate
    other = om.add([Detection(label="cushion", score=0.5, box=box_of(m1), mask=m1)], d1, p1, 3)
    assert other == [1]
    assert [c.id for c in om.candidates("sofa")] == [0]


def test_same_label_objects_two_metres_apart_stay_apart() -> None:
    om = _om()
    pose = Pose(x=0.0, y=0.0, yaw=0.0)
    depth, (ma, mb) = render(
        [Panel(2.5, (0.8, 1.2), (0.0, 0.5)), Panel(2.5, (-1.2, -0.8), (0.0, 0.5))]
    )
    dets = [Detection(label="box", score=0.7, box=box_of(m), mask=m) for m in (ma, mb)]
    ids = om.add(dets, depth, pose, 0)
    assert ids == [0, 1]
    ca, cb = om.get(0), om.get(1)
    assert math.dist(ca.centre, cb.centre) == pytest.approx(2.0, abs=2 * RES)
    # seeing the first again merges into it only
    assert om.add([dets[0]], depth, pose, 1) == [0]
    assert om.get(0).n_detections == 2 and om.get(1).n_detections == 1


def test_ids_are_never_reused_and_views_are_capped() -> None:
    om = _om(max_views=2)
    pose = Pose(x=0.0, y=0.0, yaw=0.0)
    depth, (m,) = render([Panel(2.0, (-0.2, 0.2), (0.0, 0.5))])
    for step, score in enumerate([0.3, 0.9, 0.5, 0.7]):
        om.add([Detection(label="tv", score=score, box=box_of(m), mask=m)], depth, pose, step)
    cand = om.get(0)
    assert [v.score for v in cand.views] == [0.9, 0.7]
    om.remove(0)
    assert 0 not in om and om.candidates() == []
    with pytest.raises(KeyError):
        om.get(0)
    assert om.add([Detection(label="tv", score=0.5, box=box_of(m), mask=m)], depth, pose, 9) == [1]


def test_too_few_points_or_no_depth_is_skipped() -> None:
    om = _om(min_points=50)
    pose = Pose(x=0.0, y=0.0, yaw=0.0)
    depth, (m,) = render([Panel(4.5, (-0.02, 0.02), (0.8, 0.84))], wall=MAX_DEPTH)
    assert om.add([Detection(label="cup", score=0.5, box=box_of(m), mask=m)], depth, pose, 0) == []
    far = np.full((K.height, K.width), MAX_DEPTH, np.float32)  # nothing within range
    det = Detection(label="cup", score=0.5, box=(10, 10, 60, 60))
    assert om.add([det], far, pose, 0) == []
    assert len(om) == 0


def test_footprint_follows_map_growth() -> None:
    om = _om()
    pose = Pose(x=0.0, y=0.0, yaw=0.3)
    depth, (m,) = render([Panel(2.0, (-0.3, 0.3), (0.0, 0.6))])
    om.add([Detection(label="bed", score=0.5, box=box_of(m), mask=m)], depth, pose, 0)
    cand = om.get(0)
    before = om.maps.spec.cell_to_world(cand.rows, cand.cols)
    centre = cand.centre
    assert om.maps.ensure_covers(-30.0, -25.0, 1.0, 1.0)  # grows left and down: cells shift
    after = om.maps.spec.cell_to_world(cand.rows, cand.cols)
    np.testing.assert_allclose(after[0], before[0], atol=1e-9)
    np.testing.assert_allclose(after[1], before[1], atol=1e-9)
    assert cand.centre == centre
    assert om.maps.spec.contains(cand.rows, cand.cols).all()
    # a later merge recomputes on the grown grid consistently
    om.add([Detection(label="bed", score=0.6, box=box_of(m), mask=m)], depth, pose, 1)
    r, c = om.maps.spec.world_to_cell(cand.points[:, 0], cand.points[:, 1])
    assert set(zip(r.tolist(), c.tolist(), strict=True)) == set(
        zip(cand.rows.tolist(), cand.cols.tolist(), strict=True)
    )


def test_largest_cluster_keeps_the_biggest_blob() -> None:
    rng = np.random.default_rng(1)
    a = rng.normal((0.0, 0.0, 0.5), 0.05, size=(300, 3))
    b = rng.normal((3.0, 0.0, 0.5), 0.05, size=(40, 3))
    kept = largest_cluster(np.concatenate([a, b]), 0.2)
    assert kept.shape[0] == 300
    assert float(kept[:, 0].max()) < 1.0


def test_simulated_render_of_a_box() -> None:
    """The simulator's renderer (test-side only) gives a candidate on the true object."""
    from sapnav_bt.sim.house import Area, House, HouseObject, Room, Wall
    from sapnav_bt.sim.raster import rasterize
    from sapnav_bt.sim.render import Renderer

    house = House(
        rooms=[Room(id="r", areas=[Area(type="living room", rects=[(0.0, 0.0, 5.0, 4.0)])])],
        walls=[
            Wall(id="s", x0=0, y0=0, x1=5, y1=0),
            Wall(id="n", x0=0, y0=4, x1=5, y1=4),
            Wall(id="w", x0=0, y0=0, x1=0, y1=4),
            Wall(id="e", x0=5, y0=0, x1=5, y1=4),
        ],
        doors=[],
        objects=[
            HouseObject(
                id="box1",
                category="box",
                room="r",
                x=2.5,
                y=2.0,
                width=0.5,
                depth=0.5,
                top=0.5,
                colour="red",
                material="wood",
                size="medium",
                shape="square",
            )
        ],
    )
    cam = CameraConfig(width=K.width, height=K.height, hfov_deg=K.hfov_deg, height_m=CAM_H)
    raster = rasterize(house)
    out = Renderer(raster, cam).render(Pose(x=0.8, y=1.7, yaw=0.15))
    mask = out.instance == raster.object_iid["box1"]
    om = _om()
    ids = om.add(
        [Detection(label="box", score=0.9, box=box_of(mask), mask=mask)],
        out.depth,
        Pose(x=0.8, y=1.7, yaw=0.15),
        0,
    )
    cand = om.get(ids[0])
    assert 2.25 - RES <= cand.centre[0] <= 2.75 + RES
    assert 1.75 - RES <= cand.centre[1] <= 2.25 + RES
    assert cand.top_height == pytest.approx(0.5, abs=0.05)
    x0, y0, x1, y1 = cand.bounds_xy
    assert x0 > 2.25 - 2 * RES and x1 < 2.75 + 2 * RES
    assert y0 > 1.75 - 2 * RES and y1 < 2.25 + 2 * RES


# -- projecting a candidate into a frame whose detector missed it (AVV's candidate crop) -----
def _candidate_seen_from(pose: Pose, panel: Panel) -> tuple[ObjectMap, int]:
    om = _om()
    depth, (mask,) = render([panel])
    (cid,) = om.add(
        [Detection(label="vase", score=0.6, box=box_of(mask), mask=mask)], depth, pose, 0
    )
    return om, cid


def test_projection_covers_the_object_from_a_new_pose() -> None:
    first = Pose(x=0.0, y=0.0, yaw=0.0)
    om, cid = _candidate_seen_from(first, Panel(2.5, (-0.3, 0.3), (0.2, 0.8)))
    cand = om.get(cid)
    # a step closer and sideways: the same panel, now at 1.7 m and offset to the left
    second = Pose(x=0.8, y=-0.4, yaw=0.0)
    depth, (truth,) = render([Panel(2.5 - second.x, (-0.3 - second.y, 0.3 - second.y), (0.2, 0.8))])
    det = om.project(cand, depth, second)
    assert det is not None
    assert det.label == "vase" and det.score == pytest.approx(0.6)
    assert det.mask is not None and det.mask.shape == depth.shape
    inter = np.count_nonzero(det.mask & truth)
    union = np.count_nonzero(det.mask | truth)
    assert inter / union > 0.6  # the region is the object, not its surroundings
    assert np.count_nonzero(det.mask & ~truth) < 0.2 * np.count_nonzero(det.mask)
    x0, y0, x1, y1 = det.box
    assert det.mask[y0:y1, x0:x1].any() and not det.mask[:, :x0].any()


def test_projection_is_none_when_occluded_out_of_frame_or_absent() -> None:
    first = Pose(x=0.0, y=0.0, yaw=0.0)
    panel = Panel(2.5, (-0.3, 0.3), (0.2, 0.8))
    om, cid = _candidate_seen_from(first, panel)
    cand = om.get(cid)
    # a screen in front hides it
    depth, _ = render([panel, Panel(1.0, (-0.8, 0.8), (0.0, 1.5))])
    assert om.project(cand, depth, first) is None
    # turned away: behind the camera
    depth, _ = render([])
    assert om.project(cand, depth, Pose(x=0.0, y=0.0, yaw=math.pi)) is None
    # the object is gone (only the far wall at its pixels): nothing at its depth
    assert om.project(cand, depth, first) is None
    # wrong depth shape is an error that names the field
    with pytest.raises(Exception, match="depth"):
        om.project(cand, np.zeros((10, 10), np.float32), first)
