"""Every leaf of the spine, unit-tested with mocked observations and services (no simulator).

The services are the port-satisfying fakes of :mod:`sapnav_bt.testing`.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import py_trees
import pytest
from py_trees.common import Status

from sapnav_bt.behaviours.act import Approach, GiveUp, StepBudget
from sapnav_bt.behaviours.candidate import DetectCandidate
from sapnav_bt.behaviours.explore import Explore, InitialPanorama
from sapnav_bt.behaviours.perceive import Perceive, goal_text
from sapnav_bt.core import Action, AttributeSpec, Goal, Granularity, PlanningError, TreeError
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.mapping.frontiers import Frontier
from sapnav_bt.testing import (
    FakePerception,
    FakeQSSR,
    FakeWorld,
    LeafHarness,
    box_detection,
    make_candidate,
    make_frontier,
    tick_until,
    wall_observation,
)

GOAL = Goal(granularity=Granularity.SCENE, category="sofa")
CFG = SapNavConfig()


class ExcludeRecordingWorld(FakeWorld):
    """A FakeWorld that also records the ``exclude`` set of every ``best_frontier`` call.

    FakeWorld skips its unreachable frontiers by itself, so without this a test could not
    tell whether Explore passes ``world.unreachable_frontiers`` as ``exclude``.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.excludes: list[frozenset[int]] = []

    def best_frontier(self, previous: int | None, exclude: Iterable[int] = ()) -> Frontier | None:
        excluded = frozenset(exclude)
        self.excludes.append(excluded)
        return super().best_frontier(previous, exclude=excluded)


def _tick(h: LeafHarness) -> tuple[Status, Action | None]:
    """Tick once: the status and the action emitted (one tuple, so mypy does not narrow
    ``h.action`` across ticks)."""
    return h.tick(), h.action


def _h(leaf: Any, world: Any = None, **keys: Any) -> LeafHarness:
    base = {"observation": wall_observation(3.0), "goal": GOAL, "config": CFG, "step": 0}
    base.update(keys)
    if world is not None:
        base["world"] = world
    return LeafHarness(leaf, **base)


def test_perceive_updates_every_map_and_never_acts() -> None:
    world = FakeWorld()
    det = box_detection("sofa", (10, 10, 50, 50))
    perception = FakePerception(detections=[[det]], image_text=[0.7])
    with _h(Perceive(), world, perception=perception) as h:
        assert h.tick() == Status.SUCCESS
        assert h.action is None
    assert world.calls == ["update", "update_value", "add_detections"]
    assert world.updates == [0]
    assert world.values == [0.7]
    assert len(world.detection_calls) == 1 and world.detection_calls[0][0] is det
    assert perception.calls == ["image_text", "detect"]
    image_text, detect = perception.requests
    assert image_text.args == ("Seems like there is a sofa ahead.",)
    assert detect.args == (("sofa",),)


def test_perceive_adds_qssr_detection_queries() -> None:
    sofa = box_detection("sofa", (10, 10, 50, 50))
    door = box_detection("door", (60, 10, 120, 200))
    # with QSSR: its queries are detected too; doors feed QSSR, not the object map
    world = FakeWorld()
    perception = FakePerception(detections=[[sofa, door]])
    qssr = FakeQSSR(queries=("door",))
    with _h(Perceive(), world, perception=perception, qssr=qssr) as h:
        assert h.tick() == Status.SUCCESS and h.action is None
    detect = [r for r in perception.requests if r.query == "detect"]
    assert [r.args for r in detect] == [(("sofa", "door"),)]
    assert [[d.label for d in dets] for dets in world.detection_calls] == [["sofa"]]
    assert qssr.calls == ["update"] and qssr.updates == [(0, 2)]
    # without QSSR: only the goal category is detected
    perception = FakePerception()
    with _h(Perceive(), FakeWorld(), perception=perception) as h:
        assert h.tick() == Status.SUCCESS
    detect = [r for r in perception.requests if r.query == "detect"]
    assert [r.args for r in detect] == [(("sofa",),)]


def test_perceive_asks_the_detector_for_an_out_of_vocabulary_phrase() -> None:
    """A goal outside the vocabulary is detected by its phrase (the text prompt), and the
    detections labelled with it reach the object map."""
    goal = Goal(
        granularity=Granularity.SCENE, category="bath vanity", vocabulary_matches=("cabinet",)
    )
    det = box_detection("bath vanity", (10, 10, 50, 50))
    world = FakeWorld()
    perception = FakePerception(detections=[[det]])
    with _h(Perceive(), world, perception=perception, goal=goal) as h:
        assert h.tick() == Status.SUCCESS
    detect = [r for r in perception.requests if r.query == "detect"]
    assert [r.args for r in detect] == [(("bath vanity",),)]
    assert [[d.label for d in dets] for dets in world.detection_calls] == [["bath vanity"]]


