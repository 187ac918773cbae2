"""QSSR leaves: RoomSnapshot (S2, acting), SpatialQuery (thinking), GoToCandidateRoom (acting)."""

from __future__ import annotations

from py_trees.common import Status

from ..core.errors import PerceptionError, PlanningError
from ..core.types import Action, Granularity, wrap_angle
from .base import SapNavBehaviour


class RoomSnapshot(SapNavBehaviour):
    """Take the room snapshot QSSR asks for: face its heading, rotate in place, classify.

    * The start room: classifies the initial panorama's frames (``v0``) once they exist.
    * First entry / expansion (``qssr.pending``): turns to each of the ``N_v`` yaws centred on
      the snapshot heading (the entry door's inward normal, or toward the newly explored
      part), capturing one frame at each; the frames are classified together as one
      stitched snapshot. No translation.

    RUNNING while turning; FAILURE when there is nothing to do (including the tick in which a
    snapshot was classified: classification takes no environment step, so the next branch of
    ``Act`` acts in that tick).
    """

    READS = ("observation", "qssr", "perception", "panorama")
    WRITES = ("events",)
    ACTS = True

    def __init__(self, name: str | None = None) -> None:
        super().__init__(name)
        self._frames: list[object] = []
        self._index = 0
        self._room: int | None = None

    def update(self) -> Status:
        """One snapshot step."""
        qssr = self.bb.require("qssr")
        perception = self.bb.require("perception")
        obs = self.bb.require("observation")
        if not qssr.initial_done:
            frames = self.bb.get("panorama") or []
            if len(frames) >= 2:
                types = qssr.classify_snapshot(
                    None, frames, "initial", frames[0].pose.yaw, perception
                )
                self.event(f"start room classified {sorted(types)}")
            else:
                qssr.initial_done = True  # no panorama in this tree: nothing to reuse
        pending = qssr.pending
        if pending is None:
            self._frames, self._index, self._room = [], 0, None
            return Status.FAILURE
        if self._room != pending.room_id:
            self._frames, self._index, self._room = [], 0, pending.room_id
            self.event(f"room {pending.room_id}: {pending.reason} snapshot")
        turn = float(qssr.turn_rad)
        target = pending.yaws[self._index]
        err = wrap_angle(target - obs.pose.yaw)
        if abs(err) > turn / 2 + 1e-6:
            self.emit(
                Action.TURN_LEFT if err > 0 else Action.TURN_RIGHT,
                f"snapshot of room {pending.room_id}: turning to frame {self._index + 1}",
            )
            return Status.RUNNING
        self._frames.append(obs)
        self._index += 1
        if self._index < len(pending.yaws):
            nxt = wrap_angle(pending.yaws[self._index] - obs.pose.yaw)
            self.emit(
                Action.TURN_LEFT if nxt >= 0 else Action.TURN_RIGHT,
                f"snapshot of room {pending.room_id}: frame {self._index}/{len(pending.yaws)}",
            )
            return Status.RUNNING
        types = qssr.classify_snapshot(
            pending.room_id, self._frames, pending.reason, pending.heading, perception
        )
        self.event(f"room {pending.room_id} classified: C_k = {sorted(types)}")
        self._frames, self._index, self._room = [], 0, None
        return Status.FAILURE


class SpatialQuery(SapNavBehaviour):
    """Does the candidate satisfy the goal's room / region constraint (QSSR)?

    SUCCESS when it does (or at scene / instance level, where there is none); FAILURE with
    the candidate blacklisted (reason ``spatial: ...``) when it does not; FAILURE with
    ``pending_query`` set when its room is not known yet (GoToCandidateRoom then goes closer).
    A candidate that stays unknown after the agent went to it is blacklisted.
    """

    READS = ("goal", "candidate", "world", "qssr", "perception")
    WRITES = ("pending_query", "candidate", "events")

    def __init__(self, name: str | None = None) -> None:
        super().__init__(name)
        self.investigated: set[int] = set()

    def update(self) -> Status:
        """One query (cached per candidate and room version inside QSSR)."""
        goal = self.bb.require("goal")
        if goal.granularity in (Granularity.SCENE, Granularity.INSTANCE):
            return Status.SUCCESS
        cid = self.bb.get("candidate")
        world = self.bb.require("world")
        cand = world.objects.get(cid) if cid is not None else None
        if cand is None:
            return Status.FAILURE
        qssr = self.bb.require("qssr")
        try:
            verdict = qssr.check(goal, cid, cand.rows, cand.cols, self.bb.require("perception"))
        except PerceptionError as exc:  # policy: an unanswerable region query rejects
            world.blacklist(cid, f"spatial: model error: {exc}")
            self.event(f"candidate {cid} rejected: the spatial query could not be answered")
            self.bb.set("candidate", None)
            self.bb.set("pending_query", None)
            return Status.FAILURE
        self.feedback_message = verdict.reason
        if verdict.ok:
            self.bb.set("pending_query", None)
            return Status.SUCCESS
        if verdict.ok is None and cid not in self.investigated:
            self.bb.set("pending_query", cid)
            return Status.FAILURE
        world.blacklist(cid, f"spatial: {verdict.reason}")
        self.event(f"candidate {cid} rejected: {verdict.reason}")
        self.bb.set("candidate", None)
        self.bb.set("pending_query", None)
        return Status.FAILURE


class GoToCandidateRoom(SapNavBehaviour):
    """Walk toward a candidate whose room is not known yet, so QSSR can learn it.

    RUNNING while walking; FAILURE when there is no such candidate or on arrival (the
    candidate is then marked investigated, so SpatialQuery decides next time).
    """

    READS = ("observation", "world", "config", "pending_query")
    WRITES = ("pending_query", "events")
    ACTS = True

    def __init__(self, query: SpatialQuery | None = None, name: str | None = None) -> None:
        super().__init__(name)
        self.query = query

    def update(self) -> Status:
        """One step toward the candidate."""
        cid = self.bb.get("pending_query")
        world = self.bb.require("world")
        cand = world.objects.get(cid) if cid is not None else None
        if cand is None or world.is_blacklisted(cid):
            return Status.FAILURE
        obs = self.bb.require("observation")
        goals = world.approach_points(cand, 1.5)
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
            if self.query is not None:
                self.query.investigated.add(cid)
            self.bb.set("pending_query", None)
            return Status.FAILURE
        self.emit(action, f"going to candidate {cid} to see its room")
        return Status.RUNNING
