"""Scripted reference agents for the embedded simulator: an oracle and a random walker.

They bound what any agent can score: the oracle follows the geodesic shortest path to the
nearest view point (it reads the simulator's ground truth, which only evaluation code may do)
and stops there; the random agent acts uniformly at random.  Tests use both to check the
metrics and the simulator end to end.
"""

from __future__ import annotations

import math
from typing import Protocol

import numpy as np

from ..core.types import Action, Episode, Observation, wrap_angle
from ..sim.env import SimEnv


class Agent(Protocol):
    """Anything that maps observations to actions, one episode at a time."""

    def reset(self, episode: Episode) -> None:
        """Prepare for a new episode."""
        ...

    def act(self, observation: Observation) -> Action:
        """The action for this step."""
        ...


class OracleAgent:
    """Follows the ground-truth geodesic path to the nearest view point and calls STOP.

    Turns toward a look-ahead point on the path when the heading error exceeds half a turn
    step, otherwise moves forward; stops once the geodesic distance is below
    ``stop_distance`` (a margin under the success distance).
    """

    def __init__(self, env: SimEnv, lookahead: float = 0.5, stop_distance: float = 0.15) -> None:
        self.env = env
        self.lookahead = lookahead
        self.stop_distance = stop_distance
        self._last_blocked = False

    def reset(self, episode: Episode) -> None:
        """Nothing to prepare: the oracle reads the environment's distance field."""
        self.stop_distance = min(self.stop_distance, episode.success_distance * 0.6)

    def act(self, observation: Observation) -> Action:
        """One step along the shortest path."""
        pose = self.env.pose
        if self.env.distance_to_goal() <= self.stop_distance:
            return Action.STOP
        field = self.env.distance_field
        path = field.path(pose.x, pose.y, step=0.05)
        if not path:
            return Action.STOP
        k = min(len(path) - 1, max(1, int(self.lookahead / 0.05)))
        tx, ty = path[k]
        desired = math.atan2(ty - pose.y, tx - pose.x)
        err = wrap_angle(desired - pose.yaw)
        half_turn = math.radians(self.env.config.agent.turn_angle_deg) / 2.0
        if abs(err) > half_turn + 1e-6:
            return Action.TURN_LEFT if err > 0 else Action.TURN_RIGHT
        return Action.MOVE_FORWARD


class RandomAgent:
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
