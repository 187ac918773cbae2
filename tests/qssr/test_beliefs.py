"""Spatial verdicts are beliefs: an unsure "no" suspends, new room evidence re-asks, a sure
"no" (or the last allowed unsure one) is final; DetectCandidate skips suspended candidates."""

from __future__ import annotations

from typing import Any

import numpy as np
from py_trees.common import Status

from sapnav_bt.behaviours.candidate import DetectCandidate
from sapnav_bt.behaviours.qssr_leaves import SpatialQuery
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Goal, Granularity, Intrinsics, Pose
from sapnav_bt.mapping.world import WorldModel
from sapnav_bt.qssr.query import QueryVerdict
from sapnav_bt.qssr.service import QSSR
from sapnav_bt.testing import FakePerception, FakeQSSR, FakeWorld, LeafHarness, make_candidate

CFG = SapNavConfig()
GOAL = Goal(granularity=Granularity.ROOM, category="lamp", room_type="bedroom")


def _qssr(answers: list[QueryVerdict]) -> QSSR:
    k = Intrinsics(width=64, height=48)
    world = WorldModel(CFG, k, 0.88, (0.5, 5.0), Pose(x=0.0, y=0.0, yaw=0.0))
    q = QSSR(CFG, world, k, 0.88, 5.0)
    script = list(answers)
    q._check = lambda *a, **kw: script.pop(0)  # type: ignore[method-assign]
    return q


def _no(conf: float, room: int = 3) -> QueryVerdict:
    return QueryVerdict(False, "room type 'kitchen' ≠ 'bedroom'", room, confidence=conf)


def _ask(q: QSSR, cid: int = 7) -> QueryVerdict:
    rows = cols = np.array([1])
    return q.check(GOAL, cid, rows, cols, FakePerception())


def _bump(q: QSSR, room: int = 3) -> None:
    """New evidence of the room: a snapshot re-classified it."""
    q.memory.record(room).version += 1
    q._release_suspensions()


def test_an_unsure_no_suspends_until_the_room_changes_then_can_be_overturned() -> None:
    q = _qssr([_no(0.5), QueryVerdict(True, "room type 'bedroom' = 'bedroom'", 3)])
    first = _ask(q)
    assert first.suspended and first.ok is False and q.suspended(7)
    _bump(q)
    assert not q.suspended(7)
    second = _ask(q)
    assert second.ok is True and not second.suspended
    assert {k: q.stats[k] for k in ("suspended", "requeried", "overturned")} == {
        "suspended": 1,
        "requeried": 1,
        "overturned": 1,
    }


def test_a_sure_no_is_final() -> None:
    q = _qssr([_no(0.9)])
    v = _ask(q)
    assert v.ok is False and not v.suspended and not q.suspended(7)


def test_suspensions_are_bounded() -> None:
    q = _qssr([_no(0.4), _no(0.4), _no(0.4)])
    assert _ask(q).suspended
    _bump(q)
    assert _ask(q).suspended
    _bump(q)
    third = _ask(q)  # max_suspensions = 2: the third unsure "no" is final
    assert third.ok is False and not third.suspended


def test_no_room_no_suspension() -> None:
    q = _qssr([_no(0.4, room=-1)])
    assert not _ask(q).suspended


def test_the_spatial_query_leaf_does_not_reject_a_suspended_candidate() -> None:
    world = FakeWorld(make_candidate(7))
    qssr = FakeQSSR(verdicts=[QueryVerdict(False, "unsure", 3, confidence=0.4, suspended=True)])
    with LeafHarness(
        SpatialQuery(), goal=GOAL, candidate=7, world=world, qssr=qssr, perception=FakePerception()
    ) as h:
        assert h.tick() == Status.FAILURE
        assert h.get("rejection") is None and h.get("pending_query") is None


def test_detect_candidate_skips_suspended_candidates() -> None:
    a, b = make_candidate(1, score=0.9), make_candidate(2, score=0.6)
    world: Any = FakeWorld(a, b)
    qssr = FakeQSSR()
    qssr.suspended_ids.add(1)
    with LeafHarness(DetectCandidate(), goal=GOAL, world=world, qssr=qssr) as h:
        assert h.tick() == Status.SUCCESS and h.get("candidate") == 2


def test_go_to_candidate_room_ends_inside_the_candidates_room() -> None:
    from sapnav_bt.behaviours.qssr_leaves import GoToCandidateRoom
    from sapnav_bt.core import Action
    from sapnav_bt.testing import wall_observation

    world = FakeWorld(make_candidate(7), moves=[Action.MOVE_FORWARD])
    world.set_approach(7, [(1.0, 0.0), (2.5, 0.0)])
    qssr = FakeQSSR()
    qssr.candidate_room, qssr.room_points = 4, {4: [(2.5, 0.0)]}
    with LeafHarness(
        GoToCandidateRoom(),
        pending_query=7,
        world=world,
        qssr=qssr,
        observation=wall_observation(2.0),
    ) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
    assert world.step_calls[-1].goals == ((2.5, 0.0),)
    # a room not segmented yet: any point near the candidate
    qssr.candidate_room = -1
    world.script_moves(Action.MOVE_FORWARD)
    with LeafHarness(
        GoToCandidateRoom(),
        pending_query=7,
        world=world,
        qssr=qssr,
        observation=wall_observation(2.0),
    ) as h:
        h.tick()
    assert world.step_calls[-1].goals == ((1.0, 0.0), (2.5, 0.0))


def test_a_two_room_area_goal_accepts_either_room_type() -> None:
    """LangMap's "Tie: kitchen & living room": a candidate in a living room satisfies it."""
    k = Intrinsics(width=64, height=48)
    world = WorldModel(CFG, k, 0.88, (0.5, 5.0), Pose(x=0.0, y=0.0, yaw=0.0))
    q = QSSR(CFG, world, k, 0.88, 5.0)
    asked: list[str] = []

    def check_room(fp: Any, room_type: str, *, candidate_id: Any = None) -> QueryVerdict:
        asked.append(room_type)
        ok = room_type == "living room"
        return QueryVerdict(ok, f"room type 'living room' vs {room_type!r}", 3)

    q.query.check_room = check_room  # type: ignore[method-assign]
    tie = Goal(
        granularity=Granularity.ROOM,
        category="sofa",
        room_type="kitchen",
        other_room_types=("living room",),
    )
    rows = cols = np.array([1])
    assert q.check(tie, 7, rows, cols, FakePerception()).ok is True
    assert asked == ["kitchen", "living room"]
    asked.clear()
    plain = Goal(granularity=Granularity.ROOM, category="sofa", room_type="kitchen")
    assert q.check(plain, 8, rows, cols, FakePerception()).ok is False
    assert asked == ["kitchen"]
