"""Ports: the typed seam between leaves and the services they call.

A leaf never sees a concrete service class. It declares the ports it needs (``PORTS``) and
gets each service typed as the port's :class:`~typing.Protocol`, so strict mypy checks every
call a leaf makes, and the tree validator (:mod:`sapnav_bt.trees.validate`) checks, when a
tree is built, that every port a leaf needs is provided. The concrete services —
:class:`~sapnav_bt.mapping.world.WorldModel`, :class:`~sapnav_bt.perception.suite.
PerceptionSuite`, :class:`~sapnav_bt.qssr.service.QSSR`, :class:`~sapnav_bt.avv.service.AVV`
— satisfy these protocols (``tests/testing/test_fakes.py`` checks it, and mypy checks it
where ``NavAgent`` hands them over), and so do the fakes in :mod:`sapnav_bt.testing.fakes`.

The protocols are ``runtime_checkable``: writing a value that lacks a port's members to a
port key is refused at once (``LeafHarness(root, world="not a world")`` raises).
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Sequence
from typing import Protocol, runtime_checkable

import numpy.typing as npt

from ..avv.service import SufficiencyResult, VerificationView
from ..avv.viewpoints import ViewpointChoice
from ..core.types import Action, Goal, Observation, Pose
from ..mapping.frontiers import Frontier
from ..mapping.object_map import ObjectCandidate
from ..perception.answers import Detection
from ..perception.protocols import PerceptionPort
from ..qssr.query import QueryVerdict, RoomTypeAnswer
from ..qssr.service import SnapshotStep

__all__ = [
    "PORT_TYPES",
    "AVVPort",
    "ObjectsPort",
    "PerceptionPort",
    "QSSRPort",
    "WorldPort",
]


@runtime_checkable
class ObjectsPort(Protocol):
    """The object map as leaves see it: candidates by label, one candidate by id."""

    def candidates(self, label: str | None = None) -> list[ObjectCandidate]:
        """Every candidate (of ``label``)."""
        ...

    def get(self, candidate_id: int) -> ObjectCandidate | None:
        """One candidate, or ``None`` when it no longer exists."""
        ...


@runtime_checkable
class WorldPort(Protocol):
    """The agent's maps, planner and controller (``WorldModel``)."""

    @property
    def objects(self) -> ObjectsPort:
        """The object map."""
        ...

    def update(self, obs: Observation) -> object:
        """Fuse one observation into the geometric maps."""
        ...

    def update_value(self, score: float, obs: Observation) -> None:
        """Paint one image–text score into the value map."""
        ...

    def add_detections(self, detections: Sequence[Detection], obs: Observation) -> list[int]:
        """Merge detections into the object map; the ids touched."""
        ...

    def match_detection(self, detection: Detection, obs: Observation) -> int | None:
        """The candidate a detection in ``obs`` would fuse into (``None``: a new object)."""
        ...

    def best_frontier(
        self, previous: int | None, exclude: Iterable[int] = (), *, tight_layer: bool = False
    ) -> Frontier | None:
        """The frontier to explore next (with hysteresis toward ``previous``); with
        ``tight_layer``, among the frontiers of the navigable layer without the safety
        margin (the last resort before the map counts as explored)."""
        ...

    def mark_frontier_visited(self, frontier: Frontier) -> None:
        """The agent reached a frontier's waypoint."""
        ...

    @property
    def unreachable_frontiers(self) -> frozenset[int]:
        """Frontiers the planner could not reach."""
        ...

    @property
    def unreachable_frontiers_tight(self) -> frozenset[int]:
        """Frontiers unreachable even without the safety margin."""
        ...

    def mark_frontier_unreachable(self, frontier_id: int, tight: bool = False) -> None:
        """Skip a frontier the planner cannot reach (``tight``: even without the margin)."""
        ...

    def step_toward(
        self,
        pose: Pose,
        goals: Sequence[tuple[float, float]],
        tolerance: float = 0.25,
        goal_key: Hashable | None = None,
        tight: bool = False,
    ) -> Action | None:
        """One action toward the nearest goal, ``None`` within tolerance (``tight``: plan
        without the safety margin)."""
        ...

    def face(self, pose: Pose, target: tuple[float, float]) -> Action | None:
        """A turn toward ``target``, ``None`` when facing it."""
        ...

    def approach_points(
        self, cand: ObjectCandidate, distance: float, max_points: int = 64
    ) -> list[tuple[float, float]]:
        """Navigable points within ``distance`` of a candidate."""
        ...

    def blacklist(self, candidate_id: int, reason: str) -> None:
        """Reject a candidate for the rest of the goal."""
        ...

    def is_blacklisted(self, candidate_id: int) -> bool:
        """Whether a candidate was rejected."""
        ...


