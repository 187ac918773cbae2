"""Exploration leaves: the initial panorama and frontier exploration."""

from __future__ import annotations

from py_trees.common import Status

from ..core.errors import PlanningError
from ..core.types import Action
from .base import SapNavBehaviour


class InitialPanorama(SapNavBehaviour):
    """Turn in place ``turns`` times (12 × 30° = a full circle); RUNNING while turning."""

    READS = ("observation", "panorama")
    WRITES = ("events", "panorama")
    ACTS = True

    def __init__(self, name: str | None = None, turns: int = 12) -> None:
        super().__init__(name)
        self.turns = turns
        self._done = 0

    def initialise(self) -> None:
        """Start counting turns."""
        self._done = 0

    def update(self) -> Status:
        """One turn, or SUCCESS when the circle is complete."""
        frames = list(self.bb.get("panorama") or [])
        obs = self.bb.get("observation")
        if obs is not None and len(frames) <= self._done:
            frames.append(obs)  # the frame seen before this turn (v0 of the start room)
            self.bb.set("panorama", frames)
        if self._done >= self.turns:
            return Status.SUCCESS
        self._done += 1
        self.emit(Action.TURN_LEFT, f"panorama {self._done}/{self.turns}")
        return Status.RUNNING


class Explore(SapNavBehaviour):
    """Step toward the best frontier of the value map (VLFM's hysteresis); FAILURE if none.

    RUNNING while it moves. Every frontier is tried (best first) until one can be planned to;
    one the planner cannot reach is skipped for the rest of the goal (the world remembers
    it). Only when no frontier is reachable with the navigable map's safety margin are they
    tried again without it (the bare agent radius: a gap the body fits through but the
    margin on noisy depth closes) — the last resort before giving up, so it never changes
    the choice while a frontier is reachable the normal way. Only then, last, come the
    frontiers of the navigable layer without the margin (``WorldPort.best_frontier(...,
    tight_layer=True)``): where a narrow, seen-free gap is the only border with the unknown,
    no ordinary frontier exists although the house is not explored.
    """

    PORTS = ("world",)
    READS = ("observation", "frontier")
    WRITES = ("frontier", "events")
    ACTS = True

    def update(self) -> Status:
        """One exploration step."""
        obs = self.observation
        world = self.world
        previous = self.bb.get("frontier")
        seen_any = False
        for tight, layer in ((False, False), (True, False), (True, True)):
            prev = previous
            while True:
                skip = world.unreachable_frontiers_tight if tight else world.unreachable_frontiers
                if layer:
                    frontier = world.best_frontier(prev, exclude=skip, tight_layer=True)
                else:  # the keyword only when needed: worlds written before it still work
                    frontier = world.best_frontier(prev, exclude=skip)
                if frontier is None:
                    break
                seen_any = True
                try:
                    action = world.step_toward(
                        obs.pose,
                        [frontier.waypoint],
                        tolerance=0.25,
                        goal_key=("frontier-tight" if tight else "frontier", frontier.id),
                        tight=tight,
                    )
                except PlanningError as exc:
                    world.mark_frontier_unreachable(frontier.id, tight=tight)
                    self.event(
                        f"frontier {frontier.id} unreachable"
                        f"{' even without the safety margin' if tight else ''}: {exc}"
                    )
                    prev = None
                    continue
                if frontier.id != previous:
                    self.event(
                        f"frontier {frontier.id} at {frontier.waypoint[0]:.2f},"
                        f"{frontier.waypoint[1]:.2f}" + (" (tight)" if tight else "")
                    )
                self.bb.set("frontier", frontier.id)
                if action is None:  # reached the frontier point: look around by turning
                    action = Action.TURN_LEFT
                    world.mark_frontier_visited(frontier)
                self.emit(action, f"frontier {frontier.id}")
                return Status.RUNNING
        self.bb.set("frontier", None)
        self.feedback_message = "no reachable frontier" if seen_any else "no frontier left"
        return Status.FAILURE
