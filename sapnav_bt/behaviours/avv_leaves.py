"""AVV leaves and the reposition retry node.

The shape of SAP-Nav's check is the tree's, and every piece of it is a node::

    Sufficient? (Selector, memory)
    ├── SufficiencyCheck                 s ≥ τ → verify now
    ├── RepositionAttempts ×3            a visible retry node; its ×N is a parameter
    │   └── Reposition → SufficiencyCheck   (Sequence, memory)
    └── UseBestView                      the attempts are spent: the best-s view
    Decide (Selector, memory)
    ├── Accept (Sequence, memory): Verify → GoToAccepted (first step)
    └── Blacklist                        a rejection is remembered; exploration resumes

Leaves only translate blackboard ↔ service call ↔ status: the reposition state machine, its
attempt counter and every score live in the AVV service (:class:`sapnav_bt.avv.service.AVV`),
so a reposition interrupted by a higher-priority branch (a room snapshot) resumes with its
attempts counted. Thinking leaves (SufficiencyCheck, Verify, AcceptCandidate, UseBestView,
UseCurrentView, Blacklist) finish within the tick; Reposition returns RUNNING while it moves.
"""

from __future__ import annotations

from collections.abc import Iterator

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from ..core.errors import PerceptionError
from ..mapping.object_map import ObjectCandidate
from .act import Approach
from .base import SapNavBehaviour, SapNavDecorator


def _candidate(leaf: SapNavBehaviour | SapNavDecorator) -> tuple[int, ObjectCandidate] | None:
    cid = leaf.bb.get("candidate")
    cand = leaf.world.objects.get(cid) if cid is not None else None
    return (int(cid), cand) if cand is not None else None


class SufficiencyCheck(SapNavBehaviour):
    """Score the current view of the candidate: SUCCESS when ``s ≥ τ`` (verify now).

    ``s`` = visibility + perspective from the VLM (2..10). A candidate not detected in the
    current frame scores as insufficient without a model call; so does an unanswerable call.
    """

    PORTS = ("world", "avv", "perception")
    READS = ("observation", "candidate")
    WRITES = ("verify_with", "events")

    def update(self) -> Status:
        """One sufficiency evaluation."""
        found = _candidate(self)
        if found is None:
            return Status.FAILURE
        cid, cand = found
        result = self.avv.evaluate(cid, cand, self.observation, self.perception)
        self.feedback_message = result.note
        if result.model_error:
            self.event(result.note)
        if result.sufficient:
            self.bb.set("verify_with", result.view)
            return Status.SUCCESS
        return Status.FAILURE


class Reposition(SapNavBehaviour):
    """Move to the viewpoint ``v*`` AVV selects for the candidate and face it.

    Starts a reposition (one attempt) when none is under way; RUNNING while walking and
    turning; SUCCESS on arrival (or when AVV gave up reaching ``v*``) without an action, so
    the next node scores the new view in the same tick; FAILURE when no viewpoint is valid.
    """

    PORTS = ("world", "avv")
    READS = ("observation", "candidate")
    WRITES = ("events",)
    ACTS = True

    def update(self) -> Status:
        """One reposition step."""
        found = _candidate(self)
        if found is None:
            return Status.FAILURE
        cid, cand = found
        avv = self.avv
        obs = self.observation
        if not avv.repositioning(cid):
            choice = avv.begin_reposition(cid, cand, obs.pose)
            if choice is None:
                self.feedback_message = "no valid viewpoint"
                return Status.FAILURE
            self.event(
                f"candidate {cid}: reposition {avv.attempts(cid)} to "
                f"({choice.best[0]:.2f}, {choice.best[1]:.2f}), visibility "
                f"{choice.best_visibility:.2f}"
            )
        action = avv.reposition_step(cid, cand, obs.pose)
        if action is None:
            self.feedback_message = f"reposition {avv.attempts(cid)} ended at v*"
            return Status.SUCCESS
        self.emit(action, f"to v* of candidate {cid} (attempt {avv.attempts(cid)})")
        return Status.RUNNING


class RepositionAttempts(SapNavDecorator):
    """Retry its child (Reposition → SufficiencyCheck) until it succeeds, ``attempts`` times.

    Like BehaviorTree.CPP's ``RetryUntilSuccessful``, a failed attempt is retried within
    the same tick, so the move toward the next ``v*`` starts in the tick the last view was
    scored. The attempt counter is AVV's, per candidate (a pre-empted reposition resumes
    with its attempts counted). FAILURE once ``attempts`` repositions are spent, or when the
    child fails without repositioning (no valid viewpoint).
    """

    PORTS = ("world", "avv")
    READS = ("candidate",)

    def __init__(self, child: Behaviour, name: str | None = None, attempts: int = 3) -> None:
        if attempts < 1:
            raise ValueError(f"attempts must be >= 1, got {attempts}")
        super().__init__(child=child, name=name or f"Retry ×{attempts}")
        self.attempts = int(attempts)

    def tick(self) -> Iterator[Behaviour]:
        """Tick the child, again in the same tick after a failed attempt."""
        if self.status != Status.RUNNING:
            self.initialise()
        status = Status.FAILURE
        found = _candidate(self)
        for _ in range(self.attempts + 2):
            if found is None:
                break
            cid = found[0]
            avv = self.avv
            moving, started = avv.repositioning(cid), avv.attempts(cid)
            if not moving and started >= self.attempts:
                self.feedback_message = f"{started}/{self.attempts} attempts spent"
                break
            yield from self.decorated.tick()
            status = self.decorated.status
            if status != Status.FAILURE:
                self.feedback_message = f"attempt {avv.attempts(cid)}/{self.attempts}"
                break
            progressed = avv.attempts(cid) > started or (moving and not avv.repositioning(cid))
            if not progressed:
                self.feedback_message = "no reposition possible"
                break
        if status != Status.RUNNING:
            self.stop(status)
        self.status = status
        yield self

    def update(self) -> Status:  # pragma: no cover - tick() decides
        """Unused: :meth:`tick` decides the status."""
        return self.status


