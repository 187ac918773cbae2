"""QSSR and AVV leaves, unit-tested with mocked observations and the fakes of sapnav_bt.testing."""

from __future__ import annotations

from typing import Any

import py_trees
import pytest
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from sapnav_bt.avv.service import VerificationView
from sapnav_bt.behaviours.avv_leaves import (
    AcceptCandidate,
    Blacklist,
    GoToAccepted,
    Reposition,
    RepositionAttempts,
    SufficiencyCheck,
    UseBestView,
    UseCurrentView,
    Verify,
)
from sapnav_bt.behaviours.qssr_leaves import GoToCandidateRoom, RoomSnapshot, SpatialQuery
from sapnav_bt.core import Action, AttributeSpec, Goal, Granularity, ModelServerError, PlanningError
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.errors import PerceptionError
from sapnav_bt.core.types import Anchor, Relation
from sapnav_bt.qssr.query import QueryVerdict
from sapnav_bt.testing import (
    FakeAVV,
    FakePerception,
    FakeQSSR,
    FakeWorld,
    LeafHarness,
    VerifyAnswer,
    make_candidate,
    make_view,
    wall_observation,
)
from sapnav_bt.trees.builders import build_tree

CFG = SapNavConfig()
SCENE_GOAL = Goal(granularity=Granularity.SCENE, category="lamp")
ROOM_GOAL = Goal(granularity=Granularity.ROOM, category="lamp", room_type="bedroom")
RED_GOAL = Goal(
    granularity=Granularity.INSTANCE,
    category="lamp",
    attributes=(AttributeSpec(kind="colour", value="red"),),
)


def _h(node: Behaviour, **keys: Any) -> LeafHarness:
    base: dict[str, Any] = {
        "observation": wall_observation(3.0),
        "goal": SCENE_GOAL,
        "config": CFG,
        "step": 0,
    }
    base.update(keys)
    return LeafHarness(node, **base)


def _tick(h: LeafHarness) -> tuple[Status, Action | None]:
    """Tick once: the status and the action emitted."""
    return h.tick(), h.action


def _events(h: LeafHarness) -> list[str]:
    return list(h.get("events") or [])


def _retry(attempts: int = 3) -> RepositionAttempts:
    """The ``RepositionAttempts`` node of sapnav.yaml's ``sufficient`` subtree."""
    child = py_trees.composites.Sequence(
        name="Reposition → SufficiencyCheck",
        memory=True,
        children=[Reposition(), SufficiencyCheck(name="SufficiencyCheck at v*")],
    )
    return RepositionAttempts(child, attempts=attempts)


# -- SufficiencyCheck -------------------------------------------------------------------


@pytest.mark.parametrize(("score", "status"), [(7, Status.SUCCESS), (6, Status.FAILURE)])
def test_sufficiency_check_succeeds_from_tau(score: int, status: Status) -> None:
    avv, p = FakeAVV(tau=7), FakePerception(sufficiency=[score])
    obs = wall_observation(2.0, step=3)
    world = FakeWorld(make_candidate(1))
    with _h(SufficiencyCheck(), world=world, avv=avv, perception=p, candidate=1) as h:
        h.set("observation", obs)
        assert h.tick() == status and h.action is None
        assert p.calls == ["sufficiency"] and avv.scored(1) == [score]
        view = h.get("verify_with")
        if status == Status.SUCCESS:
            assert isinstance(view, VerificationView)
            assert view.score == score and view.observation is obs
        else:
            assert view is None


def test_sufficiency_check_not_in_view_fails_without_a_model_call() -> None:
    avv, p = FakeAVV(visible=False), FakePerception(sufficiency=[10])
    with _h(
        SufficiencyCheck(), world=FakeWorld(make_candidate(1)), avv=avv, perception=p, candidate=1
    ) as h:
        assert h.tick() == Status.FAILURE
        assert p.calls == [] and h.get("verify_with") is None
        assert h.behaviour.feedback_message == "candidate not in view"


