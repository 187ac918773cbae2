"""AVV: Active Viewpoint Verification as one per-episode service.

It holds the reposition state of every candidate, chooses viewpoints ``v*`` on the agent's
maps, and keeps the diagnostics (repositions per candidate, every sufficiency score and
verification answer). The paper's ablations switch its three parts:

========  ==========  ==========  ============
variant   SE          VS          TV
========  ==========  ==========  ============
SE+VS+TV  yes         yes         yes (SAP-Nav)
VS+TV     no          yes (once)  yes
TV        no          no          yes
SE+VS     yes         yes         no (accept after the best view)
none      no          no          no (accept the first consistent candidate)
========  ==========  ==========  ============
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..core.config import SapNavConfig
from ..core.errors import PerceptionError, PlanningError
from ..core.types import Action, Observation, Pose
from ..mapping.object_map import ObjectCandidate
from ..mapping.world import WorldModel
from ..perception.answers import Detection
from ..perception.protocols import PerceptionPort
from .retry import RepositionState
from .viewpoints import ViewpointChoice, ViewpointSelector

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class AVVVariant:
    """Which AVV parts run: sufficiency evaluation, viewpoint selection, target verification."""

    se: bool = True
    vs: bool = True
    tv: bool = True

    @property
    def name(self) -> str:
        """The paper's label."""
        parts = [p for p, on in (("SE", self.se), ("VS", self.vs), ("TV", self.tv)) if on]
        return "+".join(parts) if parts else "none"


@dataclass
class VerificationView:
    """The view a candidate is verified with: observation, detection and its score ``s``."""

    observation: Observation
    detection: Detection
    score: int | None = None


@dataclass(frozen=True)
class SufficiencyResult:
    """One sufficiency evaluation as the ``SufficiencyCheck`` leaf reports it.

    ``view`` is set when ``s ≥ τ`` (verify with it); ``score`` is ``None`` when nothing was
    scored (a reposition is in progress, or the candidate is not in view); ``note`` says why
    (for the leaf's feedback and the episode's events).
    """

    sufficient: bool
    score: int | None
    view: VerificationView | None
    note: str
    model_error: bool = False


@dataclass
class CandidateLog:
    """What AVV did with one candidate (diagnostics).

    ``redetects``: re-detections asked at ``v*`` (the reposition ended facing the candidate
    and this step's detections missed it); ``redetect_hits``: those that found it (the view
    was scored); ``redetect_misses``: those that did not, or could not be answered — each
    one a missed detection. ``projections``: views scored or used from the candidate's
    projected region because no detection covered it (``AVV.projected_view``);
    ``lost_at_viewpoint``: evaluations right after a reposition with no view at all (neither
    detected, re-detected nor projected) — each one a reposition attempt lost.
    """

    scores: list[int] = field(default_factory=list)
    repositions: int = 0
    verdict: bool | None = None
    reason: str = ""
    redetects: int = 0
    redetect_hits: int = 0
    redetect_misses: int = 0
    projections: int = 0
    lost_at_viewpoint: int = 0


