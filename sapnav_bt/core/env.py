"""The ``NavEnv`` protocol: what every environment (embedded simulator, Habitat, a robot) offers.

It reads like Gymnasium without the ceremony: ``reset(episode)`` returns the first
observation, ``step(action)`` the next one.  Metrics need the geodesic distance from the
agent to the goal's view points and the path length so far; an environment that cannot
compute them (a robot) returns ``None`` / ``nan`` and the runner records that.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

from .types import Action, Episode, Intrinsics, Observation


@runtime_checkable
class NavEnv(Protocol):
    """An environment the runner can drive one discrete action at a time."""

    @property
    def intrinsics(self) -> Intrinsics:
        """Camera intrinsics of the RGB-D sensor."""
        ...

    @property
    def camera_height(self) -> float:
        """Camera height above the floor, metres."""
        ...

    @property
    def depth_range(self) -> tuple[float, float]:
        """``(min_depth, max_depth)`` in metres as the sensor clips them."""
        ...

    def reset(self, episode: Episode) -> Observation:
        """Start an episode; returns the observation at the start pose (step 0)."""
        ...

    def step(self, action: Action) -> Observation:
        """Apply one action; returns the next observation."""
        ...

    @property
    def done(self) -> bool:
        """Whether the episode has ended (STOP called or step budget used)."""
        ...

    @property
    def steps(self) -> int:
        """Actions taken so far in this episode."""
        ...

    @property
    def path_length(self) -> float:
        """Summed Euclidean length of the agent's moves so far (metres)."""
        ...

    def distance_to_goal(self) -> float:
        """Geodesic distance from the agent to the nearest view point (inf if unreachable)."""
        ...

    @property
    def stop_called(self) -> bool:
        """Whether the agent called STOP in this episode (the success check needs it)."""
        ...


@runtime_checkable
class Agent(Protocol):
    """What the episode runner drives: the tree agent (``NavAgent``) and scripted agents.

    ``start`` begins an episode at its first observation (``keep_world=True``: a later
    subtask of a mission keeps what the agent mapped, where the agent can); ``act`` returns
    the action for each observation; ``model_calls`` counts the model calls of the episode
    (empty for agents without models).
    """

    @property
    def name(self) -> str:
        """The name results record (the tree's name for a tree agent)."""
        ...

    def start(self, episode: Episode, first: Observation, *, keep_world: bool = False) -> None:
        """Begin an episode."""
        ...

    def act(self, observation: Observation) -> Action:
        """The action for this step."""
        ...

    def model_calls(self) -> dict[str, int]:
        """Model calls so far in this episode, by query type."""
        ...

    def model_errors(self) -> dict[str, int]:
        """Model calls of this episode that failed (answered by a default), by query type."""
        ...