def test_sufficiency_check_counts_an_unanswerable_call_as_two() -> None:
    avv, p = FakeAVV(), FakePerception()
    p.fail("sufficiency", ModelServerError("server down"))
    with _h(
        SufficiencyCheck(), world=FakeWorld(make_candidate(1)), avv=avv, perception=p, candidate=1
    ) as h:
        assert h.tick() == Status.FAILURE and h.get("verify_with") is None
        assert avv.scored(1) == [2] and p.calls == ["sufficiency"]
        assert any("sufficiency could not be answered (server down)" in e for e in _events(h))


def test_sufficiency_check_without_a_candidate_fails_without_evaluating() -> None:
    avv = FakeAVV()
    world = FakeWorld(make_candidate(1))
    for cid in (None, 9):
        with _h(SufficiencyCheck(), world=world, avv=avv, perception=FakePerception()) as h:
            h.set("candidate", cid)
            assert h.tick() == Status.FAILURE
    assert avv.calls == []


# -- Reposition -----------------------------------------------------------------------


def test_reposition_moves_while_running_and_succeeds_without_an_action_on_arrival() -> None:
    avv = FakeAVV(route=(Action.MOVE_FORWARD, Action.TURN_LEFT))
    with _h(Reposition(), world=FakeWorld(make_candidate(1)), avv=avv, candidate=1) as h:
        assert _tick(h) == (Status.RUNNING, Action.MOVE_FORWARD)
        assert avv.attempts(1) == 1 and avv.repositioning(1)
        assert any("reposition 1 to (" in e for e in _events(h))
        assert _tick(h) == (Status.RUNNING, Action.TURN_LEFT)
        assert _tick(h) == (Status.SUCCESS, None)
        assert avv.attempts(1) == 1 and not avv.repositioning(1)
        assert avv.calls.count("begin_reposition") == 1


def test_reposition_fails_when_no_viewpoint_is_valid() -> None:
    avv = FakeAVV(viewpoints=[])
    with _h(Reposition(), world=FakeWorld(make_candidate(1)), avv=avv, candidate=1) as h:
        assert _tick(h) == (Status.FAILURE, None)
        assert avv.attempts(1) == 0 and h.behaviour.feedback_message == "no valid viewpoint"


def test_reposition_resumes_a_reposition_under_way() -> None:
    cand = make_candidate(1)
    avv = FakeAVV(routes=[[Action.MOVE_FORWARD, Action.TURN_RIGHT]])
    avv.begin_reposition(1, cand, wall_observation(2.0).pose)
    assert avv.reposition_step(1, cand, wall_observation(2.0).pose) == Action.MOVE_FORWARD
    with _h(Reposition(), world=FakeWorld(cand), avv=avv, candidate=1) as h:  # pre-empted
        assert _tick(h) == (Status.RUNNING, Action.TURN_RIGHT)
        assert avv.attempts(1) == 1 and avv.calls.count("begin_reposition") == 1


# -- RepositionAttempts -------------------------------------------------------------------


def test_reposition_attempts_is_the_visible_retry_node() -> None:
    assert _retry().name == "Retry ×3" and _retry(2).name == "Retry ×2"
    with pytest.raises(ValueError, match="attempts"):
        _retry(0)


def test_reposition_attempts_three_attempts_then_failure() -> None:
    avv = FakeAVV(scores=[3, 4, 5])
    world = FakeWorld(make_candidate(1))
    with _h(_retry(), world=world, avv=avv, perception=FakePerception(), candidate=1) as h:
        ticks = []
        for step in range(1, 5):
            h.set("observation", wall_observation(2.0, step=step))
            ticks.append((h.tick(), h.action, avv.attempts(1), avv.scored(1)))
        assert ticks == [
            (Status.RUNNING, Action.MOVE_FORWARD, 1, []),
            (Status.RUNNING, Action.MOVE_FORWARD, 2, [3]),
            (Status.RUNNING, Action.MOVE_FORWARD, 3, [3, 4]),
            (Status.FAILURE, None, 3, [3, 4, 5]),
        ]
        assert h.get("verify_with") is None
        calls = len(avv.calls)
        assert _tick(h) == (Status.FAILURE, None)  # attempts spent: no child tick
        assert len(avv.calls) == calls
        assert h.behaviour.feedback_message == "3/3 attempts spent"


