"""The rule-based parser as it was before issue 14 (test-only reference: the new parser must give
the same goals on every instruction the episode generator writes).

It reads LangMap's four templates —

* scene: "Find the {category}"
* room: "Find the {category} in the {room}"
* region: "Find the {category} in the {room} that has {description}"
* instance: "Find the {description}" (attributes and/or "near the {category}")

— and free forms built from the same parts with the package vocabulary and its synonyms
("bring me the red bottle in my bedroom", "go to the couch" → sofa). Text it cannot parse
raises ``InputError`` naming the nearest vocabulary entries.
"""

from __future__ import annotations

import difflib
import re
from functools import cached_property

from sapnav_bt.core.errors import InputError, UnknownCategoryError
from sapnav_bt.core.types import AttributeSpec, Goal, Granularity
from sapnav_bt.core.vocabulary import Vocabulary, load_vocabulary

_LEADS = (
    "please",
    "can you",
    "could you",
    "would you",
    "i want you to",
    "i need you to",
    "find me",
    "find",
    "go find",
    "go to",
    "go and find",
    "bring me to",
    "bring me",
    "take me to",
    "navigate to",
    "walk to",
    "move to",
    "head to",
    "locate",
    "look for",
    "search for",
    "where is",
    "where's",
    "show me",
    "get to",
    "get me",
)
_ARTICLES = {"the", "a", "an", "my", "our", "your", "that", "this", "some", "any"}
_ROOM_PREPS = (
    " in the ",
    " in my ",
    " in our ",
    " in a ",
    " in an ",
    " inside the ",
    " in ",
    " inside ",
)
_REGION_SPLIT = (" that has ", " that have ", " which has ", " which have ", " with ")
_RELATIONS = {
    "near": "near",
    "next to": "near",
    "beside": "near",
    "by": "near",
    "close to": "near",
    "near to": "near",
}
_ADJECTIVES = {
    "wooden": ("material", "wood"),
    "metallic": ("material", "metal"),
    "metal": ("material", "metal"),
    "plastic": ("material", "plastic"),
    "glass": ("material", "glass"),
    "fabric": ("material", "fabric"),
    "leather": ("material", "leather"),
    "ceramic": ("material", "ceramic"),
    "stone": ("material", "stone"),
    "wicker": ("material", "wicker"),
    "wood": ("material", "wood"),
    "big": ("size", "large"),
    "large": ("size", "large"),
    "huge": ("size", "large"),
    "small": ("size", "small"),
    "little": ("size", "small"),
    "tiny": ("size", "small"),
    "medium": ("size", "medium"),
    "mid sized": ("size", "medium"),
    "gray": ("colour", "grey"),
}


def _clean(text: str) -> str:
    t = text.lower().replace("-", " ").replace("_", " ")
    t = re.sub(r"[^a-z0-9' ]+", " ", t)
    return " ".join(t.split())


