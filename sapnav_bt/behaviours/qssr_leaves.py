"""QSSR leaves: RoomSnapshot (S2, acting), SpatialQuery (thinking), GoToCandidateRoom (acting).

The state these leaves act on (snapshot schedules, captured frames, investigated candidates)
is QSSR's; the leaves translate blackboard ↔ service call ↔ status.
"""

from __future__ import annotations

from py_trees.common import Status

from ..core.errors import PerceptionError, PlanningError
from ..core.types import Action, Granularity
from .base import SapNavBehaviour


class RoomSnapshot(SapNavBehaviour):
    """Take the room snapshot QSSR asks for: face its heading, rotate in place, classify.

    * The start room: QSSR classifies the initial panorama's frames (``v0``) once they exist.
    * First entry / expansion: turns to each of the ``N_v`` yaws QSSR schedules, capturing one
      frame at each; QSSR classifies the frames together as one stitched snapshot. No
      translation. The schedule and the captured frames are QSSR's
      (:meth:`sapnav_bt.qssr.service.QSSR.snapshot_step`).

    RUNNING while turning; FAILURE when there is nothing to do (including the tick in which a
    snapshot was classified: classification takes no environment step, so the next branch of
    ``Act`` acts in that tick).
    """

    PORTS = ("qssr", "perception")
    READS = ("observation", "panorama")
    WRITES = ("events",)
    ACTS = True

    def update(self) -> Status:
        """One snapshot step."""
        frames = self.bb.get("panorama") or []
        step = self.qssr.snapshot_step(self.observation, frames, self.perception)
        for text in step.events:
            self.event(text)
        if step.action is None:
            return Status.FAILURE
        self.emit(step.action, step.note)
        return Status.RUNNING


class SpatialQuery(SapNavBehaviour):
    """Does the candidate satisfy the goal's room / region constraint (QSSR)?

    SUCCESS when it does (or at scene / instance level, where there is none); FAILURE with
    ``rejection`` set (reason ``spatial: ...``, for the Blacklist node) when QSSR is sure it
    does not; FAILURE alone when QSSR suspended the candidate (an unsure "no": DetectCandidate
    skips it until its room's evidence changes), with ``pending_query`` set when the "no" was
    unsure because the room's snapshots show too little of it (GoToCandidateRoom then walks into
    the room, where QSSR takes a coverage snapshot);
    FAILURE with ``pending_query`` set when its room is not known yet (GoToCandidateRoom then
    goes closer). A candidate that stays unknown after the agent went to it is rejected.
    """

    PORTS = ("world", "qssr", "perception")
    READS = ("goal", "candidate")
    WRITES = ("pending_query", "rejection")

    def update(self) -> Status:
        """One query (cached per candidate and room version inside QSSR)."""
        goal = self.goal
        if goal.granularity in (Granularity.SCENE, Granularity.INSTANCE):
            return Status.SUCCESS
        cid = self.bb.get("candidate")
        cand = self.world.objects.get(cid) if cid is not None else None
        if cand is None:
            return Status.FAILURE
        qssr = self.qssr
        try:
            verdict = qssr.check(goal, cid, cand.rows, cand.cols, self.perception)
        except PerceptionError as exc:  # policy: an unanswerable region query rejects
            self.bb.set("rejection", f"spatial: model error: {exc}")
            self.bb.set("pending_query", None)
            self.feedback_message = "the spatial query could not be answered"
            return Status.FAILURE
        self.feedback_message = verdict.reason
        if verdict.ok:
            self.bb.set("pending_query", None)
            return Status.SUCCESS
        if verdict.suspended:  # an unsure "no": QSSR asks again when the room's evidence changes
            # a "no" unsure because V_k shows too little of the room: go and look at the rest
            self.bb.set("pending_query", cid if qssr.needs_views(cid) else None)
            return Status.FAILURE
        if verdict.ok is None and not qssr.investigated(cid):
            self.bb.set("pending_query", cid)
            return Status.FAILURE
        self.bb.set("rejection", f"spatial: {verdict.reason}")
        self.bb.set("pending_query", None)
        return Status.FAILURE


class GoToCandidateRoom(SapNavBehaviour):
    """Walk toward a candidate whose room is not known yet, so QSSR can learn it — or whose
    region "no" waits for views of the rest of its room.

    The goal is a navigable point within 1.5 m of the candidate, inside the candidate's
    segmented room when that room exists (so the agent enters it and its first-entry snapshot
    fires), else any such point.

    RUNNING while walking; FAILURE when there is no such candidate or on arrival (QSSR then
    marks the candidate investigated, so SpatialQuery decides next time).
    """

    PORTS = ("world", "qssr")
    READS = ("observation", "pending_query")
    WRITES = ("pending_query", "events")
    ACTS = True

    def update(self) -> Status:
        """One step toward the candidate."""
        cid = self.bb.get("pending_query")
        world = self.world
        cand = world.objects.get(cid) if cid is not None else None
        if cid is None or cand is None or world.is_blacklisted(cid):
            return Status.FAILURE
        obs = self.observation
        goals = world.approach_points(cand, 1.5)
        # end inside the candidate's room when its room is known but not yet typed: arriving
        # beside an object is not entering its room, and the first-entry snapshot needs entry
        inside = self.qssr.points_in_room(goals, self.qssr.room_of(cand.rows, cand.cols))
        goals = inside or goals
        done = not goals
        action = None
        if not done:
            try:
                action = world.step_toward(
                    obs.pose, goals, tolerance=0.2, goal_key=("investigate", cid)
                )
            except PlanningError:
                done = True
        if done or action is None:
            self.qssr.mark_investigated(cid)
            self.bb.set("pending_query", None)
            return Status.FAILURE
        self.emit(action, f"going to candidate {cid} to see its room")
        return Status.RUNNING


class ReconsiderSuspended(SapNavBehaviour):
    """Nothing is left to explore: let the kept-aside candidate with the least sure spatial
    "no" through to verification before giving up.

    Candidates whose spatial "no" was unsure are suspended or parked, never blacklisted
    (QSSR's belief rules); when exploration is exhausted they are the best evidence left.
    QSSR releases the weakest one (:meth:`~sapnav_bt.qssr.service.QSSR.reconsider`), and this
    leaf takes one step toward it (or a turn when no path is known) so the next tick's
    DetectCandidate picks it up. FAILURE when there is none left (GiveUp follows).
    """

    PORTS = ("world", "qssr")
    READS = ("observation",)
    WRITES = ("events",)
    ACTS = True

    def update(self) -> Status:
        """Release one candidate and step toward it."""
        cid = self.qssr.reconsider()
        if cid is None:
            return Status.FAILURE
        world = self.world
        cand = world.objects.get(cid)
        action = None
        if cand is not None:
            goals = world.approach_points(cand, 1.5)
            if goals:
                try:
                    action = world.step_toward(
                        self.observation.pose, goals, tolerance=0.2, goal_key=("reconsider", cid)
                    )
                except PlanningError:
                    action = None
        self.event(f"nothing left to explore: reconsidering candidate {cid}")
        self.emit(action if action is not None else Action.TURN_LEFT, f"reconsidering {cid}")
        return Status.RUNNING
