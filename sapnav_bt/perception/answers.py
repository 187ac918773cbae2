"""Answer models of the perception protocols, and the per-query call statistics.

Every perception call returns one of these pydantic models, whichever backend answered
(simulated, an OpenAI-compatible VLM, a transformers model), so trees run unchanged on any.
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from ..core.types import AttributeSpec, Goal

ParsedGoal = Goal
"""What an ``InstructionParser`` returns: granularity, category, room type, region, attributes."""


class _Answer(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)


class Detection(BaseModel):
    """One open-vocabulary detection: label, score in [0, 1], pixel box and optional mask.

    ``box`` is ``(x0, y0, x1, y1)`` in pixels, inclusive-exclusive; ``mask`` a boolean H×W
    array (or ``None`` when the detector gives boxes only).
    """

    model_config = ConfigDict(frozen=True, extra="forbid", arbitrary_types_allowed=True)

    label: str
    score: float = Field(ge=0.0, le=1.0)
    box: tuple[int, int, int, int]
    mask: npt.NDArray[np.bool_] | None = None

    @field_validator("box")
    @classmethod
    def _box(cls, v: tuple[int, int, int, int]) -> tuple[int, int, int, int]:
        if not (v[2] > v[0] and v[3] > v[1]):
            raise ValueError(f"box {v} must have x0 < x1 and y0 < y1")
        return v

    @field_validator("mask")
    @classmethod
    def _mask(cls, v: Any) -> Any:
        if v is None:
            return v
        if not isinstance(v, np.ndarray) or v.ndim != 2:
            raise ValueError("mask must be a 2-D numpy array")
        return v.astype(bool, copy=False)

    @property
    def area(self) -> int:
        """Mask pixels (box area when there is no mask)."""
        if self.mask is not None:
            return int(self.mask.sum())
        return (self.box[2] - self.box[0]) * (self.box[3] - self.box[1])


class RoomTypeScore(_Answer):
    """One room type with a confidence in [0, 1]."""

    room_type: str
    confidence: float = Field(ge=0.0, le=1.0)


class RoomClassification(_Answer):
    """A room classifier's answer: room types, most confident first (at least one)."""

    room_types: tuple[RoomTypeScore, ...] = Field(min_length=1)

    @model_validator(mode="after")
    def _sorted(self) -> RoomClassification:
        confs = [r.confidence for r in self.room_types]
        if confs != sorted(confs, reverse=True):
            object.__setattr__(
                self,
                "room_types",
                tuple(sorted(self.room_types, key=lambda r: -r.confidence)),
            )
        return self

    @property
    def best(self) -> str:
        """The most confident room type."""
        return self.room_types[0].room_type


class RegionMatch(_Answer):
    """Whether views of a room match a region description."""

    match: bool
    confidence: float = Field(ge=0.0, le=1.0)


class Sufficiency(_Answer):
    """Visibility (1–5) and perspective (1–5) of a candidate; ``score`` is their sum."""

    visibility: int = Field(ge=1, le=5)
    perspective: int = Field(ge=1, le=5)

    @property
    def score(self) -> int:
        """The sufficiency score ``s`` in 2..10."""
        return self.visibility + self.perspective


class AttributeVerdict(_Answer):
    """Whether one attribute holds for the candidate."""

    attribute: AttributeSpec
    holds: bool
    confidence: float = Field(ge=0.0, le=1.0)


class Verification(_Answer):
    """A target verifier's answer: category match, then one verdict per attribute."""

    category_match: bool
    confidence: float = Field(ge=0.0, le=1.0)
    attributes: tuple[AttributeVerdict, ...] = ()

    @property
    def accepted(self) -> bool:
        """Category matches and every attribute holds."""
        return self.category_match and all(a.holds for a in self.attributes)


class SceneLogits(BaseModel):
    """Per-patch room-type logits over the indoor vocabulary ``room_types``.

    ``logits`` has shape ``(grid_rows, grid_cols, len(room_types))``; patch ``(i, j)`` covers
    image rows ``i·H/grid_rows …`` and columns ``j·W/grid_cols …``.
    """

    model_config = ConfigDict(frozen=True, extra="forbid", arbitrary_types_allowed=True)

    room_types: tuple[str, ...]
    logits: npt.NDArray[np.float32]

    @model_validator(mode="after")
    def _shape(self) -> SceneLogits:
        if self.logits.ndim != 3 or self.logits.shape[2] != len(self.room_types):
            raise ValueError(
                f"logits shape {self.logits.shape} must be (rows, cols, {len(self.room_types)})"
            )
        if not np.isfinite(self.logits).all():
            raise ValueError("logits contain NaN or inf")
        return self

    def probabilities(self) -> npt.NDArray[np.float32]:
        """Softmax over room types per patch."""
        z = self.logits - self.logits.max(axis=2, keepdims=True)
        e = np.exp(z)
        out: npt.NDArray[np.float32] = (e / e.sum(axis=2, keepdims=True)).astype(np.float32)
        return out


class QueryStats(BaseModel):
    """Counters of one query type."""

    calls: int = 0
    cache_hits: int = 0
    errors: int = 0
    latency_s: float = 0.0
    prompt_tokens: int = 0
    completion_tokens: int = 0


class CallStats(BaseModel):
    """Per-query-type call counts, latency and tokens; episodes report them."""

    queries: dict[str, QueryStats] = Field(default_factory=dict)

    def get(self, query: str) -> QueryStats:
        """The counters of one query type (created on first use)."""
        if query not in self.queries:
            self.queries[query] = QueryStats()
        return self.queries[query]

    @contextmanager
    def timed(self, query: str) -> Iterator[QueryStats]:
        """Count one call of ``query`` and add its latency (errors are counted too)."""
        q = self.get(query)
        t0 = time.perf_counter()
        try:
            yield q
        except Exception:
            q.errors += 1
            raise
        finally:
            q.calls += 1
            q.latency_s += time.perf_counter() - t0

    def add_tokens(self, query: str, prompt: int, completion: int) -> None:
        """Record token usage reported by a model server."""
        q = self.get(query)
        q.prompt_tokens += prompt
        q.completion_tokens += completion

    def calls(self) -> dict[str, int]:
        """Calls per query type (model calls, excluding cache hits)."""
        return {k: v.calls for k, v in self.queries.items() if v.calls}

    def errors(self) -> dict[str, int]:
        """Failed calls per query type (the caller fell back to its documented default)."""
        return {k: v.errors for k, v in self.queries.items() if v.errors}

    def total_calls(self) -> int:
        """All model calls."""
        return sum(v.calls for v in self.queries.values())

    def reset(self) -> None:
        """Forget all counts (a new episode)."""
        self.queries.clear()
