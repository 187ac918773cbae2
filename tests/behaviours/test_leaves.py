"""Every leaf of the spine, unit-tested with mocked observations and services (no simulator)."""

from __future__ import annotations

from dataclasses import dataclass, field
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
from sapnav_bt.testing import LeafHarness, box_detection, tick_until, wall_observation

GOAL = Goal(granularity=Granularity.SCENE, category="sofa")
CFG = SapNavConfig()


@dataclass
class Cand:
    id: int
    label: str = "sofa"
    max_score: float = 0.8
    n_detections: int = 2
    centre: tuple[float, float] = (2.0, 0.0)


@dataclass
class Frontier:
    id: int
    waypoint: tuple[float, float]


@dataclass
class FakeObjects:
    items: dict[int, Cand] = field(default_factory=dict)

    def candidates(self, label: str | None = None) -> list[Cand]:
        return [c for c in self.items.values() if label is None or c.label == label]

    def get(self, cid: int) -> Cand | None:
        return self.items.get(cid)


@dataclass
class FakeWorld:
    objects: FakeObjects = field(default_factory=FakeObjects)
    frontiers: list[Frontier] = field(default_factory=list)
    plan_actions: list[Action | Exception | None] = field(default_factory=list)
    face_actions: list[Action | None] = field(default_factory=list)
    approach: list[tuple[float, float]] = field(default_factory=lambda: [(1.2, 0.0)])
    blacklisted: dict[int, str] = field(default_factory=dict)
    visited: list[int] = field(default_factory=list)
    calls: list[str] = field(default_factory=list)

    def update(self, obs: Any) -> None:
        self.calls.append("update")

    def update_value(self, score: float, obs: Any) -> None:
        self.calls.append(f"value:{score}")

    def add_detections(self, dets: Any, obs: Any) -> list[int]:
        self.calls.append(f"detections:{len(dets)}")
        return []

    def best_frontier(self, previous: int | None, exclude: Any = ()) -> Frontier | None:
        pool = [f for f in self.frontiers if f.id not in set(exclude)]
        return pool[0] if pool else None

    def step_toward(
        self, pose: Any, goals: Any, tolerance: float = 0.25, goal_key: Any = None
    ) -> Action | None:
        nxt = self.plan_actions.pop(0) if self.plan_actions else None
        if isinstance(nxt, Exception):
            raise nxt
        return nxt

    def mark_frontier_visited(self, f: Frontier) -> None:
        self.visited.append(f.id)

    def is_blacklisted(self, cid: int) -> bool:
        return cid in self.blacklisted

    def blacklist(self, cid: int, reason: str) -> None:
        self.blacklisted[cid] = reason

    def approach_points(self, cand: Any, distance: float) -> list[tuple[float, float]]:
        return self.approach

    def face(self, pose: Any, target: Any) -> Action | None:
        return self.face_actions.pop(0) if self.face_actions else None


class FakePerception:
    def __init__(self, detections: list[Any] | None = None, score: float = 0.4) -> None:
        self.detections = detections or []
        self.score = score
        self.prompts: list[str] = []
        self.queries: list[tuple[str, ...]] = []

    def score_image_text(self, obs: Any, text: str) -> float:
        self.prompts.append(text)
        return self.score

    def detect(self, obs: Any, queries: Any) -> list[Any]:
        self.queries.append(tuple(queries))
        return self.detections


def _h(leaf: Any, world: Any = None, **keys: Any) -> LeafHarness:
    base = {"observation": wall_observation(3.0), "goal": GOAL, "config": CFG, "step": 0}
    base.update(keys)
    if world is not None:
        base["world"] = world
    return LeafHarness(leaf, **base)


