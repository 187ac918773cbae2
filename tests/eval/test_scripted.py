"""The oracle agent succeeds with near-optimal SPL; the random agent rarely succeeds."""

from __future__ import annotations

from functools import cache

import numpy as np

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Episode
from sapnav_bt.eval.metrics import aggregate
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.eval.scripted import OracleAgent, RandomAgent
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house

SMALL = SapNavConfig.from_dict({"camera": {"width": 80, "height": 60}})


@cache
def _episodes() -> tuple[Episode, ...]:
    out: list[Episode] = []
    for seed in (10, 11, 12):
        out.extend(generate_episodes(generate_house(seed), 2, seed=seed, config=SMALL))
    return tuple(out)


def test_oracle_succeeds_with_high_spl() -> None:
    env = SimEnv(SMALL)
    oracle = OracleAgent(env)
    results = [run_episode(env, oracle, ep) for ep in _episodes()]
    assert len(results) >= 20
    agg = aggregate(results)
    failed = [(r.episode_id, r.failure_cause, r.distance_to_goal) for r in results if not r.success]
    assert agg["SR"] == 1.0, failed
    assert agg["SPL"] >= 0.95, agg
    assert all(r.failure_cause == "success" for r in results)


def test_random_agent_rarely_succeeds() -> None:
    env = SimEnv(SMALL)
    results = [run_episode(env, RandomAgent(seed=1), ep) for ep in _episodes()]
    agg = aggregate(results)
    assert agg["SR"] <= 0.15, agg
    assert np.mean([r.steps for r in results]) > 5