def test_reposition_attempts_retries_in_the_tick_the_view_was_scored() -> None:
    avv = FakeAVV(scores=[4], routes=[[Action.MOVE_FORWARD], [Action.TURN_LEFT]])
    world = FakeWorld(make_candidate(1))
    with _h(_retry(), world=world, avv=avv, perception=FakePerception(), candidate=1) as h:
        assert _tick(h) == (Status.RUNNING, Action.MOVE_FORWARD)
        # one tick: arrive at v*₁, score it (s = 4 < τ), start attempt 2 and take its first step
        assert _tick(h) == (Status.RUNNING, Action.TURN_LEFT)
        assert avv.scored(1) == [4] and avv.attempts(1) == 2


def test_reposition_attempts_succeeds_when_a_view_reaches_tau() -> None:
    avv = FakeAVV(scores=[9])
    world = FakeWorld(make_candidate(1))
    with _h(_retry(), world=world, avv=avv, perception=FakePerception(), candidate=1) as h:
        assert h.tick() == Status.RUNNING
        assert _tick(h) == (Status.SUCCESS, None)
        assert avv.attempts(1) == 1 and h.get("verify_with").score == 9


def test_reposition_attempts_ends_when_the_child_fails_without_repositioning() -> None:
    avv = FakeAVV(viewpoints=[])
    world = FakeWorld(make_candidate(1))
    with _h(_retry(), world=world, avv=avv, perception=FakePerception(), candidate=1) as h:
        assert _tick(h) == (Status.FAILURE, None)
        assert avv.calls == ["begin_reposition"]  # tried once, not five times
        assert h.behaviour.feedback_message == "no reposition possible"


def test_reposition_attempts_counts_attempts_made_before_it_resumed() -> None:
    cand = make_candidate(1)
    avv = FakeAVV(scores=[3], route=())
    for _ in range(2):  # two attempts made before a higher-priority branch took over
        avv.begin_reposition(1, cand, wall_observation(2.0).pose)
        avv.reposition_step(1, cand, wall_observation(2.0).pose)
    with _h(
        _retry(), world=FakeWorld(cand), avv=avv, perception=FakePerception(), candidate=1
    ) as h:
        assert h.tick() == Status.FAILURE  # attempt 3 (arrives at once), s = 3, spent
        assert avv.attempts(1) == 3 and avv.scored(1) == [3]


# -- UseBestView / UseCurrentView -------------------------------------------------------


def test_use_best_view_takes_the_best_s_view() -> None:
    cand = make_candidate(1)
    avv = FakeAVV(scores=[4, 6, 5])
    frames = [wall_observation(2.0, step=i) for i in range(3)]
    for obs in frames:
        avv.evaluate(1, cand, obs, FakePerception())
    with _h(UseBestView(), world=FakeWorld(cand), avv=avv, candidate=1) as h:
        assert h.tick() == Status.SUCCESS
        view = h.get("verify_with")
        assert view.score == 6 and view.observation is frames[1]


def test_use_best_view_falls_back_to_the_stored_view_or_fails() -> None:
    stored = make_view(wall_observation(2.0, step=9))
    with _h(
        UseBestView(),
        world=FakeWorld(make_candidate(1, best_view=stored)),
        avv=FakeAVV(),
        candidate=1,
    ) as h:
        assert h.tick() == Status.SUCCESS
        assert h.get("verify_with").observation is stored.observation
    with _h(UseBestView(), world=FakeWorld(make_candidate(1)), avv=FakeAVV(), candidate=1) as h:
        assert h.tick() == Status.FAILURE and h.get("verify_with") is None


def test_use_current_view_prefers_the_current_frame() -> None:
    stored = make_view(wall_observation(2.0, step=1))
    cand = make_candidate(1, best_view=stored)
    now = wall_observation(2.0, step=5)
    with _h(UseCurrentView(), world=FakeWorld(cand), avv=FakeAVV(), candidate=1) as h:
        h.set("observation", now)
        assert h.tick() == Status.SUCCESS and h.get("verify_with").observation is now
    with _h(UseCurrentView(), world=FakeWorld(cand), avv=FakeAVV(visible=False), candidate=1) as h:
        assert h.tick() == Status.SUCCESS
        assert h.get("verify_with").observation is stored.observation
    world = FakeWorld(make_candidate(1))
    with _h(UseCurrentView(), world=world, avv=FakeAVV(visible=False), candidate=1) as h:
        assert h.tick() == Status.FAILURE and h.get("verify_with") is None


