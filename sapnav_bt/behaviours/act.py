"""Acting leaves that end an episode or approach a target: Approach, StepBudget, GiveUp."""

from __future__ import annotations

from typing import ClassVar

from py_trees.common import Status

from ..core.errors import PlanningError
from ..core.types import Action
from .base import SapNavBehaviour

STEP_BUDGET_REASON = "step budget"
"""The ``stop_reason`` of StepBudget's STOP: evaluation never counts it as a success."""


class Approach(SapNavBehaviour):
    """Go to a navigable point within ``approach_distance`` of a candidate, face it, STOP.

    Reads the candidate id from ``key`` (``candidate`` for the VLFM baseline, ``accepted``
    for SAP-Nav's GoToAccepted). RUNNING while moving; SUCCESS once STOP is emitted;
    FAILURE when the candidate is gone or unreachable (it is then blacklisted).
    """

    PORTS: ClassVar[tuple[str, ...]] = ("world",)
    READS: ClassVar[tuple[str, ...]] = ("observation", "config")
    OPTIONAL_READS: ClassVar[tuple[str, ...]] = ("candidate", "accepted")
    WRITES: ClassVar[tuple[str, ...]] = ("stop_reason", "events")
    ACTS = True

    def __init__(self, name: str | None = None, key: str = "candidate") -> None:
        super().__init__(name)
        if key not in ("candidate", "accepted"):
            raise ValueError("key must be 'candidate' or 'accepted'")
        self.key = key

    def required_reads(self) -> tuple[str, ...]:
        """The approached key must have a writer."""
        return (*self.READS, self.key)

    def update(self) -> Status:
        """One approach step."""
        cid = self.bb.get(self.key)
        world = self.world
        cand = world.objects.get(cid) if cid is not None else None
        if cid is None or cand is None:
            self.feedback_message = "no candidate"
            return Status.FAILURE
        obs = self.observation
        goals = world.approach_points(cand, self.config.mapping.approach_distance)
        if not goals:
            world.blacklist(cid, "no navigable point near it")
            self.event(f"candidate {cid}: no navigable approach point")
            return Status.FAILURE
        try:
            action = world.step_toward(obs.pose, goals, tolerance=0.1, goal_key=("approach", cid))
        except PlanningError as exc:
            world.blacklist(cid, f"unreachable: {exc}")
            self.event(f"candidate {cid} unreachable")
            return Status.FAILURE
        if action is None:
            turn = world.face(obs.pose, cand.centre)
            if turn is not None:
                self.emit(turn, f"facing candidate {cid}")
                return Status.RUNNING
            self.bb.set("stop_reason", f"reached candidate {cid}")
            self.emit(Action.STOP, f"at candidate {cid}")
            return Status.SUCCESS
        self.emit(action, f"approaching candidate {cid}")
        return Status.RUNNING


class StepBudget(SapNavBehaviour):
    """STOP when the step budget is spent (SUCCESS); FAILURE while steps remain.

    The STOP ends the episode cleanly (a robot must stop); the runner never scores it as a
    success (``stop_reason == "step budget"`` → failure cause ``step_budget``), as Habitat
    fails an episode that runs out of steps.
    """

    READS = ("step", "config")
    WRITES = ("stop_reason",)
    ACTS = True

    def update(self) -> Status:
        """Check the budget."""
        step = int(self.bb.get("step") or 0)
        budget = self.config.agent.max_steps
        if step < budget - 1:
            return Status.FAILURE
        self.bb.set("stop_reason", STEP_BUDGET_REASON)
        self.emit(Action.STOP, "step budget spent")
        return Status.SUCCESS


class GiveUp(SapNavBehaviour):
    """STOP because nothing is left to do (no frontier, no candidate); always SUCCESS."""

    WRITES = ("stop_reason",)
    ACTS = True

    def __init__(self, name: str | None = None, reason: str = "nothing left to explore") -> None:
        super().__init__(name)
        self.reason = reason

    def update(self) -> Status:
        """Emit STOP."""
        self.bb.set("stop_reason", self.reason)
        self.emit(Action.STOP, self.reason)
        return Status.SUCCESS
