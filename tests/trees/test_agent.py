"""NavAgent: a validated py_trees BehaviourTree, exactly one action per tick, slots, post-tick
handlers, and per-goal resets through the services' public ``reset_goal``."""

from __future__ import annotations

import py_trees
import pytest
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from sapnav_bt.behaviours.base import SapNavBehaviour
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.errors import TreeError
from sapnav_bt.core.types import Action, Goal, Intrinsics
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.testing import wall_observation
from sapnav_bt.trees.agent import NavAgent
from sapnav_bt.trees.builders import ServiceSpec

K = Intrinsics(width=64, height=48)
CFG = SapNavConfig.from_dict({"camera": {"width": 64, "height": 48}})


class Idle(SapNavBehaviour):
    """Never acts: a tree of only this leaf breaks the one-action rule."""

    def update(self) -> Status:
        return Status.SUCCESS


class Turner(SapNavBehaviour):
    """Always turns left."""

    ACTS = True

    def update(self) -> Status:
        self.emit(Action.TURN_LEFT, "turning")
        return Status.RUNNING


class NeedsAVV(SapNavBehaviour):
    """Declares the AVV port."""

    PORTS = ("avv",)
    ACTS = True

    def update(self) -> Status:
        self.emit(Action.STOP)
        return Status.SUCCESS


def _agent(factory: object, services: ServiceSpec | None = None) -> NavAgent:
    return NavAgent(
        "custom",
        make_sim_suite("perfect"),
        K,
        CFG,
        tree_factory=factory,  # type: ignore[arg-type]
        services=services or ServiceSpec(),
    )


def test_a_tick_without_an_action_is_an_error() -> None:
    with _agent(lambda g: Idle()) as agent:
        obs = wall_observation(2.0, intrinsics=K)
        agent.reset("find the sofa", obs)
        with pytest.raises(TreeError, match=r"produced no action.*exactly one"):
            agent.act(obs)


def test_a_second_action_in_one_tick_is_an_error() -> None:
    def two(_: Goal) -> Behaviour:
        return py_trees.composites.Parallel(
            "Both",
            policy=py_trees.common.ParallelPolicy.SuccessOnAll(),
            children=[Turner(name="A"), Turner(name="B")],
        )

    with _agent(two) as agent:
        obs = wall_observation(2.0, intrinsics=K)
        agent.reset("find the sofa", obs)
        with pytest.raises(TreeError, match="already has TURN_LEFT: exactly one action"):
            agent.act(obs)


def test_the_tree_is_validated_at_reset_not_at_the_first_tick() -> None:
    with (
        _agent(lambda g: NeedsAVV()) as agent,
        pytest.raises(TreeError, match=r"NeedsAVV 'NeedsAVV' needs port 'avv'"),
    ):
        agent.reset("find the sofa", wall_observation(2.0, intrinsics=K))


def test_the_agent_drives_a_py_trees_behaviour_tree_with_post_tick_handlers() -> None:
    seen: list[int] = []
    with _agent(lambda g: Turner()) as agent:
        agent.add_post_tick_handler(lambda tree: seen.append(tree.count))
        obs = wall_observation(2.0, intrinsics=K)
        agent.reset("find the sofa", obs)
        assert isinstance(agent.tree, py_trees.trees.BehaviourTree)
        assert agent.act(obs) == Action.TURN_LEFT
        assert agent.act(wall_observation(2.0, step=1, intrinsics=K)) == Action.TURN_LEFT
        assert seen == [0, 1]  # py_trees counts ticks from 0 in post-tick handlers
        assert agent.last_tick is not None and agent.last_tick.statuses["Turner"][0] == "RUNNING"


def test_slots_are_filled_from_a_factory_for_every_episode() -> None:
    made: list[Behaviour] = []

    def fresh() -> Behaviour:
        made.append(Idle(name="Mine"))
        return made[-1]

    agent = NavAgent("sapnav", make_sim_suite("perfect"), K, CFG, slots={"before_explore": fresh})
    with agent:
        obs = wall_observation(2.0, intrinsics=K)
        agent.reset("find the sofa", obs)
        agent.reset("find the sofa", obs)
        assert len(made) == 2 and made[0] is not made[1]
        assert agent.root is not None and made[1] in list(agent.root.iterate())


def test_keep_world_resets_each_service_through_its_public_reset_goal() -> None:
    with NavAgent("sapnav", make_sim_suite("perfect"), K, CFG) as agent:
        obs = wall_observation(2.0, intrinsics=K)
        agent.reset("find the lamp in the bedroom", obs)
        world, qssr, avv = agent.world, agent.qssr, agent.avv
        assert world is not None and qssr is not None and avv is not None
        world.mark_frontier_unreachable(4)
        qssr.mark_investigated(9)
        avv.logs[3] = avv.log(3)
        agent.reset("find the sofa in the kitchen", obs, keep_world=True)
        assert agent.world is world and agent.qssr is qssr and agent.avv is avv
        assert not world.unreachable_frontiers and not qssr.investigated(9) and not avv.logs
        agent.reset("find the sofa", obs)  # a new episode: new services
        assert agent.world is not world


def _stop_at_target(tree: Behaviour) -> tuple[bool, str]:
    """Run a one-step episode that starts on a view point of the target with ``tree``."""
    from sapnav_bt.core.types import Granularity, Pose
    from sapnav_bt.eval.runner import run_episode
    from sapnav_bt.sim.env import SimEnv
    from sapnav_bt.sim.episodes import generate_episodes
    from sapnav_bt.sim.generator import generate_house

    cfg = SapNavConfig.from_dict({"camera": {"width": 64, "height": 48}, "agent": {"max_steps": 1}})
    (ep,) = generate_episodes(generate_house(7), 1, seed=7, config=cfg, levels=[Granularity.SCENE])
    x, y = ep.view_points[0]
    ep = ep.model_copy(update={"start": Pose(x=x, y=y, yaw=0.0), "max_steps": 1})
    env = SimEnv(cfg)
    agent = NavAgent(
        "one-step", make_sim_suite("perfect"), env.intrinsics, cfg, tree_factory=lambda g: tree
    )
    with agent:
        r = run_episode(env, agent, ep)
    return r.success, str(r.failure_cause)


def test_a_stop_forced_by_the_step_budget_is_never_a_success() -> None:
    from sapnav_bt.behaviours.act import GiveUp, StepBudget

    assert _stop_at_target(GiveUp()) == (True, "success")  # a decided STOP there succeeds
    ok, cause = _stop_at_target(StepBudget())
    assert not ok and cause in ("step_budget", "never_saw_target")


class DeclaresNonsense(SapNavBehaviour):
    """Declares a key no schema knows."""

    READS = ("no_such_key",)

    def update(self) -> Status:
        return Status.SUCCESS


def test_an_unknown_declared_key_fails_when_built() -> None:
    with (
        _agent(lambda g: DeclaresNonsense()) as agent,
        pytest.raises(TreeError, match=r"declares unknown blackboard key 'no_such_key'"),
    ):
        agent.reset("find the sofa", wall_observation(2.0, intrinsics=K))


def test_a_value_that_is_not_a_port_is_refused_when_written() -> None:
    from sapnav_bt.behaviours.explore import Explore
    from sapnav_bt.testing import LeafHarness

    with pytest.raises(TreeError, match="blackboard key 'world' expects WorldPort"):
        LeafHarness(Explore(), world="not a WorldModel")
    with pytest.raises(TreeError, match="blackboard key 'avv' expects AVVPort"):
        LeafHarness(Explore(), avv=42)
