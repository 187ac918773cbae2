"""The simulated room classifier answers the multi-label question of the paper.

"Which room types does this view show?": an open-plan kitchen–living room is answered with
both types (so ``|C_k| > 1`` and S3 decides), a closed single-type room mostly with one, and
evidence seen through a doorway weighs by how much of the view that other room fills.
"""

from __future__ import annotations

import math

import numpy as np

from sapnav_bt.core.types import Pose
from sapnav_bt.core.vocabulary import load_vocabulary
from sapnav_bt.perception.sim import SimRoomClassifier
from sapnav_bt.perception.sim.config import SimPerceptionConfig
from sapnav_bt.sim.house import Area, House, Room, Wall

from .test_sim_perception import W_, E, S, World, box_walls, obj, rooms_house


def open_plan_house() -> House:
    """One 10 × 5 m room: a kitchen area (x < 5) and a living area (x > 5), no wall between."""
    room = Room(
        id="op",
        areas=[
            Area(type="kitchen", rects=[(0.0, 0.0, 5.0, 5.0)]),
            Area(type="living room", rects=[(5.0, 0.0, 10.0, 5.0)]),
        ],
    )
    objs = [
        obj("stove", "stove", "op", 0.35, 2.5, 0.7, 0.6, 0.9, E, material="metal"),
        obj("fridge", "refrigerator", "op", 0.5, 4.5, 0.8, 0.7, 1.8, E, material="metal"),
        obj("counter", "counter", "op", 2.5, 4.65, 3.0, 0.6, 0.9, S, material="stone"),
        obj("sofa", "sofa", "op", 7.5, 4.5, 2.2, 0.9, 0.85, S, colour="blue"),
        obj("ctable", "coffee table", "op", 7.5, 3.2, 1.2, 0.6, 0.45, S),
        obj("tvstand", "tv stand", "op", 9.6, 2.5, 1.6, 0.45, 0.55, W_),
    ]
    return House(rooms=[room], walls=box_walls("op", 0.0, 0.0, 10.0, 5.0), objects=objs)


def panorama(world: World, x: float, y: float, seed: int) -> list:
    return [
        world.observe(Pose(x=x, y=y, yaw=j * math.pi / 6), seed=seed, step=j) for j in range(12)
    ]


def test_open_plan_panorama_names_both_areas_under_the_perfect_profile() -> None:
    world = World(open_plan_house())
    rc = SimRoomClassifier(SimPerceptionConfig.profile("perfect"))
    answer = rc.classify_room(panorama(world, 5.0, 2.5, seed=0))
    named = {t.room_type: t.confidence for t in answer.room_types}
    assert set(named) == {"kitchen", "living room"}
    assert min(named.values()) > 0.5  # each type's own belief, not a share of one mass


def test_open_plan_is_often_multi_label_and_a_closed_room_rarely_is() -> None:
    rc = SimRoomClassifier(SimPerceptionConfig.profile("realistic"))
    op = World(open_plan_house())
    both = sum(
        {"kitchen", "living room"}
        <= {t.room_type for t in rc.classify_room(panorama(op, 5.0, 2.5, seed=s)).room_types}
        for s in range(60)
    )
    closed = World(rooms_house())
    extra = 0
    for s in range(60):
        k = s % 5
        answer = rc.classify_room(panorama(closed, 5.5 * k + 2.5, 2.5, seed=s))
        extra += len(answer.room_types) > 1
    assert both / 60 > 0.5
    assert extra / 60 < 0.2
    assert both / 60 > extra / 60 + 0.3


def doorway_house() -> House:
    """A 6 × 2 m hallway (y 0..2) with a 1.2 m gap in its north wall onto a bedroom."""
    hall = Room(id="hall", areas=[Area(type="hallway", rects=[(0.0, 0.0, 6.0, 2.0)])])
    bed = Room(id="bedroom1", areas=[Area(type="bedroom", rects=[(0.0, 2.0, 6.0, 6.0)])])
    walls = [
        Wall(id="s", x0=0.0, y0=0.0, x1=6.0, y1=0.0),
        Wall(id="w1", x0=0.0, y0=0.0, x1=0.0, y1=6.0),
        Wall(id="e1", x0=6.0, y0=0.0, x1=6.0, y1=6.0),
        Wall(id="n", x0=0.0, y0=6.0, x1=6.0, y1=6.0),
        Wall(id="mid_a", x0=0.0, y0=2.0, x1=2.4, y1=2.0),
        Wall(id="mid_b", x0=3.6, y0=2.0, x1=6.0, y1=2.0),
    ]
    objs = [
        obj(
            "bed1", "bed", "bedroom1", 3.0, 5.0, 1.6, 2.0, 0.6, S, colour="white", material="fabric"
        ),
        obj("shoes", "shoe rack", "hall", 0.4, 1.0, 0.6, 0.3, 0.5, E),
    ]
    return House(rooms=[hall, bed], walls=walls, objects=objs)


def test_evidence_beyond_a_doorway_weighs_by_how_much_of_the_view_it_fills() -> None:
    world = World(doorway_house())
    rc = SimRoomClassifier(SimPerceptionConfig.profile("perfect"))
    views = panorama(world, 3.0, 1.0, seed=0)
    ev = [rc.cache.get(v) for v in views]
    pix = np.sum([e.room_pixels() for e in ev], axis=0)
    assert pix[0] > pix[1] > 0  # the hallway fills more of the views than the bedroom
    z = rc.logits(views)
    types = load_vocabulary().room_types
    # the bed is in full view through the gap, but its weight is the bedroom's share
    full_bed = rc.config.room_classifier.beta * 3.0
    assert z[types.index("bedroom")] < full_bed
