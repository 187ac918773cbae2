"""Tests of the seeded house generator: layout, walls, doors, furniture and attributes.

Geometry is checked on the real raster (``sim.raster.rasterize``), the same grids the
renderer, the dynamics and the metrics use.
"""

from __future__ import annotations

import math
from collections import Counter, deque
from functools import cache
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError
from scipy import ndimage

from sapnav_bt.core.errors import SapNavError
from sapnav_bt.core.vocabulary import load_vocabulary
from sapnav_bt.sim.generator import GeneratorConfig, generate_house, load_furniture_table
from sapnav_bt.sim.house import House, HouseObject
from sapnav_bt.sim.raster import WorldRaster, convex_polygon_mask, rasterize

AGENT_RADIUS = 0.18
N_STATS = 60
seeds = st.integers(min_value=0, max_value=2**31 - 1)


@cache
def house(seed: int) -> House:
    return generate_house(seed)


@cache
def raster(seed: int) -> WorldRaster:
    return rasterize(house(seed))


@cache
def stats_houses() -> tuple[House, ...]:
    return tuple(house(s) for s in range(N_STATS))


def walkable(r: WorldRaster) -> npt.NDArray[np.bool_]:
    """Free floor eroded by the agent radius."""
    free = (r.top < 0.05) & (r.room_index >= 0)
    dist = ndimage.distance_transform_edt(np.pad(free, 1))[1:-1, 1:-1] * r.spec.resolution
    return np.asarray(dist > AGENT_RADIUS)


def wall_cells(r: WorldRaster) -> npt.NDArray[np.bool_]:
    wall_ids = np.array([i for i, info in r.instances.items() if info.kind == "wall"])
    return np.asarray(np.isin(r.layer_id, wall_ids).any(axis=2) & (r.top > 0))


def in_parent(child: HouseObject, parent: HouseObject) -> bool:
    """Every footprint corner of ``child`` lies inside ``parent``'s footprint."""
    c, s = math.cos(parent.front_yaw), math.sin(parent.front_yaw)
    for x, y in child.corners():
        dx, dy = x - parent.x, y - parent.y
        a, b = c * dx + s * dy, -s * dx + c * dy  # along front (depth), across (width)
        ha, hb = parent.depth / 2.0, parent.width / 2.0
        if parent.footprint_shape == "round":
            if (a / ha) ** 2 + (b / hb) ** 2 > 1.0 + 1e-6:
                return False
        elif abs(a) > ha + 1e-6 or abs(b) > hb + 1e-6:
            return False
    return True


# -- layout ------------------------------------------------------------------------------


@settings(max_examples=25, deadline=None)
@given(seeds)
def test_rooms_count_area_types(seed: int) -> None:
    h = house(seed)
    assert h.name == f"house-{seed}" and h.seed == seed
    assert 5 <= len(h.rooms) <= 14
    assert 50.0 <= h.floor_area_m2 <= 250.0
    types = [a.type for r in h.rooms for a in r.areas]
    assert "kitchen" in types and "bathroom" in types
    assert 1 <= types.count("bedroom") <= 4
    for room in h.rooms:
        x0, y0, x1, y1 = room.bounds
        assert math.isclose((x1 - x0) * (y1 - y0), room.area_m2, rel_tol=1e-6)  # rectangular
        limit = 1.2 if room.type == "closet" else 1.95
        for a in room.areas:
            for ax0, ay0, ax1, ay1 in a.rects:
                assert min(ax1 - ax0, ay1 - ay0) >= limit
        rects = room.rects
        for i, p in enumerate(rects):  # areas of one room do not overlap
            for q in rects[i + 1 :]:
                assert (
                    min(p[2], q[2]) - max(p[0], q[0]) <= 1e-9
                    or min(p[3], q[3]) - max(p[1], q[1]) <= 1e-9
                )


def test_deterministic() -> None:
    for seed in (0, 7, 12345):
        a, b = generate_house(seed), generate_house(seed)
        assert a.model_dump() == b.model_dump()
    assert generate_house(1).model_dump() != generate_house(2).model_dump()


def test_speed() -> None:
    import time

    load_furniture_table()  # parsed once per process, not per house
    classic = GeneratorConfig(furnishing="classic")
    t0 = time.perf_counter()
    for seed in range(1000, 1010):
        generate_house(seed, classic)
    assert (time.perf_counter() - t0) / 10 < 1.0
    # the dense world (the default) places about 2.6 times the objects, each floor-standing one
    # checked for connectivity: a looser bound
    t0 = time.perf_counter()
    for seed in range(1000, 1010):
        generate_house(seed)
    assert (time.perf_counter() - t0) / 10 < 2.0


