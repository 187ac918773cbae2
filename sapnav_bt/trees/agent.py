"""NavAgent: a behaviour tree, its blackboard namespace and its services, as one agent.

One tick = one environment step: the agent writes the observation to its blackboard, ticks
the tree once and reads exactly one action back. A tick that yields no action is an error
(``TreeError``), never a silent STOP.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field

import py_trees
from py_trees.behaviour import Behaviour

from ..avv.service import AVV, vfov_of
from ..blackboard import SCHEMA, TypedClient, clear_namespace, new_namespace
from ..core.config import SapNavConfig
from ..core.errors import TreeError
from ..core.types import Action, Goal, Intrinsics, Observation
from ..mapping.world import WorldModel
from ..perception.suite import PerceptionSuite
from ..qssr.service import QSSR
from .builders import ServiceSpec, build_tree, tree_services

log = logging.getLogger(__name__)


@dataclass
class TickRecord:
    """What one tick did: the action, and each visited node's status and feedback."""

    step: int
    action: Action
    statuses: dict[str, tuple[str, str]] = field(default_factory=dict)


class NavAgent:
    """Runs a named tree for each episode's parsed goal."""

    def __init__(
        self,
        tree: str,
        perception: PerceptionSuite,
        intrinsics: Intrinsics,
        config: SapNavConfig | None = None,
        camera_height: float | None = None,
        depth_range: tuple[float, float] | None = None,
        tree_factory: Callable[[Goal], Behaviour] | None = None,
        services: ServiceSpec | None = None,
    ) -> None:
        self.tree_name = tree
        self.config = config or SapNavConfig()
        self.perception = perception
        self.intrinsics = intrinsics
        self.camera_height = camera_height or self.config.camera.height_m
        self.depth_range = depth_range or (
            self.config.camera.min_depth,
            self.config.camera.max_depth,
        )
        self.namespace = new_namespace()
        keys = [k for k, spec in SCHEMA.keys.items() if {"runner", "*"} & set(spec.writers)]
        self._bb = TypedClient("runner", self.namespace, reads=keys, writes=keys)
        self._tree_factory = tree_factory
        self.services = services or ServiceSpec()
        self.qssr: QSSR | None = None
        self.avv: AVV | None = None
        self.root: Behaviour | None = None
        self.world: WorldModel | None = None
        self.goal: Goal | None = None
        self.step = 0
        self.tick_listeners: list[Callable[[NavAgent, TickRecord], None]] = []

    # -- episode -------------------------------------------------------------------------
    def reset(self, instruction: str, first: Observation, keep_world: bool = False) -> Goal:
        """Parse the instruction, build the tree for its granularity and fresh maps.

        ``keep_world=True`` (a later subtask of a multi-goal mission, LangMap's protocol) keeps
        the previous subtask's :class:`WorldModel`, QSSR and AVV when a world exists, and
        resets only the per-goal state: the blacklist (an object rejected for one goal may be
        the next goal's target), the AVV's per-candidate states, QSSR's per-candidate
        verdicts, cached plans and the blackboard's candidate / accepted / frontier keys. The
        tree is rebuilt for the new goal's granularity; a QSSR (AVV) is created when the new
        tree needs one and none exists yet.
        """
        self.perception.reset_episode()
        goal = self.perception.parse(instruction)
        self.goal = goal
        self.root = (
            self._tree_factory(goal)
            if self._tree_factory
            else build_tree(self.tree_name, goal.granularity, self.config)
        )
        for node in self.root.iterate():
            node.setup(namespace=self.namespace)
        keep = keep_world and self.world is not None
        if keep:
            assert self.world is not None
            _reset_goal_state(self.world, self.qssr, self.avv)
        else:
            self.world = WorldModel(
                self.config, self.intrinsics, self.camera_height, self.depth_range, first.pose
            )
            self.qssr = None
            self.avv = None
        world = self.world
        assert world is not None
        spec = (
            tree_services(self.tree_name, goal.granularity)
            if self._tree_factory is None
            else self.services
        )
        k = self.intrinsics
        if spec.qssr is not None and self.qssr is None:
            self.qssr = QSSR(
                self.config, world, k, self.camera_height, self.depth_range[1], spec.qssr
            )
        if spec.avv is not None and self.avv is None:
            self.avv = AVV(
                self.config,
                world,
                self.camera_height,
                vfov_of(k.width, k.height, k.hfov_deg),
                spec.avv,
            )
        for key in (
            "candidate",
            "accepted",
            "frontier",
            "stop_reason",
            "action",
            "verify_with",
            "pending_query",
        ):
            self._bb.set(key, None)
        self._bb.set("events", [])
        self._bb.set("panorama", [])
        self._bb.set("qssr", self.qssr)
        self._bb.set("avv", self.avv)
        self._bb.set("instruction", instruction)
        self._bb.set("goal", goal)
        self._bb.set("config", self.config)
        self._bb.set("perception", self.perception)
        self._bb.set("world", self.world)
        self.step = 0
        log.info(
            "agent %s: tree %s for %s goal %r%s",
            self.namespace,
            self.tree_name,
            goal.granularity.value,
            goal.category,
            " (maps kept)" if keep else "",
        )
        return goal

    def act(self, observation: Observation) -> Action:
        """One tick: write the observation, tick the tree, read back exactly one action."""
        if self.root is None:
            raise TreeError("NavAgent.act() before reset()")
        self._bb.set("observation", observation)
        self._bb.set("step", observation.step)
        self._bb.set("action", None)
        self.root.tick_once()
        action = self._bb.get("action")
        if action is None:
            raise TreeError(
                f"tick {observation.step} of tree {self.tree_name!r} produced no action "
                f"(root status {self.root.status.name}); every tick must emit exactly one"
            )
        assert self.world is not None
        self.world.note_action(observation.pose, Action(action))
        record = TickRecord(observation.step, action, self.statuses())
        for cb in self.tick_listeners:
            cb(self, record)
        self.step += 1
        return Action(action)

    def statuses(self) -> dict[str, tuple[str, str]]:
        """Each node's status and feedback message after the last tick."""
        assert self.root is not None
        return {n.name: (n.status.name, n.feedback_message) for n in self.root.iterate()}

    def unicode_tree(self) -> str:
        """The tree with statuses, as py_trees displays it."""
        assert self.root is not None
        return str(py_trees.display.unicode_tree(self.root, show_status=True))

    def blackboard_value(self, key: str) -> object:
        """Read any standard key of this agent's namespace (for runners and viz)."""
        return self._bb.get(key)

    def close(self) -> None:
        """Release this agent's blackboard namespace."""
        clear_namespace(self.namespace)

    def __enter__(self) -> NavAgent:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _reset_goal_state(world: WorldModel, qssr: QSSR | None, avv: AVV | None) -> None:
    """Forget what belonged to the previous goal; keep the maps, candidates and rooms."""
    world.blacklist_store.clear()
    world.controller.reset()
    world.last_path = None
    world._goal_memo = {}
    world._last_pose = None
    world._last_action = None
    world._plan_bumped_at = 0
    world.plan_version += 1  # the step counter restarts: force a replan
    world._frontiers = None
    if qssr is not None:
        qssr.decisions.clear()
        qssr.query.reset()
    if avv is not None:
        avv._states.clear()
        avv.logs.clear()
        avv.last_choice = None
        avv.move_steps.clear()
        avv.tried.clear()
        avv.facing.clear()
