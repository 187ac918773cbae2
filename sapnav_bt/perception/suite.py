"""PerceptionSuite: one backend per question, every call counted, identical queries cached.

Leaves talk to perception only through a suite, so the counts an episode reports are
complete, and a repeated question about the same image within an episode costs no model call.
"""

from __future__ import annotations

import hashlib
import logging
from collections.abc import Callable, Hashable, Sequence
from dataclasses import dataclass, field
from typing import Any, TypeVar

import numpy as np

from ..core.types import AttributeSpec, Observation, Relation
from .answers import (
    CallStats,
    Detection,
    ParsedGoal,
    RegionMatch,
    RoomClassification,
    SceneLogits,
    Sufficiency,
    Verification,
)
from .protocols import (
    Detector,
    ImageTextScorer,
    InstructionParser,
    RegionMatcher,
    RoomClassifier,
    SceneEncoder,
    SufficiencyScorer,
    TargetVerifier,
)

log = logging.getLogger(__name__)
T = TypeVar("T")

QUERY_TYPES = (
    "detect",
    "classify_room",
    "match_region",
    "sufficiency",
    "verify",
    "scene_encoder",
    "image_text",
    "parse",
)


def view_key(observation: Observation) -> str:
    """A digest identifying a view: its step, pose and a strided sample of its pixels.

    Hashing every byte of a 640×480 frame costs about 1 ms; an 8-pixel stride plus the
    step and pose identifies a view just as well within an episode at a fiftieth of that.
    """
    h = hashlib.blake2b(digest_size=16)
    h.update(np.ascontiguousarray(observation.rgb[::8, ::8]).data)
    h.update(np.ascontiguousarray(observation.depth[::8, ::8]).data)
    p = observation.pose
    h.update(f"{observation.step}:{p.x:.4f},{p.y:.4f},{p.yaw:.4f}".encode())
    return h.hexdigest()


def detection_key(det: Detection) -> tuple[Hashable, ...]:
    """A key identifying a candidate within a view."""
    mask_digest = (
        hashlib.blake2b(np.packbits(det.mask).data, digest_size=8).hexdigest()
        if det.mask is not None
        else ""
    )
    return (det.label, det.box, mask_digest)


@dataclass
class PerceptionSuite:
    """The models an agent uses, bundled, counted and cached per episode."""

    detector: Detector
    room_classifier: RoomClassifier
    region_matcher: RegionMatcher
    sufficiency_scorer: SufficiencyScorer
    verifier: TargetVerifier
    scene_encoder: SceneEncoder
    image_text: ImageTextScorer
    parser: InstructionParser
    stats: CallStats = field(default_factory=CallStats)
    cache_enabled: bool = True
    _cache: dict[tuple[Hashable, ...], Any] = field(default_factory=dict, repr=False)

    def __post_init__(self) -> None:
        for backend in self.backends():
            bind = getattr(backend, "bind_stats", None)
            if callable(bind):
                bind(self.stats)

    def backends(self) -> list[object]:
        """Every distinct backend object in the suite."""
        out: list[object] = []
        for b in (
            self.detector,
            self.room_classifier,
            self.region_matcher,
            self.sufficiency_scorer,
            self.verifier,
            self.scene_encoder,
            self.image_text,
            self.parser,
        ):
            if all(b is not o for o in out):
                out.append(b)
        return out

    def reset_episode(self) -> None:
        """Forget the cache and the counts: a new episode starts."""
        self._cache.clear()
        self.stats.reset()
        for backend in self.backends():
            reset = getattr(backend, "reset_episode", None)
            if callable(reset):
                reset()

    def _call(self, query: str, key: tuple[Hashable, ...], fn: Callable[[], T]) -> T:
        full = (query, *key)
        if self.cache_enabled and full in self._cache:
            self.stats.get(query).cache_hits += 1
            return self._cache[full]  # type: ignore[no-any-return]
        with self.stats.timed(query):
            answer = fn()
        if self.cache_enabled:
            self._cache[full] = answer
        return answer

    def detect(self, observation: Observation, queries: Sequence[str]) -> list[Detection]:
        """Open-vocabulary detections of ``queries``."""
        qs = tuple(queries)
        return self._call(
            "detect", (view_key(observation), qs), lambda: self.detector.detect(observation, qs)
        )

    def classify_room(self, views: Sequence[Observation]) -> RoomClassification:
        """Room types of a snapshot."""
        vs = tuple(views)
        return self._call(
            "classify_room",
            tuple(view_key(v) for v in vs),
            lambda: self.room_classifier.classify_room(vs),
        )

    def match_region(self, views: Sequence[Observation], description: str) -> RegionMatch:
        """Does a room's snapshot match a region description?"""
        vs = tuple(views)
        return self._call(
            "match_region",
            (*(view_key(v) for v in vs), description),
            lambda: self.region_matcher.match_region(vs, description),
        )

    def score_sufficiency(self, observation: Observation, candidate: Detection) -> Sufficiency:
        """Visibility + perspective of a candidate."""
        return self._call(
            "sufficiency",
            (view_key(observation), *detection_key(candidate)),
            lambda: self.sufficiency_scorer.score_view(observation, candidate),
        )

    def verify(
        self,
        observation: Observation,
        candidate: Detection,
        category: str,
        attributes: Sequence[AttributeSpec] = (),
        relations: Sequence[Relation] = (),
    ) -> Verification:
        """Category, attribute and relation verification of a highlighted candidate.

        ``relations`` reach the backend as a keyword only when there are some, so verifiers
        written before structured relations keep answering goals without them."""
        attrs = tuple(attributes)
        rels = tuple(relations)
        key = (view_key(observation), *detection_key(candidate), category, attrs, rels)
        verifier: Any = self.verifier
        if rels:
            answer: Verification = self._call(
                "verify",
                key,
                lambda: verifier.verify(observation, candidate, category, attrs, relations=rels),
            )
            return answer
        return self._call(
            "verify", key, lambda: self.verifier.verify(observation, candidate, category, attrs)
        )

    def encode_scene(self, observation: Observation) -> SceneLogits:
        """Per-patch room-type logits."""
        return self._call(
            "scene_encoder",
            (view_key(observation),),
            lambda: self.scene_encoder.encode(observation),
        )

    def score_image_text(self, observation: Observation, text: str) -> float:
        """Image–text score for the value map."""
        return self._call(
            "image_text",
            (view_key(observation), text),
            lambda: self.image_text.score(observation, text),
        )

    def parse(self, instruction: str) -> ParsedGoal:
        """Parse an instruction."""
        return self._call("parse", (instruction,), lambda: self.parser.parse(instruction))
