"""The parser corpus (``data/instructions.yaml``): loading, expected goals and scoring.

Used by the corpus tests and by ``benchmarks/parser_speed.py`` (which prints the per-level
accuracy docs/language.md reports). An item's expected goal is written compactly (see the
file's header); :func:`mismatches` lists the fields a parsed goal gets wrong.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import yaml

from sapnav_bt.core.errors import SapNavError
from sapnav_bt.core.types import Goal

CORPUS = Path(__file__).with_name("data") / "instructions.yaml"
LEVELS = ("scene", "room", "region", "instance")


@dataclass(frozen=True)
class ExpectedAnchor:
    """An anchor as the corpus writes it."""

    category: str
    attributes: frozenset[tuple[str, str]]
    matches: tuple[str, ...] | None


@dataclass(frozen=True)
class Item:
    """One corpus instruction with its expected goal."""

    text: str
    section: str
    level: str
    category: str
    matches: tuple[str, ...] | None
    rooms: tuple[str, ...]
    region: str | None
    attributes: frozenset[tuple[str, str]]
    relations: tuple[tuple[str, tuple[ExpectedAnchor, ...]], ...]


def _none(field: str) -> str | None:
    field = field.strip()
    return None if field == "-" else field


def _name(field: str) -> tuple[str, tuple[str, ...] | None]:
    if "~" not in field:
        return field.strip(), None
    name, _, rest = field.partition("~")
    return name.strip(), tuple(m.strip() for m in rest.split(",") if m.strip())


def _attrs(field: str | None) -> frozenset[tuple[str, str]]:
    if not field:
        return frozenset()
    out = set()
    for part in field.split(","):
        kind, _, value = part.strip().partition("=")
        out.add((kind.strip(), value.strip()))
    return frozenset(out)


def _anchor(text: str) -> ExpectedAnchor:
    text = text.strip()
    attrs: frozenset[tuple[str, str]] = frozenset()
    if text.endswith(")"):
        text, _, inner = text[:-1].partition("(")
        attrs = _attrs(inner)
    name, matches = _name(text)
    return ExpectedAnchor(name, attrs, matches)


def parse_item(line: str, section: str) -> Item:
    """An item from its corpus line ``"instruction || level | category | ..."``."""
    text, _, expect = line.partition("||")
    fields = [f.strip() for f in expect.split("|")]
    if len(fields) != 6:
        raise ValueError(f"corpus line needs 6 expected fields: {line!r}")
    level, cat, room, region, attrs, rels = fields
    category, matches = _name(cat)
    rooms = tuple(r.strip() for r in room.split("+")) if _none(room) else ()
    relations: list[tuple[str, tuple[ExpectedAnchor, ...]]] = []
    for part in rels.split(";") if _none(rels) else []:
        rel, _, anchors = part.partition(":")
        relations.append((rel.strip(), tuple(_anchor(a) for a in anchors.split("+"))))
    return Item(
        text=text.strip(),
        section=section,
        level=level,
        category=category,
        matches=matches,
        rooms=rooms,
        region=_none(region),
        attributes=_attrs(_none(attrs)),
        relations=tuple(relations),
    )


def load_corpus(path: Path = CORPUS) -> list[Item]:
    """Every item of the corpus, in file order."""
    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    return [parse_item(line, section) for section, lines in data.items() for line in lines]


def mismatches(item: Item, goal: Goal) -> list[str]:
    """The fields of ``goal`` that differ from the item's expected goal (empty: correct)."""
    out: list[str] = []
    if goal.granularity.value != item.level:
        out.append(f"level {goal.granularity.value} != {item.level}")
    if goal.category != item.category:
        out.append(f"category {goal.category!r} != {item.category!r}")
    if item.matches is not None and tuple(goal.vocabulary_matches) != item.matches:
        out.append(f"matches {goal.vocabulary_matches} != {item.matches}")
    if goal.room_types != item.rooms:
        out.append(f"rooms {goal.room_types} != {item.rooms}")
    if goal.region_description != item.region:
        out.append(f"region {goal.region_description!r} != {item.region!r}")
    own = frozenset((a.kind, a.value) for a in goal.attributes if a.kind != "relation")
    if own != item.attributes:
        out.append(f"attributes {sorted(own)} != {sorted(item.attributes)}")
    got = [
        (
            r.relation,
            tuple(
                (
                    a.category,
                    frozenset((x.kind, x.value) for x in a.attributes),
                    a.vocabulary_matches,
                )
                for a in r.anchors
            ),
        )
        for r in goal.relations
    ]
    want = item.relations
    if len(got) != len(want):
        out.append(f"relations {[(r, [a[0] for a in an]) for r, an in got]} != {want}")
    else:
        for (grel, ganchors), (wrel, wanchors) in zip(got, want, strict=True):
            if grel != wrel or len(ganchors) != len(wanchors):
                out.append(f"relation {grel} != {wrel}")
                continue
            for (gcat, gattrs, gmatch), w in zip(ganchors, wanchors, strict=True):
                if gcat != w.category or gattrs != w.attributes:
                    out.append(
                        f"anchor {gcat!r} {sorted(gattrs)} != {w.category!r} {sorted(w.attributes)}"
                    )
                if w.matches is not None and tuple(gmatch) != w.matches:
                    out.append(f"anchor matches {gmatch} != {w.matches}")
    return out


def score(
    parse: Callable[[str], Goal], items: list[Item]
) -> tuple[dict[str, tuple[int, int]], list[tuple[Item, list[str]]]]:
    """Per-level (correct, total) of ``parse`` on ``items``, and the failures with reasons."""
    per: dict[str, list[int]] = {lvl: [0, 0] for lvl in LEVELS}
    failures: list[tuple[Item, list[str]]] = []
    for item in items:
        per[item.level][1] += 1
        try:
            wrong = mismatches(item, parse(item.text))
        except SapNavError as exc:
            wrong = [f"error: {exc}"]
        if wrong:
            failures.append((item, wrong))
        else:
            per[item.level][0] += 1
    return {k: (v[0], v[1]) for k, v in per.items()}, failures