# -- walls and doors ------------------------------------------------------------------------


def _boundary_segments(h: House) -> list[tuple[str, float, float, float]]:
    out = []
    for w in h.walls:
        assert math.isclose(w.thickness, 0.1)
        if math.isclose(w.y0, w.y1):
            out.append(("x", w.y0, min(w.x0, w.x1), max(w.x0, w.x1)))
        else:
            assert math.isclose(w.x0, w.x1)
            out.append(("y", w.x0, min(w.y0, w.y1), max(w.y0, w.y1)))
    return out


@settings(max_examples=25, deadline=None)
@given(seeds)
def test_walls_and_doors(seed: int) -> None:
    h = house(seed)
    segs = _boundary_segments(h)
    for room in h.rooms:  # every room edge is walled: probe points just outside each edge
        x0, y0, x1, y1 = room.bounds
        for t in np.linspace(0.1, 0.9, 7):
            for axis, c, s in (
                ("x", y0, x0 + t * (x1 - x0)),
                ("x", y1, x0 + t * (x1 - x0)),
                ("y", x0, y0 + t * (y1 - y0)),
                ("y", x1, y0 + t * (y1 - y0)),
            ):
                assert any(
                    a == axis and math.isclose(cc, c) and s0 <= s <= s1 for a, cc, s0, s1 in segs
                ), (room.id, axis, c, s)
        for area in room.areas:  # no wall between areas of the same room
            for ax0, ay0, ax1, ay1 in area.rects:
                for axis, c, s0, s1 in (
                    ("x", ay0, ax0, ax1),
                    ("x", ay1, ax0, ax1),
                    ("y", ax0, ay0, ay1),
                    ("y", ax1, ay0, ay1),
                ):
                    on_room_edge = math.isclose(
                        c,
                        y0
                        if axis == "x" and c < (y0 + y1) / 2
                        else y1
                        if axis == "x"
                        else x0
                        if c < (x0 + x1) / 2
                        else x1,
                    )
                    if not on_room_edge:
                        mid = (s0 + s1) / 2
                        assert not any(
                            a == axis and math.isclose(cc, c) and q0 < mid < q1
                            for a, cc, q0, q1 in segs
                        )
    for d in h.doors:
        assert 0.8 - 1e-9 <= d.width <= 1.0 + 1e-9
        nx, ny = d.normal
        sides = [
            h.room_at(d.x + nx * 0.3, d.y + ny * 0.3),
            h.room_at(d.x - nx * 0.3, d.y - ny * 0.3),
        ]
        assert sorted(r.id for r in sides if r is not None) == sorted(d.rooms)
        # the door lies on a wall with >= 0.3 m of wall each side of the gap
        along = d.x if d.axis == "x" else d.y
        fixed = d.y if d.axis == "x" else d.x
        host = [
            s
            for s in segs
            if s[0] == d.axis and math.isclose(s[1], fixed) and s[2] <= along <= s[3]
        ]
        assert len(host) == 1
        _, _, s0, s1 = host[0]
        assert along - d.width / 2 - s0 >= 0.3 - 1e-6
        assert s1 - (along + d.width / 2) >= 0.3 - 1e-6


@settings(max_examples=25, deadline=None)
@given(seeds)
def test_door_graph_connected(seed: int) -> None:
    h = house(seed)
    adj: dict[str, set[str]] = {r.id: set() for r in h.rooms}
    for d in h.doors:
        adj[d.rooms[0]].add(d.rooms[1])
        adj[d.rooms[1]].add(d.rooms[0])
    seen = {h.rooms[0].id}
    todo = deque(seen)
    while todo:
        for n in adj[todo.popleft()] - seen:
            seen.add(n)
            todo.append(n)
    assert seen == set(adj)


def test_hallways_connect_several_rooms() -> None:
    degrees = [
        sum(r.id in d.rooms for d in h.doors)
        for h in stats_houses()
        for r in h.rooms
        if r.type == "hallway"
    ]
    assert degrees and sum(degrees) / len(degrees) >= 2.5


