"""Scripted fakes of the service ports, for unit-testing a leaf with mocked observations.

Each fake satisfies one port of :mod:`sapnav_bt.blackboard.ports` (mypy proves it: see
:func:`_conforms`), answers from a script given at construction, and records what it was
asked, in order, so a test can assert on the calls a leaf made::

    from py_trees.common import Status

    from sapnav_bt.behaviours.avv_leaves import SufficiencyCheck
    from sapnav_bt.testing import (
        FakeAVV, FakePerception, FakeWorld, LeafHarness, make_candidate, wall_observation,
    )

    world = FakeWorld(make_candidate(1, "lamp"))
    avv = FakeAVV(tau=7, scores=[8])
    with LeafHarness(SufficiencyCheck(), world=world, avv=avv, perception=FakePerception(),
                     candidate=1, observation=wall_observation(2.0)) as h:
        assert h.tick() == Status.SUCCESS and h.get("verify_with").score == 8
        assert avv.calls == ["evaluate"]

Answers are the real answer and data types (:class:`~sapnav_bt.mapping.object_map.
ObjectCandidate`, :class:`~sapnav_bt.avv.service.SufficiencyResult`, :class:`~sapnav_bt.qssr.
query.QueryVerdict`, :class:`~sapnav_bt.perception.answers.Verification`, ...), so a leaf sees
exactly what the real services give it. A script entry that is an exception instance is
raised when its turn comes (``PlanningError`` from ``step_toward``, ``ModelServerError`` from a
model call). A question whose script ran out, and that has no sensible default, raises
:class:`ScriptError` (an ``AssertionError``: the test did not expect the call).

The fakes are agent-side test code: they never import the simulator.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Hashable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import TypeVar

import numpy as np
import numpy.typing as npt

from ..avv.service import CandidateLog, SufficiencyResult, VerificationView
from ..avv.viewpoints import ViewpointChoice
from ..blackboard.ports import AVVPort, ObjectsPort, QSSRPort, WorldPort
from ..core.errors import InputError, ModelServerError, PerceptionError
from ..core.types import Action, AttributeSpec, Goal, Observation, Pose, Relation
from ..core.vocabulary import load_vocabulary
from ..mapping.frontiers import Frontier
from ..mapping.object_map import CandidateView, ObjectCandidate
from ..perception.answers import (
    AttributeVerdict,
    Detection,
    ParsedGoal,
    RegionMatch,
    RoomClassification,
    RoomTypeScore,
    SceneLogits,
    Sufficiency,
    Verification,
)
from ..perception.protocols import PerceptionPort
from ..perception.suite import QUERY_TYPES
from ..qssr.query import QueryVerdict, RoomTypeAnswer
from ..qssr.service import SnapshotStep
from .observations import box_detection, wall_observation

__all__ = [
    "FakeAVV",
    "FakeObjects",
    "FakePerception",
    "FakeQSSR",
    "FakeWorld",
    "PerceptionRequest",
    "ScriptError",
    "StepRequest",
    "VerifyAnswer",
    "make_candidate",
    "make_frontier",
    "make_view",
    "make_viewpoint_choice",
    "sufficiency_of",
]

T = TypeVar("T")
XY = tuple[float, float]
MoveScript = Action | None | BaseException
"""One ``step_toward`` answer: an action, ``None`` (within tolerance), or an error to raise."""
VerdictScript = QueryVerdict | bool | None | BaseException
"""One ``check`` answer: a verdict, ``True`` / ``False`` / ``None`` (unknown), or an error."""


class ScriptError(AssertionError):
    """A fake was asked a question its script does not answer (the test did not expect it)."""


def _take(queue: deque[T], what: str) -> T:
    if not queue:
        raise ScriptError(f"{what}: the script has no answer left")
    item = queue.popleft()
    if isinstance(item, BaseException):
        raise item
    return item


# -- data builders ---------------------------------------------------------------------


def make_view(
    observation: Observation | None = None,
    detection: Detection | None = None,
    label: str = "lamp",
    score: int | None = None,
) -> VerificationView:
    """A :class:`VerificationView`: ``observation`` (a wall 2 m ahead) with ``detection``
    (a ``label`` box in the middle of the frame) and sufficiency score ``score``."""
    obs = observation if observation is not None else wall_observation(2.0)
    h, w = obs.shape
    det = detection or box_detection(label, (w // 4, h // 4, 3 * w // 4, 3 * h // 4), shape=(h, w))
    return VerificationView(obs, det, score)


def make_candidate(
    candidate_id: int,
    label: str = "lamp",
    centre: XY = (2.0, 0.0),
    top_height: float = 0.8,
    best_view: CandidateView | VerificationView | None = None,
    *,
    score: float = 0.8,
    cell: tuple[int, int] = (40, 40),
    step: int = 0,
) -> ObjectCandidate:
    """A real :class:`ObjectCandidate` with a small footprint (what the object map would hold).

    Nine points within 0.1 m of ``centre`` rising to ``top_height``; a 2×2-cell footprint at
    grid cell ``cell``; one detection of ``score`` at ``step``. ``best_view`` becomes the
    candidate's best stored view (a :class:`VerificationView` is converted: its observation
    and detection), which AVV's ``fallback_view`` and ``UseCurrentView`` fall back to.
    """
    cx, cy = float(centre[0]), float(centre[1])
    offs = np.array([-0.1, 0.0, 0.1])
    gx, gy = np.meshgrid(offs, offs, indexing="ij")
    points = np.column_stack(
        [cx + gx.ravel(), cy + gy.ravel(), np.linspace(0.0, float(top_height), gx.size)]
    ).astype(np.float64)
    r, c = cell
    rows = np.array([r, r, r + 1, r + 1], dtype=np.int64)
    cols = np.array([c, c + 1, c, c + 1], dtype=np.int64)
    views: list[CandidateView] = []
    if isinstance(best_view, VerificationView):
        o, d = best_view.observation, best_view.detection
        views.append(CandidateView(o.step, o.pose, d, d.score, o, d.score * d.area))
    elif best_view is not None:
        views.append(best_view)
    return ObjectCandidate(
        id=int(candidate_id),
        label=label,
        points=points,
        rows=rows,
        cols=cols,
        centre=(cx, cy),
        top_height=float(top_height),
        max_score=float(score),
        score_sum=float(score),
        n_detections=1,
        first_seen=step,
        last_seen=step,
        views=views,
    )


def make_frontier(frontier_id: int, waypoint: XY = (3.0, 0.0), size: int = 12) -> Frontier:
    """A real :class:`Frontier` of ``size`` cells in a row, with ``waypoint`` in metres."""
    cols = np.arange(size, dtype=np.int64)
    rows = np.zeros(size, dtype=np.int64)
    return Frontier(
        id=int(frontier_id),
        cells=(rows, cols),
        waypoint=(float(waypoint[0]), float(waypoint[1])),
        size=int(size),
        length_m=0.05 * max(size - 1, 0),
    )


def make_viewpoint_choice(best: XY, centre: XY, visibility: float = 1.0) -> ViewpointChoice:
    """A minimal real :class:`ViewpointChoice`: one kept sample, ``best``, facing ``centre``."""
    bx, by = float(best[0]), float(best[1])
    return ViewpointChoice(
        best=(bx, by),
        best_visibility=float(visibility),
        yaw=math.atan2(centre[1] - by, centre[0] - bx),
        best_index=0,
        centre=(float(centre[0]), float(centre[1])),
        min_distance=math.hypot(centre[0] - bx, centre[1] - by),
        points=np.array([[bx, by]], dtype=np.float64),
        visibility=np.array([visibility], dtype=np.float64),
        kept=np.array([True]),
        reasons=("",),
        path_costs=None,
        objective=np.array([visibility], dtype=np.float64),
    )


def sufficiency_of(score: int) -> Sufficiency:
    """A :class:`Sufficiency` whose ``score`` (visibility + perspective) is ``score`` (2..10)."""
    s = int(score)
    if not 2 <= s <= 10:
        raise ValueError(f"a sufficiency score is in 2..10, got {score}")
    return Sufficiency(visibility=(s + 1) // 2, perspective=s // 2)


# -- world -------------------------------------------------------------------------------


class FakeObjects:
    """An :class:`~sapnav_bt.blackboard.ports.ObjectsPort`: candidates kept in a dict."""

    def __init__(self, candidates: Iterable[ObjectCandidate] = ()) -> None:
        self.items: dict[int, ObjectCandidate] = {c.id: c for c in candidates}

    def add(self, *candidates: ObjectCandidate) -> None:
        """Add (or replace) candidates."""
        for c in candidates:
            self.items[c.id] = c

    def remove(self, candidate_id: int) -> None:
        """Forget a candidate (``get`` then returns ``None``, as for a merged-away one)."""
        self.items.pop(candidate_id, None)

    def candidates(self, label: str | None = None) -> list[ObjectCandidate]:
        """Every candidate (of ``label``), in insertion order."""
        return [c for c in self.items.values() if label is None or c.label == label]

    def get(self, candidate_id: int) -> ObjectCandidate | None:
        """One candidate, or ``None`` when unknown."""
        return self.items.get(candidate_id)

    def __contains__(self, candidate_id: object) -> bool:
        return candidate_id in self.items

    def __len__(self) -> int:
        return len(self.items)


@dataclass(frozen=True)
class StepRequest:
    """One ``step_toward`` call as :class:`FakeWorld` recorded it."""

    pose: Pose
    goals: tuple[XY, ...]
    tolerance: float
    goal_key: Hashable | None
    tight: bool = False


class FakeWorld:
    """A :class:`~sapnav_bt.blackboard.ports.WorldPort` with scripted motion.

    * ``moves``: the answers of :meth:`step_toward`, in order (an action; ``None``: within
      tolerance; an exception instance, e.g. ``PlanningError``, is raised). When the script
      is empty the agent is there (``None``).
    * ``turns``: the answers of :meth:`face` (empty: already facing, ``None``).
    * ``approach``: the points :meth:`approach_points` returns for every candidate (default:
      one point ``distance`` metres from the centre along −x); :meth:`set_approach` sets them
      per candidate (``[]``: no navigable point).
    * ``frontiers``: :meth:`best_frontier` picks from them (``previous`` if still eligible,
      else the first one neither excluded nor visited).
    * ``detections``: the ids :meth:`add_detections` returns per call (default ``[]``).
    * ``matches``: the answers of :meth:`match_detection`, in order (a candidate id, ``None``:
      a new object, or an exception); when empty, the first candidate with the detection's
      label (``None`` when there is none).

    Records ``blacklisted`` (id → reason) and ``blacklist_calls``, ``step_calls``,
    ``face_calls``, ``approach_calls``, ``visited_frontiers``, ``updates`` (observation
    steps), ``values`` (value-map scores), ``detection_calls``, ``match_calls`` (the
    detections matched), and ``calls`` (method names in order). Unlike
    ``WorldModel.blacklist``, an unknown candidate is recorded too.
    """

    def __init__(
        self,
        *candidates: ObjectCandidate,
        moves: Iterable[MoveScript] = (),
        turns: Iterable[Action | None] = (),
        approach: Sequence[XY] | None = None,
        frontiers: Iterable[Frontier] = (),
        detections: Iterable[Sequence[int]] = (),
        matches: Iterable[int | BaseException | None] = (),
        tight_frontiers: Iterable[Frontier] = (),
    ) -> None:
        self._objects = FakeObjects(candidates)
        self.matches: deque[int | BaseException | None] = deque(matches)
        self.match_calls: list[Detection] = []
        self.moves: deque[MoveScript] = deque(moves)
        self.turns: deque[Action | None] = deque(turns)
        self.default_approach: list[XY] | None = list(approach) if approach is not None else None
        self.approach: dict[int, list[XY]] = {}
        self.frontier_pool: list[Frontier] = list(frontiers)
        self.tight_frontier_pool: list[Frontier] = list(tight_frontiers)
        """Frontiers offered only by ``best_frontier(..., tight_layer=True)``."""
        self.detection_ids: deque[list[int]] = deque(list(d) for d in detections)
        self.blacklisted: dict[int, str] = {}
        self.blacklist_calls: list[tuple[int, str]] = []
        self.step_calls: list[StepRequest] = []
        self.face_calls: list[tuple[Pose, XY]] = []
        self.approach_calls: list[tuple[int, float]] = []
        self.visited_frontiers: list[Frontier] = []
        self._unreachable: set[int] = set()
        self._unreachable_tight: set[int] = set()
        self.updates: list[int] = []
        self.values: list[float] = []
        self.detection_calls: list[list[Detection]] = []
        self.calls: list[str] = []

    # -- scripting ---------------------------------------------------------------------
    def script_moves(self, *moves: MoveScript) -> None:
        """Append answers to the :meth:`step_toward` script."""
        self.moves.extend(moves)

    def script_turns(self, *turns: Action | None) -> None:
        """Append answers to the :meth:`face` script."""
        self.turns.extend(turns)

    def set_approach(self, candidate_id: int, points: Sequence[XY]) -> None:
        """The approach points of one candidate (``[]``: no navigable point near it)."""
        self.approach[candidate_id] = list(points)

    # -- WorldPort ---------------------------------------------------------------------
    @property
    def objects(self) -> FakeObjects:
        """The object map."""
        return self._objects

    def update(self, obs: Observation) -> object:
        """Record the observation's step."""
        self.calls.append("update")
        self.updates.append(obs.step)
        return None

    def update_value(self, score: float, obs: Observation) -> None:
        """Record the value-map score."""
        self.calls.append("update_value")
        self.values.append(float(score))

    def add_detections(self, detections: Sequence[Detection], obs: Observation) -> list[int]:
        """Record the detections; the scripted ids touched (``[]`` when unscripted)."""
        self.calls.append("add_detections")
        self.detection_calls.append(list(detections))
        return self.detection_ids.popleft() if self.detection_ids else []

    def match_detection(self, detection: Detection, obs: Observation) -> int | None:
        """The next scripted match; unscripted: the first candidate of the detection's label."""
        self.calls.append("match_detection")
        self.match_calls.append(detection)
        if self.matches:
            item = self.matches.popleft()
            if isinstance(item, BaseException):
                raise item
            return item
        same = self._objects.candidates(detection.label)
        return same[0].id if same else None

    def best_frontier(
        self, previous: int | None, exclude: Iterable[int] = (), *, tight_layer: bool = False
    ) -> Frontier | None:
        """``previous`` while it is eligible, else the first eligible frontier (of
        ``tight_frontier_pool`` with ``tight_layer``).

        Like ``WorldModel.best_frontier``, only ``exclude`` (and visited frontiers) are
        skipped: a leaf must pass ``unreachable_frontiers`` itself.
        """
        self.calls.append("best_frontier")
        skip = set(exclude)
        source = self.tight_frontier_pool if tight_layer else self.frontier_pool
        pool = [f for f in source if f.id not in skip]
        for f in pool:
            if f.id == previous:
                return f
        return pool[0] if pool else None

    def mark_frontier_visited(self, frontier: Frontier) -> None:
        """Record the visit; the frontier is not offered again."""
        self.calls.append("mark_frontier_visited")
        self.visited_frontiers.append(frontier)
        self.frontier_pool = [f for f in self.frontier_pool if f.id != frontier.id]
        self.tight_frontier_pool = [f for f in self.tight_frontier_pool if f.id != frontier.id]

    @property
    def unreachable_frontiers(self) -> frozenset[int]:
        """Frontiers marked unreachable."""
        return frozenset(self._unreachable)

    @property
    def unreachable_frontiers_tight(self) -> frozenset[int]:
        """Frontiers marked unreachable even without the safety margin."""
        return frozenset(self._unreachable_tight)

    def mark_frontier_unreachable(self, frontier_id: int, tight: bool = False) -> None:
        """Record an unreachable frontier (offered again unless the caller excludes it)."""
        self.calls.append("mark_frontier_unreachable")
        (self._unreachable_tight if tight else self._unreachable).add(frontier_id)

    def step_toward(
        self,
        pose: Pose,
        goals: Sequence[tuple[float, float]],
        tolerance: float = 0.25,
        goal_key: Hashable | None = None,
        tight: bool = False,
    ) -> Action | None:
        """The next scripted move (``None`` when the script is empty: arrived)."""
        self.calls.append("step_toward")
        self.step_calls.append(StepRequest(pose, tuple(goals), tolerance, goal_key, tight))
        if not self.moves:
            return None
        item = self.moves.popleft()
        if isinstance(item, BaseException):
            raise item
        return item

    def face(self, pose: Pose, target: tuple[float, float]) -> Action | None:
        """The next scripted turn (``None`` when the script is empty: facing it)."""
        self.calls.append("face")
        self.face_calls.append((pose, (float(target[0]), float(target[1]))))
        return self.turns.popleft() if self.turns else None

    def approach_points(
        self, cand: ObjectCandidate, distance: float, max_points: int = 64
    ) -> list[tuple[float, float]]:
        """The candidate's scripted approach points (see the class docstring)."""
        self.calls.append("approach_points")
        self.approach_calls.append((cand.id, float(distance)))
        if cand.id in self.approach:
            pts = self.approach[cand.id]
        elif self.default_approach is not None:
            pts = self.default_approach
        else:
            pts = [(cand.centre[0] - float(distance), cand.centre[1])]
        return list(pts[:max_points])

    def blacklist(self, candidate_id: int, reason: str) -> None:
        """Record the rejection."""
        self.calls.append("blacklist")
        self.blacklist_calls.append((candidate_id, reason))
        self.blacklisted[candidate_id] = reason

    def is_blacklisted(self, candidate_id: int) -> bool:
        """Whether the candidate was blacklisted."""
        return candidate_id in self.blacklisted