@runtime_checkable
class QSSRPort(Protocol):
    """QSSR as leaves see it: per-step fusion, room snapshots, spatial queries."""

    def detection_queries(self) -> tuple[str, ...]:
        """Extra detector queries QSSR needs every frame."""
        ...

    def update(
        self, obs: Observation, detections: Sequence[Detection], perception: PerceptionPort
    ) -> None:
        """Fuse this step's evidence."""
        ...

    def snapshot_step(
        self, obs: Observation, panorama: Sequence[Observation], perception: PerceptionPort
    ) -> SnapshotStep:
        """One step of the room snapshots (a turn, or nothing)."""
        ...

    def check(
        self,
        goal: Goal,
        candidate_id: int,
        rows: npt.ArrayLike,
        cols: npt.ArrayLike,
        perception: PerceptionPort,
    ) -> QueryVerdict:
        """Does a candidate satisfy the goal's room / region constraint?"""
        ...

    def room_type_of(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> RoomTypeAnswer:
        """``ĉ(o)`` of a footprint (its room, ``C_k`` and the chosen type)."""
        ...

    def suspended(self, candidate_id: int) -> bool:
        """Whether an unsure spatial "no" waits for new evidence of the candidate's room."""
        ...

    def room_of(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> int:
        """The segmented room holding a footprint (−1: none yet)."""
        ...

    def points_in_room(
        self, points: Sequence[tuple[float, float]], room_id: int
    ) -> list[tuple[float, float]]:
        """The points that lie in a segmented room."""
        ...

    def investigated(self, candidate_id: int) -> bool:
        """Whether the agent already went to the candidate to learn its room."""
        ...

    def needs_views(self, candidate_id: int) -> bool:
        """Whether the candidate's region "no" waits for views of the rest of its room, and
        the agent has not yet gone to it."""
        ...

    def mark_investigated(self, candidate_id: int) -> None:
        """Record that the agent went to the candidate."""
        ...

    def reconsider(self) -> int | None:
        """Release the kept-aside candidate with the least sure spatial "no" (nothing is left
        to explore); ``None`` when there is none."""
        ...


@runtime_checkable
class AVVPort(Protocol):
    """AVV as leaves see it: sufficiency, the reposition loop, the views to verify with."""

    def evaluate(
        self,
        candidate_id: int,
        cand: ObjectCandidate,
        obs: Observation,
        perception: PerceptionPort,
    ) -> SufficiencyResult:
        """Score the current view of a candidate."""
        ...

    def attempts(self, candidate_id: int) -> int:
        """Repositions started for a candidate."""
        ...

    def repositioning(self, candidate_id: int) -> bool:
        """Whether a reposition is under way."""
        ...

    def begin_reposition(
        self, candidate_id: int, cand: ObjectCandidate, pose: Pose
    ) -> ViewpointChoice | None:
        """Choose ``v*`` and start one reposition (``None``: no valid viewpoint)."""
        ...

    def reposition_step(
        self, candidate_id: int, cand: ObjectCandidate, pose: Pose
    ) -> Action | None:
        """The next action of the reposition, ``None`` once it ended."""
        ...

    def current_view(self, candidate_id: int, obs: Observation) -> VerificationView | None:
        """The candidate as detected in this observation."""
        ...

    def view_now(
        self, candidate_id: int, cand: ObjectCandidate, obs: Observation
    ) -> VerificationView | None:
        """This observation's view of the candidate: detected, else its projected region."""
        ...

    def fallback_view(self, cand: ObjectCandidate) -> VerificationView | None:
        """The candidate's best stored view."""
        ...

    def best_view(self, candidate_id: int, cand: ObjectCandidate) -> VerificationView | None:
        """The best-``s`` view so far, else the best stored view."""
        ...

    def record_verdict(self, candidate_id: int, accepted: bool, reason: str = "") -> None:
        """Remember the verification verdict (diagnostics)."""
        ...


PORT_TYPES: dict[str, type] = {
    "world": WorldPort,
    "perception": PerceptionPort,
    "qssr": QSSRPort,
    "avv": AVVPort,
}
"""Each port's blackboard key and protocol."""
