"""The rule-based instruction parser (the default ``InstructionParser``).

It reads LangMap's four templates —

* scene: "Find the {category}"
* room: "Find the {category} in the {room}" (``room`` may be "Tie: A & B", an area spanning
  two rooms)
* region: "Find the {category} in the {room} that has {description}"
* instance: "Find the {description}" (attributes, relations to anchor objects)

— and free forms built from the same parts ("bring me the red bottle in my bedroom", "can you
go to the couch?"). The target is whatever noun phrase the instruction names, open vocabulary:
a phrase the package vocabulary knows (with its synonyms and plurals) becomes its canonical
category, any other phrase is kept as written ("bath vanity", with
``Goal.vocabulary_matches`` naming the vocabulary entries it maps to, if any). English is read
with the lexicon in :mod:`.lexicon` (colours, materials, sizes, shapes, patterns, states,
positions; relation phrases; LangMap room names) and plurals with ``inflect``.

Relations become :class:`~sapnav_bt.core.types.Relation` objects (anchor with its own
attributes) and, for the verifiers that read attributes, flat ``relation`` attributes; the
phrases the first parser knew as "near" (near, next to, beside, by, close to) keep that
flat form, so every instruction the episode generator writes parses to the goal it did
(tested against a copy of that parser).

Text that names no object, a relation without its anchor or an unknown room raises
``InputError`` saying which part failed and naming the nearest vocabulary entries.
"""

from __future__ import annotations

import difflib
import logging
import re
from dataclasses import dataclass
from functools import cache, cached_property
from types import ModuleType
from typing import Any

from ..core.errors import InputError, UnknownCategoryError
from ..core.types import RELATION_KINDS, Anchor, AttributeSpec, Goal, Granularity, Relation
from ..core.vocabulary import Vocabulary, load_vocabulary
from . import lexicon as lx

log = logging.getLogger(__name__)


def _import_inflect() -> ModuleType:
    """Import ``inflect`` without typeguard's run-time instrumentation of its engine.

    inflect decorates the methods of its ``engine`` with typeguard's ``@typechecked``, which
    re-parses inflect's 4 000-line source once per method at import (3–4 s on this project's
    machine, the largest part of a ``sapnav run`` start) and checks the argument types of
    every call afterwards. This module only ever passes ``str``, so those checks can never
    fire: ``typechecked`` is an identity while inflect is imported (restored right after; an
    inflect imported elsewhere first is used as it is). ``python -O`` does the same for
    typeguard everywhere.
    """
    import sys

    if "inflect" in sys.modules:
        return sys.modules["inflect"]
    import typeguard

    def _identity(target: Any = None, **_: Any) -> Any:
        return target if target is not None else (lambda t: t)

    original = typeguard.typechecked
    typeguard.typechecked = _identity
    try:
        import inflect
    finally:
        typeguard.typechecked = original
    return inflect


_INFLECT = _import_inflect().engine()

_PLURAL_ONLY = frozenset(
    {"clothes", "scissors", "pants", "shorts", "jeans", "trousers", "pliers", "tongs",
     "headphones", "earphones", "binoculars", "stairs", "pajamas", "pyjamas", "goggles",
     "glasses", "drawers", "blinds", "curtains", "tissues", "papers", "dishes", "books",
     "shoes", "flowers", "lights", "weights", "news"}
)  # fmt: skip
"""Plural heads kept as written when they are the whole category word ("clothes"); the
vocabulary lookup still tries their singular."""

_MEMO_LIMIT = 50_000
"""Entries per memo table of a parser (room and typo look-ups); a full table starts afresh."""

_ROOM_PREPS = frozenset({"in", "inside", "within"})
_REGION_SEPS = ("that has", "that have", "which has", "which have", "with", "where there is")
_TIE_RE = re.compile(
    r"\btie\s*:\s*([a-z][a-z' -]*?)\s*(?:&|\+|/|\band\b)\s*([a-z][a-z' -]*?)"
    r"(?=\s+(?:that|which)\s+ha(?:s|ve)\b|\s+with\b|\s*[().,;:\[\]!?]|\s*$)",
    re.IGNORECASE,
)
_PAREN_RE = re.compile(r"\s*[(\[][^()\[\]]*[)\]]")
_NOTE_RE = re.compile(
    r"\s*(?:[.;,]\s*|\s)(?:note|notes|nb|n\.b\.|annotator(?:'s)? note|comment)\s*[:\-].*$",
    re.IGNORECASE,
)