def test_perceive_updates_every_map_and_never_acts() -> None:
    world = FakeWorld()
    perception = FakePerception([box_detection("sofa", (10, 10, 50, 50))], score=0.7)
    with _h(Perceive(), world, perception=perception) as h:
        assert h.tick() == Status.SUCCESS
        assert h.action is None
        assert world.calls == ["update", "value:0.7", "detections:1"]
        assert perception.prompts == ["Seems like there is a sofa ahead."]
        assert perception.queries == [("sofa",)]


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
    with _h(InitialPanorama(turns=12), FakeWorld()) as h:
        actions = []
        for _ in range(12):
            assert h.tick() == Status.RUNNING
            actions.append(h.action)
        assert actions == [Action.TURN_LEFT] * 12
        assert h.tick() == Status.SUCCESS and h.action is None


def test_explore_steps_toward_frontier_and_fails_when_none() -> None:
    world = FakeWorld(frontiers=[Frontier(3, (2.0, 1.0))], plan_actions=[Action.MOVE_FORWARD, None])
    with _h(Explore(), world) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert h.get("frontier") == 3
        # reached the frontier point without clearing it: look around, remember it
        assert h.tick() == Status.RUNNING and h.action == Action.TURN_LEFT
        assert world.visited == [3]
        world.frontiers.clear()
        assert h.tick() == Status.FAILURE and h.action is None


def test_explore_skips_unreachable_frontier() -> None:
    world = FakeWorld(
        frontiers=[Frontier(1, (5.0, 0.0)), Frontier(2, (0.0, 5.0))],
        plan_actions=[PlanningError("walled off"), Action.TURN_RIGHT],
    )
    with _h(Explore(), world) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.TURN_RIGHT
        assert h.get("frontier") == 2


def test_detect_candidate_picks_best_non_blacklisted_and_sticks() -> None:
    objs = FakeObjects(
        {
            1: Cand(1, max_score=0.5),
            2: Cand(2, max_score=0.9),
            3: Cand(3, label="chair", max_score=0.99),
        }
    )
    world = FakeWorld(objects=objs, blacklisted={2: "verification"})
    with _h(DetectCandidate(), world) as h:
        assert h.tick() == Status.SUCCESS and h.get("candidate") == 1
        objs.items[4] = Cand(4, max_score=0.95)
        assert h.tick() == Status.SUCCESS and h.get("candidate") == 1  # sticky
        world.blacklisted[1] = "rejected"
        assert h.tick() == Status.SUCCESS and h.get("candidate") == 4
        world.blacklisted[4] = "rejected"
        assert h.tick() == Status.FAILURE and h.get("candidate") is None


def test_approach_moves_faces_and_stops() -> None:
    world = FakeWorld(
        objects=FakeObjects({7: Cand(7)}),
        plan_actions=[Action.MOVE_FORWARD, None, None],
        face_actions=[Action.TURN_LEFT, None],
    )
    with _h(Approach(key="candidate"), world, candidate=7) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert h.tick() == Status.RUNNING and h.action == Action.TURN_LEFT
        assert h.tick() == Status.SUCCESS and h.action == Action.STOP
        assert h.get("stop_reason") == "reached candidate 7"


def test_approach_blacklists_unreachable_candidate() -> None:
    world = FakeWorld(objects=FakeObjects({7: Cand(7)}), plan_actions=[PlanningError("no")])
    with _h(Approach(), world, candidate=7) as h:
        assert h.tick() == Status.FAILURE and h.action is None
        assert "unreachable" in world.blacklisted[7]
    world = FakeWorld(objects=FakeObjects({7: Cand(7)}), approach=[])
    with _h(Approach(), world, candidate=7) as h:
        assert h.tick() == Status.FAILURE and 7 in world.blacklisted
    with _h(Approach(), FakeWorld(), candidate=None) as h:
        assert h.tick() == Status.FAILURE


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
        WRITES = ("stop_reason", "goal")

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
    with _h(InitialPanorama(turns=3), FakeWorld()) as h:
        assert tick_until(h, Status.SUCCESS, max_ticks=10) == 4
        with pytest.raises(TreeError):
            tick_until(_h(InitialPanorama(turns=50), FakeWorld()), Status.SUCCESS, max_ticks=5)
