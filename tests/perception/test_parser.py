"""The rule-based parser reads LangMap's templates and free forms with synonyms."""

from __future__ import annotations

import pytest

from sapnav_bt.core import AttributeSpec, Goal, Granularity, InputError
from sapnav_bt.core.types import Anchor, Relation
from sapnav_bt.perception.parser import RuleBasedParser

P = RuleBasedParser()


@pytest.mark.parametrize(
    ("text", "goal"),
    [
        ("Find the sofa", Goal(granularity=Granularity.SCENE, category="sofa")),
        ("Find the couch", Goal(granularity=Granularity.SCENE, category="sofa")),
        ("go to the TV", Goal(granularity=Granularity.SCENE, category="tv")),
        ("Find the side tables", Goal(granularity=Granularity.SCENE, category="side table")),
        (
            "Find the lamp in the bedroom",
            Goal(granularity=Granularity.ROOM, category="lamp", room_type="bedroom"),
        ),
        (
            "Find the lamp in the bedroom that has a crib",
            Goal(
                granularity=Granularity.REGION,
                category="lamp",
                room_type="bedroom",
                region_description="a crib",
            ),
        ),
        (
            "Find the chair in the dining room that has a red armchair",
            Goal(
                granularity=Granularity.REGION,
                category="chair",
                room_type="dining room",
                region_description="a red armchair",
            ),
        ),
        (
            "Find the tall wooden wardrobe",
            Goal(
                granularity=Granularity.INSTANCE,
                category="wardrobe",
                attributes=(
                    AttributeSpec(kind="shape", value="tall"),
                    AttributeSpec(kind="material", value="wood"),
                ),
            ),
        ),
        (
            "Find the office chair near the desk",
            Goal(
                granularity=Granularity.INSTANCE,
                category="office chair",
                attributes=(AttributeSpec(kind="relation", value="desk", relation="near"),),
                relations=(
                    Relation(
                        relation="near",
                        anchors=(Anchor(category="desk", text="desk"),),
                        text="near the desk",
                    ),
                ),
            ),
        ),
        (
            "bring me the red bottle in my bedroom",
            Goal(
                granularity=Granularity.ROOM,
                category="bottle",
                room_type="bedroom",
                attributes=(AttributeSpec(kind="colour", value="red"),),
            ),
        ),
        (
            "Please find a small grey mug in the lounge",
            Goal(
                granularity=Granularity.ROOM,
                category="mug",
                room_type="living room",
                attributes=(
                    AttributeSpec(kind="size", value="small"),
                    AttributeSpec(kind="colour", value="grey"),
                ),
            ),
        ),
    ],
)
def test_templates_and_free_forms(text: str, goal: Goal | None) -> None:
    if goal is None:
        with pytest.raises(InputError):
            P.parse(text)
        return
    assert P.parse(text) == goal


def test_unparseable_text_names_nearest_entries() -> None:
    assert P.parse("find the sofaa").category == "sofa"  # one typo from a vocabulary word
    with pytest.raises(InputError, match=r"names no object, only attributes \(red\)"):
        P.parse("find the red one")
    with pytest.raises(InputError, match="empty"):
        P.parse("   ")
    with pytest.raises(InputError, match="nearest room types"):
        P.parse("Find the lamp in the ballroom")
    with pytest.raises(InputError, match="has no object after it"):
        P.parse("Find the chair near the")