class AVV:
    """Sufficiency, viewpoint selection and verification bookkeeping for one episode."""

    def __init__(
        self,
        config: SapNavConfig,
        world: WorldModel,
        camera_height: float,
        vfov: float,
        variant: AVVVariant | None = None,
    ) -> None:
        self.config = config
        self.variant = variant or AVVVariant()
        self.world = world
        ac = config.avv
        self.tau = ac.tau
        self.selector = ViewpointSelector(ac, camera_height, vfov, config.agent.radius)
        self._states: dict[int, RepositionState] = {}
        self.logs: dict[int, CandidateLog] = {}
        self.last_choice: ViewpointChoice | None = None
        self._move_steps: dict[int, int] = {}
        self._tried: dict[int, list[tuple[float, float]]] = {}
        self._aimed: set[int] = set()

    def reset_goal(self) -> None:
        """Forget every per-candidate state (a new goal of a mission keeps the maps)."""
        self._states.clear()
        self.logs.clear()
        self.last_choice = None
        self._move_steps.clear()
        self._tried.clear()
        self._aimed.clear()

    def state(self, candidate_id: int) -> RepositionState:
        """The reposition state of a candidate (created on first use).

        The number of attempts is the tree's business (the ``RepositionAttempts`` node's
        ``attempts``); the state only counts them, so its own limit is never the binding one.
        """
        if candidate_id not in self._states:
            self._states[candidate_id] = RepositionState(1_000_000, tau=self.tau)
        return self._states[candidate_id]

    # -- the reposition loop (driven by the AVV leaves) --------------------------------
    def attempts(self, candidate_id: int) -> int:
        """Repositions started for a candidate so far."""
        st = self._states.get(candidate_id)
        return st.attempts if st is not None else 0

    def repositioning(self, candidate_id: int) -> bool:
        """Whether a reposition toward ``v*`` is under way for a candidate."""
        st = self._states.get(candidate_id)
        return st is not None and st.moving

    def evaluate(
        self,
        candidate_id: int,
        cand: ObjectCandidate,
        obs: Observation,
        perception: PerceptionPort,
    ) -> SufficiencyResult:
        """Score the current view of a candidate: ``s`` = visibility + perspective (2..10).

        Nothing is scored while a reposition is under way. An unanswerable model call counts
        as insufficient (``s = 2``).

        The view scored is the candidate's detection in this step. Right after a reposition
        that ended facing the candidate (the first evaluation since), a candidate missing
        from this step's detections is looked for once more (``avv.redetect_at_viewpoint``,
        on by default): the detector is asked for its category on this observation, and a
        detection that fuses into this candidate
        (:meth:`~sapnav_bt.mapping.world.WorldModel.match_detection`) is scored as usual
        (``CandidateLog.redetect_*``). Still missing, the candidate's projected region is
        scored (``avv.project_missed_candidate``, on by default; :meth:`projected_view`): the
        agent knows where the object is, so the VLM is shown that crop, as the paper's
        sufficiency prompt is. With no view at all the frame is not sent to the model (after
        a reposition the attempt is lost: ``CandidateLog.lost_at_viewpoint``); the first time
        (nothing scored yet for the candidate) it is recorded as ``s = 2`` with its best
        stored view, so the best-``s`` fallback has a view to use.
        """
        state = self.state(candidate_id)
        if state.moving:
            return SufficiencyResult(False, None, None, "repositioning")
        aimed = candidate_id in self._aimed
        self._aimed.discard(candidate_id)  # only the first evaluation at v* re-detects
        if state.history and state.history[-1].observation is obs:
            # this frame was scored already in this tick (a reposition that ended where it
            # began): the answer would be the same, so it is not asked or recorded again
            last = state.history[-1]
            ok = last.score >= self.tau
            view_ok = last.view if ok and isinstance(last.view, VerificationView) else None
            return SufficiencyResult(ok, last.score, view_ok, f"s = {last.score} (this frame)")
        view = self.current_view(candidate_id, obs)
        found, note, error = "", "candidate not in view", False
        if view is None and aimed and self.config.avv.redetect_at_viewpoint:
            view, note, error = self.redetect(candidate_id, cand, obs, perception)
            if view is not None:
                found = "; re-detected at v*"
        if view is None and self.config.avv.project_missed_candidate:
            view = self.projected_view(candidate_id, cand, obs)
            if view is not None:
                found = "; its projected region, not detected"
        if view is None:
            if aimed:
                self.log(candidate_id).lost_at_viewpoint += 1
            if state.last_score is None:
                state.record(2, obs, self.fallback_view(cand))
                self.log(candidate_id).scores.append(2)
            return SufficiencyResult(False, None, None, note, model_error=error)
        try:
            s = int(perception.score_sufficiency(obs, view.detection).score)
        except PerceptionError as exc:  # policy: insufficient, whatever τ is
            view.score = 2
            state.record(2, obs, view)
            self.log(candidate_id).scores.append(2)
            note = f"sufficiency could not be answered ({exc}); counted as insufficient"
            return SufficiencyResult(False, 2, None, note, model_error=True)
        view.score = s
        state.record(s, obs, view)
        self.log(candidate_id).scores.append(s)
        ok = s >= self.tau
        note = f"s = {s} (τ = {self.tau}{found})"
        return SufficiencyResult(ok, s, view if ok else None, note)

    def redetect(
        self,
        candidate_id: int,
        cand: ObjectCandidate,
        obs: Observation,
        perception: PerceptionPort,
    ) -> tuple[VerificationView | None, str, bool]:
        """Ask the detector once more for the candidate's category on ``obs``.

        Returns the view with the best-scoring detection that fuses into this candidate
        (``None`` when none does), a note, and whether the detector could not answer (a
        ``PerceptionError``, counted as a miss). Counted in the candidate's log.
        """
        entry = self.log(candidate_id)
        entry.redetects += 1
        try:
            detections = perception.detect(obs, [cand.label])
        except PerceptionError as exc:  # policy: a miss, the attempt is lost
            entry.redetect_misses += 1
            note = f"re-detection at v* could not be answered ({exc}); candidate not in view"
            return None, note, True
        best: Detection | None = None
        for det in detections:
            if det.label != cand.label or (best is not None and det.score <= best.score):
                continue
            if self.world.match_detection(det, obs) == candidate_id:
                best = det
        if best is None:
            entry.redetect_misses += 1
            return None, "candidate not in view (not re-detected at v*)", False
        entry.redetect_hits += 1
        return VerificationView(obs, best), "re-detected at v*", False

    def begin_reposition(
        self, candidate_id: int, cand: ObjectCandidate, pose: Pose
    ) -> ViewpointChoice | None:
        """Choose ``v*`` and start one reposition toward it (one attempt); ``None`` when no
        viewpoint is valid (then nothing is counted)."""
        choice = self.choose_viewpoint(cand, pose)
        if choice is None:
            return None
        self.state(candidate_id).start_reposition(choice)
        self.log(candidate_id).repositions += 1
        self._move_steps[candidate_id] = 0
        self._aimed.discard(candidate_id)
        return choice

    def reposition_step(
        self, candidate_id: int, cand: ObjectCandidate, pose: Pose
    ) -> Action | None:
        """The next action of the reposition under way, or ``None`` once it has ended.

        Walks to ``v*`` and turns to face the candidate; gives up (and counts the attempt as
        arrived) after ``reposition_max_steps`` steps or when ``v*`` cannot be planned to.
        A reposition that ended facing the candidate (not given up) lets the next
        :meth:`evaluate` re-detect it.
        """
        state = self.state(candidate_id)
        choice = state.target
        assert isinstance(choice, ViewpointChoice)
        self._move_steps[candidate_id] = self._move_steps.get(candidate_id, 0) + 1
        give_up = self._move_steps[candidate_id] > self.config.avv.reposition_max_steps
        action = None
        if not give_up:
            try:
                action = self.world.step_toward(
                    pose,
                    [choice.best],
                    tolerance=0.15,
                    goal_key=("viewpoint", candidate_id, state.attempts),
                )
            except PlanningError:
                give_up = True
        if action is not None:
            return action
        turn = self.world.face(pose, cand.centre)
        if turn is not None and not give_up:
            return turn
        state.arrived()
        if not give_up:
            self._aimed.add(candidate_id)
        return None

    def record_verdict(self, candidate_id: int, accepted: bool, reason: str = "") -> None:
        """Remember a candidate's verification verdict (diagnostics)."""
        entry = self.log(candidate_id)
        entry.verdict = accepted
        if reason:
            entry.reason = reason

    def best_view(self, candidate_id: int, cand: ObjectCandidate) -> VerificationView | None:
        """The view with the highest ``s`` so far, else the candidate's best stored view."""
        st = self._states.get(candidate_id)
        view = None
        if st is not None and st.history:
            view = st.best()[2]
        if not isinstance(view, VerificationView):
            view = self.fallback_view(cand)
        return view

    def log(self, candidate_id: int) -> CandidateLog:
        """The diagnostics record of a candidate."""
        return self.logs.setdefault(candidate_id, CandidateLog())

    def current_view(self, candidate_id: int, obs: Observation) -> VerificationView | None:
        """The candidate as detected in this step's observation, if it was."""
        det = self.world.current_detections.get(candidate_id)
        if det is None or self.world.step != obs.step:
            return None
        return VerificationView(obs, det)

    def projected_view(
        self, candidate_id: int, cand: ObjectCandidate, obs: Observation
    ) -> VerificationView | None:
        """The candidate's projected region in ``obs`` when no detection covers it.

        The object map projects the candidate's points through the camera and keeps the
        unoccluded part (:meth:`~sapnav_bt.mapping.object_map.ObjectMap.project`): the
        region the VLM is shown as the candidate crop. ``None`` when the candidate is out of
        frame, occluded, or nothing lies at its depth. Counted in the log's ``projections``.
        """
        det = self.world.objects.project(cand, obs.depth, obs.pose)
        if det is None:
            return None
        self.log(candidate_id).projections += 1
        return VerificationView(obs, det)

    def view_now(
        self, candidate_id: int, cand: ObjectCandidate, obs: Observation
    ) -> VerificationView | None:
        """This step's view of the candidate: its detection, else (``avv.project_missed_candidate``)
        its projected region; ``None`` when neither."""
        view = self.current_view(candidate_id, obs)
        if view is None and self.config.avv.project_missed_candidate:
            view = self.projected_view(candidate_id, cand, obs)
        return view

    def fallback_view(self, cand: ObjectCandidate) -> VerificationView | None:
        """The candidate's best stored view (when it is not visible now)."""
        best = cand.best_view
        if best is None or best.observation is None:
            return None
        return VerificationView(best.observation, best.detection)

    def choose_viewpoint(
        self, cand: ObjectCandidate, pose: Pose, avoid_radius: float = 0.4
    ) -> ViewpointChoice | None:
        """``v*`` for a candidate on the current maps (``None`` when no viewpoint is valid).

        Viewpoints within ``avoid_radius`` of one already tried for this candidate (and of
        the agent's own position) are skipped: the view from there was already scored. Of the
        rest, the best objective wins; ties (within the selector's ``tie_tolerance``) go to
        the viewpoint nearest the agent (docs/method.md).
        """
        choice = self.selector.select(
            self.world.maps, cand.rows, cand.cols, cand.top_height, (pose.x, pose.y)
        )
        if choice is None:
            self.last_choice = None
            return None
        tried = [*self._tried.get(cand.id, []), (pose.x, pose.y)]
        pts = choice.points
        ok = choice.kept & np.isfinite(choice.objective)
        for tx, ty in tried:
            ok &= np.hypot(pts[:, 0] - tx, pts[:, 1] - ty) > avoid_radius
        if not ok.any():
            self.last_choice = None
            return None
        obj = np.where(ok, choice.objective, -np.inf)
        # the best objective; ties go to the viewpoint nearest the agent, as the selector's do
        ties = np.flatnonzero(ok & (obj >= float(obj.max()) - self.selector.tie_tolerance))
        near = np.hypot(pts[ties, 0] - pose.x, pts[ties, 1] - pose.y)
        i = int(ties[int(np.argmin(near))])
        bx, by = float(pts[i, 0]), float(pts[i, 1])
        yaw = math.atan2(choice.centre[1] - by, choice.centre[0] - bx)
        choice = replace(
            choice,
            best=(bx, by),
            best_index=i,
            best_visibility=float(choice.visibility[i]),
            yaw=yaw,
        )
        self._tried.setdefault(cand.id, []).append((bx, by))
        self.last_choice = choice
        return choice


def vfov_of(width: int, height: int, hfov_deg: float) -> float:
    """Vertical field of view (radians) of a pinhole camera with square pixels."""
    return 2.0 * math.atan(math.tan(math.radians(hfov_deg) / 2.0) * height / width)
