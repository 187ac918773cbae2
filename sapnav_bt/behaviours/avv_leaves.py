"""AVV leaves: SufficiencyCheck, RepositionRetry, Verify, AcceptCandidate, GoToAccepted.

Thinking leaves (SufficiencyCheck, Verify, AcceptCandidate) finish within the tick; the
acting leaf RepositionRetry returns RUNNING while it moves to ``v*`` and turns to face the
candidate. The reposition state lives in the AVV service, so a reposition interrupted by a
higher-priority branch (a room snapshot) resumes with its attempts counted.
"""

from __future__ import annotations

from py_trees.common import Status

from ..core.errors import PerceptionError, PlanningError
from ..core.types import Observation
from ..perception.answers import Detection
from .act import Approach
from .base import SapNavBehaviour


def _score(leaf: SapNavBehaviour, obs: Observation, detection: Detection) -> int:
    """The sufficiency score; an unanswerable check counts as insufficient (s = 2)."""
    try:
        return int(leaf.bb.require("perception").score_sufficiency(obs, detection).score)
    except PerceptionError as exc:
        leaf.event(f"sufficiency could not be answered ({exc}); counted as insufficient")
        return 2


class SufficiencyCheck(SapNavBehaviour):
    """Score the current view of the candidate: SUCCESS when ``s ≥ τ`` (verify now).

    ``s`` = visibility + perspective from the VLM (2..10). A candidate not detected in the
    current frame scores as insufficient without a model call.
    """

    READS = ("observation", "candidate", "avv", "perception")
    WRITES = ("verify_with", "events")

    def update(self) -> Status:
        """One sufficiency evaluation."""
        cid = self.bb.get("candidate")
        if cid is None:
            return Status.FAILURE
        avv = self.bb.require("avv")
        obs = self.bb.require("observation")
        state = avv.state(cid)
        view = avv.current_view(cid, obs)
        if view is None:
            self.feedback_message = "candidate not in view"
            return Status.FAILURE
        if state.moving:
            return Status.FAILURE
        s = _score(self, obs, view.detection)
        view.score = s
        state.record(s, obs, view)
        avv.log(cid).scores.append(s)
        self.feedback_message = f"s = {s} (τ = {avv.tau})"
        if s >= avv.tau:
            self.bb.set("verify_with", view)
            return Status.SUCCESS
        return Status.FAILURE


class RepositionRetry(SapNavBehaviour):
    """Move to a better viewpoint ``v*`` and score again; after the last attempt, fall back.

    With sufficiency evaluation (SE): up to ``max_repositions`` repositions while ``s < τ``;
    SUCCESS with ``verify_with`` = the first view reaching ``τ``, or the best-``s`` view once
    the attempts are spent (or no viewpoint is valid). Without SE (the VS+TV ablation): one
    reposition to ``v*``, then SUCCESS with the view there. RUNNING while moving or turning.
    """

    READS = ("observation", "candidate", "world", "avv", "perception", "config")
    WRITES = ("verify_with", "events")
    ACTS = True

    def update(self) -> Status:
        """One reposition step."""
        cid = self.bb.get("candidate")
        world = self.bb.require("world")
        cand = world.objects.get(cid) if cid is not None else None
        if cand is None:
            return Status.FAILURE
        avv = self.bb.require("avv")
        obs = self.bb.require("observation")
        state = avv.state(cid)
        if state.moving:
            return self._move(avv, world, state, cid, cand, obs)
        if avv.variant.se:
            view = avv.current_view(cid, obs)
            if state.last_score is None or (
                view is not None
                and state.history
                and state.history[-1].observation is not obs
                and state.attempts > 0
            ):
                if view is not None:
                    s = _score(self, obs, view.detection)
                    view.score = s
                    state.record(s, obs, view)
                    avv.log(cid).scores.append(s)
                else:
                    state.record(2, obs, avv.fallback_view(cand))
                    avv.log(cid).scores.append(2)
            if state.sufficient():
                self.bb.set("verify_with", state.history[-1].view)
                return Status.SUCCESS
            if state.exhausted():
                return self._fallback(avv, state, cand, "attempts spent")
            if not state.should_reposition():
                return self._fallback(avv, state, cand, "no reposition left")
        elif state.attempts >= 1:
            view = avv.current_view(cid, obs) or avv.fallback_view(cand)
            if view is None:
                return Status.FAILURE
            self.bb.set("verify_with", view)
            return Status.SUCCESS
        choice = avv.choose_viewpoint(cand, obs.pose)
        if choice is None:
            return self._fallback(avv, state, cand, "no valid viewpoint")
        state.start_reposition(choice)
        avv.log(cid).repositions += 1
        avv.move_steps[cid] = 0
        self.event(
            f"candidate {cid}: reposition {state.attempts} to "
            f"({choice.best[0]:.2f}, {choice.best[1]:.2f}), visibility "
            f"{choice.best_visibility:.2f}"
        )
        return self._move(avv, world, state, cid, cand, obs)

    def _move(self, avv, world, state, cid, cand, obs) -> Status:  # type: ignore[no-untyped-def]
        choice = state.target
        avv.move_steps[cid] = avv.move_steps.get(cid, 0) + 1
        give_up = avv.move_steps[cid] > self.bb.require("config").avv.reposition_max_steps
        action = None
        if not give_up:
            try:
                action = world.step_toward(
                    obs.pose,
                    [choice.best],
                    tolerance=0.15,
                    goal_key=("viewpoint", cid, state.attempts),
                )
            except PlanningError:
                give_up = True
        if action is None:
            turn = world.face(obs.pose, cand.centre)
            if turn is not None and not give_up:
                self.emit(turn, f"facing candidate {cid} from v*")
                return Status.RUNNING
            state.arrived()
            self.feedback_message = "arrived at v*" if not give_up else "gave up reaching v*"
            # score the view from here in this same tick
            return self.update()
        self.emit(action, f"to v* of candidate {cid} (attempt {state.attempts})")
        return Status.RUNNING

    def _fallback(self, avv, state, cand, why: str) -> Status:  # type: ignore[no-untyped-def]
        try:
            _, _, view = state.best()
        except Exception:
            view = avv.fallback_view(cand)
        if view is None:
            view = avv.fallback_view(cand)
        if view is None:
            return Status.FAILURE
        self.feedback_message = f"verify with best-s view ({why})"
        self.bb.set("verify_with", view)
        return Status.SUCCESS