# -- Verify -----------------------------------------------------------------------------


def _verify(perception: FakePerception, goal: Goal = SCENE_GOAL, **keys: Any) -> LeafHarness:
    world = keys.pop("world", FakeWorld(make_candidate(1)))
    avv = keys.pop("avv", FakeAVV())
    return _h(Verify(), world=world, avv=avv, perception=perception, goal=goal, candidate=1, **keys)


def test_verify_accepts_with_the_view_it_was_given() -> None:
    p = FakePerception(verifications=[True])
    view = make_view(wall_observation(2.0, step=7), score=8)
    avv = FakeAVV()
    with _verify(p, avv=avv, verify_with=view) as h:
        assert h.tick() == Status.SUCCESS and h.get("accepted") == 1
        assert h.get("rejection") is None and avv.verdicts[1] == (True, "")
        (req,) = p.requests
        assert req.views == (view.observation,) and req.args == (view.detection, "lamp", ())


def test_verify_without_a_given_view_uses_the_current_one() -> None:
    p = FakePerception(verifications=[True])
    now = wall_observation(2.0, step=4)
    with _verify(p) as h:
        h.set("observation", now)
        assert h.tick() == Status.SUCCESS
        assert p.requests[0].views == (now,)


def test_verify_rejects_the_category_without_blacklisting() -> None:
    world = FakeWorld(make_candidate(1))
    avv = FakeAVV()
    with _verify(FakePerception(verifications=[False]), world=world, avv=avv) as h:
        assert h.tick() == Status.FAILURE and h.get("accepted") is None
        assert h.get("rejection") == "verification: not a lamp"
        assert world.blacklist_calls == [] and h.get("candidate") == 1  # Blacklist's job
        assert avv.verdicts[1] == (False, "not a lamp")


def test_verify_rejects_a_failed_attribute() -> None:
    p = FakePerception(verifications=[VerifyAnswer(failed=("red",))])
    with _verify(p, goal=RED_GOAL) as h:
        assert h.tick() == Status.FAILURE
        assert h.get("rejection") == "verification: not red"
        assert p.requests[0].args[1:] == (RED_GOAL.category, RED_GOAL.attributes)


def test_verify_passes_the_goal_relations() -> None:
    on = Relation(relation="on", anchors=(Anchor(category="nightstand"),))
    goal = Goal(
        granularity=Granularity.INSTANCE,
        category="lamp",
        attributes=(AttributeSpec(kind="relation", value="nightstand", relation="on"),),
        relations=(on,),
    )
    p = FakePerception(verifications=[True])
    with _verify(p, goal=goal) as h:
        assert h.tick() == Status.SUCCESS
    assert p.requests[0].args[1:] == ("lamp", goal.attributes, (on,))


def test_verify_rejects_on_a_model_error() -> None:
    p = FakePerception()
    p.fail("verify", ModelServerError("unreachable"))
    avv = FakeAVV()
    with _verify(p, avv=avv) as h:
        assert h.tick() == Status.FAILURE and h.get("accepted") is None
        assert h.get("rejection") == "verification: model error: unreachable"
        assert avv.verdicts[1] == (False, "model error: unreachable")


def test_verify_fails_without_any_view() -> None:
    p = FakePerception(verifications=[True])
    with _verify(p, avv=FakeAVV(visible=False)) as h:
        assert h.tick() == Status.FAILURE and p.calls == []
        assert h.get("rejection") is None


# -- Blacklist / AcceptCandidate ----------------------------------------------------------


