"""Text prompts of the simulated open-vocabulary models: phrase → vocabulary, graded.

A real open-vocabulary detector (GroundingDINO, OWL-ViT) or VLM reads its query as text; its
score for an object depends on how close the object's visual concept is to the text, not on
whether the text is a name in some list.  The simulated models have only the vocabulary
categories of the simulator's objects, so a prompt is resolved here into

* its **label**: the canonical category for a vocabulary name or synonym ("couch" → sofa), or
  the phrase itself for an out-of-vocabulary prompt ("bath vanity"), which is what a detection
  of it is labelled with (the agent looks candidates up by the phrase it asked for);
* its **matches**: the vocabulary entries it stands for in the simulator — the category itself,
  else the goal's ``vocabulary_matches`` when the episode's goal names this phrase (the
  simulator's own mapping), else the rule parser's reading of the phrase (its head noun:
  "kitchen cabinet" → cabinet);
* its **similarity** to an object category: the vocabulary's graded similarity
  (:meth:`~sapnav_bt.core.vocabulary.Vocabulary.similarity`) restricted to the hierarchy
  (same category 1, a broader prompt the product of its link weights, a narrower prompt or a
  sibling discounted; pure confusability is left to the detector's confusion and
  false-positive models, which already model it), times ``phrase_similarity`` for a phrase
  that is not a vocabulary name (a narrower, rarer text than its vocabulary match).

Everything is memoised per (prompt, category): the detector asks for every visible instance of
every frame.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

from ...core.errors import SapNavError
from ...core.types import Goal
from ...core.vocabulary import Vocabulary, load_vocabulary

log = logging.getLogger(__name__)


def normalise_prompt(text: str) -> str:
    """A prompt in the form it is compared in: lower case, single spaces."""
    return " ".join(text.lower().split())


@dataclass(frozen=True)
class Prompt:
    """A resolved text prompt (see the module docstring)."""

    label: str
    in_vocabulary: bool
    matches: tuple[str, ...]


class PromptMatcher:
    """Resolution and graded similarity of text prompts against one vocabulary (memoised)."""

    def __init__(self, vocabulary: Vocabulary, phrase_similarity: float = 0.7) -> None:
        self.vocabulary = vocabulary
        self.phrase_similarity = phrase_similarity
        self._prompts: dict[tuple[str, tuple[str, ...] | None], Prompt] = {}
        self._hier: dict[tuple[str, str], float] = {}
        self._sim: dict[tuple[str, str], float] = {}
        self._conf: dict[str, frozenset[str]] = {}
        self._best: dict[tuple[tuple[str, ...], str], tuple[str, float]] = {}
        self._parser: object | None = None

    # -- resolution -----------------------------------------------------------------------
    def resolve(self, prompt: str, hint: tuple[str, ...] | None = None) -> Prompt:
        """The prompt's label and vocabulary matches; ``hint`` is the simulator's own mapping
        of an out-of-vocabulary phrase (a goal's ``vocabulary_matches``), when it has one."""
        key = (prompt, hint)
        hit = self._prompts.get(key)
        if hit is not None:
            return hit
        voc = self.vocabulary
        text = normalise_prompt(prompt)
        if not text:
            raise SapNavError("empty detector prompt")
        if voc.is_category(text):
            canon = voc.canonical_category(text)
            out = Prompt(label=canon, in_vocabulary=True, matches=(canon,))
        else:
            if hint is not None:
                matches = tuple(voc.canonical_category(m) for m in hint if voc.is_category(m))
            else:
                matches = self._parser_matches(text)
            out = Prompt(label=prompt, in_vocabulary=False, matches=matches)
        self._prompts[key] = out
        return out

    def _parser_matches(self, text: str) -> tuple[str, ...]:
        """The vocabulary entries the rule parser maps a free phrase to (its head noun)."""
        from ..parser import RuleBasedParser

        if self._parser is None:
            self._parser = RuleBasedParser(self.vocabulary)
        parser = self._parser
        assert isinstance(parser, RuleBasedParser)
        try:
            anchor = parser.object_phrase(text, what="the detector prompt", keep_modifiers=True)
        except SapNavError as exc:  # a phrase naming no object matches nothing
            log.debug("prompt %r maps to no vocabulary entry: %s", text, exc)
            return ()
        if self.vocabulary.is_category(anchor.category):
            return (self.vocabulary.canonical_category(anchor.category),)
        return tuple(anchor.vocabulary_matches)

    # -- similarity -----------------------------------------------------------------------
    def hierarchy_similarity(self, prompt: str, category: str) -> float:
        """``Vocabulary.similarity`` of two vocabulary categories where one names the other
        (same, broader, narrower), else 0.

        Siblings ("sofa" asked, an armchair seen) are look-alikes, not names of one thing:
        the detector's confusion model covers them, with the distance dependence a real
        detector shows (up close it tells an armchair from a sofa); counting them here too
        would add a confusion that does not fall with distance."""
        key = (prompt, category)
        hit = self._hier.get(key)
        if hit is not None:
            return hit
        voc = self.vocabulary
        up_c, up_p = voc.ancestors(category), voc.ancestors(prompt)
        # any is_a path relates them, weak ones included: a "table" prompt fires weakly on a
        # TV stand though a request for a table would not accept one (Vocabulary.covers)
        related = prompt == category or prompt in up_c or category in up_p
        s = voc.similarity(prompt, category) if related else 0.0
        self._hier[key] = s
        return s

    def similarity(self, prompt: Prompt, category: str) -> float:
        """How strongly ``prompt`` fires on an object of vocabulary ``category``, in [0, 1]."""
        key = (prompt.label, category)
        hit = self._sim.get(key)
        if hit is not None:
            return hit
        best = max((self.hierarchy_similarity(m, category) for m in prompt.matches), default=0.0)
        s = best if prompt.in_vocabulary else self.phrase_similarity * best
        self._sim[key] = s
        return s

    def covers(self, prompt: Prompt, category: str) -> bool:
        """Whether an object of ``category`` *is* what the prompt asks for (a side table is a
        table; an object of a phrase's vocabulary match is, in the simulator, that phrase)."""
        return any(self.vocabulary.covers(m, category) for m in prompt.matches)

    def confusable(self, prompt: Prompt) -> frozenset[str]:
        """Categories confusable with any of the prompt's matches."""
        hit = self._conf.get(prompt.label)
        if hit is not None:
            return hit
        out: set[str] = set()
        for m in prompt.matches:
            out |= self.vocabulary.confusable(m)
        frozen = frozenset(out)
        self._conf[prompt.label] = frozen
        return frozen

    def best(self, prompts: tuple[Prompt, ...], category: str) -> tuple[str, float]:
        """The prompt (label) that fires most strongly on ``category`` and its similarity;
        ties go to the earlier prompt, and ``("", 0.0)`` when none fires."""
        key = (tuple(p.label for p in prompts), category)
        hit = self._best.get(key)
        if hit is not None:
            return hit
        label, top = "", 0.0
        for p in prompts:
            s = self.similarity(p, category)
            if s > top:
                label, top = p.label, s
        self._best[key] = (label, top)
        return label, top

    def covering(self, prompts: tuple[Prompt, ...], category: str) -> tuple[str, float]:
        """The first prompt that covers ``category`` with similarity 1 (``("", 0.0)`` if none):
        an oracle's reading, without the graded scores."""
        for p in prompts:
            if self.covers(p, category):
                return p.label, 1.0
        return "", 0.0


_MATCHERS: dict[tuple[int, float], tuple[Vocabulary, PromptMatcher]] = {}


def prompt_matcher(phrase_similarity: float = 0.7) -> PromptMatcher:
    """The shared matcher of the current package vocabulary (rebuilt if it changes)."""
    voc = load_vocabulary()
    key = (id(voc), phrase_similarity)
    hit = _MATCHERS.get(key)
    if hit is not None and hit[0] is voc:
        return hit[1]
    m = PromptMatcher(voc, phrase_similarity)
    _MATCHERS[key] = (voc, m)
    return m


def goal_hints(goal: Goal) -> dict[str, tuple[str, ...]]:
    """The simulator's own mapping of a goal's out-of-vocabulary phrases (target and anchors)
    to vocabulary entries, by normalised phrase."""
    out: dict[str, tuple[str, ...]] = {}
    if goal.vocabulary_matches:
        out[normalise_prompt(goal.category)] = tuple(goal.vocabulary_matches)
    for rel in goal.relations:
        for a in rel.anchors:
            if a.vocabulary_matches:
                out.setdefault(normalise_prompt(a.category), tuple(a.vocabulary_matches))
    return out