class UseBestView(SapNavBehaviour):
    """Verify with the best-``s`` view so far (the paper's fallback after three attempts)."""

    PORTS = ("world", "avv")
    READS = ("candidate",)
    WRITES = ("verify_with",)

    def update(self) -> Status:
        """Pick the view."""
        found = _candidate(self)
        if found is None:
            return Status.FAILURE
        view = self.avv.best_view(*found)
        if view is None:
            self.feedback_message = "no stored view"
            return Status.FAILURE
        self.feedback_message = f"verify with the best-s view (s = {view.score})"
        self.bb.set("verify_with", view)
        return Status.SUCCESS


class UseCurrentView(SapNavBehaviour):
    """Verify with the current view of the candidate (its detection, else its projected
    region: ``AVV.view_now``), else its best stored view (VS+TV)."""

    PORTS = ("world", "avv")
    READS = ("observation", "candidate")
    WRITES = ("verify_with",)

    def update(self) -> Status:
        """Pick the view."""
        found = _candidate(self)
        if found is None:
            return Status.FAILURE
        cid, cand = found
        view = self.avv.view_now(cid, cand, self.observation) or self.avv.fallback_view(cand)
        if view is None:
            return Status.FAILURE
        self.bb.set("verify_with", view)
        return Status.SUCCESS


class Verify(SapNavBehaviour):
    """Target verification: category, then each parsed attribute; all must hold.

    Uses ``verify_with`` (from the sufficiency branch), else the current view, else the
    candidate's best stored view. Accept → ``accepted``, SUCCESS; reject → ``rejection``
    (for the Blacklist node), FAILURE. An unanswerable verification rejects.
    """

    PORTS = ("world", "avv", "perception")
    READS = ("observation", "goal", "candidate")
    OPTIONAL_READS = ("verify_with",)
    WRITES = ("accepted", "rejection", "events")

    def update(self) -> Status:
        """One verification (one category call + one call per attribute)."""
        found = _candidate(self)
        if found is None:
            return Status.FAILURE
        cid, cand = found
        avv = self.avv
        view = (
            self.bb.get("verify_with")
            or avv.current_view(cid, self.observation)
            or avv.fallback_view(cand)
        )
        if view is None:
            return Status.FAILURE
        goal = self.goal
        try:
            if goal.relations:  # judged structurally (their flat mirrors are not repeated)
                answer = self.perception.verify(
                    view.observation,
                    view.detection,
                    goal.category,
                    goal.attributes,
                    relations=goal.relations,
                )
            else:
                answer = self.perception.verify(
                    view.observation, view.detection, goal.category, goal.attributes
                )
        except PerceptionError as exc:  # policy: an unanswerable verification rejects
            avv.record_verdict(cid, False, f"model error: {exc}")
            self.bb.set("rejection", f"verification: model error: {exc}")
            self.feedback_message = "verification could not be answered"
            return Status.FAILURE
        if answer.accepted:
            avv.record_verdict(cid, True)
            self.bb.set("accepted", cid)
            self.event(f"candidate {cid} accepted")
            self.feedback_message = "accepted"
            return Status.SUCCESS
        failed = [a.attribute.phrase() for a in answer.attributes if not a.holds]
        why = "not a " + goal.category if not answer.category_match else f"not {', '.join(failed)}"
        avv.record_verdict(cid, False, why)
        self.bb.set("rejection", f"verification: {why}")
        self.feedback_message = f"rejected: {why}"
        return Status.FAILURE


class AcceptCandidate(SapNavBehaviour):
    """Accept the current candidate without verification (the no-TV ablations)."""

    READS = ("candidate",)
    WRITES = ("accepted",)

    def update(self) -> Status:
        """Accept."""
        cid = self.bb.get("candidate")
        if cid is None:
            return Status.FAILURE
        self.bb.set("accepted", cid)
        return Status.SUCCESS


class Blacklist(SapNavBehaviour):
    """Remember a rejected candidate (``rejection`` from SpatialQuery or Verify).

    The candidate is blacklisted with the rejection as its reason and cleared, so the next
    detection is considered; FAILURE either way (nothing was rejected, or the rejection was
    recorded), so ``Act`` falls through to its next branch and the agent acts this tick.
    """

    PORTS = ("world",)
    READS = ("candidate", "rejection")
    WRITES = ("candidate", "rejection", "verify_with", "events")

    def update(self) -> Status:
        """Record the rejection."""
        reason = self.bb.get("rejection")
        cid = self.bb.get("candidate")
        if reason is None or cid is None:
            self.feedback_message = "nothing rejected"
            return Status.FAILURE
        self.world.blacklist(cid, reason)
        self.event(f"candidate {cid} rejected: {reason}")
        self.bb.set("candidate", None)
        self.bb.set("rejection", None)
        self.bb.set("verify_with", None)  # never verify the next candidate with this view
        self.feedback_message = f"blacklisted {cid}: {reason}"
        return Status.FAILURE


class GoToAccepted(Approach):
    """Approach the accepted target's viewpoint and STOP (the tree's top-priority approach)."""

    WRITES = ("stop_reason", "events", "accepted")

    def __init__(self, name: str | None = None) -> None:
        super().__init__(name, key="accepted")

    def update(self) -> Status:
        """Approach; an accepted target that turns out unreachable is dropped."""
        status = super().update()
        if status == Status.FAILURE and self.bb.get("accepted") is not None:
            self.bb.set("accepted", None)
        return status
