"""Core value types shared by every part of sapnav-bt.

World frame: metres, floor plane x/y, z up, yaw in radians counter-clockwise from +x.
Images are row-major; depth is metric z-depth (``float32``; 0 means "no reading").

Serialisable records (poses, goals, episodes, results) are frozen pydantic models so they
validate on construction and round-trip through JSON/YAML.  ``Observation`` carries numpy
arrays every step and is a slotted dataclass validated in ``__post_init__``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from enum import IntEnum, StrEnum
from pathlib import Path
from typing import Any, Literal

import numpy as np
import numpy.typing as npt
from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    PrivateAttr,
    SerializerFunctionWrapHandler,
    field_validator,
    model_serializer,
    model_validator,
)

from .errors import ObservationError

FloatArray = npt.NDArray[np.float32]
UInt8Array = npt.NDArray[np.uint8]


def wrap_angle(angle: float) -> float:
    """Wrap an angle in radians to ``(-pi, pi]``."""
    a = math.fmod(angle + math.pi, 2.0 * math.pi)
    if a <= 0.0:
        a += 2.0 * math.pi
    return a - math.pi


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)


class Pose(_Frozen):
    """A planar pose: position ``(x, y)`` in metres and heading ``yaw`` in radians (CCW from +x)."""

    x: float
    y: float
    yaw: float = 0.0

    @field_validator("yaw")
    @classmethod
    def _wrap(cls, v: float) -> float:
        return wrap_angle(v)

    @property
    def xy(self) -> tuple[float, float]:
        """The position as a tuple."""
        return (self.x, self.y)

    def distance_to(self, other: Pose) -> float:
        """Euclidean distance in the floor plane."""
        return math.hypot(self.x - other.x, self.y - other.y)

    def heading(self) -> tuple[float, float]:
        """Unit vector of the heading."""
        return (math.cos(self.yaw), math.sin(self.yaw))


class Intrinsics(_Frozen):
    """Pinhole camera intrinsics, Habitat-compatible (square pixels, principal point at centre).

    ``fx = width / (2 tan(hfov / 2))``; the vertical field of view follows from the aspect ratio.
    """

    width: int = Field(640, gt=0, le=8192)
    height: int = Field(480, gt=0, le=8192)
    hfov_deg: float = Field(79.0, gt=1.0, lt=179.0)

    @property
    def fx(self) -> float:
        """Focal length in pixels (horizontal)."""
        return self.width / (2.0 * math.tan(math.radians(self.hfov_deg) / 2.0))

    @property
    def fy(self) -> float:
        """Focal length in pixels (vertical; equal to ``fx``, square pixels)."""
        return self.fx

    @property
    def cx(self) -> float:
        """Principal point column."""
        return (self.width - 1) / 2.0

    @property
    def cy(self) -> float:
        """Principal point row."""
        return (self.height - 1) / 2.0

    @property
    def hfov(self) -> float:
        """Horizontal field of view in radians."""
        return math.radians(self.hfov_deg)

    @property
    def vfov(self) -> float:
        """Vertical field of view in radians."""
        return 2.0 * math.atan(self.height / (2.0 * self.fy))


class Action(IntEnum):
    """Discrete actions, numbered as Habitat's ObjectNav task numbers them."""

    STOP = 0
    MOVE_FORWARD = 1
    TURN_LEFT = 2
    TURN_RIGHT = 3


class Granularity(StrEnum):
    """Instruction granularity (LangMap's levels; LangMap's code calls ``scene`` ``object``)."""

    SCENE = "scene"
    ROOM = "room"
    REGION = "region"
    INSTANCE = "instance"


AttributeKind = Literal[
    "colour", "material", "size", "shape", "pattern", "state", "position", "style", "relation"
]
"""What an attribute describes. The embedded simulator models ``colour``, ``material``,
``size``, ``shape`` and ``relation`` (always "near"); the rest come from instructions
(``pattern`` "striped", ``state`` "open", ``position`` "left", ``style`` "antique")."""

RELATION_KINDS: tuple[str, ...] = (
    "near",
    "beside",
    "on",
    "under",
    "above",
    "below",
    "in_front_of",
    "behind",
    "between",
    "left_of",
    "right_of",
    "at_foot_of",
    "at_head_of",
    "with",
    "against",
    "facing",
    "across_from",
    "inside",
    "in_corner_of",
    "around",
)
"""The canonical spatial relations a goal can state (``Relation.relation``)."""

