"""S2 active room perception: the room-level record ``R_k → (C_k, V_k)`` and its triggers.

SAP-Nav (Method, "Active Room Perception") associates every segmented room instance ``R_k``
with a set of semantic types ``C_k`` and a visual record ``V_k`` of holistic snapshots taken
at three events: (1) the initial panorama for the start room, (2) the first entry into a room
(face the interior along the entry door's inward normal, rotate in place for ``N_v`` frames),
(3) an expansion update when a classified room's area has grown substantially since its last
classification (aimed at the centroid of the newly explored part).  Each snapshot is classified
by a VLM and the answers are accumulated (paper, equation 1)::

    c_k^n = VLM_cls(v_k^n),        C_k = ⋃_{v_k^n ∈ V_k} {c_k^n}

This module is the bookkeeping service behind that: it decides *when* a snapshot is due
(:meth:`RoomMemory.pending_trigger`), *where* to aim it (:meth:`RoomMemory.snapshot_heading`),
and records the snapshot and the classifier's answer (:meth:`RoomMemory.classify`).  The
acting leaf that turns the agent lives in ``behaviours``; segmentation (S1) lives elsewhere and
is reached only through the small :class:`RoomLike` protocol, so this module does not depend
on the segmenter's implementation.

"Substantially" is ``QSSRConfig.expansion_factor`` (area ≥ factor × area at the last
classification) *and* ``QSSRConfig.expansion_min_m2`` (grew by at least that many m²), so a
tiny room that doubles by a few cells does not trigger a new snapshot.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace
from typing import Any, Literal, Protocol, get_args

import numpy as np
import numpy.typing as npt

from ..core.config import QSSRConfig
from ..core.errors import InputError
from ..core.grid import GridSpec
from ..core.types import Observation, Pose
from ..perception.answers import RoomClassification

log = logging.getLogger(__name__)

SnapshotReason = Literal["initial", "entry", "expansion", "coverage"]
Trigger = Literal["entry", "expansion"]
Vec2Like = tuple[float, float] | Sequence[float] | npt.NDArray[Any]
IntArray = npt.NDArray[np.int64]

_COL_OFFSET = 1 << 31
_ROW_SCALE = 1 << 32


class RoomLike(Protocol):
    """What S2 needs from a segmented room (S1's ``Room``): read-only attributes.

    ``centroid``: world ``(x, y)`` in metres; ``inward_normal``: the entry door's inward
    direction, as a 2-vector or a yaw in radians (``None`` when the room has no entry door,
    e.g. the start room).
    """

    @property
    def id(self) -> int:
        """The room instance id (as in the ``room_id`` layer)."""
        ...

    @property
    def area_m2(self) -> float:
        """Explored area of the room."""
        ...

    @property
    def centroid(self) -> Vec2Like:
        """World centroid of the room's cells."""
        ...

    @property
    def inward_normal(self) -> Vec2Like | float | None:
        """Inward normal of the entry door (vector or yaw), if any."""
        ...

    @property
    def version(self) -> int:
        """Bumped by the segmenter whenever the room changes."""
        ...


class RoomClassifierLike(Protocol):
    """The one perception call S2 makes (``PerceptionSuite`` satisfies it)."""

    def classify_room(self, views: Sequence[Observation]) -> RoomClassification:
        """Room types of a snapshot, most confident first."""
        ...


@dataclass(frozen=True)
class Snapshot:
    """One stitched room snapshot ``v_k^n``: ``N_v`` frames taken by rotating in place.

    ``heading`` is the yaw the rotation was centred on; ``classification`` the VLM's answer
    once :meth:`RoomMemory.classify` has run.
    """

    frames: tuple[Observation, ...]
    step: int
    reason: SnapshotReason
    heading: float
    classification: RoomClassification | None = None

    def __post_init__(self) -> None:
        if not self.frames:
            raise InputError("a snapshot needs at least one frame", field="frames")
        if self.reason not in get_args(SnapshotReason):
            raise InputError(f"unknown reason {self.reason!r}", field="reason")


@dataclass
class RoomRecord:
    """The room-level semantic record of ``R_k``: types ``C_k`` and snapshots ``V_k``.

    ``area_at_classification`` and ``cells_at_classification`` (absolute lattice keys, stable
    under map growth) are kept so expansion can be measured and aimed; ``classified_version``
    is the segmenter's room version at the last classification; ``version`` counts changes of
    this record (caches key on it).
    """

    room_id: int
    types: set[str] = field(default_factory=set)
    snapshots: list[Snapshot] = field(default_factory=list)
    area_at_classification: float | None = None
    classified_version: int | None = None
    cells_at_classification: IntArray | None = None
    version: int = 0

    @property
    def classified(self) -> bool:
        """Whether at least one snapshot has been classified."""
        return self.area_at_classification is not None

    def type_confidence(self) -> dict[str, float]:
        """Each type of ``C_k`` with the highest confidence any snapshot answer gave it."""
        best: dict[str, float] = {}
        for snap in self.snapshots:
            if snap.classification is None:
                continue
            for score in snap.classification.room_types:
                if score.room_type in self.types:
                    prev = best.get(score.room_type, -1.0)
                    best[score.room_type] = max(prev, score.confidence)
        return best


def lattice_keys(rows: npt.ArrayLike, cols: npt.ArrayLike, spec: GridSpec) -> IntArray:
    """Cells as int64 keys on the absolute lattice (unchanged when the ``MapStack`` grows)."""
    r = np.asarray(rows, dtype=np.int64) + round(spec.origin_y / spec.resolution)
    c = np.asarray(cols, dtype=np.int64) + round(spec.origin_x / spec.resolution)
    keys: IntArray = (r * _ROW_SCALE + (c + _COL_OFFSET)).ravel()
    return keys


def _keys_to_world(keys: IntArray, resolution: float) -> tuple[npt.NDArray[np.float64], ...]:
    r = np.floor_divide(keys, _ROW_SCALE)
    c = keys - r * _ROW_SCALE - _COL_OFFSET
    return ((c + 0.5) * resolution, (r + 0.5) * resolution)


def _as_xy(v: Any) -> tuple[float, float] | None:
    if v is None:
        return None
    a = np.asarray(v, dtype=np.float64).ravel()
    if a.size != 2 or not np.isfinite(a).all():
        return None
    return (float(a[0]), float(a[1]))


def _yaw_of(v: Any) -> float | None:
    """A yaw from a direction given as a yaw (float) or a 2-vector; ``None`` if degenerate."""
    if v is None:
        return None
    if isinstance(v, int | float | np.floating):
        return float(v) if math.isfinite(float(v)) else None
    xy = _as_xy(v)
    if xy is None or math.hypot(*xy) < 1e-9:
        return None
    return math.atan2(xy[1], xy[0])


def _yaw_toward(pose: Pose, target: Any) -> float | None:
    xy = _as_xy(target)
    if xy is None:
        return None
    dx, dy = xy[0] - pose.x, xy[1] - pose.y
    if math.hypot(dx, dy) < 1e-6:
        return None
    return math.atan2(dy, dx)


class RoomMemory:
    """``R_k → (C_k, V_k)`` for every room instance, plus S2's snapshot triggers.

    ``second_type_min_confidence``: besides the best answer of a snapshot, any other type with
    at least this confidence joins ``C_k`` — an open-plan snapshot can show two functional
    areas, and S3's field then tells them apart (paper, equation 3).
    """

    def __init__(self, config: QSSRConfig, *, second_type_min_confidence: float = 0.35) -> None:
        if not 0.0 <= second_type_min_confidence <= 1.0:
            raise InputError(
                f"must be in [0, 1], got {second_type_min_confidence}",
                field="second_type_min_confidence",
            )
        self.config = config
        self.second_type_min_confidence = second_type_min_confidence
        self._records: dict[int, RoomRecord] = {}
        self.version = 0

    # -- records -----------------------------------------------------------------------
    def record(self, room_id: int) -> RoomRecord:
        """The record of ``room_id`` (created empty on first use)."""
        rec = self._records.get(room_id)
        if rec is None:
            rec = RoomRecord(room_id=int(room_id))
            self._records[int(room_id)] = rec
        return rec

    def records(self) -> list[RoomRecord]:
        """All records, in creation order."""
        return list(self._records.values())

    def __contains__(self, room_id: int) -> bool:
        return room_id in self._records

    def _touch(self, rec: RoomRecord) -> None:
        rec.version += 1
        self.version += 1

    def add_snapshot(self, room_id: int, snapshot: Snapshot) -> None:
        """Append ``snapshot`` to ``V_k`` (its classification, if any, also joins ``C_k``)."""
        rec = self.record(room_id)
        rec.snapshots.append(snapshot)
        if snapshot.classification is not None:
            rec.types |= self._types_from(snapshot.classification)
        self._touch(rec)

    def _types_from(self, answer: RoomClassification) -> set[str]:
        out = {answer.best}
        for score in answer.room_types[1:]:
            if score.confidence >= self.second_type_min_confidence:
                out.add(score.room_type)
        return out

    def classify(
        self,
        room_id: int,
        snapshot: Snapshot,
        perception: RoomClassifierLike,
        *,
        area_m2: float | None = None,
        room_version: int | None = None,
        cells: tuple[npt.ArrayLike, npt.ArrayLike] | None = None,
        spec: GridSpec | None = None,
    ) -> RoomClassification:
        """Classify ``snapshot`` with the VLM and add its answer to ``C_k`` (equation 1).

        The snapshot is added to ``V_k`` if it is not there yet.  ``area_m2`` (the room's area
        now), ``room_version`` and the room's ``cells`` (grid rows, cols on ``spec``) are kept
        as the state "at the last classification", against which expansion is measured and
        the new part's centroid computed.
        """
        answer = perception.classify_room(snapshot.frames)
        rec = self.record(room_id)
        classified = replace(snapshot, classification=answer)
        for i, snap in enumerate(rec.snapshots):
            if snap is snapshot:
                rec.snapshots[i] = classified
                break
        else:
            rec.snapshots.append(classified)
        new_types = self._types_from(answer)
        rec.types |= new_types
        rec.area_at_classification = float(area_m2) if area_m2 is not None else 0.0
        rec.classified_version = room_version
        if cells is not None:
            if spec is None:
                raise InputError("cells need the GridSpec they index", field="spec")
            rec.cells_at_classification = np.unique(lattice_keys(cells[0], cells[1], spec))
        self._touch(rec)
        log.debug(
            "room %d (%s snapshot) classified %s -> C_k=%s",
            room_id,
            snapshot.reason,
            sorted(new_types),
            sorted(rec.types),
        )
        return answer

    # -- triggers ------------------------------------------------------------------------
    def pending_trigger(
        self, room_id: int, area_m2: float, entered: bool, has_snapshot: bool
    ) -> Trigger | None:
        """Which snapshot is due for the room the agent is in, if any.

        ``"entry"``: the agent is in (``entered``) a room that has no snapshot yet — fires once
        per room, since the snapshot it leads to is recorded.  ``"expansion"``: the agent is in
        a classified room whose area reached ``expansion_factor`` × the area at its last
        classification *and* grew by at least ``expansion_min_m2``.  Otherwise ``None``.
        Both need the agent inside the room: a snapshot is taken by rotating in place.
        """
        if not entered:
            return None
        rec = self._records.get(room_id)
        known = has_snapshot or (rec is not None and bool(rec.snapshots))
        if not known:
            return "entry"
        if rec is None or rec.area_at_classification is None:
            return None
        a0 = rec.area_at_classification
        grew = area_m2 - a0
        if area_m2 >= self.config.expansion_factor * a0 and grew >= self.config.expansion_min_m2:
            return "expansion"
        return None

    def new_cells_centroid(
        self, room_id: int, rows: npt.ArrayLike, cols: npt.ArrayLike, spec: GridSpec
    ) -> tuple[float, float] | None:
        """World centroid of the room's cells added since its last classification.

        ``rows, cols``: the room's cells now, on ``spec``.  ``None`` when nothing is new (or
        the cells at classification were not recorded and nothing is known to be new).
        """
        keys = np.unique(lattice_keys(rows, cols, spec))
        rec = self._records.get(room_id)
        if rec is not None and rec.cells_at_classification is not None:
            keys = keys[~np.isin(keys, rec.cells_at_classification, assume_unique=True)]
        if keys.size == 0:
            return None
        x, y = _keys_to_world(keys, spec.resolution)
        return (float(x.mean()), float(y.mean()))

    def snapshot_heading(
        self,
        room: RoomLike | None,
        trigger: SnapshotReason,
        agent_pose: Pose,
        new_cells_centroid: Vec2Like | None = None,
    ) -> float:
        """The yaw a snapshot's rotation is centred on.

        ``"entry"``: the entry door's inward normal (the paper's "face the room interior"),
        falling back to the direction toward the room's centroid.  ``"expansion"``: toward the
        centroid of the newly explored part, falling back to the room's centroid.  When no
        direction is defined (or for ``"initial"``) the agent's current yaw.
        """
        yaw: float | None = None
        if room is not None:
            if trigger == "entry":
                yaw = _yaw_of(room.inward_normal)
                if yaw is None:
                    yaw = _yaw_toward(agent_pose, room.centroid)
            elif trigger == "expansion":
                yaw = _yaw_toward(agent_pose, new_cells_centroid)
                if yaw is None:
                    yaw = _yaw_toward(agent_pose, room.centroid)
        elif trigger == "expansion":
            yaw = _yaw_toward(agent_pose, new_cells_centroid)
        if yaw is None:
            yaw = agent_pose.yaw
        return math.atan2(math.sin(yaw), math.cos(yaw))

    def snapshot_yaws(self, heading: float, turn_rad: float = math.radians(30.0)) -> list[float]:
        """The ``N_v`` yaws (``turn_rad`` apart) of a snapshot centred on ``heading``."""
        n = self.config.snapshot_frames
        out = []
        for k in range(n):
            yaw = heading + (k - (n - 1) / 2.0) * turn_rad
            out.append(math.atan2(math.sin(yaw), math.cos(yaw)))
        return out

    # -- reads ---------------------------------------------------------------------------
    def types_of(self, room_id: int) -> set[str]:
        """``C_k`` of the room (empty until it is classified)."""
        rec = self._records.get(room_id)
        return set(rec.types) if rec is not None else set()

    def views_of(self, room_id: int) -> list[Observation]:
        """``V_k``: every frame of every snapshot of the room, in capture order."""
        rec = self._records.get(room_id)
        if rec is None:
            return []
        return [f for snap in rec.snapshots for f in snap.frames]

    def reset(self) -> None:
        """Forget every room (a new episode)."""
        self._records.clear()
        self.version += 1