@settings(max_examples=12, deadline=None)
@given(seeds)
def test_physically_connected(seed: int) -> None:
    r = raster(seed)
    walk = walkable(r)
    labels, _ = ndimage.label(walk)
    ids_per_room = []
    for ri in range(len(r.house.rooms)):
        ids = set(np.unique(labels[(r.room_index == ri) & walk]).tolist()) - {0}
        assert ids, f"room {r.house.rooms[ri].id} has no walkable floor"
        ids_per_room.append(ids)
    # one component reaches every room
    common = set.intersection(*ids_per_room)
    assert common, "no walkable component reaches every room"
    main = common.pop()
    # every floor-standing object can be approached from the main component
    for o in r.house.objects:
        if o.on is None and not o.wall_mounted and o.top >= 0.05:
            x0, y0 = min(p[0] for p in o.corners()), min(p[1] for p in o.corners())
            x1, y1 = max(p[0] for p in o.corners()), max(p[1] for p in o.corners())
            m = AGENT_RADIUS + 0.35
            rr, cc = convex_polygon_mask(
                r.spec, [(x0 - m, y0 - m), (x1 + m, y0 - m), (x1 + m, y1 + m), (x0 - m, y1 + m)]
            )
            assert np.any(labels[rr, cc] == main), o.id


# -- objects ----------------------------------------------------------------------------


@settings(max_examples=12, deadline=None)
@given(seeds)
def test_objects_placed_cleanly(seed: int) -> None:
    h = house(seed)
    r = raster(seed)
    walls = wall_cells(r)
    by_id = {o.id: o for o in h.objects}
    voc = load_vocabulary()
    for o in h.objects:
        assert o.category != "door" and o.category in voc.categories
        room = h.room(o.room)
        assert room.contains(o.x, o.y)
        if o.wall_mounted:
            assert 0.05 <= o.depth <= 0.1 + 1e-9 and o.top <= h.wall_height
            rr, cc = convex_polygon_mask(r.spec, o.footprint_polygon())
            assert walls[rr, cc].any(), f"{o.id} does not touch a wall"
            assert r.object_iid[o.id] in set(r.layer_id[rr, cc].ravel().tolist())
            continue
        if o.on is not None:
            parent = by_id[o.on]
            assert parent.room == o.room
            assert math.isclose(o.bottom, parent.top, abs_tol=1e-6)
            assert in_parent(o, parent), (o.id, parent.id)
            continue
        assert o.bottom == 0.0
        rr, cc = convex_polygon_mask(r.spec, o.footprint_polygon())
        assert not walls[rr, cc].any(), f"{o.id} stands in a wall"
        assert (r.room_index[rr, cc] == h.rooms.index(room)).all(), f"{o.id} leaves its room"
    # floor-standing objects do not overlap each other
    floor = [o for o in h.objects if o.on is None and not o.wall_mounted]
    for i, a in enumerate(floor):
        ax = [p[0] for p in a.corners()]
        ay = [p[1] for p in a.corners()]
        for b in floor[i + 1 :]:
            bx = [p[0] for p in b.corners()]
            by = [p[1] for p in b.corners()]
            assert (
                min(max(ax), max(bx)) - max(min(ax), min(bx)) <= 1e-6
                or min(max(ay), max(by)) - max(min(ay), min(by)) <= 1e-6
            ), (a.id, b.id)
    # doors are kept clear on both sides
    for d in h.doors:
        hw = d.width / 2
        zone = (
            (d.x - hw, d.y - 0.75, d.x + hw, d.y + 0.75)
            if d.axis == "x"
            else (d.x - 0.75, d.y - hw, d.x + 0.75, d.y + hw)
        )
        for o in floor:
            if o.top < 0.05:
                continue
            xs = [p[0] for p in o.corners()]
            ys = [p[1] for p in o.corners()]
            assert (
                max(xs) <= zone[0] or min(xs) >= zone[2] or max(ys) <= zone[1] or min(ys) >= zone[3]
            ), (o.id, d.id)
    # rooms are not filled
    for room in h.rooms:
        covered = sum(o.width * o.depth for o in floor if o.room == room.id and o.top >= 0.05)
        assert covered <= 0.45 * room.area_m2, room.id


def test_required_furniture() -> None:
    needs = {
        "bedroom": ["bed"],
        "bathroom": ["toilet"],
        "kitchen": ["stove", "refrigerator"],
        "living room": ["sofa"],
        "office": ["desk", "office chair"],
        "laundry room": ["washing machine"],
        "nursery": ["crib"],
        "dining room": ["dining table", "chair"],
    }
    misses = 0
    total = 0
    for h in stats_houses():
        for room in h.rooms:
            cats = {o.category for o in h.objects if o.room == room.id}
            for t in room.types:
                for c in needs.get(t, []):
                    total += 1
                    misses += c not in cats
    assert misses <= 0.01 * total