def test_blacklist_records_the_rejection_clears_it_and_fails() -> None:
    world = FakeWorld(make_candidate(1))
    with _h(Blacklist(), world=world, candidate=1, rejection="spatial: not in a bedroom") as h:
        assert _tick(h) == (Status.FAILURE, None)
        assert world.blacklist_calls == [(1, "spatial: not in a bedroom")]
        assert h.get("candidate") is None and h.get("rejection") is None
        assert "Blacklist: candidate 1 rejected: spatial: not in a bedroom" in _events(h)


def test_blacklist_without_a_rejection_does_nothing() -> None:
    world = FakeWorld(make_candidate(1))
    with _h(Blacklist(), world=world, candidate=1) as h:
        assert h.tick() == Status.FAILURE
        assert world.blacklist_calls == [] and h.get("candidate") == 1


def test_accept_candidate() -> None:
    with _h(AcceptCandidate(), candidate=5) as h:
        assert h.tick() == Status.SUCCESS and h.get("accepted") == 5
    with _h(AcceptCandidate()) as h:
        assert h.tick() == Status.FAILURE and h.get("accepted") is None


# -- GoToAccepted -----------------------------------------------------------------------


def test_go_to_accepted_approaches_faces_and_stops() -> None:
    world = FakeWorld(make_candidate(1), moves=[Action.MOVE_FORWARD], turns=[Action.TURN_LEFT])
    with _h(GoToAccepted(), world=world, accepted=1) as h:
        assert _tick(h) == (Status.RUNNING, Action.MOVE_FORWARD)
        assert world.step_calls[0].goal_key == ("approach", 1)
        assert world.approach_calls[0] == (1, CFG.mapping.approach_distance)
        assert _tick(h) == (Status.RUNNING, Action.TURN_LEFT)
        assert _tick(h) == (Status.SUCCESS, Action.STOP)
        assert h.get("stop_reason") == "reached candidate 1" and h.get("accepted") == 1


def test_go_to_accepted_drops_an_unreachable_target() -> None:
    world = FakeWorld(make_candidate(1), moves=[PlanningError("no path")])
    with _h(GoToAccepted(), world=world, accepted=1) as h:
        assert _tick(h) == (Status.FAILURE, None)
        assert h.get("accepted") is None and world.blacklisted == {1: "unreachable: no path"}
    world = FakeWorld(make_candidate(1))
    world.set_approach(1, [])
    with _h(GoToAccepted(), world=world, accepted=1) as h:
        assert h.tick() == Status.FAILURE and h.get("accepted") is None
        assert world.blacklisted == {1: "no navigable point near it"}


def test_go_to_accepted_without_a_target_fails() -> None:
    world = FakeWorld(make_candidate(1))
    with _h(GoToAccepted(), world=world) as h:
        assert _tick(h) == (Status.FAILURE, None) and world.calls == []


# -- SpatialQuery -----------------------------------------------------------------------


def _query(qssr: FakeQSSR, goal: Goal = ROOM_GOAL, **keys: Any) -> LeafHarness:
    world = keys.pop("world", FakeWorld(make_candidate(1)))
    return _h(
        SpatialQuery(),
        world=world,
        qssr=qssr,
        perception=FakePerception(),
        goal=goal,
        candidate=1,
        **keys,
    )


@pytest.mark.parametrize("goal", [SCENE_GOAL, RED_GOAL], ids=["scene", "instance"])
def test_spatial_query_passes_without_a_query_where_there_is_no_constraint(goal: Goal) -> None:
    qssr = FakeQSSR()
    with _query(qssr, goal=goal) as h:
        assert h.tick() == Status.SUCCESS and qssr.checks == []


def test_spatial_query_yes_passes_and_clears_the_pending_query() -> None:
    qssr = FakeQSSR([True])
    with _query(qssr, pending_query=1) as h:
        assert h.tick() == Status.SUCCESS and qssr.checks == [1]
        assert h.get("pending_query") is None and h.get("rejection") is None


def test_spatial_query_no_writes_a_rejection() -> None:
    world = FakeWorld(make_candidate(1))
    with _query(FakeQSSR([False]), world=world) as h:
        assert h.tick() == Status.FAILURE
        assert h.get("rejection") == "spatial: not in a bedroom"
        assert h.get("pending_query") is None and world.blacklist_calls == []


