"""Exploration does not give up while a frontier can be reached: every frontier is tried
(not only five), and without the safety margin when none is reachable with it."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from py_trees.common import Status

from sapnav_bt.behaviours.explore import Explore
from sapnav_bt.core import Action, PlanningError
from sapnav_bt.testing import FakeWorld, LeafHarness, make_frontier, wall_observation

ROOT = Path(__file__).resolve().parents[2]


def _explore(world: FakeWorld) -> LeafHarness:
    return LeafHarness(Explore(), world=world, observation=wall_observation(2.0))


def test_every_frontier_is_tried_before_giving_up() -> None:
    frontiers = [make_frontier(i, (float(i), 0.0)) for i in range(8)]
    moves = [PlanningError("blocked")] * 7 + [Action.MOVE_FORWARD]
    world = FakeWorld(frontiers=frontiers, moves=moves)
    with _explore(world) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert h.get("frontier") == 7 and world.unreachable_frontiers == frozenset(range(7))
        assert not any(c.tight for c in world.step_calls)


def test_without_a_reachable_frontier_it_plans_again_without_the_safety_margin() -> None:
    world = FakeWorld(
        frontiers=[make_frontier(1), make_frontier(2, (0.0, 3.0))],
        moves=[PlanningError("gap closed"), PlanningError("gap closed"), Action.TURN_LEFT],
    )
    with _explore(world) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.TURN_LEFT
        tight = [c for c in world.step_calls if c.tight]
        assert len(tight) == 1 and tight[0].goal_key == ("frontier-tight", 1)
        assert world.unreachable_frontiers == {1, 2} and not world.unreachable_frontiers_tight


def test_it_gives_up_only_when_nothing_is_reachable_even_without_the_margin() -> None:
    world = FakeWorld(frontiers=[make_frontier(1)], moves=[PlanningError("x")] * 2)
    with _explore(world) as h:
        assert h.tick() == Status.FAILURE and h.action is None
        assert world.unreachable_frontiers_tight == {1}


@pytest.mark.slow
def test_the_dev_episode_that_ended_after_the_panorama_now_explores() -> None:
    """house-121-scene-001: the only way out of the start corner is a gap the safety margin
    closed; every tree stopped after 13 steps with "nothing left to explore"."""
    from sapnav_bt.core.config import SapNavConfig
    from sapnav_bt.core.types import Episode
    from sapnav_bt.eval.runner import run_episode
    from sapnav_bt.perception.sim.factory import make_sim_suite
    from sapnav_bt.sim.env import SimEnv
    from sapnav_bt.trees.agent import NavAgent

    lines = (ROOT / "results" / "dev" / "episodes.jsonl").read_text().splitlines()
    ep = next(
        Episode.model_validate(json.loads(x))
        for x in lines
        if json.loads(x)["episode_id"] == "house-121-scene-001"
    )
    cfg = SapNavConfig.from_dict({"camera": {"width": 320, "height": 240}})
    env = SimEnv(cfg)
    with NavAgent("vlfm", make_sim_suite("realistic"), env.intrinsics, cfg) as agent:
        r = run_episode(env, agent, ep)
    assert r.steps > 13 and r.diagnostics.get("stop_reason") != "nothing left to explore"


def test_frontiers_of_the_layer_without_the_margin_come_last() -> None:
    """No ordinary frontier at all, but one on the navigable layer without the margin (a
    seen-free gap narrower than the margin's clearance): explored, planned without the
    margin, before giving up."""
    world = FakeWorld(
        tight_frontiers=[make_frontier(1_000_001, (0.0, 3.0))], moves=[Action.MOVE_FORWARD]
    )
    with _explore(world) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert h.get("frontier") == 1_000_001
        (call,) = world.step_calls
        assert call.tight and call.goal_key == ("frontier-tight", 1_000_001)


def test_an_ordinary_frontier_is_always_preferred_to_one_without_the_margin() -> None:
    world = FakeWorld(
        frontiers=[make_frontier(2)],
        tight_frontiers=[make_frontier(1_000_001, (0.0, 3.0))],
        moves=[Action.TURN_RIGHT],
    )
    with _explore(world) as h:
        assert h.tick() == Status.RUNNING and h.get("frontier") == 2
        assert not any(c.tight for c in world.step_calls)


@pytest.mark.slow
def test_the_dev_episode_that_bumped_a_door_jamb_for_400_steps_now_goes_through() -> None:
    """house-100-scene-000: the vlfm agent pressed against the jamb of door_7 (a corner its
    depth never showed) from step ~60 to the 500-step budget (path 2.25 m). With blocked
    moves marked in the map it goes round and finds a box."""
    from sapnav_bt.core.config import SapNavConfig
    from sapnav_bt.core.types import Episode
    from sapnav_bt.eval.runner import run_episode
    from sapnav_bt.perception.sim.factory import make_sim_suite
    from sapnav_bt.sim.env import SimEnv
    from sapnav_bt.trees.agent import NavAgent

    lines = (ROOT / "results" / "dev" / "episodes.jsonl").read_text().splitlines()
    ep = next(
        Episode.model_validate(json.loads(x))
        for x in lines
        if json.loads(x)["episode_id"] == "house-100-scene-000"
    )
    results = {}
    for mark in (False, True):
        cfg = SapNavConfig.from_dict(
            {
                "camera": {"width": 320, "height": 240},
                "mapping": {"obstacles": {"mark_collisions": mark}},
            }
        )
        env = SimEnv(cfg)
        with NavAgent("vlfm", make_sim_suite("realistic"), env.intrinsics, cfg) as agent:
            results[mark] = (run_episode(env, agent, ep), agent.world)
    before, _ = results[False]
    after, world = results[True]
    assert before.steps == 500 and before.path_length < 3.0  # the defect, reproduced
    assert after.success and after.steps < 200 and world.collision_cells > 0
