"""The spatial semantic query of QSSR: a candidate's room type ``ĉ(o)`` and region check.

For a candidate ``o`` with BEV footprint ``U(o)`` in room ``R_k`` (the room holding most of the
footprint's cells), SAP-Nav (Method, "Spatial Semantic Query", equation 3) answers::

    ĉ(o) = c                                            if C_k = {c}
    ĉ(o) = argmax_{c ∈ C_k} (1/|U(o)|) Σ_{u∈U(o)} Φ_t(u)_c   if |C_k| > 1

with ``C_k`` from S2 (:class:`~sapnav_bt.qssr.rooms.RoomMemory`) and ``Φ`` from S3
(:class:`~sapnav_bt.qssr.field.SubRoomField`).  Before ``R_k`` is classified the answer is
unknown, never a guess.  A region goal then asks the VLM whether ``R_k``'s snapshots ``V_k``
match the region description.

Ablations of the paper are constructor flags of this one service (the trees choose them):
``use_rooms=False`` is "S3 only" (argmax of the footprint's mean ``Φ`` over all of ``T``);
``use_field=False`` is "S1+S2" (with ``|C_k| > 1`` the type the snapshots were most confident
about).  Region answers are cached per (room, record version, description), and verdicts per
candidate id, so asking again about the same candidate costs no model call.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, Literal, Protocol

import cv2
import numpy as np
import numpy.typing as npt

from ..core.errors import InputError
from ..core.types import Observation
from ..mapping.grid_maps import MapStack
from ..perception.answers import RegionMatch
from .field import SubRoomField
from .rooms import RoomMemory

log = logging.getLogger(__name__)

ROOM_ID_LAYER = "room_id"
Method = Literal["single", "field", "snapshot", "field_only", "unknown"]
Footprint = tuple[npt.ArrayLike, npt.ArrayLike]
"""A BEV footprint ``U(o)``: grid ``(rows, cols)`` on the shared ``MapStack``."""


class RoomSegmenterLike(Protocol):
    """What the query needs from S1's segmenter: its rooms (each with ``id`` and ``version``).

    ``rooms()`` may return a sequence of rooms or a mapping id → room.  The per-cell room ids
    are read from the ``"room_id"`` layer of the ``MapStack`` (int32, −1 = none).
    """

    def rooms(self) -> Iterable[Any]:
        """The current room instances."""
        ...


class RegionMatcherLike(Protocol):
    """The perception call of the region check (``PerceptionSuite`` satisfies it)."""

    def match_region(self, views: Sequence[Observation], description: str) -> RegionMatch:
        """Does a room's snapshot match a region description?"""
        ...


@dataclass(frozen=True)
class RoomTypeAnswer:
    """``ĉ(o)`` with its evidence.

    ``room_id``: the room holding the footprint (−1 none); ``candidates``: ``C_k``;
    ``scores``: per candidate type, the footprint mean of normalised ``Φ`` (``"field"``,
    ``"field_only"``) or the best snapshot confidence (``"single"``, ``"snapshot"``);
    ``method``: which branch of equation 3 (or of an ablation) answered.
    """

    room_id: int
    room_type: str | None
    candidates: frozenset[str]
    scores: dict[str, float] = field(default_factory=dict)
    method: Method = "unknown"


@dataclass(frozen=True)
class QueryVerdict:
    """Whether a candidate satisfies a spatial constraint: ``ok`` is ``None`` while unknown.

    ``confidence`` is how sure a ``no`` is (the model's confidence in the room type it saw
    instead, or in its region "no"); ``suspended`` marks a ``no`` too uncertain to blacklist
    on (QSSR re-asks once the room's evidence changes).
    """

    ok: bool | None
    reason: str
    room_id: int
    confidence: float = 1.0
    suspended: bool = False
    stage: str = "room"
    """Which check decided: ``"room"`` (the room type) or ``"region"`` (the region VQA)."""


