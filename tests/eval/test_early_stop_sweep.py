"""Exploration does not give up in its start room (issue: "nothing left to explore" after 13
steps): over a sweep of unseen generated houses, no SAP-Nav episode stops before the agent has
left the room it started in, unless that room is the whole house.

The sweep reads the simulator's ground truth (which room the agent stands in) on the
evaluation side only. 50 houses take a few minutes, so the full sweep is marked ``slow``; a
10-house slice runs by default.
"""

from __future__ import annotations

import pytest

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Action, Granularity
from sapnav_bt.eval.metrics import episode_result_from_env
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.trees.agent import NavAgent

CFG = SapNavConfig.from_dict({"camera": {"width": 160, "height": 120}})
FIRST_UNSEEN_HOUSE = 2000


def stops_in_start_room(seed: int, tree: str = "sapnav") -> tuple[bool, str]:
    """Run one scene-level episode of house ``seed`` until the agent leaves its start room
    (False) or stops first (True, with the agent's stop reason). A one-room house, and a
    STOP that succeeds (the target seen and reached from the start room, as in house 2009
    once blocked moves mark the map), never count as stopping early; nor does a STOP at a
    candidate verification accepted (house 2009 since AVV verifies projected candidate
    regions: a wrong object accepted at step 20, which the benchmark counts as
    ``accepted_wrong_object``). What counts is giving up: nothing left to explore, the budget."""
    house = generate_house(seed)
    episode = generate_episodes(house, 1, seed=seed, config=CFG, levels=[Granularity.SCENE])[0]
    env = SimEnv(CFG)
    agent = NavAgent(tree, make_sim_suite("realistic"), env.intrinsics, CFG)
    obs = env.reset(episode)
    agent.start(episode, obs)
    start = env.house.room_at(env.pose.x, env.pose.y)
    if start is None or len(env.house.rooms) == 1:
        return False, "one room"
    while not env.done:
        here = env.house.room_at(env.pose.x, env.pose.y)
        if here is not None and here.id != start.id:
            return False, f"left {start.id} at step {env.steps}"
        action = agent.act(obs)
        obs = env.step(action)
        if action == Action.STOP:
            if episode_result_from_env(env, episode).success:
                return False, "found the target from its start room"  # stopping there is right
            why = str(agent.blackboard_value("stop_reason"))
            if why.startswith("reached candidate"):
                # verification accepted a candidate (here a wrong one): a perception error,
                # counted by the benchmark as accepted_wrong_object, not exploration giving up
                return False, f"step {env.steps}: {why} (accepted, not given up)"
            return True, f"step {env.steps}: {why}"
    return True, f"budget ran out in {start.id}"


def _sweep(n: int) -> None:
    early = {}
    for seed in range(FIRST_UNSEEN_HOUSE, FIRST_UNSEEN_HOUSE + n):
        stopped, why = stops_in_start_room(seed)
        if stopped:
            early[seed] = why
    assert not early, f"stopped before leaving the start room: {early}"


def test_no_episode_stops_in_its_start_room_10_houses() -> None:
    _sweep(10)


@pytest.mark.slow
def test_no_episode_stops_in_its_start_room_50_houses() -> None:
    _sweep(50)
