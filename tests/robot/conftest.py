"""Shared pieces of the robot-bridge tests: a short easy episode, its direct run, profiles,
and the loopback rosbridge server with a connected ``RobotEnv`` (always closed)."""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass
from functools import cache
from typing import Any

import pytest

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Action, Episode, EpisodeResult, Granularity, Observation
from sapnav_bt.robot.profile import RobotProfile

# the bridge tests pin the classic world: their short, easy reference episode is one of its
# houses (the bridge, not the world, is under test)
CFG = SapNavConfig.from_dict(
    {"camera": {"width": 160, "height": 120}, "sim": {"furnishing": "classic"}}
)


@cache
def easy_episode() -> Episode:
    """'Find the trash can' in classic house 1, 2.6 m away (a short, easy episode)."""
    from sapnav_bt.sim.episodes import generate_episodes
    from sapnav_bt.sim.generator import GeneratorConfig, generate_house

    house = generate_house(1, GeneratorConfig(furnishing="classic"))
    eps = generate_episodes(house, 5, seed=1, config=CFG, levels=(Granularity.SCENE,))
    return eps[4]


@dataclass(frozen=True)
class DirectRun:
    result: EpisodeResult
    actions: tuple[Action, ...]
    observations: tuple[Observation, ...]


@cache
def direct_run() -> DirectRun:
    """The episode run straight in the simulator (the reference for every bridge test)."""
    from sapnav_bt.eval.runner import run_episode
    from sapnav_bt.perception.sim.factory import make_sim_suite
    from sapnav_bt.sim.env import SimEnv
    from sapnav_bt.trees.agent import NavAgent

    env = SimEnv(CFG)
    actions: list[Action] = []
    observations: list[Observation] = []

    def on_step(_step: int, obs: Observation, action: Action, _agent: object) -> None:
        actions.append(action)
        observations.append(obs)

    with NavAgent("vlfm", make_sim_suite("realistic"), env.intrinsics, CFG) as agent:
        result = run_episode(env, agent, easy_episode(), on_step=on_step)
    return DirectRun(result, tuple(actions), tuple(observations))


def make_profile(**motion: Any) -> RobotProfile:
    """A profile matching CFG's camera, fast motion, short timeouts (tests must not hang)."""
    safety = motion.pop("safety", {})
    topics = motion.pop("topics", {})
    bridge = motion.pop("bridge", {})
    base = {
        "linear_speed": 2.5,
        "angular_speed": 10.0,
        "max_linear_speed": 5.0,
        "max_angular_speed": 20.0,
    }
    return RobotProfile.from_dict(
        {
            "camera": {
                "min_depth": CFG.camera.min_depth,
                "max_depth": CFG.camera.max_depth,
                "height_m": CFG.camera.height_m,
            },
            "motion": {**base, **motion},
            "safety": {"frame_timeout_s": 5.0, "reconnect_initial_s": 0.2, **safety},
            "topics": topics,
            "bridge": bridge,
        }
    )


@pytest.fixture
def profile_for() -> Callable[..., RobotProfile]:
    """``profile_for(**motion)``: :func:`make_profile`."""
    return make_profile


@pytest.fixture
def direct() -> DirectRun:
    """The direct run of the easy episode (computed once)."""
    return direct_run()


@pytest.fixture
def episode() -> Episode:
    """The easy episode."""
    return easy_episode()


@pytest.fixture
def bridge() -> Iterator[Callable[[RobotProfile], tuple[Any, Any]]]:
    """``bridge(profile)`` → ``(server, robot_env)`` on an ephemeral localhost port."""
    pytest.importorskip("roslibpy")
    pytest.importorskip("websockets")
    from sapnav_bt.eval.rosbridge_server import LoopbackRosbridge
    from sapnav_bt.robot.env import RobotEnv
    from sapnav_bt.robot.link import make_link
    from sapnav_bt.sim.env import SimEnv

    made: list[tuple[Any, Any]] = []

    def make(profile: RobotProfile, **server_kw: Any) -> tuple[Any, Any]:
        server = LoopbackRosbridge(SimEnv(CFG), easy_episode(), profile, **server_kw).start()
        link = make_link(
            server.url,
            profile.bridge.transport,
            connect_timeout=5.0,
            reconnect_initial=profile.safety.reconnect_initial_s,
            reconnect_max=1.0,
        )
        env = RobotEnv(profile, link, privileged=server.privileged)
        made.append((server, env))
        return server, env

    yield make
    for server, env in made:
        env.close()
        server.stop()


@pytest.fixture
def run_through() -> Callable[[Any, Any], tuple[EpisodeResult, list[Action]]]:
    """``run_through(server, env)``: the vlfm agent over the bridge on the easy episode; the
    robot-side result and actions (after the STOP reached the simulator)."""

    def run(server: Any, env: Any) -> tuple[EpisodeResult, list[Action]]:
        from sapnav_bt.eval.runner import run_episode
        from sapnav_bt.perception.sim.factory import make_sim_suite
        from sapnav_bt.trees.agent import NavAgent

        actions: list[Action] = []
        with NavAgent(
            "vlfm",
            make_sim_suite("realistic"),
            env.intrinsics,
            CFG,
            env.camera_height,
            env.depth_range,
        ) as agent:
            env.waypoint_source = lambda: agent.action_path  # as `sapnav robot` connects it
            result = run_episode(
                env, agent, easy_episode(), on_step=lambda _s, _o, a, _g: actions.append(a)
            )
        assert server.finished.wait(5), "the STOP never reached the simulator"
        return result, actions

    return run