class RuleBasedParser:
    """Parse instructions into :class:`~sapnav_bt.core.types.Goal` with the vocabulary."""

    def __init__(self, vocabulary: Vocabulary | None = None) -> None:
        self.vocabulary = vocabulary or load_vocabulary()

    @cached_property
    def _category_phrases(self) -> dict[str, str]:
        out: dict[str, str] = {}
        v = self.vocabulary
        for canon in v.categories:
            for name in (canon, *v.category_synonyms[canon]):
                out.setdefault(name, canon)
                out.setdefault(name + "s", canon)
                out.setdefault(name + "es", canon)
                if name.endswith("y"):
                    out.setdefault(name[:-1] + "ies", canon)
        return out

    @cached_property
    def _adjectives(self) -> dict[str, tuple[str, str]]:
        v = self.vocabulary
        out: dict[str, tuple[str, str]] = dict(_ADJECTIVES)
        for c in v.colours:
            out[c] = ("colour", c)
        for m in v.materials:
            out.setdefault(m, ("material", m))
        for s in v.sizes:
            out.setdefault(s, ("size", s))
        for s in v.shapes:
            out.setdefault(s, ("shape", s))
        return out

    # -- pieces ------------------------------------------------------------------------
    def _strip_lead(self, t: str) -> str:
        changed = True
        while changed:
            changed = False
            for lead in sorted(_LEADS, key=len, reverse=True):
                if t == lead or t.startswith(lead + " "):
                    t = t[len(lead) :].strip()
                    changed = True
        return t

    def _strip_articles(self, words: list[str]) -> list[str]:
        while words and words[0] in _ARTICLES:
            words = words[1:]
        return words

    def _find_category(self, words: list[str]) -> tuple[str, int, int] | None:
        """The last, longest category phrase in ``words``: (category, start, end)."""
        phrases = self._category_phrases
        for end in range(len(words), 0, -1):
            for n in (3, 2, 1):
                start = end - n
                if start >= 0 and " ".join(words[start:end]) in phrases:
                    return phrases[" ".join(words[start:end])], start, end
        return None

    def _nearest(self, words: list[str]) -> str:
        choices = list(self._category_phrases)
        near: list[str] = []
        for w in [*words, " ".join(words)]:
            for m in difflib.get_close_matches(w, choices, n=3, cutoff=0.6):
                if m not in near:
                    near.append(m)
        return ", ".join(near[:5]) if near else "none close"

    def _noun_phrase(self, text: str, original: str) -> tuple[str, list[AttributeSpec]]:
        """Category and attributes of a noun phrase like "tall red wooden chair near the bed"."""
        attrs: list[AttributeSpec] = []
        relation_part = ""
        for phrase in sorted(_RELATIONS, key=len, reverse=True):
            m = re.search(rf"\b{phrase}\b", text)
            if m:
                relation_part = text[m.end() :].strip()
                rel_kind = _RELATIONS[phrase]
                text = text[: m.start()].strip()
                ref_words = self._strip_articles(relation_part.split())
                ref = self._find_category(ref_words)
                if ref is None:
                    raise InputError(
                        f"cannot tell what {relation_part!r} is in {original!r}; nearest "
                        f"categories: {self._nearest(ref_words)}",
                        field="instruction",
                    )
                attrs.append(AttributeSpec(kind="relation", value=ref[0], relation=rel_kind))
                break
        words = self._strip_articles(text.split())
        found = self._find_category(words)
        if found is None:
            raise InputError(
                f"no object category found in {original!r}; nearest vocabulary entries: "
                f"{self._nearest(words)}",
                field="instruction",
            )
        category, start, _ = found
        adjs = self._adjectives
        i = 0
        pre = words[:start]
        while i < len(pre):
            two = " ".join(pre[i : i + 2])
            if two in adjs:
                kind, value = adjs[two]
                i += 2
            elif pre[i] in adjs:
                kind, value = adjs[pre[i]]
                i += 1
            else:
                i += 1
                continue
            spec = AttributeSpec(kind=kind, value=value)
            if spec not in attrs:
                attrs.insert(len([a for a in attrs if a.kind != "relation"]), spec)
        return category, attrs

    def _room(self, text: str, original: str) -> str:
        words = self._strip_articles(text.split())
        phrase = " ".join(words)
        try:
            return self.vocabulary.canonical_room_type(phrase)
        except UnknownCategoryError:
            pass
        for n in (3, 2, 1):
            for i in range(len(words) - n + 1):
                try:
                    return self.vocabulary.canonical_room_type(" ".join(words[i : i + n]))
                except UnknownCategoryError:
                    continue
        rooms = list(self.vocabulary.room_types)
        near = difflib.get_close_matches(phrase, rooms, n=3, cutoff=0.4)
        raise InputError(
            f"unknown room {phrase!r} in {original!r}; nearest room types: "
            f"{', '.join(near) if near else ', '.join(rooms[:5])}",
            field="instruction",
        )

    # -- the protocol ------------------------------------------------------------------
    def parse(self, instruction: str) -> Goal:
        """Parse ``instruction``; raises ``InputError`` when no category can be found."""
        if not isinstance(instruction, str) or not instruction.strip():
            raise InputError("empty instruction", field="instruction")
        t = self._strip_lead(_clean(instruction))
        region: str | None = None
        for sep in _REGION_SPLIT:
            if sep in f" {t} ":
                head, _, tail = f" {t} ".partition(sep)
                # "with" only introduces a region when a room precedes it
                if sep == " with " and not any(p in head + " " for p in _ROOM_PREPS):
                    continue
                t, region = head.strip(), tail.strip()
                break
        room: str | None = None
        for prep in _ROOM_PREPS:
            idx = f" {t} ".rfind(prep)
            if idx >= 0:
                head = f" {t} "[:idx].strip()
                tail = f" {t} "[idx + len(prep) :].strip()
                if head and tail:
                    room = self._room(tail, instruction)
                    t = head
                    break
        category, attrs = self._noun_phrase(t, instruction)
        if region:
            if room is None:
                raise InputError(
                    f"a region ({region!r}) needs a room in {instruction!r}", field="instruction"
                )
            gran = Granularity.REGION
        elif room is not None:
            gran = Granularity.ROOM
        elif attrs:
            gran = Granularity.INSTANCE
        else:
            gran = Granularity.SCENE
        return Goal(
            granularity=gran,
            category=category,
            room_type=room,
            region_description=region,
            attributes=tuple(attrs),
        )