def test_goal_text_per_granularity() -> None:
    assert goal_text(Goal(granularity=Granularity.ROOM, category="lamp", room_type="bedroom")) == (
        "lamp in the bedroom"
    )
    g = Goal(
        granularity=Granularity.INSTANCE,
        category="chair",
        attributes=(
            AttributeSpec(kind="colour", value="red"),
            AttributeSpec(kind="relation", value="bed", relation="near"),
        ),
    )
    assert goal_text(g) == "red chair near the bed"


def test_initial_panorama_turns_twelve_times_then_succeeds() -> None:
    with _h(InitialPanorama(turns=12)) as h:
        actions = []
        for i in range(12):
            h.set("observation", wall_observation(3.0, step=i))
            assert h.tick() == Status.RUNNING
            actions.append(h.action)
        assert actions == [Action.TURN_LEFT] * 12
        h.set("observation", wall_observation(3.0, step=12))
        assert h.tick() == Status.SUCCESS and h.action is None
        # the frame seen before each turn is kept (v0 of the start room)
        assert [f.step for f in h.get("panorama")][:12] == list(range(12))


def test_explore_steps_toward_frontier_and_fails_when_none() -> None:
    world = FakeWorld(frontiers=[make_frontier(3, (2.0, 1.0))], moves=[Action.MOVE_FORWARD, None])
    with _h(Explore(), world) as h:
        assert _tick(h) == (Status.RUNNING, Action.MOVE_FORWARD)
        assert h.get("frontier") == 3
        req = world.step_calls[0]
        assert req.goals == ((2.0, 1.0),) and req.goal_key == ("frontier", 3)
        # reached the frontier point without clearing it: look around, remember it
        assert _tick(h) == (Status.RUNNING, Action.TURN_LEFT)
        assert [f.id for f in world.visited_frontiers] == [3]
        world.frontier_pool.clear()
        assert h.tick() == Status.FAILURE and h.action is None
        assert h.get("frontier") is None


def test_explore_skips_unreachable_frontier() -> None:
    world = ExcludeRecordingWorld(
        frontiers=[make_frontier(1, (5.0, 0.0)), make_frontier(2, (0.0, 5.0))],
        moves=[PlanningError("walled off"), Action.TURN_RIGHT],
    )
    with _h(Explore(), world) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.TURN_RIGHT
        assert h.get("frontier") == 2
    # the world remembers the unreachable frontier, and Explore excludes what it remembers
    assert world.unreachable_frontiers == frozenset({1})
    assert "mark_frontier_unreachable" in world.calls
    assert world.excludes == [frozenset(), frozenset({1})]
    assert [r.goal_key for r in world.step_calls] == [("frontier", 1), ("frontier", 2)]
    # a fresh Explore leaf on the same world (same goal) passes the remembered set too
    world.script_moves(Action.MOVE_FORWARD)
    with _h(Explore(), world) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert h.get("frontier") == 2
    assert world.excludes[-1] == frozenset({1})


def test_explore_fails_when_every_frontier_is_unreachable() -> None:
    world = FakeWorld(
        frontiers=[make_frontier(1, (5.0, 0.0)), make_frontier(2, (0.0, 5.0))],
        moves=[PlanningError("walled off")] * 4,  # with the margin, then without it
    )
    with _h(Explore(), world) as h:
        assert h.tick() == Status.FAILURE and h.action is None
        assert h.get("frontier") is None
    assert world.unreachable_frontiers == frozenset({1, 2})
    assert world.unreachable_frontiers_tight == frozenset({1, 2})


def test_detect_candidate_picks_best_non_blacklisted_and_sticks() -> None:
    world = FakeWorld(
        make_candidate(1, "sofa", score=0.5),
        make_candidate(2, "sofa", score=0.9),
        make_candidate(3, "chair", score=0.99),
    )
    world.blacklist(2, "verification")
    with _h(DetectCandidate(), world) as h:
        assert h.tick() == Status.SUCCESS and h.get("candidate") == 1
        world.objects.add(make_candidate(4, "sofa", score=0.95))
        assert h.tick() == Status.SUCCESS and h.get("candidate") == 1  # sticky
        world.blacklist(1, "rejected")
        assert h.tick() == Status.SUCCESS and h.get("candidate") == 4
        world.blacklist(4, "rejected")
        assert h.tick() == Status.FAILURE and h.get("candidate") is None