def test_spatial_query_unknown_defers_then_rejects_after_investigation() -> None:
    qssr = FakeQSSR([None, None])
    with _query(qssr) as h:
        assert h.tick() == Status.FAILURE
        assert h.get("pending_query") == 1 and h.get("rejection") is None
        qssr.mark_investigated(1)  # GoToCandidateRoom went there; still unknown
        assert h.tick() == Status.FAILURE
        assert h.get("pending_query") is None
        assert h.get("rejection") == "spatial: the room of candidate 1 is not known"


def test_spatial_query_rejects_on_a_model_error() -> None:
    with _query(FakeQSSR([PerceptionError("vlm down")]), pending_query=1) as h:
        assert h.tick() == Status.FAILURE
        assert h.get("rejection") == "spatial: model error: vlm down"
        assert h.get("pending_query") is None


def test_spatial_query_passes_the_candidates_footprint() -> None:
    qssr = FakeQSSR([QueryVerdict(True, "in a bedroom", 3)])
    cand = make_candidate(1, cell=(7, 8))
    with _query(qssr, world=FakeWorld(cand)) as h:
        assert h.tick() == Status.SUCCESS and h.behaviour.feedback_message == "in a bedroom"
    with _query(FakeQSSR(), world=FakeWorld()) as h:  # the candidate is gone
        assert h.tick() == Status.FAILURE


# -- GoToCandidateRoom ------------------------------------------------------------------


def test_go_to_candidate_room_walks_then_marks_investigated() -> None:
    world = FakeWorld(make_candidate(1), moves=[Action.MOVE_FORWARD, None])
    qssr = FakeQSSR()
    with _h(GoToCandidateRoom(), world=world, qssr=qssr, pending_query=1) as h:
        assert _tick(h) == (Status.RUNNING, Action.MOVE_FORWARD)
        req = world.step_calls[0]
        assert req.goal_key == ("investigate", 1) and req.tolerance == 0.2
        assert world.approach_calls == [(1, 1.5)] and not qssr.investigated(1)
        assert h.get("pending_query") == 1
        assert _tick(h) == (Status.FAILURE, None)
        assert qssr.investigated(1) and h.get("pending_query") is None


def test_go_to_candidate_room_gives_up_on_an_unplannable_walk() -> None:
    world = FakeWorld(make_candidate(1), moves=[PlanningError("blocked")])
    qssr = FakeQSSR()
    with _h(GoToCandidateRoom(), world=world, qssr=qssr, pending_query=1) as h:
        assert _tick(h) == (Status.FAILURE, None)
        assert qssr.investigated(1) and h.get("pending_query") is None


def test_go_to_candidate_room_ignores_no_pending_or_a_blacklisted_candidate() -> None:
    world = FakeWorld(make_candidate(1), moves=[Action.MOVE_FORWARD])
    qssr = FakeQSSR()
    with _h(GoToCandidateRoom(), world=world, qssr=qssr) as h:
        assert h.tick() == Status.FAILURE
    world.blacklist(1, "verification: not a lamp")
    with _h(GoToCandidateRoom(), world=world, qssr=qssr, pending_query=1) as h:
        assert _tick(h) == (Status.FAILURE, None)
    assert world.step_calls == [] and not qssr.investigated(1)


# -- RoomSnapshot -----------------------------------------------------------------------


def test_room_snapshot_emits_the_turns_qssr_schedules() -> None:
    qssr = FakeQSSR()
    qssr.schedule_snapshot(4, [Action.TURN_LEFT, Action.TURN_RIGHT])
    frames = [wall_observation(2.0, step=i) for i in range(3)]
    with _h(RoomSnapshot(), qssr=qssr, perception=FakePerception(), panorama=frames) as h:
        assert _tick(h) == (Status.RUNNING, Action.TURN_LEFT)
        assert _tick(h) == (Status.RUNNING, Action.TURN_RIGHT)
        assert _tick(h) == (Status.FAILURE, None)  # classified: no step taken
        assert _events(h) == [
            "RoomSnapshot: room 4: entry snapshot",
            "RoomSnapshot: room 4 classified",
        ]
        assert [n for _, n in qssr.snapshot_calls] == [3, 3, 3]


