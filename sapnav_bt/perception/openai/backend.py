"""``OpenAIVLM``: the SAP-Nav VLM / LLM queries answered by an OpenAI-compatible chat server.

One object implements :class:`~sapnav_bt.perception.protocols.RoomClassifier`,
``RegionMatcher``, ``SufficiencyScorer``, ``TargetVerifier`` and ``InstructionParser``.
Every query is one prompt file (``prompts/<name>.txt``, ``{placeholders}`` filled with
``str.format``), a strict JSON schema for the answer, and a pydantic check of the reply;
answers that fail the check (an unknown room type, a score of 9) are re-asked by the client.
Vocabulary-constrained fields (room types) are enums in the schema, so servers with guided
decoding cannot even produce an off-vocabulary answer.
"""

from __future__ import annotations

import json
import logging
from collections.abc import Sequence
from functools import cache
from importlib import resources
from typing import Any

from pydantic import BaseModel, ConfigDict, Field

from ...core.errors import InputError, UnknownCategoryError
from ...core.types import (
    RELATION_KINDS,
    AttributeKind,
    AttributeSpec,
    Goal,
    Granularity,
    Observation,
    Relation,
)
from ...core.vocabulary import Vocabulary, load_vocabulary
from ..answers import (
    AttributeVerdict,
    CallStats,
    Detection,
    ParsedGoal,
    RegionMatch,
    RoomClassification,
    RoomTypeScore,
    Sufficiency,
    Verification,
)
from ..parser import RuleBasedParser
from ..protocols import relation_attribute
from .breaker import BreakerPool
from .client import AnswerRejectedError, ChatClient, OpenAIConfig, Usage
from .images import crop_candidate, encode_image, highlight_candidate, stitch_views

log = logging.getLogger(__name__)

SYSTEM_PROMPT = (
    "You are the vision-language module of a household navigation robot. Answer precisely "
    "from what the images show, and reply with a single JSON object only."
)

ATTRIBUTE_KINDS: tuple[AttributeKind, ...] = (
    "colour",
    "material",
    "size",
    "shape",
    "pattern",
    "state",
    "position",
    "style",
    "relation",
)


@cache
def load_prompt(name: str) -> str:
    """The text of ``prompts/<name>.txt`` (package data)."""
    pkg = resources.files("sapnav_bt.perception.openai").joinpath("prompts")
    return pkg.joinpath(f"{name}.txt").read_text("utf-8")


# -- JSON schemas (strict mode: every property required, no extra properties) ------------
def _object(properties: dict[str, Any]) -> dict[str, Any]:
    return {
        "type": "object",
        "properties": properties,
        "required": list(properties),
        "additionalProperties": False,
    }


_CONFIDENCE = {"type": "number", "minimum": 0, "maximum": 1}
_SCORE = {"type": "integer", "enum": [1, 2, 3, 4, 5]}


def room_schema(room_types: Sequence[str]) -> dict[str, Any]:
    """``{room_types: [{room_type: enum, confidence}]}``."""
    item = _object(
        {"room_type": {"type": "string", "enum": list(room_types)}, "confidence": _CONFIDENCE}
    )
    return _object({"room_types": {"type": "array", "items": item, "minItems": 1}})


MATCH_SCHEMA = _object({"match": {"type": "boolean"}, "confidence": _CONFIDENCE})
HOLDS_SCHEMA = _object({"holds": {"type": "boolean"}, "confidence": _CONFIDENCE})


def relations_schema(n: int) -> dict[str, Any]:
    """``{verdicts: [{holds, confidence}] × n}``: one verdict per numbered relation."""
    return _object(
        {"verdicts": {"type": "array", "items": HOLDS_SCHEMA, "minItems": n, "maxItems": n}}
    )


def relations_prompt(category: str, relations: Sequence[Relation]) -> str:
    """The relation question: the whole description ("Is this the lamp on the nightstand,
    to the left of the bed?") and the relations numbered for per-relation verdicts."""
    description = ", ".join([f"the {category}", *(r.phrase() for r in relations)])
    numbered = "\n".join(f"{i}. {r.phrase()}" for i, r in enumerate(relations, 1))
    return load_prompt("verify_relations").format(
        category=category, description=description, relations=numbered
    )


SUFFICIENCY_SCHEMA = _object({"visibility": _SCORE, "perspective": _SCORE})