def region_verdict(
    match: RegionMatch, threshold: float, description: str, room_id: int, where: str = ""
) -> QueryVerdict:
    """The verdict of a region VQA answer: ``ok`` for a "yes" at least ``threshold`` sure.

    A "no" is as sure as the model's no; a weak "yes" below the threshold is an unsure no
    (``1 − confidence``). ``where`` names the views it was asked on, for the reason.
    """
    ok = bool(match.match and match.confidence >= threshold)
    reason = (
        f"region {'matches' if ok else 'does not match'} {description!r}{where} "
        f"(match={match.match}, confidence {match.confidence:.2f}, threshold {threshold:.2f})"
    )
    conf = float(match.confidence) if not match.match else 1.0 - float(match.confidence)
    return QueryVerdict(ok, reason, room_id, confidence=conf if not ok else 1.0, stage="region")


def _argmax(scores: Mapping[str, float]) -> str:
    """The highest-scoring name; ties go to the alphabetically first (deterministic)."""
    return min(scores, key=lambda t: (-scores[t], t))


def _norm(name: str) -> str:
    return " ".join(name.strip().lower().replace("_", " ").split())


class SpatialQuery:
    """Queries QSSR (S1 rooms, S2 ``C_k``/``V_k``, S3 ``Φ``) about candidate footprints.

    ``maps``: where the ``"room_id"`` layer lives (defaults to the field's maps).
    ``use_rooms`` / ``use_field``: the paper's ablations (see the module docstring);
    ``use_field`` defaults to "whether a field is given".
    """

    def __init__(
        self,
        memory: RoomMemory,
        field: SubRoomField | None,
        segmenter: RoomSegmenterLike,
        *,
        maps: MapStack | None = None,
        use_rooms: bool = True,
        use_field: bool | None = None,
    ) -> None:
        if use_field is None:
            use_field = field is not None
        if use_field and field is None:
            raise InputError("use_field=True needs a SubRoomField", field="field")
        if not use_rooms and field is None:
            raise InputError("use_rooms=False (S3 only) needs a SubRoomField", field="field")
        if not use_rooms and not use_field:
            raise InputError("use_rooms=False needs use_field=True", field="use_field")
        self.memory = memory
        self.field = field
        self.segmenter = segmenter
        self.maps = maps if maps is not None else (field.maps if field is not None else None)
        if self.maps is None and use_rooms:
            raise InputError("no MapStack to read the room_id layer from", field="maps")
        self.use_rooms = use_rooms
        self.use_field = use_field
        self._region_cache: dict[tuple[Hashable, ...], RegionMatch] = {}
        self._verdicts: dict[tuple[Hashable, ...], QueryVerdict] = {}
        self.methods: dict[str, int] = {}
        """How each room-type check was decided (``single``: ``|C_k| = 1``; ``field``: S3 chose
        among ``|C_k| > 1`` types by Φ; ``snapshot``, ``field_only``, ``unknown``), counted
        over the episode's (uncached) checks: the share of queries where S3 is consulted."""

    # -- rooms ---------------------------------------------------------------------------
    def room_of(
        self,
        rows: npt.ArrayLike,
        cols: npt.ArrayLike,
        ring_m: float = 0.6,
        wall_height: float = 1.5,
    ) -> int:
        """The room holding most of the footprint's cells (−1: none, or no segmentation).

        An object's own cells are obstacles, so rooms (which partition free space) rarely
        cover them. Then the footprint is grown outward — through free cells and low
        furniture, never through tall obstacles (walls: height-map height ≥ ``wall_height``)
        — until it reaches labelled cells (at most ``ring_m``); the room labelling most of
        them is the object's room. Growing through walls would hand an object standing
        against a wall to the room behind it.
        """
        if self.maps is None or ROOM_ID_LAYER not in self.maps:
            return -1
        r = np.asarray(rows, dtype=np.int64).ravel()
        c = np.asarray(cols, dtype=np.int64).ravel()
        inside = self.maps.spec.contains(r, c)
        r, c = r[inside], c[inside]
        layer = self.maps[ROOM_ID_LAYER]
        ids = layer[r, c].astype(np.int64)
        ids = ids[ids >= 0]
        if ids.size == 0 and r.size:
            spec = self.maps.spec
            steps = max(1, math.ceil(ring_m / spec.resolution))
            pad = steps + 1
            r0, r1 = max(int(r.min()) - pad, 0), min(int(r.max()) + pad + 1, spec.rows)
            c0, c1 = max(int(c.min()) - pad, 0), min(int(c.max()) + pad + 1, spec.cols)
            sub = layer[r0:r1, c0:c1]
            passable = np.ones(sub.shape, dtype=bool)
            if "obstacle" in self.maps and "height" in self.maps:
                tall = self.maps["height"][r0:r1, c0:c1] >= wall_height
                passable = ~(self.maps["obstacle"][r0:r1, c0:c1] & tall)
            grown = np.zeros(sub.shape, dtype=np.uint8)
            grown[r - r0, c - c0] = 1
            kernel = np.ones((3, 3), np.uint8)
            for _ in range(steps):
                nxt = (cv2.dilate(grown, kernel) > 0) & passable
                nxt[r - r0, c - c0] = True
                if not (nxt & ~(grown > 0)).any():
                    break
                grown = nxt.astype(np.uint8)
                ids = sub[grown > 0].astype(np.int64)
                ids = ids[ids >= 0]
                if ids.size:
                    break
        if ids.size == 0:
            return -1
        values, counts = np.unique(ids, return_counts=True)
        return int(values[int(np.argmax(counts))])

    def _room_version(self, room_id: int) -> int:
        rooms = self.segmenter.rooms()
        if isinstance(rooms, Mapping):
            room = rooms.get(room_id)
        else:
            room = next((r for r in rooms if getattr(r, "id", None) == room_id), None)
        version = getattr(room, "version", -1)
        return int(version) if isinstance(version, int | np.integer) else -1

    # -- ĉ(o) ----------------------------------------------------------------------------
    def _field_scores(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> dict[str, float] | None:
        assert self.field is not None
        if not self.field.observed(rows, cols).any():
            return None
        mean = self.field.mean_over(rows, cols)
        return {t: float(mean[i]) for i, t in enumerate(self.field.room_types)}

    def room_type_of(
        self, footprint_rows: npt.ArrayLike, footprint_cols: npt.ArrayLike
    ) -> RoomTypeAnswer:
        """``ĉ(o)`` for the footprint ``U(o)`` (equation 3, or the configured ablation)."""
        rows, cols = footprint_rows, footprint_cols
        room_id = self.room_of(rows, cols)
        if not self.use_rooms:
            scores = self._field_scores(rows, cols)
            if scores is None:
                return RoomTypeAnswer(room_id, None, frozenset(), {}, "unknown")
            best = _argmax(scores)
            return RoomTypeAnswer(room_id, best, frozenset(), scores, "field_only")
        if room_id < 0 or room_id not in self.memory:
            return RoomTypeAnswer(room_id, None, frozenset(), {}, "unknown")
        rec = self.memory.record(room_id)
        types = frozenset(rec.types)
        if not types:
            return RoomTypeAnswer(room_id, None, types, {}, "unknown")
        conf = rec.type_confidence()
        if len(types) == 1:
            (only,) = types
            return RoomTypeAnswer(room_id, only, types, {only: conf.get(only, 1.0)}, "single")
        if self.use_field:
            fscores = self._field_scores(rows, cols)
            if fscores is not None:
                assert self.field is not None
                scores = {t: fscores[t] for t in types if self.field.index_of(t) is not None}
                if scores:
                    best = _argmax(scores)
                    return RoomTypeAnswer(room_id, best, types, scores, "field")
            log.debug("room %d: no Φ evidence over the footprint; using snapshot answers", room_id)
        scores = {t: conf.get(t, 0.0) for t in types}
        best = _argmax(scores)
        return RoomTypeAnswer(room_id, best, types, scores, "snapshot")

    # -- checks --------------------------------------------------------------------------
    def _verdict_key(
        self, candidate_id: Hashable | None, room_id: int, *rest: Hashable
    ) -> tuple[Hashable, ...] | None:
        if candidate_id is None:
            return None
        rec_version = self.memory.record(room_id).version if room_id in self.memory else -1
        field_version = self.field.version if self.field is not None and self.use_field else -1
        return (
            candidate_id,
            room_id,
            self._room_version(room_id),
            rec_version,
            self.memory.version,
            field_version,
            *rest,
        )

    def check_room(
        self, footprint: Footprint, room_type: str, *, candidate_id: Hashable | None = None
    ) -> QueryVerdict:
        """Is ``ĉ(o)`` the goal's ``room_type``?  ``ok=None`` while the room is unclassified."""
        room_id = self.room_of(*footprint)
        key = self._verdict_key(candidate_id, room_id, "room", _norm(room_type))
        if key is not None and key in self._verdicts:
            return self._verdicts[key]
        verdict = self._check_room(footprint, room_type)
        if key is not None:
            self._verdicts[key] = verdict
        return verdict

    def _check_room(self, footprint: Footprint, room_type: str) -> QueryVerdict:
        ans = self.room_type_of(*footprint)
        self.methods[ans.method] = self.methods.get(ans.method, 0) + 1
        if ans.room_type is None:
            why = "not in any room yet" if ans.room_id < 0 else "room not classified yet"
            if not self.use_rooms:
                why = "no field evidence over the footprint"
            return QueryVerdict(None, why, ans.room_id)
        ok = _norm(ans.room_type) == _norm(room_type)
        reason = f"room type {ans.room_type!r} ({ans.method}) {'=' if ok else '≠'} {room_type!r}"
        conf = float(ans.scores.get(ans.room_type, 1.0)) if not ok else 1.0
        return QueryVerdict(ok, reason, ans.room_id, confidence=min(max(conf, 0.0), 1.0))

    def check_region(
        self,
        footprint: Footprint,
        room_type: str | None,
        description: str,
        perception: RegionMatcherLike,
        *,
        candidate_id: Hashable | None = None,
    ) -> QueryVerdict:
        """Room-type check, then region VQA on ``V_k`` of the footprint's room.

        ``ok`` when the VLM answers "match" with confidence ≥ ``region_min_confidence``;
        ``None`` while the room or its snapshots are unknown.  The VLM is asked at most once
        per (room, record version, description).
        """
        room_id = self.room_of(*footprint)
        rt = _norm(room_type) if room_type else ""
        key = self._verdict_key(candidate_id, room_id, "region", rt, description)
        if key is not None and key in self._verdicts:
            return self._verdicts[key]
        verdict = self._check_region(footprint, room_type, description, perception)
        if key is not None:
            self._verdicts[key] = verdict
        return verdict

    def _check_region(
        self,
        footprint: Footprint,
        room_type: str | None,
        description: str,
        perception: RegionMatcherLike,
    ) -> QueryVerdict:
        room_id = self.room_of(*footprint)
        if room_type:
            room_verdict = self._check_room(footprint, room_type)
            if room_verdict.ok is not True:
                return room_verdict
            room_id = room_verdict.room_id
        if room_id < 0:
            return QueryVerdict(None, "not in any room yet", room_id)
        views = self.memory.views_of(room_id)
        if not views:
            return QueryVerdict(None, "room has no snapshot yet", room_id)
        rkey = (room_id, self.memory.record(room_id).version, description)
        match = self._region_cache.get(rkey)
        if match is None:
            match = perception.match_region(views, description)
            self._region_cache[rkey] = match
        return region_verdict(match, self.memory.config.region_min_confidence, description, room_id)

    def reset(self) -> None:
        """Forget cached answers (a new episode)."""
        self._region_cache.clear()
        self._verdicts.clear()
        self.methods.clear()
