"""NavAgent: a behaviour tree, its blackboard namespace and its services, as one agent.

One tick = one environment step: the agent writes the observation to its blackboard, ticks
the tree once (a :class:`py_trees.trees.BehaviourTree`, so py_trees' visitors and pre/post
tick handlers work as usual) and reads exactly one action back. A tick that yields no action
is an error (``TreeError``), never a silent STOP. Every tree is validated when it is built
(:func:`sapnav_bt.trees.validate.validate_tree`): a port it needs that its services do not
provide, or a key it reads that nothing writes, fails at ``reset``, not at the first tick.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass, field

import py_trees
from py_trees.behaviour import Behaviour

from ..avv.service import AVV, vfov_of
from ..behaviours.act import STEP_BUDGET_REASON
from ..blackboard import TypedClient, clear_namespace, new_namespace
from ..blackboard.ports import AVVPort, QSSRPort, WorldPort
from ..core.config import SapNavConfig
from ..core.errors import TreeError
from ..core.types import Action, Episode, Goal, Intrinsics, Observation
from ..mapping.world import WorldModel
from ..perception.protocols import PerceptionPort
from ..qssr.service import QSSR
from .builders import ServiceSpec, Slots, TreeRegistry, build_tree, tree_services
from .validate import tree_schema, validate_tree

log = logging.getLogger(__name__)


@dataclass
class TickRecord:
    """What one tick did: the action, and each visited node's status and feedback."""

    step: int
    action: Action
    statuses: dict[str, tuple[str, str]] = field(default_factory=dict)


