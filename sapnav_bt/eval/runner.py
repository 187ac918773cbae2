"""The episode loop: reset, then one tree tick per environment step until the episode ends.

``run_episode`` never raises for a failing episode: an exception inside the agent or the
environment is logged with its traceback and returned as an ``EpisodeResult`` whose
``failure_cause`` is ``"error"`` (benchmarks record it and go on).
"""

from __future__ import annotations

import logging
import time
import traceback
from collections.abc import Callable
from typing import Any, Protocol

from ..core.env import NavEnv
from ..core.types import Action, Episode, EpisodeResult, Observation
from ..trees.agent import NavAgent
from .diagnostics import EpisodeDiagnostics
from .metrics import episode_result, episode_result_from_env

log = logging.getLogger(__name__)


class ScriptedAgent(Protocol):
    """A scripted agent (oracle, random): ``reset(episode)`` then ``act(observation)``."""

    def reset(self, episode: Episode) -> None:
        """Prepare for an episode."""
        ...

    def act(self, observation: Observation) -> Action:
        """The action for this step."""
        ...


StepCallback = Callable[[int, Observation, Action, Any], None]


def run_episode(
    env: NavEnv,
    agent: NavAgent | ScriptedAgent,
    episode: Episode,
    *,
    on_step: StepCallback | None = None,
    tree_name: str | None = None,
) -> EpisodeResult:
    """Run one episode to its end and measure it.

    ``on_step(step, observation, action, agent)`` is called after each action is chosen
    (recorders use it). Ground-truth diagnostics are collected when the environment's
    observations carry them (the embedded simulator's do); the agent never sees them.
    """
    t0 = time.perf_counter()
    name = tree_name or (agent.tree_name if isinstance(agent, NavAgent) else type(agent).__name__)
    diag = EpisodeDiagnostics(episode)
    obs: Observation | None = None
    try:
        obs = env.reset(episode)
        if isinstance(agent, NavAgent):
            agent.reset(episode.instruction, obs)
        else:
            agent.reset(episode)
        while not env.done:
            diag.observe(obs)
            action = agent.act(obs)
            if on_step is not None:
                on_step(obs.step, obs, action, agent)
            obs = env.step(action)
        diag.observe(obs)
    except Exception as exc:  # one bad episode must not end a benchmark
        log.error("episode %s failed: %s\n%s", episode.episode_id, exc, traceback.format_exc())
        msg = f"{type(exc).__name__}: {exc}"
        try:
            return episode_result_from_env(
                env,
                episode,
                tree=name,
                failure_cause="error",
                error=msg,
                model_calls=_calls(agent),
                wall_time_s=time.perf_counter() - t0,
            )
        except Exception:  # the environment itself is broken
            return episode_result(
                episode,
                stop_called=False,
                distance_to_goal=float("inf"),
                path_length=0.0,
                steps=0,
                tree=name,
                failure_cause="error",
                error=msg,
                wall_time_s=time.perf_counter() - t0,
            )
    stop_called = bool(getattr(env, "stop_called", False))
    base = episode_result_from_env(env, episode, tree=name)
    cause = diag.failure_cause(base, agent if isinstance(agent, NavAgent) else None)
    return base.model_copy(
        update={
            "failure_cause": cause,
            "stop_called": stop_called,
            "model_calls": _calls(agent),
            "diagnostics": diag.summary(
                agent if isinstance(agent, NavAgent) else None, getattr(env, "raster", None)
            ),
            "wall_time_s": time.perf_counter() - t0,
        }
    )


def _calls(agent: object) -> dict[str, int]:
    if isinstance(agent, NavAgent):
        return agent.perception.stats.calls()
    return {}