def _clean(text: str) -> str:
    """Lower case, hyphens and underscores as spaces, other punctuation dropped (the first
    parser's normalisation: region descriptions keep exactly this form)."""
    t = text.lower().replace("-", " ").replace("_", " ").replace("&", " and ")
    t = re.sub(r"[^a-z0-9' ]+", " ", t)
    t = re.sub(r"(?<![a-z])'|'(?![a-z])", " ", t)
    return " ".join(t.split())


_IRREGULAR_PLURAL_ENDINGS = ("men", "ice", "ren", "eet", "eeth", "ople", "ese", "i", "a", "ae")


@cache
def singular(word: str) -> str:
    """The singular of a noun by ``inflect`` (the word itself when it is not a plural).

    Words that cannot be an English plural (no final "s" and no irregular plural ending,
    "mice", "children", "cacti") skip inflect."""
    if len(word) < 3 or word.endswith(("ss", "us", "is")):
        return word
    if not word.endswith("s") and not word.endswith(_IRREGULAR_PLURAL_ENDINGS):
        return word
    out = _INFLECT.singular_noun(word)
    return out if isinstance(out, str) and out else word


@cache
def plural(phrase: str) -> str:
    """The plural of a noun phrase by ``inflect`` ("chest of drawers" → "chests of drawers")."""
    return str(_INFLECT.plural_noun(phrase))


def _one_edit(a: str, b: str) -> bool:
    """Whether ``a`` and ``b`` differ by one insertion, deletion, substitution or swap."""
    if a == b or abs(len(a) - len(b)) > 1:
        return False
    if len(a) == len(b):
        diff = [i for i in range(len(a)) if a[i] != b[i]]
        return len(diff) == 1 or (
            len(diff) == 2
            and diff[1] == diff[0] + 1
            and a[diff[0]] == b[diff[1]]
            and a[diff[1]] == b[diff[0]]
        )
    short, long_ = (a, b) if len(a) < len(b) else (b, a)
    return any(long_[:i] + long_[i + 1 :] == short for i in range(len(long_)))


@dataclass(frozen=True)
class _Phrase:
    """A parsed noun phrase."""

    category: str
    attributes: tuple[AttributeSpec, ...]
    vocabulary_matches: tuple[str, ...]
    text: str
    in_vocabulary: bool


