"""RoomSegmenter on hand-built maps and on a generated house (ground truth scores it).

Hand-built maps write the ``explored`` / ``obstacle`` / ``navigable`` layers directly; the
simulator is used only to build inputs and to score the result (the agent code never sees it).
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np
import numpy.typing as npt
import pytest

from sapnav_bt.core.config import CameraConfig, QSSRConfig
from sapnav_bt.core.types import Pose
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.perception.answers import Detection
from sapnav_bt.qssr.doors import Door, DoorTracker
from sapnav_bt.qssr.segmentation import ROOM_ID, RoomSegmenter
from sapnav_bt.sim.house import Door as SimDoor
from sapnav_bt.sim.house import House

RES = 0.05


def make_maps(size_m: float = 14.0) -> MapStack:
    """An empty MapStack centred on the origin with the ObstacleMap layers."""
    maps = MapStack(resolution=RES, centre=(0.0, 0.0), initial_size_m=size_m)
    for name in ("explored", "obstacle", "navigable", "free_seen"):
        maps.add_layer(name, np.bool_, False)
    return maps


def box(maps: MapStack, x0: float, y0: float, x1: float, y1: float) -> tuple[slice, slice]:
    """Cells whose centres lie in the box."""
    spec = maps.spec
    r0, c0 = spec.cell_of(x0 + RES / 2, y0 + RES / 2)
    r1, c1 = spec.cell_of(x1 - RES / 2, y1 - RES / 2)
    return slice(r0, r1 + 1), slice(c0, c1 + 1)


def paint_room(maps: MapStack, x0: float, y0: float, x1: float, y1: float) -> None:
    """Mark a rectangle explored; walls (0.1 m) on its border are obstacles."""
    maps["explored"][box(maps, x0, y0, x1, y1)] = True
    t = 0.1
    for b in (
        (x0 - t, y0 - t, x1 + t, y0),
        (x0 - t, y1, x1 + t, y1 + t),
        (x0 - t, y0 - t, x0, y1 + t),
        (x1, y0 - t, x1 + t, y1 + t),
    ):
        maps["obstacle"][box(maps, *b)] = True
    finish(maps)


def finish(maps: MapStack) -> None:
    """Derive ``navigable`` and keep obstacles out of ``explored`` (as the ObstacleMap does)."""
    explored = maps["explored"]
    explored &= ~maps["obstacle"]
    maps["navigable"][:] = explored


def open_gap(maps: MapStack, x0: float, y0: float, x1: float, y1: float) -> None:
    """Knock a doorway / opening out of a wall: free and explored."""
    b = box(maps, x0, y0, x1, y1)
    maps["obstacle"][b] = False
    maps["explored"][b] = True
    finish(maps)


def door(did: int, centre: tuple[float, float], along_y: bool, width: float = 0.9) -> Door:
    """A confirmed door in a wall running along y (``along_y``) or along x."""
    d = (0.0, 1.0) if along_y else (1.0, 0.0)
    n = (1.0, 0.0) if along_y else (0.0, 1.0)
    return Door(did, centre, d, width, n, 3, 0, 2, True)


def two_rooms() -> MapStack:
    """Room A x∈[-4,0], room B x∈[0,4] (y∈[-2,2]), a 0.9 m doorway at (0, 0)."""
    maps = make_maps()
    paint_room(maps, -4.0, -2.0, -0.05, 2.0)
    paint_room(maps, 0.05, -2.0, 4.0, 2.0)
    open_gap(maps, -0.15, -0.45, 0.15, 0.45)
    return maps


def test_two_rooms_split_only_once_door_confirmed() -> None:
    maps = two_rooms()
    seg = RoomSegmenter(maps, QSSRConfig())
    seg.update([], (-2.0, 0.0), 0)
    assert len(seg.rooms()) == 1
    assert seg.room_at(-2.0, 0.0) == seg.room_at(2.0, 0.0)
    unconfirmed = Door(0, (0.0, 0.0), (0.0, 1.0), 0.9, (1.0, 0.0), 1, 1, 1, False)
    seg.update([unconfirmed], (-2.0, 0.0), 1)
    assert len(seg.rooms()) == 1
    seg.update([door(0, (0.0, 0.0), True)], (-2.0, 0.0), 2)
    rooms = seg.rooms()
    assert len(rooms) == 2
    a, b = seg.room_at(-2.0, 0.0), seg.room_at(2.0, 0.0)
    assert a is not None and b is not None and a != b
    # each room covers its floor up to the walls
    for rid, x0 in ((a, -4.0), (b, 0.05)):
        assert seg.area_m2(rid) == pytest.approx(3.95 * 4.0, rel=0.08)
        assert seg.room(rid).bbox[0] == pytest.approx(x0, abs=0.2)
    assert maps[ROOM_ID].dtype == np.int32
    rr, _cc = seg.cells_of(a)
    assert rr.size == seg.room(a).cells


def test_open_plan_stays_one_room() -> None:
    maps = make_maps()
    paint_room(maps, -4.0, -2.0, 4.0, 2.0)  # 32 m², below the fallback limit
    seg = RoomSegmenter(maps, QSSRConfig())
    up = seg.update([], (-3.0, 0.0), 0)
    assert len(seg.rooms()) == 1
    assert up.new_rooms == [seg.rooms()[0].id]
    assert seg.room_at(3.5, 1.5) == seg.room_at(-3.5, -1.5)


def test_ids_stable_as_room_grows() -> None:
    maps = make_maps()
    seg = RoomSegmenter(maps, QSSRConfig())
    maps["obstacle"][box(maps, -4.1, -2.1, 4.1, -2.0)] = True
    maps["obstacle"][box(maps, -4.1, 2.0, 4.1, 2.1)] = True
    ids = []
    for k, x1 in enumerate((-2.0, -1.0, 0.0, 1.0, 2.0, 3.0)):
        maps["explored"][box(maps, -4.0, -2.0, x1, 2.0)] = True
        finish(maps)
        up = seg.update([], (-3.0, 0.0), k)
        ids.append(seg.room_at(-3.0, 0.0))
        assert len(seg.rooms()) == 1
        if k:
            assert ids[-1] in up.grown_rooms
    assert len(set(ids)) == 1
    assert ids[0] is not None
    room = seg.room(ids[0])
    assert room.area_m2 == pytest.approx(7.0 * 4.0, rel=0.08)
    assert room.version >= 1
    assert room.entry_door is None


def test_split_by_new_door_keeps_id_on_larger_part_and_fires_entered() -> None:
    maps = make_maps()
    paint_room(maps, -5.0, -2.0, -0.05, 2.0)  # larger (≈ 20 m²)
    paint_room(maps, 0.05, -2.0, 3.0, 2.0)  # smaller (≈ 12 m²)
    open_gap(maps, -0.15, -0.45, 0.15, 0.45)
    seg = RoomSegmenter(maps, QSSRConfig())
    seg.update([], (1.5, 0.0), 0)  # agent in the smaller part
    (only,) = seg.rooms()
    d = door(7, (0.0, 0.0), True)
    up = seg.update([d], (1.5, 0.0), 1)
    assert seg.room_at(-2.5, 0.0) == only.id  # the larger part keeps the id
    small = seg.room_at(1.5, 0.0)
    assert small is not None and small != only.id
    assert small in up.new_rooms
    # walk from the small room through the door into the large one
    events = []
    for k, x in enumerate(np.linspace(1.0, -1.0, 9)):
        events.append(seg.update([d], (float(x), 0.0), 2 + k).entered)
    entered = [e for e in events if e is not None]
    assert entered == [only.id]
    # ...and back: the small room now records its entry door and inward normal
    for k, x in enumerate(np.linspace(-1.0, 1.0, 9)):
        ev = seg.update([d], (float(x), 0.0), 20 + k).entered
        if ev is not None:
            assert ev == small
    room = seg.room(small)
    assert room.entry_door is not None and room.entry_door.id == 7
    assert room.inward_normal == pytest.approx((1.0, 0.0))
    assert seg.room(only.id).inward_normal == pytest.approx((-1.0, 0.0))


def test_ids_never_reused() -> None:
    maps = two_rooms()
    seg = RoomSegmenter(maps, QSSRConfig())
    seg.update([door(0, (0.0, 0.0), True)], (-2.0, 0.0), 0)
    first = {r.id for r in seg.rooms()}
    seg.update([], (-2.0, 0.0), 10)  # cannot happen in use (doors stay); rooms merge
    assert len(seg.rooms()) == 1
    seg.update([door(0, (0.0, 0.0), True)], (-2.0, 0.0), 20)
    again = {r.id for r in seg.rooms()}
    assert len(again) == 2
    gone = first - again
    assert all(r not in gone for r in again - first)


def test_small_fragments_merge_into_neighbour() -> None:
    maps = two_rooms()
    # a 0.5 m² alcove cut off from room A by a spurious "door" line
    seg = RoomSegmenter(maps, QSSRConfig())
    fake = door(3, (-3.5, 1.5), False, width=1.2)  # cuts a 0.5 × 0.5 m corner
    seg.update([door(0, (0.0, 0.0), True), fake], (-2.0, 0.0), 0)
    assert len(seg.rooms()) == 2
    assert seg.room_at(-3.9, 1.9) == seg.room_at(-2.0, 0.0)


def test_doorless_huge_space_is_split_by_fallback() -> None:
    maps = make_maps(24.0)
    # two 6 × 5 m halls joined by a 1.2 m wide, 1 m long passage (no door detected): 61 m²
    paint_room(maps, -7.0, -2.5, -1.0, 2.5)
    paint_room(maps, 1.0, -2.5, 7.0, 2.5)
    maps["explored"][box(maps, -1.1, -0.6, 1.1, 0.6)] = True
    maps["obstacle"][box(maps, -1.1, -0.6, 1.1, 0.6)] = False
    maps["obstacle"][box(maps, -1.0, 0.6, 1.0, 0.7)] = True
    maps["obstacle"][box(maps, -1.0, -0.7, 1.0, -0.6)] = True
    finish(maps)
    cfg = QSSRConfig()
    seg = RoomSegmenter(maps, cfg)
    seg.update([], (-4.0, 0.0), 0)
    rooms = seg.rooms()
    assert len(rooms) == 2
    assert seg.room_at(-4.0, 0.0) != seg.room_at(4.0, 0.0)
    assert all(r.area_m2 < cfg.fallback_split_area_m2 for r in rooms)
    # an open plan below the limit is not split
    cfg2 = QSSRConfig(fallback_split_area_m2=80.0)
    seg2 = RoomSegmenter(maps, cfg2)
    seg2.update([], (-4.0, 0.0), 0)
    assert len(seg2.rooms()) == 1


def test_recompute_policy_and_incremental_growth() -> None:
    maps = make_maps()
    seg = RoomSegmenter(maps, QSSRConfig(), recompute_every=5)
    maps["explored"][box(maps, -3.0, -2.0, 0.0, 2.0)] = True
    finish(maps)
    fulls = []
    for k in range(10):
        maps["explored"][box(maps, -3.0, -2.0, 0.1 * (k + 1), 2.0)] = True
        finish(maps)
        up = seg.update([], (-2.0, 0.0), k)
        fulls.append(up.full_recompute)
        # incremental steps still cover the newly explored strip
        assert seg.room_at(0.1 * (k + 1) - 0.02, 0.0) is not None
    assert fulls == [True, False, False, False, False, True, False, False, False, False]
    # the agent on an uncovered cell forces a full pass
    maps["explored"][box(maps, 3.0, -1.0, 4.0, 1.0)] = True
    finish(maps)
    assert seg.update([], (3.5, 0.0), 10).full_recompute


def test_map_growth_keeps_rooms() -> None:
    maps = two_rooms()
    seg = RoomSegmenter(maps, QSSRConfig())
    seg.update([door(0, (0.0, 0.0), True)], (-2.0, 0.0), 0)
    a = seg.room_at(-2.0, 0.0)
    maps.ensure_covers(-20.0, -1.0, 0.0, 1.0)
    seg.update([door(0, (0.0, 0.0), True)], (-2.0, 0.0), 1)
    assert seg.room_at(-2.0, 0.0) == a
    assert len(seg.rooms()) == 2


# -- simulator end-to-end ---------------------------------------------------------------------


def _door_views(
    door_x: float, door_y: float, normal: tuple[float, float], axis: str
) -> Iterator[Pose]:
    dx, dy = (1.0, 0.0) if axis == "x" else (0.0, 1.0)
    for sgn in (1.0, -1.0):
        for dist, lat in ((1.8, 0.0), (2.1, 0.3), (1.6, -0.3)):
            px = door_x + sgn * normal[0] * dist + lat * dx
            py = door_y + sgn * normal[1] * dist + lat * dy
            yaw = math.atan2(door_y - py, door_x - px)
            yield Pose(x=px, y=py, yaw=yaw)


def _three_adjacent_rooms(house: House) -> tuple[list[str], list[SimDoor]] | None:
    """Three rooms A, B, C with doors A–B and (A or B)–C, none open-plan-joined otherwise."""
    ids = [r.id for r in house.rooms]
    for d1 in house.doors:
        for d2 in house.doors:
            if d1.id == d2.id:
                continue
            common = set(d1.rooms) & set(d2.rooms)
            trio = set(d1.rooms) | set(d2.rooms)
            if len(common) == 1 and len(trio) == 3:
                inner = [d for d in house.doors if set(d.rooms) <= trio]
                if len(inner) == 2:
                    return [i for i in ids if i in trio], inner
    return None


@pytest.mark.parametrize("seed", [3, 11])
def test_generated_house_three_rooms_iou(seed: int) -> None:
    sim_gen = pytest.importorskip("sapnav_bt.sim.generator")
    from sapnav_bt.sim.raster import rasterize_cached
    from sapnav_bt.sim.render import Renderer

    house = sim_gen.generate_house(seed)
    found = _three_adjacent_rooms(house)
    assert found is not None
    room_ids, doors = found
    raster = rasterize_cached(house, RES)
    cam = CameraConfig()
    x0, y0, x1, y1 = house.bounds
    maps = MapStack(resolution=RES, centre=((x0 + x1) / 2, (y0 + y1) / 2), initial_size_m=4.0)
    for name in ("explored", "obstacle", "navigable", "free_seen"):
        maps.add_layer(name, np.bool_, False)
    maps.ensure_covers(x0 - 1, y0 - 1, x1 + 1, y1 + 1)
    rspec = raster.spec
    rr, cc = np.mgrid[0 : rspec.rows, 0 : rspec.cols]
    wx, wy = rspec.cell_to_world(rr, cc)
    mr, mc = maps.spec.world_to_cell(wx, wy)
    idx = [i for i, r in enumerate(house.rooms) if r.id in room_ids]
    in_rooms = np.isin(raster.room_index, idx)
    floor = in_rooms & (raster.top <= 0.0)
    near = np.zeros_like(floor)
    ys, xs = np.nonzero(in_rooms)
    near[max(ys.min() - 4, 0) : ys.max() + 5, max(xs.min() - 4, 0) : xs.max() + 5] = True
    obstacle = (raster.top > 0.1) & near
    maps["explored"][mr[floor], mc[floor]] = True
    maps["obstacle"][mr[obstacle], mc[obstacle]] = True
    finish(maps)

    tracker = DoorTracker(maps, cam.intrinsics, cam.height_m, cam.max_depth, QSSRConfig())
    renderer = Renderer(raster, cam)
    step = 0
    for d in doors:
        for pose in _door_views(d.x, d.y, d.normal, d.axis):
            out = renderer.render(pose)
            mask: npt.NDArray[np.bool_] = out.instance == raster.door_iid[d.id]
            dets = []
            if mask.any():
                vs, us = np.nonzero(mask)
                b = (int(us.min()), int(vs.min()), int(us.max()) + 1, int(vs.max()) + 1)
                dets.append(Detection(label="door", score=0.9, box=b, mask=mask))
            tracker.observe(dets, out.depth, pose, step)
            step += 1
    confirmed = tracker.doors()
    assert len(confirmed) == 2

    seg = RoomSegmenter(maps, QSSRConfig())
    start = house.room(room_ids[0])
    sx, sy = start.areas[0].rects[0][0] + 1.0, start.areas[0].rects[0][1] + 1.0
    seg.update(confirmed, (sx, sy), step)
    assert len(seg.rooms()) == 3
    lab = maps[ROOM_ID][mr, mc]
    for i in idx:
        truth = floor & (raster.room_index == i)
        vals, cnt = np.unique(lab[truth], return_counts=True)
        best = int(vals[int(np.argmax(cnt))])
        assert best >= 0
        pred = lab == best
        iou = (pred & truth).sum() / (pred | truth).sum()
        assert iou >= 0.7, (house.rooms[i].id, iou)