# -- perception ----------------------------------------------------------------------------


@dataclass(frozen=True)
class VerifyAnswer:
    """A scripted verification, answered for whatever attributes the leaf asks about.

    ``category_match``: the category verdict; ``failed``: attributes that do not hold, by
    value (``"red"``) or phrase; every other attribute holds.
    """

    category_match: bool = True
    failed: tuple[str, ...] = ()
    confidence: float = 0.9

    def answer(self, attributes: Sequence[AttributeSpec]) -> Verification:
        """The :class:`Verification` for ``attributes``."""
        return Verification(
            category_match=self.category_match,
            confidence=self.confidence,
            attributes=tuple(
                AttributeVerdict(
                    attribute=a,
                    holds=a.value not in self.failed and a.phrase() not in self.failed,
                    confidence=self.confidence,
                )
                for a in attributes
            ),
        )


VerifyScript = bool | Verification | VerifyAnswer | BaseException
"""One ``verify`` answer: ``True`` (all holds), ``False`` (wrong category), an answer, an error."""


@dataclass(frozen=True)
class PerceptionRequest:
    """One call to :class:`FakePerception`: the query type (``PerceptionSuite``'s names:
    ``detect``, ``classify_room``, ``match_region``, ``sufficiency``, ``verify``,
    ``scene_encoder``, ``image_text``, ``parse``), the views and the other arguments."""

    query: str
    views: tuple[Observation, ...] = ()
    args: tuple[object, ...] = field(default=())


