"""Candidate leaves: pick the detection to consider next."""

from __future__ import annotations

from py_trees.common import Status

from ..blackboard.ports import QSSRPort
from .base import SapNavBehaviour


class DetectCandidate(SapNavBehaviour):
    """The best non-blacklisted, non-suspended object-map candidate of the goal category.

    SUCCESS (writing ``candidate``) when one scores at least ``min_score``; FAILURE
    otherwise. A candidate already chosen stays chosen while it exists and is not
    blacklisted ("sticky"), so the agent does not flip between two objects.
    """

    PORTS = ("world",)
    OPTIONAL_PORTS = ("qssr",)
    READS = ("goal", "candidate")
    WRITES = ("candidate", "events")

    def __init__(
        self, name: str | None = None, min_score: float = 0.0, min_detections: int = 1
    ) -> None:
        super().__init__(name)
        self.min_score = min_score
        self.min_detections = min_detections

    def update(self) -> Status:
        """Choose (or keep) a candidate."""
        goal = self.goal
        world = self.world
        qssr: QSSRPort | None = self.bb.get("qssr")
        current = self.bb.get("candidate")
        pool = [
            c
            for c in world.objects.candidates(goal.category)
            if not world.is_blacklisted(c.id)
            and c.max_score >= self.min_score
            and c.n_detections >= self.min_detections
            and not (qssr is not None and qssr.suspended(c.id))
        ]
        if not pool:
            if current is not None:
                self.bb.set("candidate", None)
            self.feedback_message = f"no {goal.category} candidate"
            return Status.FAILURE
        ids = {c.id for c in pool}
        if current in ids:
            chosen = current
        else:
            chosen = max(pool, key=lambda c: (c.max_score, c.n_detections)).id
            self.event(f"candidate {chosen} ({goal.category})")
        self.bb.set("candidate", chosen)
        self.feedback_message = f"candidate {chosen}"
        return Status.SUCCESS