_RELATION_WORDS: dict[str, str] = {
    "in_front_of": "in front of",
    "left_of": "to the left of",
    "right_of": "to the right of",
    "at_foot_of": "at the foot of",
    "at_head_of": "at the head of",
    "across_from": "across from",
    "in_corner_of": "in the corner of",
}


def relation_words(relation: str) -> str:
    """A canonical relation as English words (``"at_foot_of"`` → ``"at the foot of"``)."""
    return _RELATION_WORDS.get(relation, relation.replace("_", " "))


class AttributeSpec(_Frozen):
    """One discriminative attribute of an instance-level goal.

    ``kind`` is one of :data:`AttributeKind`; for a relation, ``value`` is the reference
    object's category and ``relation`` says how ("near"). ``text`` is the phrase as it reads
    in the instruction when that differs from ``value`` ("white-sheeted" for colour white).
    The structured form of relations (anchor attributes, two anchors) is :class:`Relation`;
    a relation attribute is its flat mirror, kept for the verifiers that read attributes.
    """

    kind: AttributeKind
    value: str = Field(min_length=1)
    relation: str | None = None
    text: str = ""

    def phrase(self) -> str:
        """The attribute as an English phrase."""
        if self.text:
            return self.text
        if self.kind == "relation":
            return f"{relation_words(self.relation or 'near')} the {self.value}"
        return self.value


class Anchor(_Frozen):
    """The object a relation refers to: its category (canonical, or the phrase itself when it
    is outside the vocabulary), its own attributes and the vocabulary entries it maps to."""

    category: str = Field(min_length=1)
    attributes: tuple[AttributeSpec, ...] = ()
    vocabulary_matches: tuple[str, ...] = ()
    text: str = ""

    def phrase(self) -> str:
        """The anchor as an English noun phrase ("the white dresser")."""
        words = [a.phrase() for a in self.attributes if a.kind != "relation"]
        return "the " + " ".join([*words, self.category])


class Relation(_Frozen):
    """A spatial relation of the target to one anchor (two for ``between``).

    ``relation`` is one of :data:`RELATION_KINDS`; ``text`` is the relation as written
    ("at the foot of the bed")."""

    relation: str
    anchors: tuple[Anchor, ...] = Field(min_length=1, max_length=2)
    text: str = ""

    @field_validator("relation")
    @classmethod
    def _known(cls, v: str) -> str:
        if v not in RELATION_KINDS:
            raise ValueError(f"unknown relation {v!r}; use one of {', '.join(RELATION_KINDS)}")
        return v

    @model_validator(mode="after")
    def _arity(self) -> Relation:
        if (self.relation == "between") != (len(self.anchors) == 2):
            raise ValueError("'between' takes exactly two anchors, every other relation one")
        return self

    def phrase(self) -> str:
        """The relation as an English phrase ("at the foot of the bed")."""
        if self.relation == "between":
            return f"between {self.anchors[0].phrase()} and {self.anchors[1].phrase()}"
        return f"{relation_words(self.relation)} {self.anchors[0].phrase()}"


_OPTIONAL_GOAL_FIELDS = ("relations", "vocabulary_matches", "other_room_types")


