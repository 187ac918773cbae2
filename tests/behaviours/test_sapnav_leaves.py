"""QSSR and AVV leaves, unit-tested with mocked observations and scripted services."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from py_trees.common import Status

from sapnav_bt.avv.retry import RepositionState
from sapnav_bt.avv.service import AVVVariant, VerificationView
from sapnav_bt.behaviours.avv_leaves import (
    AcceptCandidate,
    RepositionRetry,
    SufficiencyCheck,
    Verify,
)
from sapnav_bt.behaviours.qssr_leaves import GoToCandidateRoom, RoomSnapshot, SpatialQuery
from sapnav_bt.core import Action, AttributeSpec, Goal, Granularity
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.perception.answers import AttributeVerdict, Sufficiency, Verification
from sapnav_bt.qssr.query import QueryVerdict
from sapnav_bt.qssr.service import PendingSnapshot
from sapnav_bt.testing import LeafHarness, box_detection, pose, wall_observation

CFG = SapNavConfig()
ROOM_GOAL = Goal(granularity=Granularity.ROOM, category="lamp", room_type="bedroom")


@dataclass
class Cand:
    id: int
    label: str = "lamp"
    centre: tuple[float, float] = (2.0, 0.0)
    rows: Any = field(default_factory=lambda: np.array([10]))
    cols: Any = field(default_factory=lambda: np.array([10]))
    top_height: float = 0.8
    best_view: Any = None


class Objects:
    def __init__(self, *cands: Cand) -> None:
        self.items = {c.id: c for c in cands}

    def get(self, cid: int) -> Cand | None:
        return self.items.get(cid)

    def candidates(self, label: str | None = None) -> list[Cand]:
        return list(self.items.values())


class World:
    def __init__(self, *cands: Cand) -> None:
        self.objects = Objects(*cands)
        self.blacklisted: dict[int, str] = {}
        self.moves: list[Action | None] = []
        self.faces: list[Action | None] = []

    def blacklist(self, cid: int, reason: str) -> None:
        self.blacklisted[cid] = reason

    def is_blacklisted(self, cid: int) -> bool:
        return cid in self.blacklisted

    def approach_points(self, cand: Any, d: float) -> list[tuple[float, float]]:
        return [(1.0, 0.0)]

    def step_toward(self, *a: Any, **k: Any) -> Action | None:
        return self.moves.pop(0) if self.moves else None

    def face(self, *a: Any) -> Action | None:
        return self.faces.pop(0) if self.faces else None


class Perception:
    def __init__(self, scores: list[int] | None = None, accept: bool = True) -> None:
        self.scores = list(scores or [])
        self.accept = accept
        self.calls: list[str] = []

    def score_sufficiency(self, obs: Any, det: Any) -> Sufficiency:
        self.calls.append("sufficiency")
        s = self.scores.pop(0)
        return Sufficiency(visibility=math.ceil(s / 2), perspective=s // 2)

    def verify(self, obs: Any, det: Any, category: str, attrs: Any = ()) -> Verification:
        self.calls.append("verify")
        return Verification(
            category_match=self.accept,
            confidence=0.9,
            attributes=tuple(
                AttributeVerdict(attribute=a, holds=False, confidence=0.8) for a in attrs
            ),
        )


class FakeAVV:
    def __init__(self, visible: bool = True, tau: int = 7, se: bool = True) -> None:
        self.tau = tau
        self.variant = AVVVariant(se=se, vs=True, tv=True)
        self.visible = visible
        self.states: dict[int, RepositionState] = {}
        self.logs: dict[int, Any] = {}
        self.move_steps: dict[int, int] = {}
        self.choices = 0

    def state(self, cid: int) -> RepositionState:
        return self.states.setdefault(cid, RepositionState(3 if self.variant.se else 1, tau=7))

    def log(self, cid: int) -> Any:
        @dataclass
        class L:
            scores: list[int] = field(default_factory=list)
            repositions: int = 0
            verdict: bool | None = None
            reason: str = ""

        return self.logs.setdefault(cid, L())

    def current_view(self, cid: int, obs: Any) -> VerificationView | None:
        return (
            VerificationView(obs, box_detection("lamp", (5, 5, 20, 20))) if self.visible else None
        )

    def fallback_view(self, cand: Any) -> VerificationView:
        return VerificationView(wall_observation(2.0), box_detection("lamp", (1, 1, 4, 4)))

    def choose_viewpoint(self, cand: Any, p: Any) -> Any:
        self.choices += 1

        @dataclass
        class C:
            best: tuple[float, float] = (1.0, float(self.choices))
            best_visibility: float = 1.0

        return C()


def _h(leaf: Any, **keys: Any) -> LeafHarness:
    base: dict[str, Any] = {
        "observation": wall_observation(3.0),
        "goal": ROOM_GOAL,
        "config": CFG,
        "step": 0,
    }
    base.update(keys)
    return LeafHarness(leaf, **base)


# -- SpatialQuery ---------------------------------------------------------------------


class FakeQSSR:
    def __init__(self, verdicts: list[bool | None]) -> None:
        self.verdicts = verdicts
        self.asked = 0

    def check(self, goal: Goal, cid: int, rows: Any, cols: Any, perception: Any) -> QueryVerdict:
        self.asked += 1
        ok = self.verdicts.pop(0)
        return QueryVerdict(ok, f"verdict {ok}", 1)


def test_spatial_query_passes_blacklists_or_defers() -> None:
    world = World(Cand(1))
    with _h(
        SpatialQuery(), world=world, qssr=FakeQSSR([True]), perception=object(), candidate=1
    ) as h:
        assert h.tick() == Status.SUCCESS
    with _h(
        SpatialQuery(), world=world, qssr=FakeQSSR([False]), perception=object(), candidate=1
    ) as h:
        assert h.tick() == Status.FAILURE
        assert world.blacklisted[1].startswith("spatial:") and h.get("candidate") is None
    world = World(Cand(2))
    q = SpatialQuery()
    with _h(q, world=world, qssr=FakeQSSR([None, None]), perception=object(), candidate=2) as h:
        assert h.tick() == Status.FAILURE and h.get("pending_query") == 2
        assert 2 not in world.blacklisted
        q.investigated.add(2)  # the agent went there and still does not know
        assert h.tick() == Status.FAILURE and 2 in world.blacklisted


def test_spatial_query_is_skipped_at_scene_level() -> None:
    qssr = FakeQSSR([])
    goal = Goal(granularity=Granularity.SCENE, category="lamp")
    with _h(SpatialQuery(), world=World(Cand(1)), qssr=qssr, goal=goal, candidate=1) as h:
        assert h.tick() == Status.SUCCESS and qssr.asked == 0


def test_go_to_candidate_room_walks_then_marks_investigated() -> None:
    world = World(Cand(3))
    world.moves = [Action.MOVE_FORWARD, None]
    q = SpatialQuery()
    with _h(GoToCandidateRoom(q), world=world, pending_query=3) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert h.tick() == Status.FAILURE and h.action is None
        assert 3 in q.investigated and h.get("pending_query") is None


# -- RoomSnapshot ---------------------------------------------------------------------


class SnapQSSR:
    def __init__(self, pending: PendingSnapshot | None, initial_done: bool = True) -> None:
        self.pending = pending
        self.initial_done = initial_done
        self.turn_rad = math.radians(30)
        self.classified: list[tuple[Any, int, str]] = []

    def classify_snapshot(
        self, room: Any, frames: Any, reason: str, heading: float, perception: Any
    ) -> set[str]:
        self.classified.append((room, len(frames), reason))
        self.initial_done = True
        self.pending = None
        return {"bedroom"}


def test_room_snapshot_rotates_captures_and_classifies() -> None:
    yaws = tuple(math.radians(a) for a in (-30, 0, 30))
    qssr = SnapQSSR(PendingSnapshot(room_id=4, reason="entry", heading=0.0, yaws=yaws))
    with _h(RoomSnapshot(), qssr=qssr, perception=object(), panorama=[]) as h:
        actions = []
        for yaw_deg in (0, -30, 0):  # the agent's yaw as the leaf turns it
            h.set("observation", wall_observation(2.0, at=pose(yaw=math.radians(yaw_deg))))
            assert h.tick() == Status.RUNNING
            actions.append(h.action)
        h.set("observation", wall_observation(2.0, at=pose(yaw=math.radians(30))))
        assert h.tick() == Status.FAILURE and h.action is None  # classified, no step taken
        assert actions == [Action.TURN_RIGHT, Action.TURN_LEFT, Action.TURN_LEFT]
        assert qssr.classified == [(4, 3, "entry")]
        assert h.tick() == Status.FAILURE  # nothing due


def test_room_snapshot_classifies_the_initial_panorama_once() -> None:
    qssr = SnapQSSR(None, initial_done=False)
    frames = [wall_observation(2.0, step=i) for i in range(12)]
    with _h(RoomSnapshot(), qssr=qssr, perception=object(), panorama=frames) as h:
        assert h.tick() == Status.FAILURE
        assert qssr.classified == [(None, 12, "initial")]
        h.tick()
        assert len(qssr.classified) == 1


# -- AVV ------------------------------------------------------------------------------


def test_sufficiency_check_passes_at_tau() -> None:
    avv = FakeAVV()
    p = Perception(scores=[8])
    with _h(SufficiencyCheck(), avv=avv, perception=p, candidate=1) as h:
        assert h.tick() == Status.SUCCESS and h.get("verify_with") is not None
    p = Perception(scores=[5])
    with _h(SufficiencyCheck(), avv=FakeAVV(), perception=p, candidate=1) as h:
        assert h.tick() == Status.FAILURE
    p = Perception(scores=[])
    with _h(SufficiencyCheck(), avv=FakeAVV(visible=False), perception=p, candidate=1) as h:
        assert h.tick() == Status.FAILURE and p.calls == []  # not in view: no model call


def test_reposition_retry_three_attempts_then_best_s() -> None:
    world = World(Cand(1))
    avv = FakeAVV()
    avv.state(1).record(4, "first", "view-s4")  # SufficiencyCheck's insufficient score
    p = Perception(scores=[6, 3, 5])
    with _h(RepositionRetry(), world=world, avv=avv, perception=p, candidate=1) as h:
        statuses = []
        world.moves = [Action.MOVE_FORWARD, None] * 3  # one step to each viewpoint, arrive
        for i in range(20):
            h.set("observation", wall_observation(3.0, step=i + 1))  # a new frame every step
            st = h.tick()
            statuses.append((st, h.action))
            if st == Status.SUCCESS:
                break
        assert statuses[-1][0] == Status.SUCCESS
        assert avv.state(1).attempts == 3
        best = h.get("verify_with")
        assert best.score == 6  # the best-s view of the three repositions
        assert p.calls == ["sufficiency"] * 3


def test_reposition_retry_stops_when_tau_reached() -> None:
    world = World(Cand(1))
    avv = FakeAVV()
    avv.state(1).record(4, "first", "v")
    p = Perception(scores=[9])
    with _h(RepositionRetry(), world=world, avv=avv, perception=p, candidate=1) as h:
        world.moves = [Action.MOVE_FORWARD, None]
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert h.tick() == Status.SUCCESS
        assert avv.state(1).attempts == 1 and h.get("verify_with").score == 9


def test_reposition_without_se_moves_once_then_verifies() -> None:
    world = World(Cand(1))
    avv = FakeAVV(se=False)
    with _h(RepositionRetry(), world=world, avv=avv, perception=Perception(), candidate=1) as h:
        world.moves = [Action.MOVE_FORWARD, None]
        assert h.tick() == Status.RUNNING
        assert h.tick() == Status.SUCCESS and avv.state(1).attempts == 1


def test_verify_accepts_or_blacklists() -> None:
    world = World(Cand(1))
    with _h(
        Verify(), world=world, avv=FakeAVV(), perception=Perception(accept=True), candidate=1
    ) as h:
        assert h.tick() == Status.SUCCESS and h.get("accepted") == 1
    goal = Goal(
        granularity=Granularity.INSTANCE,
        category="lamp",
        attributes=(AttributeSpec(kind="colour", value="red"),),
    )
    with _h(
        Verify(),
        world=world,
        avv=FakeAVV(),
        perception=Perception(accept=True),
        candidate=1,
        goal=goal,
    ) as h:
        assert h.tick() == Status.FAILURE and h.get("accepted") is None
        assert world.blacklisted[1] == "verification: not red"
    world = World(Cand(2))
    with _h(
        Verify(), world=world, avv=FakeAVV(), perception=Perception(accept=False), candidate=2
    ) as h:
        assert h.tick() == Status.FAILURE and "not a lamp" in world.blacklisted[2]


def test_accept_candidate() -> None:
    with _h(AcceptCandidate(), candidate=5) as h:
        assert h.tick() == Status.SUCCESS and h.get("accepted") == 5


class BrokenPerception:
    """A model server that never answers."""

    def score_sufficiency(self, *a: Any) -> Sufficiency:
        from sapnav_bt.core import ModelServerError

        raise ModelServerError("http://127.0.0.1:9/v1: unreachable")

    def verify(self, *a: Any, **k: Any) -> Verification:
        from sapnav_bt.core import ModelServerError

        raise ModelServerError("http://127.0.0.1:9/v1: unreachable")


def test_unanswerable_model_calls_follow_the_documented_policy() -> None:
    avv = FakeAVV()
    with _h(SufficiencyCheck(), avv=avv, perception=BrokenPerception(), candidate=1) as h:
        assert h.tick() == Status.FAILURE  # insufficient
        assert avv.state(1).last_score == 2
    world = World(Cand(1))
    with _h(Verify(), world=world, avv=FakeAVV(), perception=BrokenPerception(), candidate=1) as h:
        assert h.tick() == Status.FAILURE
        assert world.blacklisted[1].startswith("verification: model error")
