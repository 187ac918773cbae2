"""NavGrid and DistanceField on small hand-built houses with known geometry."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from sapnav_bt.sim.house import Area, Door, House, Room, Wall
from sapnav_bt.sim.navgrid import NavGrid
from sapnav_bt.sim.raster import rasterize

RES = 0.05
RADIUS = 0.18
T = 0.1  # wall thickness: walls are centred on the room boundary, so 0.05 m intrudes


def _box_walls(prefix: str, x0: float, y0: float, x1: float, y1: float) -> list[Wall]:
    return [
        Wall(id=f"{prefix}s", x0=x0, y0=y0, x1=x1, y1=y0, thickness=T),
        Wall(id=f"{prefix}n", x0=x0, y0=y1, x1=x1, y1=y1, thickness=T),
        Wall(id=f"{prefix}w", x0=x0, y0=y0, x1=x0, y1=y1, thickness=T),
        Wall(id=f"{prefix}e", x0=x1, y0=y0, x1=x1, y1=y1, thickness=T),
    ]


def corridor_house() -> House:
    """A straight 10 × 1.2 m hallway enclosed by walls."""
    room = Room(id="hall", areas=[Area(type="hallway", rects=[(0.0, 0.0, 10.0, 1.2)])])
    return House(rooms=[room], walls=_box_walls("c", 0.0, 0.0, 10.0, 1.2))


def l_house() -> House:
    """Room A (0..6 × 0..1.2) and room B (4.8..6 × 1.2..6) joined by a door at (5.4, 1.2)."""
    a = Room(id="a", areas=[Area(type="hallway", rects=[(0.0, 0.0, 6.0, 1.2)])])
    b = Room(id="b", areas=[Area(type="hallway", rects=[(4.8, 1.2, 6.0, 6.0)])])
    walls = [
        Wall(id="s", x0=0.0, y0=0.0, x1=6.0, y1=0.0, thickness=T),
        Wall(id="w", x0=0.0, y0=0.0, x1=0.0, y1=1.2, thickness=T),
        Wall(id="e", x0=6.0, y0=0.0, x1=6.0, y1=6.0, thickness=T),
        Wall(id="mid", x0=0.0, y0=1.2, x1=6.0, y1=1.2, thickness=T),
        Wall(id="bw", x0=4.8, y0=1.2, x1=4.8, y1=6.0, thickness=T),
        Wall(id="bn", x0=4.8, y0=6.0, x1=6.0, y1=6.0, thickness=T),
    ]
    door = Door(id="d", x=5.4, y=1.2, axis="x", width=0.9, rooms=("a", "b"))
    return House(rooms=[a, b], walls=walls, doors=[door])


def sealed_house() -> House:
    """Two 3 × 3 m rooms sharing a wall with no door."""
    a = Room(id="a", areas=[Area(type="bedroom", rects=[(0.0, 0.0, 3.0, 3.0)])])
    b = Room(id="b", areas=[Area(type="office", rects=[(3.0, 0.0, 6.0, 3.0)])])
    return House(rooms=[a, b], walls=_box_walls("a", 0, 0, 3, 3) + _box_walls("b", 3, 0, 6, 3))


def grid_of(house: House) -> NavGrid:
    return NavGrid.from_raster(rasterize(house, RES), agent_radius=RADIUS)


def test_navigable_excludes_agent_radius_from_walls() -> None:
    g = grid_of(corridor_house())
    # inner wall faces at y = 0.05 and y = 1.15; the agent centre needs > 0.18 m clearance
    assert g.free.any() and g.navigable.any()
    assert g.is_navigable(5.0, 0.6)
    assert g.is_navigable(5.0, 0.05 + RADIUS + 0.03)
    assert not g.is_navigable(5.0, 0.05 + RADIUS - 0.03)
    assert not g.is_navigable(5.0, 1.15 - RADIUS + 0.03)
    assert not g.is_navigable(0.05 + RADIUS - 0.03, 0.6)
    assert not g.is_navigable(5.0, 0.0)  # inside the wall
    assert not g.is_navigable(-3.0, 0.6)  # off the grid
    # every navigable cell is at least the radius from a non-free cell (the clearance contract)
    assert float(g.clearance[g.navigable].min()) > RADIUS
    assert float(g.clearance[~g.free].max()) == 0.0
    # the clearance at the centre line is the distance to the wall face
    r, c = g.spec.cell_of(5.0, 0.6)
    assert g.clearance[r, c] == pytest.approx(0.525, abs=RES)


def test_segment_navigable_blocked_by_wall() -> None:
    g = grid_of(sealed_house())
    assert g.segment_navigable(1.0, 1.5, 2.0, 1.5)
    assert not g.segment_navigable(2.0, 1.5, 4.0, 1.5)  # through the shared wall
    assert not g.segment_navigable(2.6, 1.5, 2.9, 1.5)  # into the inflated zone


def test_nearest_navigable_snaps_within_limit() -> None:
    g = grid_of(corridor_house())
    assert g.nearest_navigable(5.0, 0.6, 0.1) == (5.0, 0.6)
    p = g.nearest_navigable(5.0, 0.2, 0.1)
    assert p is not None and g.is_navigable(*p) and math.hypot(p[0] - 5.0, p[1] - 0.2) <= 0.1
    assert g.nearest_navigable(5.0, 0.0, 0.1) is None  # wall centre is 0.25+ m away
    assert g.nearest_navigable(50.0, 0.6, 1.0) is None


def test_straight_corridor_distance_is_euclidean() -> None:
    g = grid_of(corridor_house())
    goal = (9.4, 0.6)
    df = g.distance_field([goal])
    assert df.value(*goal) == pytest.approx(0.0, abs=0.02)
    for x in (0.6, 2.0, 5.13, 8.0):
        expect = 9.4 - x
        assert abs(df.value(x, 0.6) - expect) <= 0.02 * expect + RES
    # off-axis: still the straight-line distance in the open corridor
    assert abs(df.value(1.0, 0.35) - math.hypot(8.4, 0.25)) <= 0.02 * 8.4 + RES
    # cached by source tuple
    assert g.distance_field([goal]) is df


def test_l_shaped_distance_goes_around_inflated_corner() -> None:
    g = grid_of(l_house())
    start, goal = (0.6, 0.6), (5.4, 5.4)
    d = g.distance_field([goal]).value(*start)
    # The inflated door jamb edge sits at x = 4.95 + 0.18 = 5.13 between the wall faces
    # y = 1.15 and 1.25.  Lower bound: the path must cross both faces at x >= 5.13.
    lower = math.hypot(5.13 - 0.6, 1.15 - 0.6) + 0.1 + math.hypot(5.4 - 5.13, 5.4 - 1.25)
    # Upper bound: going around the square-inflated corner (y from 0.97 to 1.43 at x = 5.13).
    upper = math.hypot(5.13 - 0.6, 0.97 - 0.6) + 0.46 + math.hypot(5.4 - 5.13, 5.4 - 1.43)
    assert lower * 0.97 <= d <= upper * 1.03
    assert d > math.hypot(4.8, 4.8) + 1.0  # clearly not Euclidean


def test_unreachable_goal_is_inf() -> None:
    g = grid_of(sealed_house())
    df = g.distance_field([(4.5, 1.5)])
    assert math.isinf(df.value(1.5, 1.5))
    assert df.value(5.0, 1.5) == pytest.approx(0.5, abs=0.03)
    assert df.path(1.5, 1.5) == []
    assert df.descend(1.5, 1.5) is None


def test_value_near_wall_uses_nearest_navigable_cell() -> None:
    g = grid_of(corridor_house())
    df = g.distance_field([(9.4, 0.6)])
    on_band = df.value(5.0, 0.3)
    off_band = df.value(5.0, 0.2)  # not navigable, within one radius of navigable space
    assert math.isfinite(off_band) and off_band >= on_band - RES
    assert math.isinf(df.value(5.0, -0.3))  # outside the house
    # the scalar fast path and the vectorised form agree
    xs = np.array([0.6, 3.33, 5.0, 8.97, 9.41, 5.0, 5.0])
    ys = np.array([0.6, 0.41, 0.3, 0.62, 0.6, 0.2, -0.3])
    scalar = np.array([df.value(x, y) for x, y in zip(xs, ys, strict=True)])
    np.testing.assert_allclose(scalar, df.values(xs, ys), rtol=1e-12)


def test_path_and_descend_lead_to_the_source() -> None:
    g = grid_of(l_house())
    goal = (5.4, 5.4)
    df = g.distance_field([goal])
    path = df.path(0.6, 0.6, step=0.05)
    assert len(path) > 10
    assert math.hypot(path[-1][0] - goal[0], path[-1][1] - goal[1]) < 0.1
    vals = df.values([p[0] for p in path], [p[1] for p in path])
    assert np.all(np.diff(vals[:-1]) < 1e-9)  # monotone descent
    assert all(g.is_navigable(*p) for p in path[:-1])
    length = sum(math.dist(a, b) for a, b in itertools.pairwise(path))
    assert length == pytest.approx(df.value(0.6, 0.6), rel=0.05)
    wp = df.descend(0.6, 0.6)
    assert wp is not None and df.value(*wp) < df.value(0.6, 0.6)
    assert df.descend(*goal) is None


def test_multiple_sources_take_the_nearest() -> None:
    g = grid_of(corridor_house())
    df = g.distance_field([(1.0, 0.6), (9.0, 0.6)])
    assert df.value(2.0, 0.6) == pytest.approx(1.0, abs=0.03)
    assert df.value(8.0, 0.6) == pytest.approx(1.0, abs=0.03)
    assert df.value(5.0, 0.6) == pytest.approx(4.0, abs=0.06)