def parse_schema() -> dict[str, Any]:
    """The structured goal an LLM returns for an instruction (the rule parser's fields)."""
    nullable = {"type": ["string", "null"]}
    attribute = _object(
        {
            "kind": {"type": "string", "enum": list(ATTRIBUTE_KINDS)},
            "value": {"type": "string"},
            "relation": nullable,
        }
    )
    anchor = _object(
        {"category": {"type": "string"}, "attributes": {"type": "array", "items": attribute}}
    )
    relation = _object(
        {
            "relation": {"type": "string", "enum": list(RELATION_KINDS)},
            "anchors": {"type": "array", "items": anchor, "minItems": 1, "maxItems": 2},
        }
    )
    return _object(
        {
            "granularity": {"type": "string", "enum": [g.value for g in Granularity]},
            "category": {"type": "string"},
            "room_type": nullable,
            "other_room_types": {"type": "array", "items": {"type": "string"}},
            "region_description": nullable,
            "attributes": {"type": "array", "items": attribute},
            "relations": {"type": "array", "items": relation},
        }
    )


# -- reply models (what the server must send back) ----------------------------------------
class _Reply(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)


class _MatchReply(_Reply):
    match: bool
    confidence: float = Field(ge=0.0, le=1.0)


class _HoldsReply(_Reply):
    holds: bool
    confidence: float = Field(ge=0.0, le=1.0)


class _RelationsReply(_Reply):
    verdicts: tuple[_HoldsReply, ...]


class _AttributeReply(_Reply):
    kind: AttributeKind
    value: str = Field(min_length=1)
    relation: str | None = None


class _AnchorReply(_Reply):
    category: str = Field(min_length=1)
    attributes: tuple[_AttributeReply, ...] = ()


class _RelationReply(_Reply):
    relation: str = Field(min_length=1)
    anchors: tuple[_AnchorReply, ...] = Field(min_length=1, max_length=2)


class _ParseReply(_Reply):
    granularity: Granularity
    category: str = Field(min_length=1)
    room_type: str | None = None
    other_room_types: tuple[str, ...] = ()
    region_description: str | None = None
    attributes: tuple[_AttributeReply, ...] = ()
    relations: tuple[_RelationReply, ...] = ()

    def goal(self, parser: RuleBasedParser, instruction: str) -> Goal:
        """The core goal, every name in the rule parser's canonical form (vocabulary category
        or the phrase, lexicon attribute values, canonical relations and room types).

        A relation written the old way, as an attribute of kind ``relation`` whose value is
        the anchor, becomes a relation too. Raises ``InputError`` (``UnknownCategoryError``
        for a room) naming the bad value and the instruction.
        """
        where = f" (parsed from instruction {instruction!r})"
        target = parser.object_phrase(self.category, "the parsed category", keep_modifiers=True)
        attrs = list(target.attributes)
        for a in self.attributes:
            if a.kind != "relation":
                spec = parser.attribute(a.kind, a.value)
                if spec not in attrs:
                    attrs.append(spec)
        raw_rel = [(r.relation, r.anchors) for r in self.relations] + [
            (a.relation or "near", (_AnchorReply(category=a.value),))
            for a in self.attributes
            if a.kind == "relation"
        ]
        relations: list[Relation] = []
        near: list[bool] = []
        for rel, anchors in raw_rel:
            kind = parser.relation_kind(rel)
            built = []
            for an in anchors:
                anchor = parser.object_phrase(
                    an.category, f"the anchor of {rel!r}", keep_modifiers=True
                )
                extra = tuple(parser.attribute(x.kind, x.value) for x in an.attributes)
                both = tuple(dict.fromkeys((*anchor.attributes, *extra)))
                built.append(anchor.model_copy(update={"attributes": both}))
            relations.append(Relation(relation=kind, anchors=tuple(built)))
            near.append(kind == "near")
        attrs += parser.mirror(tuple(relations), tuple(near))
        rooms: list[str] = []
        for name in (self.room_type, *self.other_room_types):
            if not name:
                continue
            room = parser.room_type(name)
            if room is None:
                raise UnknownCategoryError(
                    f"unknown room type {name!r}; nearest: {parser.nearest_rooms(name)}{where}",
                    field="room type",
                )
            if room not in rooms:
                rooms.append(room)
        raw_region = (self.region_description or "").strip()
        region = " ".join(parser.strip_notes(raw_region)[0].lower().split()) or None
        return Goal(
            granularity=self.granularity,
            category=target.category,
            room_type=rooms[0] if rooms else None,
            region_description=region,
            attributes=tuple(attrs),
            relations=tuple(relations),
            vocabulary_matches=target.vocabulary_matches,
            other_room_types=tuple(rooms[1:]),
        )


