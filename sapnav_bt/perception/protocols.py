"""Perception protocols: what the agent may ask of its models.

Each protocol is one kind of question. A backend (simulated, an OpenAI-compatible VLM, a
transformers model) implements any subset; :class:`~sapnav_bt.perception.suite.PerceptionSuite`
bundles one backend per question, counts every call and caches identical queries.

Views are passed as :class:`~sapnav_bt.core.types.Observation` objects: real backends use
``rgb`` (and ``depth`` where useful); simulated backends also read ``privileged``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol, runtime_checkable

from ..core.types import AttributeSpec, Observation, Relation
from .answers import (
    Detection,
    ParsedGoal,
    RegionMatch,
    RoomClassification,
    SceneLogits,
    Sufficiency,
    Verification,
)


def relation_attribute(relation: Relation) -> AttributeSpec:
    """The flat attribute a relation's verdict is reported under (an ``AttributeVerdict`` in
    ``Verification.attributes``): kind ``relation``, the first anchor's category (or first
    vocabulary match) as value, the relation kind, and the relation's phrase as ``text``."""
    a = relation.anchors[0]
    value = a.vocabulary_matches[0] if a.vocabulary_matches else a.category
    return AttributeSpec(
        kind="relation", value=value, relation=relation.relation, text=relation.phrase()
    )


@runtime_checkable
class Detector(Protocol):
    """Open-vocabulary detection: text queries → boxes (+ masks) with scores."""

    def detect(self, observation: Observation, queries: Sequence[str]) -> list[Detection]:
        """Detections of any of ``queries`` in the observation's image."""
        ...


@runtime_checkable
class RoomClassifier(Protocol):
    """Room type(s) from one or more views of a room (a stitched snapshot's frames)."""

    def classify_room(self, views: Sequence[Observation]) -> RoomClassification:
        """Room types with confidence, most confident first."""
        ...


@runtime_checkable
class RegionMatcher(Protocol):
    """Whether views of a room match a region description ("a crib beside the window")."""

    def match_region(self, views: Sequence[Observation], description: str) -> RegionMatch:
        """Yes / no with confidence."""
        ...


@runtime_checkable
class SufficiencyScorer(Protocol):
    """Is this view good enough to verify the candidate? Visibility and perspective, 1–5."""

    def score_view(self, observation: Observation, candidate: Detection) -> Sufficiency:
        """Visibility and perspective of the candidate in this image."""
        ...


@runtime_checkable
class TargetVerifier(Protocol):
    """Does the highlighted candidate match the category, and does each attribute hold?

    ``category`` is the goal's text (a vocabulary name or any phrase). A backend that judges
    structured relations (``Goal.relations``) takes them as the keyword ``relations`` and
    answers one verdict per relation after the attribute verdicts; callers pass the keyword
    only when a goal has relations, so a backend without it keeps working for other goals.
    """

    def verify(
        self,
        observation: Observation,
        candidate: Detection,
        category: str,
        attributes: Sequence[AttributeSpec] = (),
    ) -> Verification:
        """The category verdict and one verdict per attribute (and per relation)."""
        ...


@runtime_checkable
class SceneEncoder(Protocol):
    """Per-patch room-type logits over the indoor room-type vocabulary (Places365-style)."""

    def encode(self, observation: Observation) -> SceneLogits:
        """Logits per image patch."""
        ...


@runtime_checkable
class ImageTextScorer(Protocol):
    """How well an image matches a text (the value map's "is the target ahead?" score)."""

    def score(self, observation: Observation, text: str) -> float:
        """A score in [0, 1]."""
        ...


@runtime_checkable
class InstructionParser(Protocol):
    """Instruction text → structured goal (granularity, category, room, region, attributes)."""

    def parse(self, instruction: str) -> ParsedGoal:
        """The parsed goal; raises ``InputError`` when the text cannot be parsed."""
        ...


@runtime_checkable
class PerceptionPort(Protocol):
    """Everything agent code asks of its models, one method per question.

    This is the port leaves and services (QSSR, AVV) are typed against;
    :class:`~sapnav_bt.perception.suite.PerceptionSuite` implements it (counting and caching
    every call), and so does :class:`sapnav_bt.testing.FakePerception`.
    """

    def detect(self, observation: Observation, queries: Sequence[str]) -> list[Detection]:
        """Open-vocabulary detections of ``queries``."""
        ...

    def classify_room(self, views: Sequence[Observation]) -> RoomClassification:
        """Room types of a snapshot."""
        ...

    def match_region(self, views: Sequence[Observation], description: str) -> RegionMatch:
        """Whether a room's snapshots fit a region description."""
        ...

    def score_sufficiency(self, observation: Observation, candidate: Detection) -> Sufficiency:
        """Visibility + perspective of a candidate view."""
        ...

    def verify(
        self,
        observation: Observation,
        candidate: Detection,
        category: str,
        attributes: Sequence[AttributeSpec],
        relations: Sequence[Relation] = (),
    ) -> Verification:
        """Category, attribute and relation verification of a highlighted candidate."""
        ...

    def encode_scene(self, observation: Observation) -> SceneLogits:
        """Per-patch room-type logits."""
        ...

    def score_image_text(self, observation: Observation, text: str) -> float:
        """Image–text similarity for the value map."""
        ...

    def parse(self, instruction: str) -> ParsedGoal:
        """Instruction → structured goal."""
        ...

    def reset_episode(self) -> None:
        """A new episode starts: forget caches and per-episode counts."""
        ...