def _room_answer(item: object) -> RoomClassification:
    if isinstance(item, RoomClassification):
        return item
    if isinstance(item, str):
        return RoomClassification(room_types=(RoomTypeScore(room_type=item, confidence=0.9),))
    if isinstance(item, Mapping):
        return RoomClassification(
            room_types=tuple(
                RoomTypeScore(room_type=str(k), confidence=float(v)) for k, v in item.items()
            )
        )
    raise TypeError(f"a room answer is a str, a mapping or a RoomClassification, got {item!r}")


class FakePerception:
    """A :class:`~sapnav_bt.perception.protocols.PerceptionPort` with scripted answers.

    Scripts, each answered in order:

    * ``sufficiency``: scores ``s`` (2..10) or :class:`Sufficiency` answers;
    * ``verifications``: ``True`` (category and every attribute hold), ``False`` (not the
      category), a :class:`VerifyAnswer` or a :class:`Verification`;
    * ``detections``: the detections of each ``detect`` call (default: none);
    * ``rooms``: room classifications (a room type, ``{type: confidence}``, or an answer);
    * ``regions``: region matches (``True`` / ``False`` or a :class:`RegionMatch`);
    * ``image_text``: value-map scores (default ``image_text_default``);
    * ``scenes``: scene logits (default: uniform over the vocabulary's room types);
    * ``goals``: instruction → parsed goal (an unknown instruction raises ``InputError``).

    Any entry may be an exception instance (raised in its turn). :meth:`fail` makes every
    call of one query type raise a :class:`PerceptionError` until :meth:`recover`. Every
    call is recorded in ``requests`` (``calls``: the query types in order), failing ones too.
    """

    def __init__(
        self,
        *,
        sufficiency: Iterable[int | Sufficiency | BaseException] = (),
        verifications: Iterable[VerifyScript] = (),
        detections: Iterable[Sequence[Detection] | BaseException] = (),
        rooms: Iterable[str | Mapping[str, float] | RoomClassification | BaseException] = (),
        regions: Iterable[bool | RegionMatch | BaseException] = (),
        image_text: Iterable[float | BaseException] = (),
        scenes: Iterable[SceneLogits | BaseException] = (),
        goals: Mapping[str, Goal] | None = None,
        image_text_default: float = 0.5,
        default_sufficiency: int | None = None,
        default_verification: bool | None = None,
    ) -> None:
        self.sufficiency: deque[object] = deque(
            sufficiency_of(s) if isinstance(s, int) else s for s in sufficiency
        )
        self.verifications: deque[object] = deque(verifications)
        self.detections: deque[object] = deque(
            d if isinstance(d, BaseException) else list(d) for d in detections
        )
        self.rooms: deque[object] = deque(
            r if isinstance(r, BaseException) else _room_answer(r) for r in rooms
        )
        self.regions: deque[object] = deque(
            RegionMatch(match=r, confidence=0.9) if isinstance(r, bool) else r for r in regions
        )
        self.image_text: deque[object] = deque(image_text)
        self.scenes: deque[object] = deque(scenes)
        self.goals: dict[str, Goal] = dict(goals or {})
        self.image_text_default = float(image_text_default)
        self.default_sufficiency = (
            sufficiency_of(default_sufficiency) if default_sufficiency is not None else None
        )
        self.default_verification = default_verification
        self.failing: dict[str, PerceptionError] = {}
        self.requests: list[PerceptionRequest] = []
        self.resets = 0

    # -- scripting and inspection ------------------------------------------------------
    def fail(self, query: str, error: PerceptionError | None = None) -> None:
        """Every ``query`` call raises ``error`` (default: a ``ModelServerError``)."""
        if query not in QUERY_TYPES:
            raise ValueError(f"unknown query type {query!r}; choose from {', '.join(QUERY_TYPES)}")
        self.failing[query] = error or ModelServerError(f"{query}: scripted model error")

    def recover(self, query: str) -> None:
        """``query`` calls are answered again."""
        self.failing.pop(query, None)

    @property
    def calls(self) -> list[str]:
        """The query types asked, in order."""
        return [r.query for r in self.requests]

    def count(self, query: str) -> int:
        """How often ``query`` was asked."""
        return sum(r.query == query for r in self.requests)

    def _ask(self, query: str, views: Sequence[Observation], *args: object) -> None:
        self.requests.append(PerceptionRequest(query, tuple(views), tuple(args)))
        err = self.failing.get(query)
        if err is not None:
            raise err

    # -- PerceptionPort ----------------------------------------------------------------
    def detect(self, observation: Observation, queries: Sequence[str]) -> list[Detection]:
        """The next scripted detections (none when the script is empty)."""
        self._ask("detect", [observation], tuple(queries))
        if not self.detections:
            return []
        out = _take(self.detections, "detect")
        assert isinstance(out, list)
        return list(out)

    def classify_room(self, views: Sequence[Observation]) -> RoomClassification:
        """The next scripted room classification."""
        self._ask("classify_room", views)
        out = _take(self.rooms, "classify_room")
        assert isinstance(out, RoomClassification)
        return out

    def match_region(self, views: Sequence[Observation], description: str) -> RegionMatch:
        """The next scripted region match."""
        self._ask("match_region", views, description)
        out = _take(self.regions, "match_region")
        assert isinstance(out, RegionMatch)
        return out

    def score_sufficiency(self, observation: Observation, candidate: Detection) -> Sufficiency:
        """The next scripted sufficiency (``default_sufficiency`` once the script is empty)."""
        self._ask("sufficiency", [observation], candidate)
        if not self.sufficiency and self.default_sufficiency is not None:
            return self.default_sufficiency
        out = _take(self.sufficiency, "score_sufficiency")
        assert isinstance(out, Sufficiency)
        return out

    def verify(
        self,
        observation: Observation,
        candidate: Detection,
        category: str,
        attributes: Sequence[AttributeSpec],
        relations: Sequence[Relation] = (),
    ) -> Verification:
        """The next scripted verification (``default_verification`` once it is empty);
        ``relations`` are recorded as a further argument when given (not scripted)."""
        rels = (tuple(relations),) if relations else ()
        self._ask("verify", [observation], candidate, category, tuple(attributes), *rels)
        if not self.verifications and self.default_verification is not None:
            return VerifyAnswer(self.default_verification).answer(attributes)
        out = _take(self.verifications, "verify")
        if isinstance(out, bool):
            out = VerifyAnswer(category_match=out)
        if isinstance(out, VerifyAnswer):
            return out.answer(attributes)
        assert isinstance(out, Verification)
        return out

    def encode_scene(self, observation: Observation) -> SceneLogits:
        """The next scripted scene logits (uniform when the script is empty)."""
        self._ask("scene_encoder", [observation])
        if not self.scenes:
            types = load_vocabulary().room_types
            return SceneLogits(room_types=types, logits=np.zeros((2, 2, len(types)), np.float32))
        out = _take(self.scenes, "encode_scene")
        assert isinstance(out, SceneLogits)
        return out

    def score_image_text(self, observation: Observation, text: str) -> float:
        """The next scripted score (``image_text_default`` when the script is empty)."""
        self._ask("image_text", [observation], text)
        if not self.image_text:
            return self.image_text_default
        out = _take(self.image_text, "score_image_text")
        assert isinstance(out, int | float)
        return float(out)

    def parse(self, instruction: str) -> ParsedGoal:
        """The scripted goal of ``instruction`` (``InputError`` when there is none)."""
        self._ask("parse", (), instruction)
        goal = self.goals.get(instruction)
        if goal is None:
            raise InputError(f"cannot parse {instruction!r}", field="instruction")
        return goal

    def reset_episode(self) -> None:
        """A new episode: forget the recorded requests (scripts and failures stay)."""
        self.resets += 1
        self.requests.clear()


