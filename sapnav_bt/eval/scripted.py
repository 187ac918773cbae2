"""Scripted reference agents for the embedded simulator: an oracle and a random walker.

They bound what any agent can score: the oracle follows the geodesic shortest path to the
nearest view point (it reads the simulator's ground truth, which only evaluation code may do)
and stops there; the random agent acts uniformly at random.  Tests use both to check the
metrics and the simulator end to end.
"""

from __future__ import annotations

import heapq
import itertools
import math

import numpy as np

from ..core.types import Action, Episode, Observation
from ..sim.env import SimEnv


class _ScriptedAgent:
    """The runner's :class:`~sapnav_bt.core.env.Agent` protocol for agents without models."""

    def reset(self, episode: Episode) -> None:  # pragma: no cover - subclasses implement
        """Prepare for an episode."""
        raise NotImplementedError

    @property
    def name(self) -> str:
        """The name results record."""
        return type(self).__name__

    def start(self, episode: Episode, first: Observation, *, keep_world: bool = False) -> None:
        """Begin an episode (the runner's :class:`~sapnav_bt.core.env.Agent` protocol)."""
        self.reset(episode)

    def model_calls(self) -> dict[str, int]:
        """No models: no calls."""
        return {}

    def model_errors(self) -> dict[str, int]:
        """No models: no failed calls."""
        return {}


class OracleAgent(_ScriptedAgent):
    """Plans the shortest discrete action sequence to a view point with the true map, then STOPs.

    A* over the agent's own dynamics (forward 0.25 m with the simulator's collision check,
    30° turns), states deduplicated on a 5 cm × heading lattice, cost = path length (+ a
    tiny cost per turn), heuristic = the true geodesic distance to the nearest view point.
    It replans if the executed motion ever differs from the plan. Evaluation-only: it reads
    ground truth.
    """

    def __init__(
        self, env: SimEnv, stop_distance: float = 0.15, max_expansions: int = 200_000
    ) -> None:
        self.env = env
        self.stop_distance = stop_distance
        self.max_expansions = max_expansions
        self._plan: list[Action] = []
        self._expect: tuple[float, float, float] | None = None

    def reset(self, episode: Episode) -> None:
        """Forget the previous plan; stop comfortably inside the success radius."""
        self.stop_distance = min(self.stop_distance, episode.success_distance * 0.6)
        self._plan = []
        self._expect = None

    def _search(self) -> list[Action]:
        env = self.env
        pose = env.pose
        turn = math.radians(env.config.agent.turn_angle_deg)
        step = env.config.agent.forward_step
        n = max(1, round(2 * math.pi / turn))
        field = env.distance_field
        nav = env.navgrid

        def key(x: float, y: float, h: int) -> tuple[int, int, int]:
            return (round(x / 0.05), round(y / 0.05), h % n)

        start = (pose.x, pose.y, 0)
        frontier: list[tuple[float, float, int, tuple[float, float, int]]] = []
        counter = itertools.count()
        heapq.heappush(frontier, (field.value(pose.x, pose.y), 0.0, next(counter), start))
        parents: dict[tuple[int, int, int], tuple[tuple[int, int, int] | None, Action | None]]
        parents = {key(*start): (None, None)}
        best_g: dict[tuple[int, int, int], float] = {key(*start): 0.0}
        expansions = 0
        while frontier and expansions < self.max_expansions:
            _, g, _, (x, y, h) = heapq.heappop(frontier)
            k = key(x, y, h)
            if g > best_g.get(k, math.inf) + 1e-9:
                continue
            expansions += 1
            if field.value(x, y) <= self.stop_distance:
                actions: list[Action] = []
                cur: tuple[int, int, int] | None = k
                while cur is not None:
                    prev, act = parents[cur]
                    if act is not None:
                        actions.append(act)
                    cur = prev
                return [*reversed(actions), Action.STOP]
            yaw = pose.yaw + h * turn
            succ = [(x, y, h + 1, Action.TURN_LEFT, 1e-3), (x, y, h - 1, Action.TURN_RIGHT, 1e-3)]
            x1, y1 = x + step * math.cos(yaw), y + step * math.sin(yaw)
            if nav.segment_navigable(x, y, x1, y1):
                succ.append((x1, y1, h, Action.MOVE_FORWARD, step))
            for nx, ny, nh, act, cost in succ:
                nk = key(nx, ny, nh)
                ng = g + cost
                if ng < best_g.get(nk, math.inf) - 1e-9:
                    hv = field.value(nx, ny)
                    if not math.isfinite(hv):
                        continue
                    best_g[nk] = ng
                    parents[nk] = (k, act)
                    heapq.heappush(frontier, (ng + hv, ng, next(counter), (nx, ny, nh)))
        return [Action.STOP]

    def act(self, observation: Observation) -> Action:
        """The next action of the plan (replanning after any surprise)."""
        env = self.env
        p = env.pose
        if self._expect is not None and (
            abs(p.x - self._expect[0]) > 1e-6 or abs(p.y - self._expect[1]) > 1e-6
        ):
            self._plan = []
        if not self._plan:
            self._plan = self._search()
        action = self._plan.pop(0)
        step = env.config.agent.forward_step
        if action == Action.MOVE_FORWARD:
            self._expect = (p.x + step * math.cos(p.yaw), p.y + step * math.sin(p.yaw), p.yaw)
        else:
            self._expect = (p.x, p.y, p.yaw)
        return action


class RandomAgent(_ScriptedAgent):
    """Acts uniformly at random (STOP with a small probability each step)."""

    def __init__(self, seed: int = 0, p_stop: float = 0.01) -> None:
        self.seed = seed
        self.p_stop = p_stop
        self.rng = np.random.default_rng(seed)

    def reset(self, episode: Episode) -> None:
        """Reseed from the episode so runs are reproducible."""
        self.rng = np.random.default_rng([self.seed, episode.seed])

    def act(self, observation: Observation) -> Action:
        """A random action."""
        if self.rng.random() < self.p_stop:
            return Action.STOP
        return Action(int(self.rng.integers(1, 4)))
