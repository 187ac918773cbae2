"""The packaged vocabulary (issue 14's world): size, hierarchy, synonyms and look-alikes."""

from __future__ import annotations

from collections import Counter

import pytest

from sapnav_bt.core.vocabulary import load_vocabulary

V = load_vocabulary()


def test_at_least_200_distinct_categories_with_the_household_things() -> None:
    assert len(V.categories) >= 200
    assert len(set(V.categories)) == len(V.categories)
    for c in (
        "curtain", "blind", "towel", "shoe", "blanket", "pillow", "cushion", "basket",
        "radiator", "mirror", "clock", "book", "box", "plant", "bottle", "paper stack", "toy",
        "stuffed animal", "jar", "cup", "mug", "bowl", "plate", "pot", "pan", "kettle",
        "toaster", "soap dispenser", "toilet paper", "tissue box", "candle", "photo frame",
        "speaker", "keyboard", "monitor", "printer", "fan", "heater", "air conditioner",
        "window", "door", "ceiling lamp", "wall lamp", "kitchen cabinet", "side table",
    ):  # fmt: skip
        assert c in V.categories, c


@pytest.mark.parametrize(
    ("general", "kinds"),
    [
        ("table", ["dining table", "side table", "coffee table", "desk", "nightstand",
                   "console table"]),
        ("seat", ["chair", "sofa", "armchair", "stool", "bench", "office chair", "ottoman"]),
        ("lamp", ["ceiling lamp", "wall lamp", "floor lamp", "table lamp", "desk lamp",
                  "chandelier"]),
        ("cabinet", ["kitchen cabinet", "bathroom cabinet", "wall cabinet", "filing cabinet",
                     "display cabinet", "tool cabinet"]),
        ("bottle", ["wine bottle", "water bottle", "shampoo"]),
        ("rug", ["bath mat", "doormat"]),
        ("toy", ["stuffed animal", "doll", "toy car"]),
    ],
)  # fmt: skip
def test_broader_categories_cover_their_kinds(general: str, kinds: list[str]) -> None:
    for k in kinds:
        assert V.covers(general, k), (general, k)
        assert not V.covers(k, general)
    assert set(kinds) <= V.descendants(general)


def test_weights_grade_how_readily_the_broader_name_is_used() -> None:
    s = V.similarity
    assert s("table", "dining table") > s("table", "side table") > s("table", "desk")
    assert s("table", "desk") > s("table", "nightstand") > s("table", "kitchen island") > 0
    assert s("seat", "chair") > s("seat", "sofa")
    assert s("lamp", "chandelier") == pytest.approx(0.8 * 0.9)  # through ceiling lamp
    assert s("table", "bed") == 0.0
    # weak links (below COVERS_MIN_WEIGHT) relate for similarity, not as answers
    for weak in ("kitchen island", "tv stand"):
        assert weak in V.descendants("table") and not V.covers("table", weak)


def test_hypernyms_left_the_synonyms_and_names_are_unambiguous() -> None:
    assert V.canonical_category("seat") == "seat"  # was a synonym of chair
    assert V.canonical_category("cushions") == "cushion"
    assert V.canonical_category("couch") == "sofa"
    assert V.canonical_category("bath vanity") == "vanity"
    names = Counter([*V.categories, *(s for c in V.categories for s in V.category_synonyms[c])])
    assert [n for n, k in names.items() if k > 1] == []


def test_no_synonym_swallows_an_attribute_word() -> None:
    """No name is an attribute word before another category's name ("wicker basket" would hide
    the material of a basket); compounds of their own ("paper towel", "toilet paper") are fine."""
    attribute_words = set(V.colours) | set(V.materials) | set(V.sizes) | set(V.shapes)
    for c in V.categories:
        for name in (c, *V.category_synonyms[c]):
            first, _, rest = name.partition(" ")
            if first in attribute_words and rest:
                assert not V.is_category(rest) or V.canonical_category(rest) != c, (c, name)


def test_look_alikes_are_confusable() -> None:
    pairs = [("pillow", "cushion"), ("curtain", "blind"), ("radiator", "heater")]
    pairs += [("tv", "monitor"), ("cup", "drinking glass"), ("photo frame", "picture")]
    for a, b in pairs:
        assert V.are_confusable(a, b) and V.are_confusable(b, a)