# -- QSSR ------------------------------------------------------------------------------


class FakeQSSR:
    """A :class:`~sapnav_bt.blackboard.ports.QSSRPort` with scripted verdicts and snapshots.

    * ``verdicts``: the answers of :meth:`check`, in order (a :class:`QueryVerdict`, or
      ``True`` / ``False`` / ``None`` for "in the room" / "not in it" / "room unknown", or an
      exception); :meth:`script_candidate` gives one candidate its own answers (used first).
    * ``snapshots``: the steps of :meth:`snapshot_step` (a turn, ``None``, or a
      :class:`SnapshotStep`); when empty, nothing is due. :meth:`schedule_snapshot` appends
      one snapshot as the real service performs it: a turn per frame, then a step with no
      action in which the frames are classified.
    * ``investigated``: candidates the agent already went to.
    * ``room_type``: ``ĉ(o)`` of every footprint (``None``: unknown);
      :meth:`set_room_type` sets it for one candidate's footprint.

    Records ``checks`` (candidate ids), ``snapshot_calls`` (observation step, panorama
    length), ``updates`` (observation step, number of detections), ``room_type_calls``
    (number of footprint cells) and ``calls``.
    """

    def __init__(
        self,
        verdicts: Iterable[VerdictScript] = (),
        *,
        snapshots: Iterable[Action | SnapshotStep | None] = (),
        investigated: Iterable[int] = (),
        queries: Sequence[str] = (),
        room_type: str | None = None,
    ) -> None:
        self.verdicts: deque[VerdictScript] = deque(verdicts)
        self.by_candidate: dict[int, deque[VerdictScript]] = {}
        self.room_type = room_type
        self.room_types: dict[frozenset[tuple[int, int]], tuple[str | None, int]] = {}
        self.snapshots: deque[SnapshotStep] = deque(self._step(s) for s in snapshots)
        self.investigated_ids: set[int] = set(investigated)
        self.queries = tuple(queries)
        self.checks: list[int] = []
        self.room_type_calls: list[int] = []
        self.suspended_ids: set[int] = set()
        self.needs_views_ids: set[int] = set()
        self.reconsider_ids: deque[int] = deque()
        self.candidate_room = -1
        self.room_points: dict[int, list[tuple[float, float]]] = {}
        self.snapshot_calls: list[tuple[int, int]] = []
        self.updates: list[tuple[int, int]] = []
        self.calls: list[str] = []

    @staticmethod
    def _cells(rows: npt.ArrayLike, cols: npt.ArrayLike) -> frozenset[tuple[int, int]]:
        r = np.asarray(rows, dtype=np.int64).ravel().tolist()
        c = np.asarray(cols, dtype=np.int64).ravel().tolist()
        return frozenset(zip(r, c, strict=True))

    @staticmethod
    def _step(item: Action | SnapshotStep | None) -> SnapshotStep:
        if isinstance(item, SnapshotStep):
            return item
        return SnapshotStep(item, (), "scripted turn" if item is not None else "")

    # -- scripting ---------------------------------------------------------------------
    def script_candidate(self, candidate_id: int, *verdicts: VerdictScript) -> None:
        """Answers for one candidate's checks (used before the shared ``verdicts``)."""
        self.by_candidate.setdefault(candidate_id, deque()).extend(verdicts)

    def set_room_type(
        self, candidate: ObjectCandidate, room_type: str | None, room_id: int = 1
    ) -> None:
        """``ĉ(o)`` of one candidate's footprint (in room ``room_id``)."""
        self.room_types[self._cells(candidate.rows, candidate.cols)] = (room_type, room_id)

    def schedule_snapshot(
        self, room_id: int, turns: Sequence[Action], reason: str = "entry"
    ) -> None:
        """Append one room snapshot: ``turns`` (one per frame), then its classification."""
        for i, turn in enumerate(turns):
            events = (f"room {room_id}: {reason} snapshot",) if i == 0 else ()
            note = f"snapshot of room {room_id}: frame {i + 1}/{len(turns)}"
            self.snapshots.append(SnapshotStep(turn, events, note))
        self.snapshots.append(SnapshotStep(None, (f"room {room_id} classified",)))

    # -- QSSRPort ----------------------------------------------------------------------
    def detection_queries(self) -> tuple[str, ...]:
        """The extra detector queries given at construction."""
        return self.queries

    def update(
        self, obs: Observation, detections: Sequence[Detection], perception: PerceptionPort
    ) -> None:
        """Record the step."""
        self.calls.append("update")
        self.updates.append((obs.step, len(detections)))

    def snapshot_step(
        self, obs: Observation, panorama: Sequence[Observation], perception: PerceptionPort
    ) -> SnapshotStep:
        """The next scheduled step (no action when nothing is due)."""
        self.calls.append("snapshot_step")
        self.snapshot_calls.append((obs.step, len(panorama)))
        return self.snapshots.popleft() if self.snapshots else SnapshotStep(None)

    def check(
        self,
        goal: Goal,
        candidate_id: int,
        rows: npt.ArrayLike,
        cols: npt.ArrayLike,
        perception: PerceptionPort,
    ) -> QueryVerdict:
        """The next scripted verdict for the candidate."""
        self.calls.append("check")
        self.checks.append(candidate_id)
        own = self.by_candidate.get(candidate_id)
        item = _take(own if own else self.verdicts, f"check(candidate {candidate_id})")
        if isinstance(item, QueryVerdict):
            return item
        room = goal.room_type or "room"
        if item is None:
            return QueryVerdict(None, f"the room of candidate {candidate_id} is not known", -1)
        assert isinstance(item, bool)
        return QueryVerdict(item, f"in a {room}" if item else f"not in a {room}", 1)

    def room_type_of(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> RoomTypeAnswer:
        """The scripted room type of the footprint (``method="unknown"`` when ``None``)."""
        self.calls.append("room_type_of")
        cells = self._cells(rows, cols)
        self.room_type_calls.append(len(cells))
        room_type, room_id = self.room_types.get(cells, (self.room_type, 1))
        if room_type is None:
            return RoomTypeAnswer(-1, None, frozenset(), {}, "unknown")
        return RoomTypeAnswer(
            room_id, room_type, frozenset({room_type}), {room_type: 1.0}, "single"
        )

    def suspended(self, candidate_id: int) -> bool:
        """Whether the candidate is in ``suspended_ids`` (set by a test)."""
        return candidate_id in self.suspended_ids

    def room_of(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> int:
        """``candidate_room`` (set by a test; −1 by default)."""
        return self.candidate_room

    def points_in_room(
        self, points: Sequence[tuple[float, float]], room_id: int
    ) -> list[tuple[float, float]]:
        """The points a test listed in ``room_points`` for that room."""
        inside = set(self.room_points.get(room_id, ()))
        return [p for p in points if p in inside]

    def investigated(self, candidate_id: int) -> bool:
        """Whether the agent already went to the candidate."""
        return candidate_id in self.investigated_ids

    def needs_views(self, candidate_id: int) -> bool:
        """Whether the candidate is in ``needs_views_ids`` (set by a test) and not yet
        investigated."""
        return candidate_id in self.needs_views_ids and candidate_id not in self.investigated_ids

    def mark_investigated(self, candidate_id: int) -> None:
        """Record that the agent went to the candidate."""
        self.calls.append("mark_investigated")
        self.investigated_ids.add(candidate_id)

    def reconsider(self) -> int | None:
        """The next of ``reconsider_ids`` (set by a test), else ``None``."""
        self.calls.append("reconsider")
        return self.reconsider_ids.popleft() if self.reconsider_ids else None


# -- AVV -------------------------------------------------------------------------------


@dataclass
class _Track:
    attempts: int = 0
    moving: bool = False
    aimed: bool = False
    route: deque[Action] = field(default_factory=deque)
    history: list[tuple[int, VerificationView | None]] = field(default_factory=list)


class FakeAVV:
    """An :class:`~sapnav_bt.blackboard.ports.AVVPort` with scripted scores and repositions.

    It keeps :class:`~sapnav_bt.avv.service.AVV`'s semantics (see its methods) without maps:

    * :meth:`evaluate` scores nothing while a reposition is under way; a candidate not in
      view (``visible``) is not scored (the first time it is recorded as ``s = 2`` with its
      best stored view); else ``s`` is the next of ``scores``, or, without a score script,
      the perception port's ``score_sufficiency`` answer. An unanswerable score (a
      ``PerceptionError``, scripted or raised) counts as ``s = 2``. ``s ≥ tau`` is sufficient.
      As the real AVV (``redetect``, its ``avv.redetect_at_viewpoint``), the first evaluation
      after a reposition ended re-detects a candidate not in view: the perception port's
      ``detect`` for the candidate's label; a detection of that label counts as found (the
      fake has no maps to project it on) and is scored, else the attempt is lost; both are
      counted in the log's ``redetects`` / ``redetect_hits`` / ``redetect_misses``.
    * :meth:`begin_reposition` takes the next of ``viewpoints`` (a point, a
      :class:`ViewpointChoice`, or ``None``: no valid viewpoint, nothing counted); without a
      viewpoint script every call finds one (on a ring around the candidate); once a given
      script is spent there is no valid viewpoint. Each reposition started is one attempt.
    * :meth:`reposition_step` walks the reposition's route (the next of ``routes``, else
      ``route``), one action per call, then ends it (``None``).
    * :meth:`best_view` is the first view with the highest ``s``, else the best stored view.

    Records ``logs`` (the real :class:`CandidateLog` per candidate: scores, repositions,
    verdict), ``choices`` (the viewpoints chosen), ``verdicts`` and ``calls``.
    """

    def __init__(
        self,
        *,
        tau: int = 7,
        scores: Iterable[int | BaseException] | None = None,
        visible: bool | Iterable[int] = True,
        viewpoints: Iterable[XY | ViewpointChoice | None] | None = None,
        route: Sequence[Action] = (Action.MOVE_FORWARD,),
        routes: Iterable[Sequence[Action]] = (),
        redetect: bool = True,
    ) -> None:
        self.tau = int(tau)
        self.redetect = bool(redetect)
        self._scored_obs: dict[int, Observation] = {}
        self.scores: deque[int | BaseException] | None = None
        if scores is not None:
            self.scores = deque(s if isinstance(s, BaseException) else int(s) for s in scores)
            for s in self.scores:
                if not isinstance(s, BaseException):
                    sufficiency_of(s)  # range check
        self.visible_all = visible if isinstance(visible, bool) else False
        self.visible_ids: set[int] = set() if isinstance(visible, bool) else set(visible)
        self.detections: dict[int, Detection] = {}
        self.viewpoints: deque[XY | ViewpointChoice | None] | None = (
            deque(viewpoints) if viewpoints is not None else None
        )
        self.route = tuple(route)
        self.routes: deque[tuple[Action, ...]] = deque(tuple(r) for r in routes)
        self.logs: dict[int, CandidateLog] = {}
        self.choices: list[ViewpointChoice] = []
        self.verdicts: dict[int, tuple[bool, str]] = {}
        self.calls: list[str] = []
        self._tracks: dict[int, _Track] = {}

    # -- scripting and inspection ------------------------------------------------------
    def set_visible(
        self, candidate_id: int, visible: bool = True, detection: Detection | None = None
    ) -> None:
        """Whether a candidate is detected in the current frame (and as what)."""
        if visible:
            self.visible_ids.add(candidate_id)
        else:
            self.visible_ids.discard(candidate_id)
            self.visible_all = False
        if detection is not None:
            self.detections[candidate_id] = detection

    def is_visible(self, candidate_id: int) -> bool:
        """Whether :meth:`current_view` sees the candidate."""
        return self.visible_all or candidate_id in self.visible_ids

    def scored(self, candidate_id: int) -> list[int]:
        """Every ``s`` recorded for a candidate, oldest first."""
        return [s for s, _ in self._track(candidate_id).history]

    def log(self, candidate_id: int) -> CandidateLog:
        """The diagnostics record of a candidate."""
        return self.logs.setdefault(candidate_id, CandidateLog())

    def reset_goal(self) -> None:
        """Forget every per-candidate state (scripts stay)."""
        self._tracks.clear()
        self.logs.clear()
        self.verdicts.clear()
        self.choices.clear()

    def _track(self, candidate_id: int) -> _Track:
        return self._tracks.setdefault(candidate_id, _Track())

    def _record(self, candidate_id: int, s: int, view: VerificationView | None) -> None:
        self._track(candidate_id).history.append((s, view))
        self.log(candidate_id).scores.append(s)

    # -- AVVPort -----------------------------------------------------------------------
    def evaluate(
        self,
        candidate_id: int,
        cand: ObjectCandidate,
        obs: Observation,
        perception: PerceptionPort,
    ) -> SufficiencyResult:
        """Score the current view of a candidate (see the class docstring)."""
        self.calls.append("evaluate")
        track = self._track(candidate_id)
        if track.moving:
            return SufficiencyResult(False, None, None, "repositioning")
        aimed, track.aimed = track.aimed, False
        if track.history and self._scored_obs.get(candidate_id) is obs:  # as the real AVV
            s_prev, v_prev = track.history[-1]
            ok_prev = s_prev >= self.tau
            return SufficiencyResult(ok_prev, s_prev, v_prev if ok_prev else None, "this frame")
        self._scored_obs[candidate_id] = obs
        view = self.current_view(candidate_id, obs)
        found = ""
        if view is None and aimed and self.redetect:
            view, note, error = self._redetect(candidate_id, cand, obs, perception)
            if view is None:
                if not track.history:
                    self._record(candidate_id, 2, self.fallback_view(cand))
                return SufficiencyResult(False, None, None, note, model_error=error)
            found = "; re-detected at v*"
        if view is None:
            if not track.history:
                self._record(candidate_id, 2, self.fallback_view(cand))
            return SufficiencyResult(False, None, None, "candidate not in view")
        try:
            if self.scores is None:
                s = int(perception.score_sufficiency(obs, view.detection).score)
            else:
                item = _take(self.scores, f"evaluate(candidate {candidate_id})")
                assert isinstance(item, int)
                s = item
        except PerceptionError as exc:  # as the real AVV: insufficient, whatever τ is
            view.score = 2
            self._record(candidate_id, 2, view)
            note = f"sufficiency could not be answered ({exc}); counted as insufficient"
            return SufficiencyResult(False, 2, None, note, model_error=True)
        view.score = s
        self._record(candidate_id, s, view)
        ok = s >= self.tau
        note = f"s = {s} (τ = {self.tau}{found})"
        return SufficiencyResult(ok, s, view if ok else None, note)

    def _redetect(
        self,
        candidate_id: int,
        cand: ObjectCandidate,
        obs: Observation,
        perception: PerceptionPort,
    ) -> tuple[VerificationView | None, str, bool]:
        entry = self.log(candidate_id)
        entry.redetects += 1
        try:
            detections = perception.detect(obs, [cand.label])
        except PerceptionError as exc:  # as the real AVV: a miss
            entry.redetect_misses += 1
            note = f"re-detection at v* could not be answered ({exc}); candidate not in view"
            return None, note, True
        mine = [d for d in detections if d.label == cand.label]
        if not mine:
            entry.redetect_misses += 1
            return None, "candidate not in view (not re-detected at v*)", False
        entry.redetect_hits += 1
        best = max(mine, key=lambda d: d.score)
        return VerificationView(obs, best), "re-detected at v*", False

    def attempts(self, candidate_id: int) -> int:
        """Repositions started for a candidate."""
        t = self._tracks.get(candidate_id)
        return t.attempts if t is not None else 0

    def repositioning(self, candidate_id: int) -> bool:
        """Whether a reposition is under way."""
        t = self._tracks.get(candidate_id)
        return t is not None and t.moving

    def begin_reposition(
        self, candidate_id: int, cand: ObjectCandidate, pose: Pose
    ) -> ViewpointChoice | None:
        """Start one reposition toward the next viewpoint (``None``: none valid)."""
        self.calls.append("begin_reposition")
        track = self._track(candidate_id)
        if track.moving:
            raise InputError("a reposition is already in progress", field="choice")
        if self.viewpoints is None:
            a = math.pi + track.attempts * 2.0 * math.pi / 3.0
            item: XY | ViewpointChoice | None = (
                cand.centre[0] + 1.2 * math.cos(a),
                cand.centre[1] + 1.2 * math.sin(a),
            )
        else:
            item = self.viewpoints.popleft() if self.viewpoints else None
        if item is None:
            return None
        choice = (
            item if isinstance(item, ViewpointChoice) else make_viewpoint_choice(item, cand.centre)
        )
        track.attempts += 1
        track.moving = True
        track.aimed = False
        track.route = deque(self.routes.popleft() if self.routes else self.route)
        self.log(candidate_id).repositions += 1
        self.choices.append(choice)
        return choice

    def reposition_step(
        self, candidate_id: int, cand: ObjectCandidate, pose: Pose
    ) -> Action | None:
        """The next action of the route; ``None`` (and the reposition ends) once walked."""
        self.calls.append("reposition_step")
        track = self._track(candidate_id)
        if not track.moving:
            raise InputError("reposition_step() without a reposition under way", field="choice")
        if track.route:
            return track.route.popleft()
        track.moving = False
        track.aimed = True
        return None

    def current_view(self, candidate_id: int, obs: Observation) -> VerificationView | None:
        """The candidate in this observation, when it is visible."""
        if not self.is_visible(candidate_id):
            return None
        det = self.detections.get(candidate_id)
        return make_view(obs, det, label="object")

    def view_now(
        self, candidate_id: int, cand: ObjectCandidate, obs: Observation
    ) -> VerificationView | None:
        """As :meth:`current_view` (the fake has no maps to project a candidate on)."""
        return self.current_view(candidate_id, obs)

    def fallback_view(self, cand: ObjectCandidate) -> VerificationView | None:
        """The candidate's best stored view (``None`` without one)."""
        best = cand.best_view
        if best is None or best.observation is None:
            return None
        return VerificationView(best.observation, best.detection)

    def best_view(self, candidate_id: int, cand: ObjectCandidate) -> VerificationView | None:
        """The first view with the highest ``s`` so far, else the best stored view."""
        history = self._track(candidate_id).history
        view: VerificationView | None = None
        if history:
            top = max(s for s, _ in history)
            view = next(v for s, v in history if s == top)
        return view if view is not None else self.fallback_view(cand)

    def record_verdict(self, candidate_id: int, accepted: bool, reason: str = "") -> None:
        """Remember the verdict."""
        self.calls.append("record_verdict")
        self.verdicts[candidate_id] = (accepted, reason)
        entry = self.log(candidate_id)
        entry.verdict = accepted
        if reason:
            entry.reason = reason


def _conforms(
    objects: FakeObjects,
    world: FakeWorld,
    perception: FakePerception,
    qssr: FakeQSSR,
    avv: FakeAVV,
) -> tuple[ObjectsPort, WorldPort, PerceptionPort, QSSRPort, AVVPort]:
    """Never called: mypy proves here that every fake satisfies its port."""
    return (objects, world, perception, qssr, avv)