class Verify(SapNavBehaviour):
    """Target verification: category, then each parsed attribute; all must hold.

    Uses ``verify_with`` (from the sufficiency branch), else the current view, else the
    candidate's best stored view. Accept → ``accepted``; reject → blacklist
    (``verification: ...``) and FAILURE.
    """

    READS = ("observation", "goal", "candidate", "world", "avv", "perception", "verify_with")
    WRITES = ("accepted", "candidate", "events")

    def update(self) -> Status:
        """One verification (one category call + one call per attribute)."""
        cid = self.bb.get("candidate")
        world = self.bb.require("world")
        cand = world.objects.get(cid) if cid is not None else None
        if cand is None:
            return Status.FAILURE
        avv = self.bb.require("avv")
        obs = self.bb.require("observation")
        view = self.bb.get("verify_with") or avv.current_view(cid, obs) or avv.fallback_view(cand)
        if view is None:
            return Status.FAILURE
        goal = self.bb.require("goal")
        try:
            answer = self.bb.require("perception").verify(
                view.observation, view.detection, goal.category, goal.attributes
            )
        except PerceptionError as exc:  # policy: an unanswerable verification rejects
            avv.log(cid).verdict = False
            avv.log(cid).reason = f"model error: {exc}"
            world.blacklist(cid, f"verification: model error: {exc}")
            self.event(f"candidate {cid} rejected: verification could not be answered ({exc})")
            self.bb.set("candidate", None)
            return Status.FAILURE
        log = avv.log(cid)
        log.verdict = answer.accepted
        if answer.accepted:
            self.bb.set("accepted", cid)
            self.event(f"candidate {cid} accepted")
            self.feedback_message = "accepted"
            return Status.SUCCESS
        failed = [a.attribute.phrase() for a in answer.attributes if not a.holds]
        why = "not a " + goal.category if not answer.category_match else f"not {', '.join(failed)}"
        log.reason = why
        world.blacklist(cid, f"verification: {why}")
        self.event(f"candidate {cid} rejected: {why}")
        self.bb.set("candidate", None)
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


class GoToAccepted(Approach):
    """Approach the accepted target's viewpoint and STOP (DESIGN.md's GoToAccepted)."""

    WRITES = ("stop_reason", "events", "accepted")

    def __init__(self, name: str | None = None) -> None:
        super().__init__(name, key="accepted")

    def update(self) -> Status:
        """Approach; an accepted target that turns out unreachable is dropped."""
        status = super().update()
        if status == Status.FAILURE and self.bb.get("accepted") is not None:
            self.bb.set("accepted", None)
        return status