def test_statistics_over_seeds() -> None:
    hs = stats_houses()
    open_plan = sum(any(r.is_open_plan for r in h.rooms) for h in hs)
    assert open_plan >= len(hs) / 3
    for h in hs:
        for r in h.rooms:
            if r.is_open_plan:
                assert 2 <= len(r.areas) <= 3 and len(set(r.types)) == len(r.areas)
    repeated = 0
    for h in hs:
        types = Counter(r.type for r in h.rooms)
        repeated += types["bedroom"] >= 2 or types["bathroom"] >= 2
    assert repeated > len(hs) / 2
    with_living = sum(any("living room" in r.types for r in h.rooms) for h in hs)
    assert with_living >= 0.7 * len(hs)


def test_vocabulary_coverage_and_shared_categories() -> None:
    hs = stats_houses()
    cats = {o.category for h in hs for o in h.objects}
    assert len(cats) >= 55, sorted(set(load_vocabulary().categories) - cats)
    voc = load_vocabulary()
    where: dict[str, set[str]] = {}
    for h in hs:
        for o in h.objects:
            where.setdefault(o.category, set()).add(h.object_room_type(o))
    for c in ("lamp", "chair", "plant", "shelf", "picture", "trash can", "towel", "cabinet"):
        # the category or its kinds (the dense world's lamps are table, floor, desk lamps)
        rooms = set().union(*(v for k, v in where.items() if voc.covers(c, k)))
        assert len(rooms) >= 2, (c, rooms)


def test_attributes_distinct_and_consistent() -> None:
    voc = load_vocabulary()
    multi = 0
    distinct = 0
    for h in stats_houses()[:20]:
        by_cat: dict[str, list[HouseObject]] = {}
        for o in h.objects:
            by_cat.setdefault(o.category, []).append(o)
            assert o.size in voc.sizes and o.shape in voc.shapes
            if o.shape == "round":
                assert o.footprint_shape == "round"
        for objs in by_cat.values():
            if len(objs) < 2:
                continue
            multi += 1
            tuples = {(o.colour, o.material, o.size, o.shape) for o in objs}
            distinct += len(tuples) == len(objs)
    assert multi > 0 and distinct >= 0.8 * multi


def test_room_colours_and_stacks() -> None:
    h = house(3)
    floors = [r.floor_colour for r in h.rooms]
    assert len(set(floors)) >= len(floors) - 1
    hs = stats_houses()
    assert any(o.on is not None for hh in hs for o in hh.objects)
    assert any(o.wall_mounted for hh in hs for o in hh.objects)
    small = [
        o
        for hh in hs
        for o in hh.objects
        if o.on is None and not o.wall_mounted and o.top <= 0.5 and o.width <= 0.6
    ]
    assert small, "no small or low floor objects to hide"


# -- configuration and tables ----------------------------------------------------------------


def test_config_is_frozen_and_strict() -> None:
    cfg = GeneratorConfig()
    with pytest.raises(ValidationError):
        GeneratorConfig(unknown=1)  # type: ignore[call-arg]
    with pytest.raises(ValidationError):
        GeneratorConfig(room_count=(9, 5))
    with pytest.raises(ValidationError):
        cfg.p_open_plan = 0.1  # type: ignore[misc]
    h = generate_house(5, GeneratorConfig(room_count=(6, 6), p_open_plan=0.0))
    assert len(h.rooms) == 6 and not any(r.is_open_plan for r in h.rooms)


def test_bad_furniture_table(tmp_path: Path) -> None:
    table = load_furniture_table()
    assert len(table.categories) >= 55
    text = (Path(__file__).resolve().parents[2] / "sapnav_bt/sim/data/furniture.yaml").read_text()
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace("category: toilet,", "category: toilett,", 1))
    with pytest.raises(SapNavError, match="toilett"):
        load_furniture_table(bad)
    bad.write_text(text.replace("  bed: {w:", "  couch: {w:", 1))
    with pytest.raises(SapNavError, match="couch"):
        load_furniture_table(bad)
    bad.write_text(
        text.replace(
            "colours: [white, beige, grey, black], materials: [ceramic]",
            "colours: [white, mauve], materials: [ceramic]",
            1,
        )
    )
    with pytest.raises(SapNavError, match="mauve"):
        load_furniture_table(bad)
    bad.write_text(
        text.replace(
            "place: [on:nightstand/dresser/desk, corner]", "place: [on:nightstandd, corner]", 1
        )
    )
    with pytest.raises(SapNavError, match="nightstandd"):
        load_furniture_table(bad)
    bad.write_text("rooms: [1, 2]\n")
    with pytest.raises(SapNavError):
        load_furniture_table(bad)
