"""The package vocabulary: object categories, indoor room types, synonyms, confusability,
and the attribute values (colours, materials, sizes, shapes) the simulator and parsers share.

Loaded once from ``core/data/vocabulary.yaml``.  Names are canonicalised (case, spaces,
underscores, simple plurals, synonyms); an unknown name raises ``UnknownCategoryError``
listing the nearest vocabulary entries.

Categories form a hierarchy: a category may name its broader categories with ``is_a``
("side table" is a "table", "sofa" is a "seat"), each link with a weight in (0, 1] that says
how readily a person (or an open-vocabulary detector) would call the narrower thing by the
broader name: a side table is plainly a table (0.9), a desk less so (0.6).
:meth:`Vocabulary.covers` answers "does a request for A accept a B"; :meth:`Vocabulary.similarity`
grades how strongly a text prompt for one category matches an object of another.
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
    is_a: dict[str, dict[str, float]] = field(default_factory=dict)
    _confusable: dict[str, frozenset[str]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )
    _up: dict[str, dict[str, float]] = field(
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
            is_a = {
                _norm(k): _parse_is_a((v or {}).get("is_a"), source, _norm(k))
                for k, v in data["categories"].items()
                if (v or {}).get("is_a")
            }
        except (KeyError, TypeError, ValueError, IndexError, AttributeError) as exc:
            raise SapNavError(f"{source}: malformed vocabulary: {exc!r}") from exc
        for child, parents in is_a.items():
            unknown_p = set(parents) - set(cats)
            if unknown_p:
                raise SapNavError(
                    f"{source}: category {child!r}: is_a names unknown {sorted(unknown_p)}"
                )
        _check_acyclic(is_a, source)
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
            is_a=is_a,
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

    # -- hierarchy ----------------------------------------------------------------------
    def parents(self, category: str) -> tuple[str, ...]:
        """The broader categories ``category`` is directly a kind of ("side table" → table)."""
        return tuple(self.is_a.get(self.canonical_category(category), {}))

    def _ancestor_weights(self, c: str) -> dict[str, float]:
        """Every ancestor of canonical ``c`` with the strongest path weight to it (memoised)."""
        hit = self._up.get(c)
        if hit is not None:
            return hit
        best: dict[str, float] = {}
        stack: list[tuple[str, float]] = [(c, 1.0)]
        while stack:
            node, w = stack.pop()
            for p, pw in self.is_a.get(node, {}).items():
                ww = w * pw
                if ww > best.get(p, 0.0):
                    best[p] = ww
                    stack.append((p, ww))
        self._up[c] = best
        return best

    def ancestors(self, category: str) -> frozenset[str]:
        """Every broader category of ``category``, transitively (not including itself)."""
        return frozenset(self._ancestor_weights(self.canonical_category(category)))

    def descendants(self, category: str) -> frozenset[str]:
        """Every narrower category of ``category``, transitively (not including itself)."""
        c = self.canonical_category(category)
        return frozenset(k for k in self.is_a if c in self._ancestor_weights(k))

    def covers(self, general: str, specific: str) -> bool:
        """Whether a request for ``general`` accepts a ``specific`` ("table" covers "desk").

        True when they are the same category, or ``general`` is an ancestor of ``specific``
        through links whose weight product is at least :data:`COVERS_MIN_WEIGHT`: a person
        asked for "the table" accepts a desk (0.6) or a nightstand (0.5), not a TV stand or a
        kitchen island (0.3), which the hierarchy still relates for graded similarity.
        """
        g, s = self.canonical_category(general), self.canonical_category(specific)
        return g == s or self._ancestor_weights(s).get(g, 0.0) >= COVERS_MIN_WEIGHT

    def similarity(self, prompt: str, category: str) -> float:
        """How strongly a text prompt for ``prompt`` matches an object of ``category``, in [0, 1].

        1 for the same category; the product of link weights when the prompt is broader
        ("table" on a side table 0.9, on a desk 0.6); a discounted weight when the prompt is
        narrower than the object's category (:data:`NARROWER_PROMPT`); siblings under a shared
        parent score lower still (:data:`SIBLING`), and categories only in one confusability
        group :data:`CONFUSABLE`.  Unrelated categories score 0.
        """
        p, c = self.canonical_category(prompt), self.canonical_category(category)
        if p == c:
            return 1.0
        up_c = self._ancestor_weights(c)
        if p in up_c:
            return up_c[p]
        up_p = self._ancestor_weights(p)
        if c in up_p:
            return NARROWER_PROMPT * up_p[c]
        shared = set(up_c) & set(up_p)
        best = max((SIBLING * up_c[a] * up_p[a] for a in shared), default=0.0)
        if c in self.confusable(p):
            best = max(best, CONFUSABLE)
        return best


COVERS_MIN_WEIGHT = 0.5
"""The weakest is_a path that still makes the narrower thing an answer to the broader name."""
NARROWER_PROMPT = 0.7
"""Discount when a prompt is narrower than the object ("side table" asked, a plain table seen)."""
SIBLING = 0.6
"""Discount for two kinds of one broader category ("side table" asked, a coffee table seen)."""
CONFUSABLE = 0.35
"""Similarity of two categories only listed as confusable with each other."""


def _parse_is_a(raw: Any, source: str, child: str) -> dict[str, float]:
    """``is_a: [table]`` or ``is_a: {table: 0.6}`` → ``{"table": 0.6}`` (weight 0.9 by default)."""
    if isinstance(raw, str):
        raw = [raw]
    if isinstance(raw, list):
        out = {_norm(str(p)): 0.9 for p in raw}
    elif isinstance(raw, dict):
        out = {}
        for p, w in raw.items():
            if isinstance(w, bool) or not isinstance(w, int | float) or not 0.0 < w <= 1.0:
                raise SapNavError(
                    f"{source}: category {child!r}: is_a weight of {p!r} must be a number in "
                    f"(0, 1], got {w!r}"
                )
            out[_norm(str(p))] = float(w)
    else:
        raise SapNavError(
            f"{source}: category {child!r}: is_a must be a list of categories or a mapping "
            f"category: weight, got {type(raw).__name__}"
        )
    if child in out:
        raise SapNavError(f"{source}: category {child!r} is_a itself")
    return out


def _check_acyclic(is_a: dict[str, dict[str, float]], source: str) -> None:
    state: dict[str, int] = {}

    def visit(node: str, path: list[str]) -> None:
        if state.get(node) == 2:
            return
        if state.get(node) == 1:
            cycle = " → ".join([*path[path.index(node) :], node])
            raise SapNavError(f"{source}: the is_a hierarchy has a cycle: {cycle}")
        state[node] = 1
        for p in is_a.get(node, {}):
            visit(p, [*path, node])
        state[node] = 2

    for k in is_a:
        visit(k, [])


@cache
def load_vocabulary() -> Vocabulary:
    """The package vocabulary (cached)."""
    text = resources.files("sapnav_bt.core").joinpath("data/vocabulary.yaml").read_text("utf-8")
    return Vocabulary.from_dict(yaml.safe_load(text), source="sapnav_bt/core/data/vocabulary.yaml")
