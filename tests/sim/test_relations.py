"""The ground-truth geometry of spatial relations (sapnav_bt.sim.relations)."""

from __future__ import annotations

import math

import pytest

from sapnav_bt.core.types import RELATION_KINDS
from sapnav_bt.sim.house import HouseObject
from sapnav_bt.sim.relations import (
    OBJECT_RELATIONS,
    footprint_gap,
    relation_holds,
    relations_between,
)


def obj(
    oid: str,
    cat: str,
    x: float,
    y: float,
    w: float = 0.4,
    d: float = 0.4,
    *,
    bottom: float = 0.0,
    top: float = 0.5,
    yaw: float = 0.0,
    on: str | None = None,
) -> HouseObject:
    return HouseObject(
        id=oid,
        category=cat,
        room="r",
        x=x,
        y=y,
        width=w,
        depth=d,
        bottom=bottom,
        top=top,
        front_yaw=yaw,
        colour="white",
        material="wood",
        size="medium",
        shape="square",
        on=on,
    )


# a bed whose foot faces +x (front_yaw 0): head at x = -1, foot at x = +1
BED = obj("bed", "bed", 0.0, 0.0, w=1.6, d=2.0, top=0.6)


def test_gap_is_zero_when_touching_and_the_clearance_otherwise() -> None:
    a = obj("a", "chair", 0.0, 0.0)
    assert footprint_gap(a, obj("b", "chair", 0.4, 0.0)) == pytest.approx(0.0, abs=1e-9)
    assert footprint_gap(a, obj("c", "chair", 1.4, 0.0)) == pytest.approx(1.0)
    assert footprint_gap(a, obj("d", "chair", 0.1, 0.1)) == 0.0  # overlapping


def test_on_uses_supported_by_and_otherwise_resting_geometry() -> None:
    table = obj("t", "desk", 0.0, 0.0, w=1.2, d=0.6, top=0.75)
    lamp = obj("l", "lamp", 0.2, 0.0, bottom=0.75, top=1.2, on="t")
    loose = obj("m", "mug", -0.3, 0.1, bottom=0.76, top=0.85)
    floor = obj("f", "trash can", 0.9, 0.0)
    assert relation_holds("on", lamp, [table])
    assert relation_holds("on", loose, [table])  # no supported_by: the geometry decides
    assert not relation_holds("on", floor, [table])
    assert not relation_holds("on", table, [lamp])
    assert relation_holds("with", table, [lamp])  # "the desk with a lamp"
    assert relation_holds("above", obj("p", "picture", 0.0, 0.0, bottom=1.4, top=1.8), [table])
    assert not relation_holds("above", lamp, [table])  # on it, not above it


def test_under_inside_and_below() -> None:
    table = obj("t", "dining table", 0.0, 0.0, w=1.6, d=0.9, bottom=0.0, top=0.75)
    # a table's legs: model the top slab as the anchor for "under"
    slab = obj("s", "dining table", 0.0, 0.0, w=1.6, d=0.9, bottom=0.7, top=0.75)
    box = obj("b", "box", 0.2, 0.1, top=0.3)
    assert relation_holds("under", box, [slab])
    assert not relation_holds("under", box, [obj("o", "box", 3.0, 0.0, bottom=0.7, top=0.8)])
    shelf = obj("k", "bookshelf", 0.0, 0.0, w=1.0, d=0.35, top=1.9)
    book = obj("bk", "book", 0.1, 0.0, w=0.2, d=0.15, bottom=1.0, top=1.25, on="k")
    assert relation_holds("inside", book, [shelf])
    assert not relation_holds("inside", book, [table])
    tv = obj("tv", "tv", 0.0, 0.0, w=1.2, d=0.1, bottom=1.0, top=1.7)
    stand = obj("st", "tv stand", 0.0, 0.05, w=1.4, d=0.4, top=0.5)
    assert relation_holds("below", stand, [tv])


def test_front_behind_foot_head_and_sides_follow_the_anchor_front() -> None:
    chest = obj("c", "box", 1.5, 0.0)  # beyond the foot end
    nightstand = obj("n", "nightstand", -0.8, 1.1, top=0.55)  # beside the head end
    assert relation_holds("at_foot_of", chest, [BED])
    assert relation_holds("in_front_of", chest, [BED])
    assert not relation_holds("behind", chest, [BED])
    assert relation_holds("at_head_of", nightstand, [BED])
    assert not relation_holds("at_foot_of", nightstand, [BED])
    # standing at the foot (x > 1) looking at the bed (towards -x), +y is on the right
    assert relation_holds("right_of", nightstand, [BED])
    assert not relation_holds("left_of", nightstand, [BED])
    assert relation_holds("left_of", obj("l", "lamp", 0.0, -1.2), [BED])
    assert relation_holds("behind", obj("h", "plant", -1.6, 0.0), [BED])


def test_rotated_anchor_turns_the_relations_with_it() -> None:
    sofa = obj("s", "sofa", 0.0, 0.0, w=2.0, d=0.9, yaw=math.pi / 2)  # faces +y
    table = obj("t", "coffee table", 0.0, 1.2, w=1.0, d=0.6, top=0.45)
    assert relation_holds("in_front_of", table, [sofa])
    # facing the sofa from +y (looking towards -y), +x is on the viewer's left
    assert relation_holds("left_of", obj("l", "lamp", 1.3, 0.0), [sofa])
    assert relation_holds("facing", sofa, [table])
    tv = obj("tv", "tv", 0.0, 3.2, w=1.2, d=0.1, bottom=0.6, top=1.3, yaw=-math.pi / 2)
    assert relation_holds("across_from", tv, [sofa])
    assert relation_holds("facing", tv, [sofa])
    assert not relation_holds("across_from", table, [sofa])  # too close


def test_beside_near_around_against_between() -> None:
    table = obj("t", "dining table", 0.0, 0.0, w=1.6, d=0.9, top=0.75)
    chair = obj("c", "chair", 0.0, 0.75, w=0.45, d=0.45, top=0.9)
    far = obj("f", "chair", 3.0, 0.0)
    assert relation_holds("beside", chair, [table])
    assert relation_holds("around", chair, [table])
    assert relation_holds("near", chair, [table])
    assert not relation_holds("near", far, [table])
    assert relation_holds("against", obj("a", "cabinet", 0.7, 0.0, w=0.4, d=0.4), [table])
    a, b = obj("a", "armchair", -1.0, 0.0), obj("b", "armchair", 1.0, 0.0)
    assert relation_holds("between", obj("m", "lamp", 0.0, 0.1), [a, b])
    assert not relation_holds("between", obj("m", "lamp", 0.0, 1.5), [a, b])


def test_arity_unknown_kinds_and_self_relations() -> None:
    a, b = obj("a", "chair", 0.0, 0.0), obj("b", "chair", 0.5, 0.0)
    with pytest.raises(ValueError, match="unknown relation"):
        relation_holds("atop", a, [b])
    with pytest.raises(ValueError, match="2 anchor"):
        relation_holds("between", a, [b])
    with pytest.raises(ValueError, match="1 anchor"):
        relation_holds("near", a, [a, b])
    assert not relation_holds("near", a, [a])
    assert not relation_holds("in_corner_of", a, [b])
    assert frozenset(RELATION_KINDS) - {"in_corner_of"} == OBJECT_RELATIONS


def test_relations_between_lists_what_holds() -> None:
    rels = relations_between(obj("c", "box", 1.5, 0.0), BED)
    assert {"near", "in_front_of", "at_foot_of"} <= set(rels)
    assert "behind" not in rels and "on" not in rels