class RuleBasedParser:
    """Parse instructions into :class:`~sapnav_bt.core.types.Goal` (open vocabulary)."""

    def __init__(self, vocabulary: Vocabulary | None = None) -> None:
        self.vocabulary = vocabulary or load_vocabulary()
        self._room_memo: dict[str, str | None] = {}
        self._typo_memo: dict[str, str | AttributeSpec | None] = {}

    # -- tables (built once per parser) -------------------------------------------------
    @cached_property
    def _category_phrases(self) -> dict[str, str]:
        """Every vocabulary name and synonym, singular and plural (by inflect) → canonical."""
        out: dict[str, str] = {}
        v = self.vocabulary
        for canon in v.categories:
            for name in (canon, *v.category_synonyms[canon]):
                out.setdefault(name, canon)
                out.setdefault(name.replace(" ", ""), canon)
        for name, canon in list(out.items()):
            out.setdefault(plural(name), canon)
        return out

    @cached_property
    def _suggestion_words(self) -> list[str]:
        v = self.vocabulary
        return [*v.categories, *(s for c in v.categories for s in v.category_synonyms[c])]

    @cached_property
    def _typo_targets(self) -> dict[str, str]:
        """Single vocabulary words a head one typo away is corrected to."""
        return {
            p: c
            for p, c in self._category_phrases.items()
            if " " not in p and len(p) >= 3 and singular(p) == p
        }

    @cached_property
    def _colours(self) -> dict[str, str]:
        out = lx.colour_names()
        for c in self.vocabulary.colours:
            out[c] = c
        return out

    @cached_property
    def _attribute_words(self) -> dict[str, tuple[str, str]]:
        """Written attribute word or phrase (not colours) → (kind, value); vocabulary values
        as the vocabulary writes them."""
        v = self.vocabulary
        out: dict[str, tuple[str, str]] = {}
        for kind, table in lx.ATTRIBUTE_TABLES:
            for word, value in table.items():
                out.setdefault(word, (kind, value))
        for w in lx.STYLES:
            out.setdefault(w, ("style", w))
        for m in v.materials:
            out[m] = ("material", m)
        for s in v.sizes:
            out[s] = ("size", s)
        for s in v.shapes:
            out[s] = ("shape", s)
        return out

    @cached_property
    def _room_names(self) -> dict[str, str]:
        v = self.vocabulary
        out: dict[str, str] = {}
        for canon in v.room_types:
            for name in (canon, *v.room_synonyms[canon]):
                out.setdefault(name, canon)
                out.setdefault(name.replace(" ", ""), canon)
        for alias, canon in lx.ROOM_ALIASES.items():
            if canon in v.room_types:
                out.setdefault(alias, canon)
        for name, canon in list(out.items()):
            out.setdefault(plural(name), canon)
        return out

    @cached_property
    def _room_name_list(self) -> list[str]:
        return list(self._room_names)

    @cached_property
    def _relations(self) -> list[tuple[list[str], str, str]]:
        """(words, canonical relation, written phrase), longest first."""
        rels = [(p.split(), r, p) for p, r in lx.RELATION_PHRASES.items()]
        return sorted(rels, key=lambda x: -len(x[0]))

    @cached_property
    def _lead_set(self) -> frozenset[str]:
        return frozenset((*lx.LEADS, *lx.TRAILERS))

    @cached_property
    def _leads(self) -> list[list[str]]:
        return sorted((lead.split() for lead in lx.LEADS), key=len, reverse=True)

    # -- suggestions --------------------------------------------------------------------
    def nearest_categories(self, words: list[str], n: int = 5) -> str:
        """Vocabulary entries (names and synonyms, never made-up plurals) closest to ``words``."""
        choices = self._suggestion_words
        near: list[str] = []
        for w in [" ".join(words), *words]:
            if not w:
                continue
            for m in difflib.get_close_matches(singular(w), choices, n=3, cutoff=0.6):
                if m not in near:
                    near.append(m)
        if not near:
            near = list(self.vocabulary.categories[:n])
        return ", ".join(near[:n])

    def nearest_rooms(self, phrase: str) -> str:
        """Room types (and their names) closest to ``phrase``."""
        rooms = list(self.vocabulary.room_types)
        near = difflib.get_close_matches(phrase, [*rooms, *self._room_names], n=3, cutoff=0.5)
        out = list(dict.fromkeys(self._room_names.get(n, n) for n in near))
        return ", ".join(out if out else rooms[:5])

    # -- rooms --------------------------------------------------------------------------
    def room_type(self, phrase: str) -> str | None:
        """The vocabulary room type a room name means ("rec room" → playroom), else ``None``.

        Memoised per parser: the fuzzy match for typos ("bedrom") costs about a millisecond."""
        if phrase in self._room_memo:
            return self._room_memo[phrase]
        found = self._room_type(phrase)
        if len(self._room_memo) >= _MEMO_LIMIT:
            self._room_memo.clear()
        self._room_memo[phrase] = found
        return found

    def _room_type(self, phrase: str) -> str | None:
        words = [w for w in _clean(phrase).split() if w not in lx.DETERMINERS]
        p = " ".join(words)
        if p in self._room_names:
            return self._room_names[p]
        try:
            return self.vocabulary.canonical_room_type(p)
        except UnknownCategoryError:
            pass
        if len(p) >= 5 and len(words) <= 3:
            near = difflib.get_close_matches(p, self._room_name_list, n=1, cutoff=0.84)
            if near:
                return self._room_names[near[0]]
        return None

    def _room_at(self, words: list[str]) -> tuple[str, int] | None:
        """A room phrase at the start of ``words`` (after up to two modifiers): (type, length)."""
        for skip in (0, 1, 2):
            rest = words[skip:]
            if skip and not all(
                w in self._attribute_words or w in ("master", "guest", "main", "kids", "spare")
                for w in words[:skip]
            ):
                break
            for n in (3, 2, 1):
                if len(rest) >= n:
                    room = self.room_type(" ".join(rest[:n]))
                    if room is not None:
                        return room, skip + n
        return None

    # -- noun phrases -------------------------------------------------------------------
    def _strip_det(self, words: list[str]) -> list[str]:
        while words and words[0] in lx.DETERMINERS:
            words = words[1:]
        return words

    def _modifier_attributes(self, words: list[str]) -> tuple[list[AttributeSpec], list[str]]:
        """Attributes among the words before a head, and the words that are not attributes."""
        attrs: list[AttributeSpec] = []
        rest: list[str] = []
        table = self._attribute_words
        i = 0
        while i < len(words):
            spec: AttributeSpec | None = None
            used = 0
            two = " ".join(words[i : i + 2])
            colour = lx.colour_compound(words[i:], self._colours)
            if colour is not None and (
                colour[1] > 1 or words[i] not in lx.AMBIGUOUS_COLOURS or i + 1 < len(words)
            ):
                spec, used = AttributeSpec(kind="colour", value=colour[0]), colour[1]
                # a table entry spanning more words wins ("light weight")
                if used == 1 and two in table and i + 1 < len(words):
                    spec = None
            if spec is None:
                if i + 1 < len(words) and two in table:
                    kind, value = table[two]
                    spec, used = AttributeSpec(kind=kind, value=value), 2
                elif words[i] in table:
                    kind, value = table[words[i]]
                    spec, used = AttributeSpec(kind=kind, value=value), 1
            if spec is None and words[i] in ("and", "or") and attrs and i + 1 < len(words):
                i += 1  # "red and white", "black or grey"
                continue
            if spec is None:
                fixed = self._attribute_typo(words[i])
                if fixed is None:
                    rest.append(words[i])
                    i += 1
                    continue
                spec, used = fixed, 1
            nxt = i + used
            # "gold-framed", "white-sheeted", "glass-topped": the attribute with its text
            if (
                nxt < len(words)
                and spec.kind in ("colour", "material")
                and words[nxt].endswith("ed")
                and words[nxt] not in self._colours
                and (words[nxt] not in table or table[words[nxt]][0] == "state")
            ):
                text = " ".join(words[i:nxt]).replace(" ", "-") + "-" + words[nxt]
                spec = AttributeSpec(kind=spec.kind, value=spec.value, text=text)
                nxt += 1
            if spec not in attrs:
                attrs.append(spec)
            i = nxt
        return attrs, rest

    def _noun_phrase(
        self, words: list[str], original: str, what: str, keep_modifiers: bool = False
    ) -> _Phrase:
        """Category, attributes and vocabulary mapping of a noun phrase ("tall red bath vanity").

        The head is the phrase's last word (or the word before "of ...": "stack of papers");
        noun modifiers before it stay part of the category ("bed table"), never replacing it.
        """
        words = self._strip_det(list(words))
        while words and words[-1] in lx.NP_TAIL_FILLERS:
            words = words[:-1]
        text = " ".join(words)
        if not words:
            raise InputError(
                f"{what}: there is no object phrase in {original!r}; name an object, "
                f"e.g. {self.nearest_categories([], 5)}",
                field="instruction",
            )
        phrases = self._category_phrases
        extra: list[AttributeSpec] = []
        # a relative clause of attributes: "the bed that is red"
        for k in range(1, len(words)):
            if words[k] in ("that", "which", "who"):
                tail = [w for w in words[k + 1 :] if w not in ("is", "are", "looks", "look")]
                got, left = self._modifier_attributes(tail)
                if got and not left:
                    words, extra = words[:k], got
                    text = " ".join(words)
                break
        # vocabulary phrase ending at the last word, longest first (with the head singular)
        vocab: tuple[str, int] | None = None
        singular_head = False
        of_tail: list[str] = []
        for n in range(min(5, len(words)), 0, -1):
            span = words[-n:]
            one = " ".join([*span[:-1], singular(span[-1])])
            for cand in (one, " ".join(span)):
                if cand in phrases:
                    vocab = (phrases[cand], n)
                    singular_head = cand == one
                    break
            if vocab is not None:
                break
        core = words
        if "of" in words[1:-1] and (vocab is None or "of" not in words[-vocab[1] :]):
            k = len(words) - 1 - words[::-1].index("of")
            tail_vocab = vocab
            core, of_tail, vocab = words[:k], words[k:], None
            for n in range(min(4, len(core)), 0, -1):
                span = core[-n:]
                cand = " ".join([*span[:-1], singular(span[-1])])
                if cand in phrases:
                    vocab = (phrases[cand], n)
                    break
            if vocab is None and tail_vocab is not None:
                of_match: str | None = tail_vocab[0]
            else:
                of_match = None
        else:
            of_match = None
            if singular_head:  # the head as its singular ("kitchen cabinets")
                core = [*core[:-1], singular(core[-1])]
        head_len = vocab[1] if vocab is not None else 1
        attrs: list[AttributeSpec]
        if keep_modifiers:
            attrs, nouns = [], list(core[:-head_len])
        else:
            attrs, nouns = self._modifier_attributes(core[:-head_len])
        attrs += [a for a in extra if a not in attrs]
        head = core[-head_len:]
        if vocab is None:
            head = [*head[:-1], self._head_word(head[-1])]
            fixed = self._typo(head[-1]) if not nouns else None
            if fixed is not None and not of_tail:
                log.debug("head %r read as %r", head[-1], fixed)
                vocab, head = (fixed, 1), [fixed]
        if (
            not head
            or head[-1] in lx.GENERIC_HEADS
            or (
                not nouns
                and vocab is None
                and not of_tail
                and (head[-1] in self._attribute_words or head[-1] in self._colours)
                and head[-1] not in lx.KNOWN_NOUNS
            )
        ):
            only = ", ".join(a.phrase() for a in attrs) or text
            raise InputError(
                f"{what}: {text!r} in {original!r} names no object, only attributes ({only}); "
                f"name the object, e.g. {self.nearest_categories(words, 5)}",
                field="instruction",
            )
        if not nouns and not of_tail and vocab is not None:
            return _Phrase(vocab[0], tuple(attrs), (), text, True)
        phrase = " ".join([*nouns, *head, *of_tail])
        joined = phrase.replace(" ", "")
        if not of_tail and joined in phrases:  # "book shelf" → bookshelf
            return _Phrase(phrases[joined], tuple(attrs), (), text, True)
        matches = (vocab[0],) if vocab is not None else (of_match,) if of_match else ()
        return _Phrase(phrase, tuple(attrs), matches, text, False)

    def _head_word(self, word: str) -> str:
        if word in _PLURAL_ONLY or word in lx.KNOWN_NOUNS:
            return singular(word) if singular(word) in lx.KNOWN_NOUNS else word
        return singular(word)

    @cached_property
    def _attribute_typo_targets(self) -> dict[str, AttributeSpec]:
        out: dict[str, AttributeSpec] = {}
        for w, (kind, value) in self._attribute_words.items():
            if " " not in w and len(w) >= 5:
                out[w] = AttributeSpec(kind=kind, value=value)
        for w, value in self._colours.items():
            if " " not in w and len(w) >= 5 and w not in lx.AMBIGUOUS_COLOURS:
                out[w] = AttributeSpec(kind="colour", value=value)
        return out

    def _attribute_typo(self, word: str) -> AttributeSpec | None:
        """The attribute one typo from an unknown modifier ("blakc" → black), else ``None``."""
        key = "attr:" + word
        if key not in self._typo_memo:
            if len(self._typo_memo) >= _MEMO_LIMIT:
                self._typo_memo.clear()
            self._typo_memo[key] = self._find_attribute_typo(word)
        hit = self._typo_memo[key]
        return hit if isinstance(hit, AttributeSpec) else None

    def _find_attribute_typo(self, word: str) -> AttributeSpec | None:
        if len(word) < 5 or word in lx.KNOWN_NOUNS or word in self._category_phrases:
            return None
        hits = {spec for w, spec in self._attribute_typo_targets.items() if _one_edit(word, w)}
        return hits.pop() if len(hits) == 1 else None

    def _typo(self, word: str) -> str | None:
        """The vocabulary word one typo from an unknown head (``None`` for real nouns)."""
        key = "head:" + word
        if key not in self._typo_memo:
            if len(self._typo_memo) >= _MEMO_LIMIT:
                self._typo_memo.clear()
            self._typo_memo[key] = self._find_typo(word)
        hit = self._typo_memo[key]
        return hit if isinstance(hit, str) else None

    def _find_typo(self, word: str) -> str | None:
        if len(word) < 3 or word in lx.KNOWN_NOUNS or word in lx.PLACE_WORDS:
            return None
        hits = {
            c
            for p, c in self._typo_targets.items()
            if _one_edit(word, p) and (len(word) >= 4 or sorted(word) == sorted(p))
        }
        return hits.pop() if len(hits) == 1 else None

    # -- relations ----------------------------------------------------------------------
    def _relation_at(self, words: list[str], i: int) -> tuple[int, str, str] | None:
        """A relation phrase starting at ``words[i]``: (length, relation, phrase)."""
        for rw, rel, phrase in self._relations:
            n = len(rw)
            if words[i : i + n] == rw:
                return n, rel, phrase
        return None

    def _split_relations(
        self, words: list[str], original: str
    ) -> tuple[list[str], list[tuple[str, str, list[str]]]]:
        """The target's words and its (relation, phrase, anchor words) in order."""
        cuts: list[tuple[int, int, str, str]] = []
        i = 1
        while i < len(words):
            hit = self._relation_at(words, i)
            if hit is not None and i + hit[0] <= len(words):
                n, rel, phrase = hit
                # "between the sofa and the lamp" keeps its "and"; a bare "and" is no relation
                cuts.append((i, n, rel, phrase))
                i += n
                continue
            i += 1
        if not cuts:
            return words, []
        target = words[: cuts[0][0]]
        out: list[tuple[str, str, list[str]]] = []
        for k, (start, n, rel, phrase) in enumerate(cuts):
            end = cuts[k + 1][0] if k + 1 < len(cuts) else len(words)
            out.append((rel, phrase, words[start + n : end]))
        return target, out

    def _anchor(self, words: list[str], original: str, phrase: str) -> Anchor:
        words = [w for w in words if w not in ("it", "them")] or words
        p = self._noun_phrase(words, original, f"the object after {phrase!r}")
        return Anchor(
            category=p.category,
            attributes=p.attributes,
            vocabulary_matches=p.vocabulary_matches,
            text=p.text,
        )

    def _relation(self, rel: str, phrase: str, words: list[str], original: str) -> Relation:
        """The relation ``rel`` written ``phrase`` with the anchor phrase ``words``."""
        anchors: tuple[Anchor, ...]
        if rel == "between":
            bare = self._strip_det(words)
            if "and" not in words and words[:2] in (["the", "two"], ["two"]) and bare:
                one = self._anchor(bare, original, phrase)  # "between the two beds"
                return Relation(relation=rel, anchors=(one, one), text=" ".join([phrase, *words]))
            if "and" not in words:
                raise InputError(
                    f"'between' in {original!r} needs two objects ('between the sofa and the "
                    f"lamp'), got {' '.join(words)!r}",
                    field="instruction",
                )
            k = words.index("and")
            anchors = (
                self._anchor(words[:k], original, phrase),
                self._anchor(words[k + 1 :], original, phrase),
            )
        else:
            if not self._strip_det(words):
                raise InputError(
                    f"the relation {phrase!r} in {original!r} has no object after it; say "
                    f"what the target is {phrase} (e.g. {phrase} the "
                    f"{self.vocabulary.categories[0]})",
                    field="instruction",
                )
            anchors = (self._anchor(words, original, phrase),)
        return Relation(relation=rel, anchors=anchors, text=" ".join([phrase, *words]))

    # -- canonical forms (shared with the LLM parser) ---------------------------------------
    def object_phrase(
        self, phrase: str, what: str = "the object", keep_modifiers: bool = False
    ) -> Anchor:
        """A free noun phrase ("Kitchen cabinets", "white-sheeted bed") in canonical form: the
        vocabulary category or the phrase itself, its attributes and vocabulary matches.
        ``keep_modifiers`` reads every modifier as part of the name ("paper towel holder"):
        for a phrase already stripped of its attributes, as the LLM parser's are."""
        p = self._noun_phrase(_clean(phrase).split(), phrase, what, keep_modifiers)
        return Anchor(
            category=p.category,
            attributes=p.attributes,
            vocabulary_matches=p.vocabulary_matches,
            text=p.text,
        )

    def attribute(self, kind: str, value: str) -> AttributeSpec:
        """An attribute with its value as the lexicon writes it ("Gray" → grey, "wooden" → wood);
        a value the lexicon does not know is kept (lower case)."""
        v = " ".join(_clean(value).split())
        if not v:
            raise InputError(f"empty {kind} value", field="attributes")
        if kind == "colour":
            c = lx.colour_compound(v.split(), self._colours)
            if c is not None and c[1] == len(v.split()):
                v = c[0]
        elif v in self._attribute_words and self._attribute_words[v][0] == kind:
            v = self._attribute_words[v][1]
        return AttributeSpec(kind=kind, value=v)

    def relation_kind(self, relation: str) -> str:
        """A relation word or canonical name as a canonical relation ("next to" → beside)."""
        r = " ".join(_clean(relation).split())
        if r.replace(" ", "_") in RELATION_KINDS:
            return r.replace(" ", "_")
        if r in lx.RELATION_PHRASES:
            return lx.RELATION_PHRASES[r]
        raise InputError(
            f"unknown relation {relation!r}; use one of {', '.join(RELATION_KINDS)}",
            field="relations",
        )

    @staticmethod
    def mirror(relations: tuple[Relation, ...], near: tuple[bool, ...]) -> list[AttributeSpec]:
        """The flat ``relation`` attributes of ``relations`` (for verifiers reading attributes);
        ``near[i]`` writes relation ``i`` as "near" (the first parser's reading of its
        phrases). The value is the anchor's category, or its first vocabulary match."""
        out: list[AttributeSpec] = []
        for rel, as_near in zip(relations, near, strict=True):
            for a in rel.anchors:
                value = a.vocabulary_matches[0] if a.vocabulary_matches else a.category
                out.append(
                    AttributeSpec(
                        kind="relation", value=value, relation="near" if as_near else rel.relation
                    )
                )
        return out

    # -- sentence pieces ----------------------------------------------------------------
    def _strip_lead(self, words: list[str]) -> list[str]:
        changed = True
        while changed and words:
            changed = False
            for lead in self._leads:
                if words[: len(lead)] == lead and len(words) > len(lead):
                    words = words[len(lead) :]
                    changed = True
                    break
        changed = True
        while changed and words:
            changed = False
            for t in lx.TRAILERS:
                tw = t.split()
                if len(words) > len(tw) and words[-len(tw) :] == tw:
                    words = words[: -len(tw)]
                    changed = True
        return words

    @staticmethod
    def strip_notes(text: str) -> tuple[str, list[str]]:
        """``text`` without annotators' notes (parenthesised or "Note: ..."), and the notes."""
        notes = [m.group(0).strip() for m in _PAREN_RE.finditer(text)]
        text = _PAREN_RE.sub("", text)
        m = _NOTE_RE.search(text)
        if m:
            notes.append(m.group(0).strip(" .;,"))
            text = text[: m.start()]
        return text.strip(), notes

    def _ties(self, text: str, original: str) -> tuple[str, list[str]]:
        """Replace each "Tie: A & B" by "A"; the room types A, B of the ties in order."""
        rooms: list[str] = []

        def sub(m: re.Match[str]) -> str:
            for part in (m.group(1), m.group(2)):
                room = self.room_type(part)
                if room is None:
                    raise InputError(
                        f"unknown room {part.strip()!r} in the two-room area {m.group(0)!r} of "
                        f"{original!r}; nearest room types: {self.nearest_rooms(_clean(part))}",
                        field="instruction",
                    )
                rooms.append(room)
            return " " + m.group(1) + " "

        return _TIE_RE.sub(sub, text), rooms

    def _find_room(self, words: list[str], original: str) -> tuple[list[str], str | None]:
        """Split "... in the <room> ..." off ``words``: (the other words, room type)."""
        for idx in range(len(words) - 1, 0, -1):
            if words[idx] not in _ROOM_PREPS:
                continue
            rel = self._relation_at(words, idx)
            if rel is not None and rel[0] > 1:
                continue  # "in front of", "in between", "in the corner of"
            j = idx + 1
            while j < len(words) and words[j] in lx.DETERMINERS:
                j += 1
            rest = words[j:]
            if not rest:
                continue
            found = self._room_at(rest)
            if found is not None:
                room, n = found
                tail = rest[n:]
                if not tail or self._relation_at(tail, 0) is not None:
                    return words[:idx] + tail, room
                continue
            # "in the <place>": a room we do not know (never an object relation)
            end = next(
                (k for k in range(len(rest)) if self._relation_at(rest, k) is not None),
                len(rest),
            )
            place = rest[:end]
            if place and (place[-1] in lx.PLACE_WORDS or place[-1].endswith("room")):
                p = " ".join(place)
                raise InputError(
                    f"unknown room {p!r} in {original!r}; nearest room types: "
                    f"{self.nearest_rooms(p)}",
                    field="instruction",
                )
        return words, None

    # -- the protocol ------------------------------------------------------------------
    def parse(self, instruction: str) -> Goal:
        """Parse ``instruction``; raises ``InputError`` saying which part could not be read."""
        if not isinstance(instruction, str) or not instruction.strip():
            raise InputError("empty instruction", field="instruction")
        raw, tie_rooms = self._ties(instruction, instruction)
        raw, _ = self.strip_notes(raw)
        words = self._strip_lead(_clean(raw).split())
        if not words or " ".join(words) in self._lead_set:
            raise InputError(
                f"no object in {instruction!r}; name one, e.g. {self.nearest_categories([], 5)}",
                field="instruction",
            )
        region: str | None = None
        text = " " + " ".join(words) + " "
        for sep in _REGION_SEPS:
            k = text.find(f" {sep} ")
            if k < 0:
                continue
            head = text[:k].split()
            # a region follows a room: "the lamp in the bedroom that has a crib"
            _, room_before = self._find_room(head, instruction)
            if room_before is None:
                continue
            tail = text[k + len(sep) + 2 :].strip()
            if tail:
                words, region = head, tail
                break
        words, room = self._find_room(words, instruction)
        if tie_rooms and room is None:
            room = tie_rooms[0]
        target_words, rel_parts = self._split_relations(words, instruction)
        target = self._noun_phrase(target_words, instruction, "the target")
        kept: list[tuple[str, str, list[str]]] = []
        for r, p, w in rel_parts:
            bare = self._strip_det(w)
            if bare and all(x in ("it", "them", "this", "that", "one") for x in bare):
                continue  # "with a mirror above it": refers back to the target
            place = self.room_type(" ".join(bare)) if r in ("inside", "in_corner_of") else None
            if place is not None and bare and bare[-1] not in ("bed", "bath", "toilet"):
                room = room or place  # "in the corner of the living room"
                continue
            kept.append((r, p, w))
        rel_parts = kept
        relations = tuple(self._relation(r, p, w, instruction) for r, p, w in rel_parts)
        attrs = list(target.attributes)
        attrs += self.mirror(relations, tuple(p in lx.LEGACY_NEAR for _, p, _ in rel_parts))
        if region is not None:
            gran = Granularity.REGION
        elif room is not None:
            gran = Granularity.ROOM
        elif attrs:
            gran = Granularity.INSTANCE
        else:
            gran = Granularity.SCENE
        others = tuple(dict.fromkeys(r for r in tie_rooms if r != room)) if room else ()
        return Goal(
            granularity=gran,
            category=target.category,
            room_type=room,
            region_description=region,
            attributes=tuple(attrs),
            relations=relations,
            vocabulary_matches=target.vocabulary_matches,
            other_room_types=others,
        )