class Goal(_Frozen):
    """A parsed navigation goal: what must hold for a target to satisfy the instruction.

    ``category`` is the target's canonical vocabulary name, or, for a target outside the
    vocabulary, the target phrase itself ("bath vanity": a detector text prompt);
    ``vocabulary_matches`` then lists vocabulary entries it maps to ("kitchen cabinet" →
    ``("cabinet",)``), empty when none does. ``relations`` are the target's structured
    relations to anchors; ``other_room_types`` the further room types of a LangMap
    "Tie: A & B" area spanning two rooms (``room_type`` is A). The three optional fields are
    left out of dumps while empty, so goals without them serialise as before they existed.
    """

    granularity: Granularity
    category: str = Field(min_length=1)
    room_type: str | None = None
    region_description: str | None = None
    attributes: tuple[AttributeSpec, ...] = ()
    relations: tuple[Relation, ...] = ()
    vocabulary_matches: tuple[str, ...] = ()
    other_room_types: tuple[str, ...] = ()

    @model_validator(mode="after")
    def _check_level(self) -> Goal:
        g = self.granularity
        if g in (Granularity.ROOM, Granularity.REGION) and not self.room_type:
            raise ValueError(f"a {g.value}-level goal needs room_type")
        if g == Granularity.REGION and not self.region_description:
            raise ValueError("a region-level goal needs region_description")
        if self.other_room_types and not self.room_type:
            raise ValueError("other_room_types needs room_type")
        return self

    @model_serializer(mode="wrap")
    def _drop_empty(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        data: dict[str, Any] = handler(self)
        for name in _OPTIONAL_GOAL_FIELDS:
            if name in data and not data[name]:
                del data[name]
        return data

    @property
    def room_types(self) -> tuple[str, ...]:
        """Every room type the target's area counts as (``room_type`` first; empty if none)."""
        return (self.room_type, *self.other_room_types) if self.room_type else ()


class HouseRef(_Frozen):
    """Which house an episode runs in: a generator seed or a house file (exactly one).

    In an episode or mission file, ``path`` is relative to the file's own folder (the dataset
    root) and may not leave it; the loaders check that and attach the root (:attr:`root`,
    never read from or written to a file). A reference made in code or from a command-line
    flag has no root, and its ``path`` is used as given.
    """

    seed: int | None = None
    path: str | None = None
    furnishing: Literal["classic", "dense"] | None = None
    """For a seed: how the generator furnished the house (``SimConfig.furnishing``). ``None``
    in a reference made in code means the run's configuration decides; an episode or mission
    file without it was written before the dense world existed, and its loader reads it as
    ``classic`` (:func:`adopt_classic_furnishing`), so old files keep meaning their houses."""
    _root: str | None = PrivateAttr(default=None)

    @model_validator(mode="after")
    def _one(self) -> HouseRef:
        if (self.seed is None) == (self.path is None):
            raise ValueError("give exactly one of seed or path")
        if self.furnishing is not None and self.seed is None:
            raise ValueError("furnishing applies to a generated house (a seed), not a file")
        return self

    @model_serializer(mode="wrap")
    def _drop_unset(self, handler: SerializerFunctionWrapHandler) -> dict[str, Any]:
        data: dict[str, Any] = handler(self)
        if data.get("furnishing") is None:
            data.pop("furnishing", None)
        return data

    @property
    def root(self) -> str | None:
        """The dataset root ``path`` is relative to (set by the file loaders), else ``None``."""
        return self._root

    def with_root(self, root: str | Path) -> HouseRef:
        """A copy whose ``path`` is read relative to ``root``."""
        ref = self.model_copy()
        ref._root = str(root)
        return ref

    def key(self) -> str:
        """A short stable identifier (the root included, so two datasets never share one)."""
        if self.seed is not None:
            tail = f":{self.furnishing}" if self.furnishing is not None else ""
            return f"seed:{self.seed}{tail}"
        return f"file:{self.path}" if self._root is None else f"file:{self._root}::{self.path}"


class Episode(_Frozen):
    """One navigation episode: a house, a start pose, an instruction and its valid targets.

    ``goal`` is the reference parse of the instruction: for tests and metrics only; the agent
    parses ``instruction`` itself.  ``view_points`` are navigable positions from which a target
    is visible; success is measured against them.
    """

    episode_id: str = Field(min_length=1)
    house: HouseRef
    start: Pose
    instruction: str = Field(min_length=1, max_length=2000)
    granularity: Granularity
    goal: Goal
    target_ids: tuple[str, ...] = Field(min_length=1)
    view_points: tuple[tuple[float, float], ...] = Field(min_length=1)
    geodesic_distance: float = Field(ge=0.0)
    max_steps: int = Field(500, gt=0)
    success_distance: float = Field(0.25, gt=0.0)
    seed: int = 0
    info: dict[str, Any] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _check(self) -> Episode:
        if self.goal.granularity != self.granularity:
            raise ValueError("goal.granularity differs from granularity")
        return self


@dataclass(slots=True)
class Observation:
    """What the agent receives each step.

    ``rgb``: uint8 H×W×3; ``depth``: float32 H×W metres (0 = invalid); ``pose``: odometry.
    ``privileged`` holds simulator ground truth for simulated perception and metrics only;
    agent code (mapping, qssr, avv, behaviours, trees) must never read it.
    """

    rgb: UInt8Array
    depth: FloatArray
    pose: Pose
    step: int = 0
    privileged: Any = field(default=None, repr=False)

    def __post_init__(self) -> None:
        validate_images(self.rgb, self.depth)
        if not isinstance(self.pose, Pose):
            raise ObservationError(f"expected a Pose, got {type(self.pose).__name__}", field="pose")
        if self.step < 0:
            raise ObservationError(f"must be >= 0, got {self.step}", field="step")

    @property
    def shape(self) -> tuple[int, int]:
        """Image size as ``(height, width)``."""
        return (int(self.depth.shape[0]), int(self.depth.shape[1]))


def validate_images(rgb: Any, depth: Any) -> None:
    """Check an RGB-D pair; raise ``ObservationError`` naming the field that is wrong."""
    if not isinstance(rgb, np.ndarray):
        raise ObservationError(f"expected a numpy array, got {type(rgb).__name__}", field="rgb")
    if rgb.dtype != np.uint8:
        raise ObservationError(f"expected dtype uint8, got {rgb.dtype}", field="rgb")
    if rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ObservationError(f"expected shape H×W×3, got {rgb.shape}", field="rgb")
    if not isinstance(depth, np.ndarray):
        raise ObservationError(f"expected a numpy array, got {type(depth).__name__}", field="depth")
    if depth.dtype != np.float32:
        raise ObservationError(f"expected dtype float32, got {depth.dtype}", field="depth")
    if depth.ndim != 2:
        raise ObservationError(f"expected shape H×W, got {depth.shape}", field="depth")
    if depth.size == 0:
        raise ObservationError("empty image", field="depth")
    if depth.shape != rgb.shape[:2]:
        raise ObservationError(
            f"shape {depth.shape} differs from rgb's {rgb.shape[:2]}", field="depth"
        )
    if not np.isfinite(depth).all():
        bad = int((~np.isfinite(depth)).sum())
        raise ObservationError(f"{bad} non-finite values (NaN or inf)", field="depth")
    if float(depth.min()) < 0.0:
        raise ObservationError("negative values", field="depth")


class StepRecord(_Frozen):
    """One step of an episode as recorded by the runner."""

    step: int = Field(ge=0)
    action: Action
    pose: Pose
    collided: bool = False
    distance_to_goal: float | None = None
    note: str = ""


FailureCause = Literal[
    "success",
    "never_saw_target",
    "rejected_true_target",
    "accepted_wrong_object",
    "spatial_query_rejected_target",
    "stopped_away_from_target",
    "step_budget",
    "stuck",
    "model_unavailable",
    "error",
]


class EpisodeResult(_Frozen):
    """The outcome of one episode: metrics as the benchmarks define them, plus diagnostics."""

    episode_id: str
    granularity: Granularity
    instruction: str = ""
    tree: str = ""
    success: bool
    spl: float = Field(ge=0.0, le=1.0)
    soft_spl: float = Field(ge=0.0, le=1.0)
    distance_to_goal: float
    geodesic_distance: float = Field(ge=0.0)
    path_length: float = Field(ge=0.0)
    steps: int = Field(ge=0)
    stop_called: bool
    failure_cause: FailureCause | None = None
    error: str | None = None
    model_calls: dict[str, int] = Field(default_factory=dict)
    model_errors: dict[str, int] = Field(
        default_factory=dict,
        description="per query type, the calls that failed and were answered by the leaves' "
        "default (server down, circuit open, malformed after re-asks)",
    )
    diagnostics: dict[str, Any] = Field(default_factory=dict)
    wall_time_s: float = 0.0

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=True)


def adopt_classic_furnishing(records: list[tuple[str, Any]]) -> int:
    """Mark seed houses of ``(where, record)`` pairs read from an episode or mission file
    without ``house.furnishing`` as ``classic`` (files written before the dense world);
    returns how many were marked."""
    n = 0
    for _where, rec in records:
        house = rec.get("house") if isinstance(rec, dict) else None
        if isinstance(house, dict) and house.get("seed") is not None and "furnishing" not in house:
            house["furnishing"] = "classic"
            n += 1
    return n
