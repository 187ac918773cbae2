"""The package vocabulary: object categories, indoor room types, synonyms, confusability,
and the attribute values (colours, materials, sizes, shapes) the simulator and parsers share.

Loaded once from ``core/data/vocabulary.yaml``.  Names are canonicalised (case, spaces,
underscores, simple plurals, synonyms); an unknown name raises ``UnknownCategoryError``
listing the nearest vocabulary entries.
"""

from __future__ import annotations

import difflib
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from typing import Any

import yaml

from .errors import SapNavError, UnknownCategoryError


def _norm(name: str) -> str:
    return " ".join(name.strip().lower().replace("_", " ").replace("-", " ").split())


def _singulars(name: str) -> list[str]:
    out = [name]
    if name.endswith("ies"):
        out.append(name[:-3] + "y")
    if name.endswith("es"):
        out.append(name[:-2])
    if name.endswith("s"):
        out.append(name[:-1])
    return out


@dataclass(frozen=True)
class Vocabulary:
    """Categories, room types and attribute values with synonym lookup."""

    categories: tuple[str, ...]
    room_types: tuple[str, ...]
    category_synonyms: dict[str, tuple[str, ...]]
    room_synonyms: dict[str, tuple[str, ...]]
    confusable_groups: tuple[frozenset[str], ...]
    colours: dict[str, tuple[int, int, int]]
    materials: tuple[str, ...]
    sizes: tuple[str, ...]
    shapes: tuple[str, ...]
    _confusable: dict[str, frozenset[str]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )

    @classmethod
    def from_dict(cls, data: dict[str, Any], source: str = "<dict>") -> Vocabulary:
        """Build from the YAML structure; raises ``SapNavError`` naming the bad entry."""
        try:
            cats = {
                _norm(k): tuple(_norm(s) for s in (v or {}).get("synonyms", []))
                for k, v in data["categories"].items()
            }
            rooms = {
                _norm(k): tuple(_norm(s) for s in (v or {}).get("synonyms", []))
                for k, v in data["room_types"].items()
            }
            groups = tuple(frozenset(_norm(c) for c in g) for g in data.get("confusable", []))
            colours = {
                _norm(k): (int(v[0]), int(v[1]), int(v[2])) for k, v in data["colours"].items()
            }
            materials = tuple(_norm(m) for m in data["materials"])
            sizes = tuple(_norm(m) for m in data["sizes"])
            shapes = tuple(_norm(m) for m in data["shapes"])
        except (KeyError, TypeError, ValueError, IndexError, AttributeError) as exc:
            raise SapNavError(f"{source}: malformed vocabulary: {exc!r}") from exc
        for g in groups:
            unknown = g - set(cats)
            if unknown:
                raise SapNavError(f"{source}: confusable group names unknown {sorted(unknown)}")
        return cls(
            categories=tuple(cats),
            room_types=tuple(rooms),
            category_synonyms=cats,
            room_synonyms=rooms,
            confusable_groups=groups,
            colours=colours,
            materials=materials,
            sizes=sizes,
            shapes=shapes,
        )

    # -- lookup -------------------------------------------------------------------------
    def _lookup(self, name: str, table: dict[str, tuple[str, ...]], what: str) -> str:
        n = _norm(name)
        for cand in _singulars(n):
            if cand in table:
                return cand
        for canon, syns in table.items():
            for cand in _singulars(n):
                if cand in syns:
                    return canon
        choices = list(table) + [s for syns in table.values() for s in syns]
        near = difflib.get_close_matches(n, choices, n=5, cutoff=0.5)
        hint = f"; nearest: {', '.join(near)}" if near else ""
        raise UnknownCategoryError(f"unknown {what} {name!r}{hint}", field=what)

    def canonical_category(self, name: str) -> str:
        """The canonical category for a name or synonym ("couch" → "sofa")."""
        return self._lookup(name, self.category_synonyms, "category")

    def canonical_room_type(self, name: str) -> str:
        """The canonical room type for a name or synonym ("bed room" → "bedroom")."""
        return self._lookup(name, self.room_synonyms, "room type")

    def is_category(self, name: str) -> bool:
        """Whether ``name`` (or a synonym of it) is a known category."""
        try:
            self.canonical_category(name)
        except UnknownCategoryError:
            return False
        return True

    def synonyms(self, category: str) -> tuple[str, ...]:
        """Synonyms of a category (not including itself)."""
        return self.category_synonyms[self.canonical_category(category)]

    def confusable(self, category: str) -> frozenset[str]:
        """Categories easily mistaken for ``category`` (excluding itself).

        Memoised per name (the simulated detector asks for every visible instance, every
        frame); the answer is an immutable set computed from the frozen vocabulary.
        """
        hit = self._confusable.get(category)
        if hit is not None:
            return hit
        c = self.canonical_category(category)
        out: set[str] = set()
        for g in self.confusable_groups:
            if c in g:
                out |= g
        out.discard(c)
        frozen = frozenset(out)
        self._confusable[category] = frozen
        return frozen

    def are_confusable(self, a: str, b: str) -> bool:
        """Whether two categories are in one confusability group."""
        return self.canonical_category(b) in self.confusable(a)


@cache
def load_vocabulary() -> Vocabulary:
    """The package vocabulary (cached)."""
    text = resources.files("sapnav_bt.core").joinpath("data/vocabulary.yaml").read_text("utf-8")
    return Vocabulary.from_dict(yaml.safe_load(text), source="sapnav_bt/core/data/vocabulary.yaml")