class NavAgent:
    """Runs a named tree for each episode's parsed goal.

    ``slots`` fills the tree's named insertion points (``{"before_explore": MyLeaf()}`` or a
    factory ``goal -> nodes`` when the nodes depend on the goal); ``registry`` is the tree
    registry to build from (default :data:`sapnav_bt.trees.TREES`).
    """

    def __init__(
        self,
        tree: str,
        perception: PerceptionPort,
        intrinsics: Intrinsics,
        config: SapNavConfig | None = None,
        camera_height: float | None = None,
        depth_range: tuple[float, float] | None = None,
        tree_factory: Callable[[Goal], Behaviour] | None = None,
        services: ServiceSpec | None = None,
        slots: Slots | Callable[[Goal], Slots] | None = None,
        registry: TreeRegistry | None = None,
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
        self._bb: TypedClient | None = None
        self._tree_factory = tree_factory
        self._slots = slots
        self.registry = registry
        self.services = services or ServiceSpec()
        self.qssr: QSSR | None = None
        self.avv: AVV | None = None
        self.root: Behaviour | None = None
        self.tree: py_trees.trees.BehaviourTree | None = None
        self.world: WorldModel | None = None
        self.goal: Goal | None = None
        self.step = 0
        self.last_tick: TickRecord | None = None
        self._post_tick: list[Callable[[py_trees.trees.BehaviourTree], None]] = []

    # -- episode -------------------------------------------------------------------------
    def build(self, goal: Goal) -> tuple[Behaviour, ServiceSpec]:
        """The tree and services for ``goal`` (validated), without touching the episode."""
        if self._tree_factory is not None:
            root, spec = self._tree_factory(goal), self.services
        else:
            slots = self._slots(goal) if callable(self._slots) else self._slots
            root = build_tree(
                self.tree_name, goal.granularity, self.config, slots=slots, registry=self.registry
            )
            spec = tree_services(self.tree_name, goal.granularity, registry=self.registry)
        validate_tree(root, spec, source=f"tree {self.tree_name!r}")
        return root, spec

    def add_post_tick_handler(
        self, handler: Callable[[py_trees.trees.BehaviourTree], None]
    ) -> None:
        """Call ``handler(tree)`` after every tick (kept across episodes; py_trees' hook)."""
        self._post_tick.append(handler)
        if self.tree is not None:
            self.tree.add_post_tick_handler(handler)

    def reset(self, instruction: str, first: Observation, keep_world: bool = False) -> Goal:
        """Parse the instruction, build the tree for its granularity and fresh maps.

        ``keep_world=True`` (a later subtask of a multi-goal mission, LangMap's protocol) keeps
        the previous subtask's :class:`WorldModel`, QSSR and AVV when a world exists, and
        resets only their per-goal state (each service's ``reset_goal()``: the blacklist, the
        AVV's per-candidate states, QSSR's per-candidate verdicts, cached plans) and the
        blackboard's candidate / accepted / frontier keys. The tree is rebuilt for the new
        goal's granularity; a QSSR (AVV) is created when the new tree needs one and none
        exists yet.
        """
        self.perception.reset_episode()
        goal = self.perception.parse(instruction)
        self.goal = goal
        root, spec = self.build(goal)
        if self._bb is not None:
            clear_namespace(self.namespace)
        schema = tree_schema(root)
        keys = list(schema.keys)
        self._bb = TypedClient("runner", self.namespace, reads=keys, writes=keys, schema=schema)
        self.root = root
        for node in root.iterate():
            node.setup(namespace=self.namespace, schema=schema)
        self.tree = py_trees.trees.BehaviourTree(root)
        for handler in self._post_tick:
            self.tree.add_post_tick_handler(handler)
        keep = keep_world and self.world is not None
        if keep:
            assert self.world is not None
            self.world.reset_goal()
            if self.qssr is not None:
                self.qssr.reset_goal()
            if self.avv is not None:
                self.avv.reset_goal()
        else:
            self.world = WorldModel(
                self.config, self.intrinsics, self.camera_height, self.depth_range, first.pose
            )
            self.qssr = None
            self.avv = None
        world = self.world
        assert world is not None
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
        bb = self._bb
        for key in (
            "candidate",
            "accepted",
            "frontier",
            "stop_reason",
            "action",
            "verify_with",
            "pending_query",
            "rejection",
        ):
            bb.set(key, None)
        bb.set("events", [])
        bb.set("panorama", [])
        # the concrete services handed over as their ports (mypy checks they satisfy them)
        world_port: WorldPort = world
        qssr_port: QSSRPort | None = self.qssr
        avv_port: AVVPort | None = self.avv
        bb.set("qssr", qssr_port)
        bb.set("avv", avv_port)
        bb.set("instruction", instruction)
        bb.set("goal", goal)
        bb.set("config", self.config)
        bb.set("perception", self.perception)
        bb.set("world", world_port)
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

    @property
    def name(self) -> str:
        """The tree's name (what results record)."""
        return self.tree_name

    def start(self, episode: Episode, first: Observation, *, keep_world: bool = False) -> None:
        """Begin an episode (the runner's :class:`~sapnav_bt.core.env.Agent` protocol)."""
        self.reset(episode.instruction, first, keep_world=keep_world)

    def stopped_for_budget(self) -> bool:
        """Whether the episode's STOP came from the step budget (``StepBudget``), not from a
        decision that the target was reached."""
        return self.blackboard_value("stop_reason") == STEP_BUDGET_REASON

    def model_calls(self) -> dict[str, int]:
        """Model calls of this episode, by query type."""
        stats = getattr(self.perception, "stats", None)
        return dict(stats.calls()) if stats is not None else {}

    def model_errors(self) -> dict[str, int]:
        """Failed model calls of this episode (the leaves used their default), by query."""
        stats = getattr(self.perception, "stats", None)
        return dict(stats.errors()) if stats is not None else {}

    def act(self, observation: Observation) -> Action:
        """One tick: write the observation, tick the tree, read back exactly one action."""
        if self.tree is None or self.root is None or self._bb is None:
            raise TreeError("NavAgent.act() before reset()")
        bb = self._bb
        bb.set("observation", observation)
        bb.set("step", observation.step)
        bb.set("action", None)
        self.tree.tick()
        action = bb.get("action")
        if action is None:
            raise TreeError(
                f"tick {observation.step} of tree {self.tree_name!r} produced no action "
                f"(root status {self.root.status.name}); every tick must emit exactly one"
            )
        assert self.world is not None
        self.world.note_action(observation.pose, Action(action))
        self.last_tick = TickRecord(observation.step, Action(action), self.statuses())
        self.step += 1
        return Action(action)

    @property
    def action_path(self) -> list[tuple[float, float]] | None:
        """The waypoints of the planned path the last action followed (``None``: it was a
        turn in place, a recovery move, STOP, or there is no episode). A robot in waypoint
        mode sends the path's next waypoint as its navigation goal."""
        path = self.world.action_path if self.world is not None else None
        return None if path is None else list(path.waypoints)

    def statuses(self) -> dict[str, tuple[str, str]]:
        """Each node's status and feedback message after the last tick."""
        assert self.root is not None
        return {n.name: (n.status.name, n.feedback_message) for n in self.root.iterate()}

    def unicode_tree(self) -> str:
        """The tree with statuses, as py_trees displays it."""
        assert self.root is not None
        return str(py_trees.display.unicode_tree(self.root, show_status=True))

    def blackboard_value(self, key: str) -> object:
        """Read any key of this agent's namespace (for runners and viz; ``None`` before
        the first reset)."""
        return self._bb.get(key) if self._bb is not None else None

    def close(self) -> None:
        """Release this agent's blackboard namespace."""
        clear_namespace(self.namespace)

    def __enter__(self) -> NavAgent:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