class OpenAIVLM:
    """The VLM queries of SAP-Nav (room, region, sufficiency, verification) and the LLM parser.

    ``vocabulary`` constrains room types and canonicalises parsed names (the package
    vocabulary by default). ``breakers`` shares circuit breakers with other clients of the
    same endpoint (by default the backend's client has its own). Token usage of every HTTP
    reply goes to the stats bound with :meth:`bind_stats` under the suite's query names.
    """

    def __init__(
        self,
        config: OpenAIConfig,
        vocabulary: Vocabulary | None = None,
        breakers: BreakerPool | None = None,
    ) -> None:
        self.config = config
        self.vocabulary = vocabulary if vocabulary is not None else load_vocabulary()
        self._stats: CallStats | None = None
        self._rule_parser = RuleBasedParser(self.vocabulary)
        self.client = ChatClient(config, on_usage=self._record_usage, breakers=breakers)

    def __repr__(self) -> str:
        return f"OpenAIVLM(url={self.config.chat_url!r}, model={self.config.model!r})"

    def bind_stats(self, stats: CallStats) -> None:
        """Record token usage into ``stats`` (the suite calls this once)."""
        self._stats = stats

    def _record_usage(self, query: str, usage: Usage) -> None:
        if self._stats is not None:
            self._stats.add_tokens(query, usage.prompt_tokens, usage.completion_tokens)

    # -- message building -----------------------------------------------------------------
    def _image(self, rgb: Any, max_side: int | None = None) -> dict[str, Any]:
        url = encode_image(rgb, max_side or self.config.image_max_side, self.config.jpeg_quality)
        return {"type": "image_url", "image_url": {"url": url}}

    def _messages(
        self, text: str, images: Sequence[dict[str, Any]], schema: dict[str, Any]
    ) -> list[dict[str, Any]]:
        if not self.config.use_json_schema:
            text += (
                "\n\nReply with only a JSON object that matches this JSON schema:\n"
                + json.dumps(schema)
            )
        content: list[dict[str, Any]] = [{"type": "text", "text": text}, *images]
        return [
            {"role": "system", "content": SYSTEM_PROMPT},
            {"role": "user", "content": content},
        ]

    def _views_image(self, views: Sequence[Observation]) -> dict[str, Any]:
        if not views:
            raise InputError("at least one view is needed", field="views")
        pano = stitch_views([v.rgb for v in views], self.config.image_max_side)
        return self._image(pano, 2 * self.config.image_max_side)

    def _candidate_images(self, obs: Observation, cand: Detection) -> list[dict[str, Any]]:
        return [
            self._image(highlight_candidate(obs.rgb, cand)),
            self._image(crop_candidate(obs.rgb, cand)),
        ]

    # -- RoomClassifier -------------------------------------------------------------------
    def classify_room(self, views: Sequence[Observation]) -> RoomClassification:
        """Room types of a stitched snapshot, constrained to the vocabulary's room types."""
        image = self._views_image(views)
        rooms = self.vocabulary.room_types
        text = load_prompt("classify_room").format(n_views=len(views), room_types=", ".join(rooms))
        schema = room_schema(rooms)

        def build(data: dict[str, Any]) -> RoomClassification:
            raw = RoomClassification.model_validate(data)
            best: dict[str, float] = {}
            for r in raw.room_types:
                try:
                    name = self.vocabulary.canonical_room_type(r.room_type)
                except UnknownCategoryError as exc:
                    raise AnswerRejectedError(
                        f"room_type {r.room_type!r} is not one of the allowed room types"
                    ) from exc
                best[name] = max(best.get(name, 0.0), r.confidence)
            return RoomClassification(
                room_types=tuple(RoomTypeScore(room_type=k, confidence=v) for k, v in best.items())
            )

        data, _ = self.client.complete_json(
            "classify_room",
            self._messages(text, [image], schema),
            schema,
            "classify_room",
            validate=build,
        )
        return build(data)

    # -- RegionMatcher --------------------------------------------------------------------
    def match_region(self, views: Sequence[Observation], description: str) -> RegionMatch:
        """Whether a room's snapshot matches a region description."""
        if not description.strip():
            raise InputError("empty region description", field="description")
        image = self._views_image(views)
        text = load_prompt("match_region").format(n_views=len(views), description=description)
        data, _ = self.client.complete_json(
            "match_region",
            self._messages(text, [image], MATCH_SCHEMA),
            MATCH_SCHEMA,
            "match_region",
            validate=_MatchReply.model_validate,
        )
        reply = _MatchReply.model_validate(data)
        return RegionMatch(match=reply.match, confidence=reply.confidence)

    # -- SufficiencyScorer ----------------------------------------------------------------
    def score_view(self, observation: Observation, candidate: Detection) -> Sufficiency:
        """Visibility and perspective (1–5 each) of the highlighted candidate."""
        images = self._candidate_images(observation, candidate)
        text = load_prompt("sufficiency").format(category=candidate.label)
        data, _ = self.client.complete_json(
            "sufficiency",
            self._messages(text, images, SUFFICIENCY_SCHEMA),
            SUFFICIENCY_SCHEMA,
            "sufficiency",
            validate=Sufficiency.model_validate,
        )
        return Sufficiency.model_validate(data)

    # -- TargetVerifier -------------------------------------------------------------------
    def verify(
        self,
        observation: Observation,
        candidate: Detection,
        category: str,
        attributes: Sequence[AttributeSpec] = (),
        relations: Sequence[Relation] = (),
    ) -> Verification:
        """Category check, then one check per attribute, then one question for all the
        structured relations with a verdict per relation (all skipped if the category fails).

        With ``relations`` the flat ``relation`` attributes are their mirror and are not asked
        again; each relation's verdict is reported as an ``AttributeVerdict`` whose attribute
        is the relation's flat form with its phrase as ``text``."""
        if not category.strip():
            raise InputError("empty category", field="category")
        images = self._candidate_images(observation, candidate)
        text = load_prompt("verify_category").format(category=category)
        data, _ = self.client.complete_json(
            "verify",
            self._messages(text, images, MATCH_SCHEMA),
            MATCH_SCHEMA,
            "verify_category",
            validate=_MatchReply.model_validate,
        )
        cat = _MatchReply.model_validate(data)
        if not cat.match:
            return Verification(category_match=False, confidence=cat.confidence)
        verdicts: list[AttributeVerdict] = []
        rels = tuple(relations)
        for attr in attributes:
            if rels and attr.kind == "relation":
                continue
            text = load_prompt("verify_attribute").format(
                category=category, kind=attr.kind, attribute=attr.phrase()
            )
            data, _ = self.client.complete_json(
                "verify",
                self._messages(text, images, HOLDS_SCHEMA),
                HOLDS_SCHEMA,
                "verify_attribute",
                validate=_HoldsReply.model_validate,
            )
            held = _HoldsReply.model_validate(data)
            verdicts.append(
                AttributeVerdict(attribute=attr, holds=held.holds, confidence=held.confidence)
            )
        if rels:
            schema = relations_schema(len(rels))

            def check(data: dict[str, Any]) -> _RelationsReply:
                reply = _RelationsReply.model_validate(data)
                if len(reply.verdicts) != len(rels):
                    raise AnswerRejectedError(
                        f"{len(reply.verdicts)} relation verdicts for {len(rels)} relations"
                    )
                return reply

            data, _ = self.client.complete_json(
                "verify",
                self._messages(relations_prompt(category, rels), images, schema),
                schema,
                "verify_relations",
                validate=check,
            )
            reply = check(data)
            for r, v in zip(rels, reply.verdicts, strict=True):
                verdicts.append(
                    AttributeVerdict(
                        attribute=relation_attribute(r), holds=v.holds, confidence=v.confidence
                    )
                )
        return Verification(
            category_match=True, confidence=cat.confidence, attributes=tuple(verdicts)
        )

    # -- InstructionParser ----------------------------------------------------------------
    def parse(self, instruction: str) -> ParsedGoal:
        """Instruction → core ``Goal`` with the rule parser's structure (open-vocabulary
        category, attributes, relations with anchors, tie rooms), every name canonicalised
        as the rule parser writes it (:meth:`_ParseReply.goal`).

        A reply whose names cannot be read (an anchor with no object, an unknown relation) is
        re-asked; an unknown room type raises ``UnknownCategoryError`` (an ``InputError``)
        naming the value and its nearest room types.
        """
        if not instruction.strip():
            raise InputError("empty instruction", field="instruction")
        v = self.vocabulary
        text = load_prompt("parse_instruction").format(
            instruction=instruction.strip(),
            categories=", ".join(v.categories),
            room_types=", ".join(v.room_types),
            colours=", ".join(v.colours),
            materials=", ".join(v.materials),
            sizes=", ".join(v.sizes),
            shapes=", ".join(v.shapes),
            relations=", ".join(RELATION_KINDS),
        )
        schema = parse_schema()
        parser = self._rule_parser

        def check(data: dict[str, Any]) -> Goal:
            # Level consistency (a room goal names a room) is the model's job: re-ask if not.
            try:
                return _ParseReply.model_validate(data).goal(parser, instruction)
            except InputError as exc:
                if isinstance(exc, UnknownCategoryError):
                    raise  # an unknown room: the model was told the list; no re-ask
                raise AnswerRejectedError(str(exc)) from exc

        data, _ = self.client.complete_json(
            "parse",
            self._messages(text, [], schema),
            schema,
            "parse_instruction",
            validate=check,
        )
        goal = _ParseReply.model_validate(data).goal(parser, instruction)
        log.debug("parsed %r → %s", instruction, goal)
        return goal
