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
# the belief rules on the model's own confidence: V_k's view of the candidate (which weighs a
# room "no" down when no snapshot shows the candidate) is tested in test_coverage.py
RULES_CFG = SapNavConfig.from_dict({"qssr": {"room_no_by_view": False}})
GOAL = Goal(granularity=Granularity.ROOM, category="lamp", room_type="bedroom")


def _qssr(answers: list[QueryVerdict], cfg: SapNavConfig = RULES_CFG) -> QSSR:
    k = Intrinsics(width=64, height=48)
    world = WorldModel(cfg, k, 0.88, (0.5, 5.0), Pose(x=0.0, y=0.0, yaw=0.0))
    q = QSSR(cfg, world, k, 0.88, 5.0)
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


def test_re_asks_are_bounded_then_an_unsure_candidate_is_parked_not_blacklisted() -> None:
    q = _qssr([_no(0.4), _no(0.3), _no(0.45)])
    assert _ask(q).suspended
    _bump(q)
    assert _ask(q).suspended
    _bump(q)
    third = _ask(q)  # max_suspensions = 2: the third unsure "no" parks it
    assert third.ok is False and third.suspended and "parked" in third.reason
    _bump(q)
    assert q.suspended(7)  # parked: new evidence does not re-ask it
    assert q.stats["parked"] == 1


def test_without_parking_the_last_unsure_no_is_final() -> None:
    cfg = SapNavConfig.from_dict({"qssr": {"room_no_by_view": False, "park_unsure": False}})
    q = _qssr([_no(0.4), _no(0.4), _no(0.4)], cfg=cfg)
    _ask(q)
    _bump(q)
    _ask(q)
    _bump(q)
    third = _ask(q)
    assert third.ok is False and not third.suspended


def test_reconsider_releases_the_least_sure_no_first_and_each_candidate_once() -> None:
    q = _qssr([_no(0.6), _no(0.2), QueryVerdict(False, "sure", 3, confidence=0.9)])
    _ask(q, cid=1)
    _ask(q, cid=2)
    _ask(q, cid=3)  # a sure no: blacklisted by the tree, never reconsidered
    assert q.reconsider() == 2 and not q.suspended(2)
    v = _ask(q, cid=2)  # let through: verification decides
    assert v.ok is True and "reconsidered" in v.reason
    assert q.reconsider() == 1
    assert q.reconsider() is None
    assert q.stats["reconsidered"] == 2
    off = _qssr([_no(0.2)], cfg=SapNavConfig.from_dict({"qssr": {"reconsider_at_end": False}}))
    _ask(off)
    assert off.reconsider() is None


def test_the_reconsider_leaf_steps_toward_the_released_candidate_or_fails() -> None:
    from sapnav_bt.behaviours.qssr_leaves import ReconsiderSuspended
    from sapnav_bt.core import Action
    from sapnav_bt.testing import wall_observation

    world = FakeWorld(make_candidate(7), moves=[Action.MOVE_FORWARD])
    world.set_approach(7, [(1.0, 0.0)])
    qssr = FakeQSSR()
    qssr.reconsider_ids.append(7)
    with LeafHarness(
        ReconsiderSuspended(), world=world, qssr=qssr, observation=wall_observation(2.0)
    ) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert any("reconsidering candidate 7" in e for e in h.get("events") or [])
        assert h.tick() == Status.FAILURE  # none left: GiveUp is next


def test_a_room_no_whose_snapshots_never_show_the_candidate_is_unsure_and_asks_for_a_look() -> None:
    q = _qssr([_no(1.0)], cfg=CFG)  # no frame of V_k shows the candidate
    v = _ask(q)
    assert v.ok is False and v.suspended and v.confidence < CFG.qssr.reject_min_confidence
    assert "never shows the candidate" in v.reason
    assert q.needs_views(7)  # GoToCandidateRoom walks to it, a coverage snapshot follows


def test_an_untyped_room_after_the_visit_waits_for_its_snapshot_instead_of_rejecting() -> None:
    unknown = QueryVerdict(None, "room not classified yet", 3)
    q = _qssr([unknown, unknown, QueryVerdict(True, "room type 'bedroom' = 'bedroom'", 3)])
    first = _ask(q)
    assert first.ok is None and not first.suspended  # not visited yet: GoToCandidateRoom next
    q.mark_investigated(7)
    q.room_of = lambda rows, cols: 3  # type: ignore[method-assign]
    waiting = _ask(q)
    assert waiting.suspended and q.suspended(7) and "waiting for room 3" in waiting.reason
    q._release_suspensions()
    assert q.suspended(7)  # nothing new about room 3: still waiting
    _bump(q)  # room 3's first-entry snapshot
    assert not q.suspended(7)
    assert _ask(q).ok is True
    assert q.stats["awaiting_room_type"] == 1


def test_an_untyped_room_after_the_visit_is_rejected_when_waiting_is_off() -> None:
    cfg = SapNavConfig.from_dict({"qssr": {"room_no_by_view": False, "await_room_type": False}})
    q = _qssr([QueryVerdict(None, "room not classified yet", 3)], cfg=cfg)
    q.mark_investigated(7)
    v = _ask(q)
    assert v.ok is None and not v.suspended and not q.suspended(7)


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