def test_room_snapshot_fails_when_nothing_is_due() -> None:
    qssr = FakeQSSR()
    with _h(RoomSnapshot(), qssr=qssr, perception=FakePerception()) as h:
        assert _tick(h) == (Status.FAILURE, None)
        assert qssr.snapshot_calls == [(0, 0)]


# -- the sufficient / decide subtrees of sapnav.yaml -----------------------------------


class _Fallthrough(py_trees.behaviour.Behaviour):
    """Stands for the branches after CheckCandidate in Act: records that it was reached."""

    def __init__(self) -> None:
        super().__init__(name="Fallthrough")
        self.reached = 0

    def update(self) -> Status:
        self.reached += 1
        return Status.SUCCESS


def _check_candidate() -> tuple[Behaviour, _Fallthrough]:
    """``Act[CheckCandidate, Fallthrough]`` with sapnav.yaml's CheckCandidate at scene level."""
    root = build_tree("sapnav", "scene")
    check = next(n for n in root.iterate() if n.name == "CheckCandidate")
    names = [c.name for c in check.children]
    assert names == ["DetectCandidate", "Sufficient?", "Decide"]
    suff = check.children[1]
    assert [c.name for c in suff.children] == ["SufficiencyCheck", "Retry ×3", "UseBestView"]
    assert [c.name for c in check.children[2].children] == ["Accept", "Blacklist"]
    parent = check.parent
    assert isinstance(parent, py_trees.composites.Composite)
    parent.remove_child(check)
    tail = _Fallthrough()
    act = py_trees.composites.Selector(name="Act", memory=False, children=[check, tail])
    return act, tail


def _tree_harness(world: FakeWorld, avv: FakeAVV, p: FakePerception) -> LeafHarness:
    act, _ = _check_candidate()
    return _h(act, world=world, avv=avv, perception=p)


def test_tree_accepts_a_sufficient_view_and_approaches_in_one_tick() -> None:
    world = FakeWorld(make_candidate(1), moves=[Action.MOVE_FORWARD])
    p = FakePerception(sufficiency=[8], verifications=[True])
    with _tree_harness(world, FakeAVV(), p) as h:
        assert _tick(h) == (Status.RUNNING, Action.MOVE_FORWARD)
        assert h.get("accepted") == 1 and p.calls == ["sufficiency", "verify"]


def test_tree_rejects_a_sufficient_view_and_blacklists_in_the_same_tick() -> None:
    world = FakeWorld(make_candidate(1))
    p = FakePerception(sufficiency=[8], verifications=[False])
    act, tail = _check_candidate()
    with _h(act, world=world, avv=FakeAVV(), perception=p) as h:
        assert h.tick() == Status.SUCCESS and tail.reached == 1  # Act fell through
        assert world.blacklisted == {1: "verification: not a lamp"}
        assert h.get("candidate") is None and h.get("rejection") is None
        assert h.action is None and h.get("accepted") is None


def test_tree_full_reject_path_after_three_repositions() -> None:
    world = FakeWorld(make_candidate(1))
    avv = FakeAVV()
    p = FakePerception(sufficiency=[4, 6, 3, 5], verifications=[False])
    act, tail = _check_candidate()
    with _h(act, world=world, avv=avv, perception=p) as h:
        frames = [wall_observation(2.0, step=i) for i in range(4)]
        for i, obs in enumerate(frames[:3]):
            h.set("observation", obs)
            assert _tick(h) == (Status.RUNNING, Action.MOVE_FORWARD)
            assert avv.attempts(1) == i + 1 and world.blacklisted == {}
        h.set("observation", frames[3])
        assert _tick(h) == (Status.SUCCESS, None) and tail.reached == 1
        # the fourth tick: score v*₃, attempts spent, best-s view, reject, blacklist
        assert p.calls == ["sufficiency"] * 4 + ["verify"]
        assert avv.scored(1) == [4, 6, 3, 5]
        assert p.requests[-1].views == (frames[1],)  # verified with the best-s (6) view
        assert world.blacklisted == {1: "verification: not a lamp"}
        assert h.get("candidate") is None and h.get("rejection") is None
