"""The category hierarchy of the vocabulary: is_a links, covers() and graded similarity."""

from __future__ import annotations

from typing import Any

import pytest

from sapnav_bt.core.errors import SapNavError
from sapnav_bt.core.vocabulary import CONFUSABLE, NARROWER_PROMPT, SIBLING, Vocabulary


def vocab(categories: dict[str, Any], confusable: list[list[str]] | None = None) -> Vocabulary:
    return Vocabulary.from_dict(
        {
            "room_types": {"kitchen": {}},
            "categories": categories,
            "confusable": confusable or [],
            "colours": {"red": [255, 0, 0]},
            "materials": ["wood"],
            "sizes": ["small"],
            "shapes": ["round"],
        },
        source="test.yaml",
    )


V = vocab(
    {
        "furniture": {},
        "table": {"is_a": ["furniture"]},
        "side table": {"is_a": {"table": 0.9}, "synonyms": ["end table"]},
        "coffee table": {"is_a": {"table": 0.85}},
        "desk": {"is_a": {"table": 0.6}},
        "tv stand": {"is_a": {"table": 0.3}},
        "seat": {"is_a": ["furniture"]},
        "chair": {"is_a": ["seat"]},
        "mug": {},
        "cup": {},
    },
    confusable=[["mug", "cup"]],
)


def test_parents_ancestors_descendants() -> None:
    assert V.parents("end tables") == ("table",)
    assert V.ancestors("side table") == {"table", "furniture"}
    assert V.descendants("table") == {"side table", "coffee table", "desk", "tv stand"}
    assert V.descendants("furniture") >= {"table", "desk", "chair", "seat"}
    assert V.parents("mug") == ()


def test_covers_goes_down_the_hierarchy_only() -> None:
    assert V.covers("table", "desk")
    assert V.covers("furniture", "chair")
    assert V.covers("table", "table")
    assert not V.covers("desk", "table")
    assert not V.covers("seat", "desk")
    assert not V.covers("mug", "cup")
    # a weak link relates for similarity but is not an answer to the broader name
    assert not V.covers("table", "tv stand")
    assert "tv stand" in V.descendants("table")
    assert V.similarity("table", "tv stand") == pytest.approx(0.3)


def test_similarity_is_graded() -> None:
    assert V.similarity("table", "table") == 1.0
    assert V.similarity("table", "side table") == pytest.approx(0.9)
    assert V.similarity("table", "desk") == pytest.approx(0.6)
    assert V.similarity("table", "side table") > V.similarity("table", "desk")
    assert V.similarity("furniture", "side table") == pytest.approx(0.81)
    assert V.similarity("side table", "table") == pytest.approx(NARROWER_PROMPT * 0.9)
    assert V.similarity("side table", "coffee table") == pytest.approx(SIBLING * 0.9 * 0.85)
    assert V.similarity("mug", "cup") == CONFUSABLE
    assert V.similarity("mug", "chair") == 0.0
    assert V.similarity("desk", "chair") > 0.0  # both furniture, far apart
    assert V.similarity("desk", "chair") < V.similarity("side table", "coffee table")


@pytest.mark.parametrize(
    ("cats", "match"),
    [
        ({"a": {"is_a": ["b"]}}, "unknown"),
        ({"a": {"is_a": ["b"]}, "b": {"is_a": ["a"]}}, "cycle: a → b → a"),
        ({"a": {"is_a": ["a"]}}, "is_a itself"),
        ({"a": {"is_a": {"b": 1.5}}, "b": {}}, r"weight of 'b' must be a number in \(0, 1\]"),
        ({"a": {"is_a": {"b": True}}, "b": {}}, "weight"),
        ({"a": {"is_a": 3}, "b": {}}, "is_a must be a list"),
    ],
)
def test_bad_hierarchies_are_refused_naming_the_entry(cats: dict[str, Any], match: str) -> None:
    with pytest.raises(SapNavError, match=match):
        vocab(cats)
