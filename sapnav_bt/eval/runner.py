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
from typing import Any

from ..core.env import Agent, NavEnv
from ..core.errors import SapNavError
from ..core.types import Action, Episode, EpisodeResult, Observation
from ..trees.agent import NavAgent
from .diagnostics import EpisodeDiagnostics
from .metrics import episode_result, episode_result_from_env

log = logging.getLogger(__name__)

StepCallback = Callable[[int, Observation, Action, Any], None]
StartCallback = Callable[[Agent], None]


def run_episode(
    env: NavEnv,
    agent: Agent,
    episode: Episode,
    *,
    on_step: StepCallback | None = None,
    on_start: StartCallback | None = None,
    keep_world: bool = False,
    tree_name: str | None = None,
) -> EpisodeResult:
    """Run one episode to its end and measure it.

    ``on_start(agent)`` runs after the agent started the episode and before its first action
    (a mission loads saved maps there); ``on_step(step, observation, action, agent)`` after
    each action is chosen (recorders use it). ``keep_world`` is passed to
    :meth:`~sapnav_bt.core.env.Agent.start` (a mission's later subtasks). Ground-truth
    diagnostics are collected when the environment's observations carry them (the embedded
    simulator's do); the agent never sees them.
    """
    t0 = time.perf_counter()
    name = tree_name or agent.name
    nav = agent if isinstance(agent, NavAgent) else None  # tree agents get tree diagnostics
    diag = EpisodeDiagnostics(episode)
    obs: Observation | None = None
    try:
        obs = env.reset(episode)
        agent.start(episode, obs, keep_world=keep_world)
        if on_start is not None:
            on_start(agent)
        while not env.done:
            diag.observe(obs)
            action = agent.act(obs)
            if on_step is not None:
                on_step(obs.step, obs, action, agent)
            obs = env.step(action)
        diag.observe(obs)
    except Exception as exc:  # one bad episode must not end a benchmark
        if isinstance(exc, SapNavError):  # a known, explained failure: its message says it all
            log.error("episode %s failed: %s", episode.episode_id, exc)
            log.debug("episode %s traceback:\n%s", episode.episode_id, traceback.format_exc())
        else:
            log.error("episode %s failed: %s\n%s", episode.episode_id, exc, traceback.format_exc())
        msg = f"{type(exc).__name__}: {exc}"
        try:
            return episode_result_from_env(
                env,
                episode,
                tree=name,
                failure_cause="error",
                error=msg,
                model_calls=agent.model_calls(),
                model_errors=agent.model_errors(),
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
    stop_called = bool(env.stop_called)
    base = episode_result_from_env(env, episode, tree=name)
    if base.success and nav is not None and nav.stopped_for_budget():
        # a STOP issued because the step budget ran out is never a success (as in Habitat,
        # where an episode that runs out of steps fails): the agent did not decide to stop
        base = base.model_copy(update={"success": False, "spl": 0.0})
    cause = diag.failure_cause(base, nav)
    errors = agent.model_errors()
    if errors and cause not in ("success", "error"):
        # the decisions rested on defaulted answers: a benchmark against a dead server must
        # not read as a worse method
        cause = "model_unavailable"
    return base.model_copy(
        update={
            "failure_cause": cause,
            "stop_called": stop_called,
            "model_calls": agent.model_calls(),
            "model_errors": errors,
            "diagnostics": diag.summary(nav, getattr(env, "raster", None)),
            "wall_time_s": time.perf_counter() - t0,
        }
    )