def test_approach_moves_faces_and_stops() -> None:
    world = FakeWorld(
        make_candidate(7, "sofa", centre=(2.0, 0.0)),
        moves=[Action.MOVE_FORWARD, None, None],
        turns=[Action.TURN_LEFT, None],
    )
    with _h(Approach(key="candidate"), world, candidate=7) as h:
        assert _tick(h) == (Status.RUNNING, Action.MOVE_FORWARD)
        assert _tick(h) == (Status.RUNNING, Action.TURN_LEFT)
        assert _tick(h) == (Status.SUCCESS, Action.STOP)
        assert h.get("stop_reason") == "reached candidate 7"
    dist = CFG.mapping.approach_distance
    assert world.approach_calls[0] == (7, dist)
    req = world.step_calls[0]
    assert req.goals == ((2.0 - dist, 0.0),) and req.goal_key == ("approach", 7)
    assert [target for _, target in world.face_calls] == [(2.0, 0.0), (2.0, 0.0)]
    assert world.blacklisted == {}


def test_approach_blacklists_unreachable_candidate() -> None:
    world = FakeWorld(make_candidate(7, "sofa"), moves=[PlanningError("no")])
    with _h(Approach(), world, candidate=7) as h:
        assert h.tick() == Status.FAILURE and h.action is None
        assert "unreachable" in world.blacklisted[7]
    world = FakeWorld(make_candidate(7, "sofa"), approach=[])
    with _h(Approach(), world, candidate=7) as h:
        assert h.tick() == Status.FAILURE and h.action is None
        assert 7 in world.blacklisted
        assert world.step_calls == []
    world = FakeWorld()
    with _h(Approach(), world, candidate=None) as h:
        assert h.tick() == Status.FAILURE and h.action is None
    with _h(Approach(), world, candidate=9) as h:  # gone from the object map
        assert h.tick() == Status.FAILURE and h.action is None
    assert world.blacklisted == {} and world.step_calls == []


def test_step_budget_and_give_up() -> None:
    with _h(StepBudget(), step=10) as h:
        assert h.tick() == Status.FAILURE and h.action is None
        h.set("step", CFG.agent.max_steps - 1)
        assert h.tick() == Status.SUCCESS and h.action == Action.STOP
        assert h.get("stop_reason") == "step budget"
    with _h(GiveUp()) as h:
        assert h.tick() == Status.SUCCESS and h.action == Action.STOP


def test_two_actions_in_one_tick_is_an_error() -> None:
    seq = py_trees.composites.Parallel(
        name="both",
        policy=py_trees.common.ParallelPolicy.SuccessOnAll(),
        children=[GiveUp(name="a"), GiveUp(name="b")],
    )
    with _h(seq) as h, pytest.raises(TreeError, match="exactly one action per tick"):
        h.tick()


def test_undeclared_access_fails_loudly() -> None:
    class Sneaky(GiveUp):
        WRITES = ("stop_reason", "goal")  # type: ignore[assignment]

    with pytest.raises(TreeError, match="may not write blackboard key 'goal'"):
        _h(Sneaky())

    class Peeker(GiveUp):
        def update(self) -> Status:
            self.bb.get("world")
            return Status.SUCCESS

    with _h(Peeker()) as h, pytest.raises(TreeError, match="did not declare a read"):
        h.tick()


def test_wrong_type_write_fails() -> None:
    class BadWriter(GiveUp):
        def update(self) -> Status:
            self.bb.set("stop_reason", 42)
            return Status.SUCCESS

    with _h(BadWriter()) as h, pytest.raises(TreeError, match="expects str"):
        h.tick()


def test_namespaces_are_isolated() -> None:
    with _h(GiveUp()) as a, _h(GiveUp()) as b:
        a.tick()
        assert a.get("stop_reason") is not None
        assert b.get("stop_reason") is None


def test_tick_until() -> None:
    with _h(InitialPanorama(turns=3)) as h:
        assert tick_until(h, Status.SUCCESS, max_ticks=10) == 4
    with _h(InitialPanorama(turns=50)) as h, pytest.raises(TreeError):
        tick_until(h, Status.SUCCESS, max_ticks=5)
