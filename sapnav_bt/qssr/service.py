"""QSSR: the Queryable Spatial-Semantic Representation as one per-episode service.

It owns S1 (door tracking and room segmentation), S2 (room memory: snapshots ``V_k`` and types
``C_k``, and the snapshot triggers) and S3 (the sub-room field ``Φ``), and answers spatial
queries about candidates. Each stage can be switched off for the paper's ablations:

=============  ============  =========  ======================================
variant        segmentation  snapshots  field
=============  ============  =========  ======================================
S1+S2+S3       yes           yes        yes  (SAP-Nav)
S1+S2          yes           yes        no
S3 only        no            no         yes
no QSSR        (the tree has no SpatialQuery leaf; the service is not built)
=============  ============  =========  ======================================

Per step :meth:`QSSR.update` (called by the ``Perceive`` leaf) fuses this frame's door
detections, updates the segmentation and ``Φ``, and works out whether a room snapshot is due
(``pending``); the ``RoomSnapshot`` leaf performs it.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
import numpy.typing as npt

from ..core.config import SapNavConfig
from ..core.errors import PerceptionError
from ..core.types import Action, Goal, Granularity, Intrinsics, Observation, Pose, wrap_angle
from ..core.vocabulary import load_vocabulary
from ..mapping.world import WorldModel
from ..perception.answers import Detection, RegionMatch
from ..perception.protocols import PerceptionPort
from .coverage import COVERAGE_CELL_STRIDE, covered_cells, no_given_coverage
from .doors import DoorTracker
from .field import SubRoomField
from .query import QueryVerdict, RoomTypeAnswer, SpatialQuery, region_verdict
from .rooms import RoomMemory, Snapshot
from .segmentation import RoomSegmenter, SegmentationUpdate

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class QSSRVariant:
    """Which QSSR stages run."""

    segmentation: bool = True
    snapshots: bool = True
    field: bool = True

    @property
    def name(self) -> str:
        """The paper's label of the variant."""
        parts = [
            p
            for p, on in (("S1", self.segmentation), ("S2", self.snapshots), ("S3", self.field))
            if on
        ]
        return "+".join(parts) if parts else "none"


@dataclass(frozen=True)
class SnapshotStep:
    """What the ``RoomSnapshot`` leaf does this tick: turn (``action``) or nothing (``None``:
    no snapshot due, or one was just classified), and what happened (``events``)."""

    action: Action | None
    events: tuple[str, ...] = ()
    note: str = ""


@dataclass(frozen=True)
class PendingSnapshot:
    """A room snapshot that is due: which room, why, and the yaws to capture."""

    room_id: int
    reason: str
    heading: float
    yaws: tuple[float, ...]
    for_candidate: int | None = None
    """The candidate a coverage snapshot looks for (its region "no" waits for new views)."""


_CoverageEntry = tuple[tuple[int, int, int], float, tuple[float, float] | None]
"""(room evidence key, share of the room ``V_k`` shows, centroid of the unseen cells)."""


class QSSR:
    """Rooms, their types and snapshots, the sub-room field, and spatial queries."""

    def __init__(
        self,
        config: SapNavConfig,
        world: WorldModel,
        intrinsics: Intrinsics,
        camera_height: float,
        max_depth: float,
        variant: QSSRVariant | None = None,
    ) -> None:
        self.config = config
        self.variant = variant or QSSRVariant()
        v = self.variant
        qc = config.qssr
        self.world = world
        self.doors = DoorTracker(world.maps, intrinsics, camera_height, max_depth, qc)
        self.segmenter = RoomSegmenter(world.maps, qc, clearance_m=config.agent.radius)
        self.memory = RoomMemory(qc)
        self.field = (
            SubRoomField(
                world.maps, intrinsics, camera_height, max_depth, load_vocabulary().room_types, qc
            )
            if v.field
            else None
        )
        self.query = SpatialQuery(
            self.memory,
            self.field,
            self.segmenter,
            maps=world.maps,
            use_rooms=v.segmentation and v.snapshots,
            use_field=v.field,
        )
        self.last_update: SegmentationUpdate | None = None
        self.pending: PendingSnapshot | None = None
        self.entered_rooms: set[int] = set()
        self.initial_done = False
        self._turn = math.radians(config.agent.turn_angle_deg)
        self.turn_rad = self._turn
        self.min_snapshot_area_m2 = 2.0
        self.decisions: dict[int, tuple[bool | None, str]] = {}
        self.classification_errors = 0
        self._investigated: set[int] = set()
        # suspended candidate -> (room id, room version, room-record version) at suspension
        self._suspended: dict[int, tuple[int, int, int]] = {}
        self._suspensions: dict[int, int] = {}
        self._overturned: set[int] = set()
        # candidate -> (room id, room-record version) while it waits for its room to be typed
        self._awaiting: dict[int, tuple[int, int]] = {}
        # candidate -> how sure its last spatial "no" was, while it is suspended or parked
        self._last_no: dict[int, float] = {}
        # candidates whose re-asks are used up with every "no" unsure: kept, never re-asked,
        # reconsidered when nothing is left to explore
        self._parked: set[int] = set()
        self._reconsidered: set[int] = set()
        self.stats: dict[str, int] = {
            "suspended": 0,
            "requeried": 0,
            "overturned": 0,
            "coverage_suspended": 0,
            "coverage_snapshots": 0,
            "awaiting_room_type": 0,
            "parked": 0,
            "reconsidered": 0,
        }
        self._intrinsics = intrinsics
        self._max_depth = float(max_depth)
        # room id -> (room evidence key, coverage of the room by V_k, unseen cells' centroid)
        self._coverage: dict[int, _CoverageEntry] = {}
        # candidate -> (room id, snapshot-record version) of its last region suspension: an
        # unsure region "no" that waits for a new look at the candidate's surroundings
        self._look: dict[int, tuple[int, int]] = {}
        self._view_region_cache: dict[tuple[int, int, str], RegionMatch] = {}
        self._looks_taken: dict[int, int] = {}
        self._frames: list[Observation] = []
        self._frame_index = 0
        self._snapshot_room: int | None = None

    def reset_goal(self) -> None:
        """Forget per-goal state (a new goal of a mission keeps rooms, snapshots and Φ)."""
        self.decisions.clear()
        self.query.reset()
        self._investigated.clear()
        self._suspended.clear()
        self._suspensions.clear()
        self._overturned.clear()
        self._awaiting.clear()
        self._last_no.clear()
        self._parked.clear()
        self._reconsidered.clear()
        self._look.clear()
        self._looks_taken.clear()
        self._view_region_cache.clear()
        self._frames, self._frame_index, self._snapshot_room = [], 0, None

    # -- what the trees ask ------------------------------------------------------------
    def detection_queries(self) -> tuple[str, ...]:
        """Extra detector queries QSSR needs every frame (doors, for S1)."""
        return ("door",) if self.variant.segmentation else ()

    def room_type_of(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> RoomTypeAnswer:
        """``ĉ(o)`` of a footprint: its room, that room's types ``C_k`` and the chosen type."""
        return self.query.room_type_of(rows, cols)

    def room_of(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> int:
        """The segmented room holding a footprint (−1: none yet)."""
        return self.query.room_of(rows, cols) if self.variant.segmentation else -1

    def points_in_room(
        self, points: Sequence[tuple[float, float]], room_id: int
    ) -> list[tuple[float, float]]:
        """The points that lie in segmented room ``room_id``."""
        if room_id < 0 or not points:
            return []
        spec = self.world.maps.spec
        layer = self.segmenter.room_layer
        out = []
        for x, y in points:
            r, c = spec.cell_of(x, y)
            if 0 <= r < spec.rows and 0 <= c < spec.cols and int(layer[r, c]) == room_id:
                out.append((x, y))
        return out

    def memory_room_ids(self) -> list[int]:
        """The rooms S2 holds a record of (classified or snapshotted)."""
        return [rec.room_id for rec in self.memory.records()]

    def suspended(self, candidate_id: int) -> bool:
        """Whether a candidate's uncertain spatial "no" — or its untyped room — waits for new
        evidence of its room."""
        return (
            candidate_id in self._suspended
            or candidate_id in self._awaiting
            or candidate_id in self._parked
        )

    def needs_views(self, candidate_id: int) -> bool:
        """Whether a candidate's unsure region "no" waits for a new look at its surroundings and
        the agent has not yet gone to it (GoToCandidateRoom then walks to it, and a coverage
        snapshot is taken there)."""
        return (
            candidate_id in self._look
            and candidate_id in self._suspended
            and candidate_id not in self._investigated
        )

    def view_coverage(self, room_id: int) -> float:
        """Share of the room's floor cells inside the view cones of ``V_k``
        (:func:`sapnav_bt.qssr.coverage.view_coverage`); 0 for an unknown room."""
        return self._coverage_of(room_id)[0]

    def _coverage_of(self, room_id: int) -> tuple[float, tuple[float, float] | None]:
        key = self._room_evidence(room_id)
        hit = self._coverage.get(room_id)
        if hit is not None and hit[0] == key:
            return hit[1], hit[2]
        try:
            rows, cols = self.segmenter.cells_of(room_id)
        except KeyError:
            return 0.0, None
        stride = COVERAGE_CELL_STRIDE
        keep = (rows % stride == 0) & (cols % stride == 0)
        xs, ys = self.world.maps.spec.cell_to_world(rows[keep], cols[keep])
        views = self.memory.views_of(room_id)
        seen = covered_cells((xs, ys), views, self._intrinsics, self._max_depth)
        cov = float(seen.mean()) if seen.size else 1.0
        unseen = None
        if seen.size and not seen.all():
            unseen = (float(xs[~seen].mean()), float(ys[~seen].mean()))
        self._coverage[room_id] = (key, cov, unseen)
        return cov, unseen

    def _room_evidence(self, room_id: int) -> tuple[int, int, int]:
        try:
            room_version = int(self.segmenter.room(room_id).version)
        except KeyError:
            room_version = -1
        rec = self.memory.record(room_id).version if room_id in self.memory else -1
        return (room_id, room_version, rec)

    def _release_suspensions(self) -> None:
        """Suspended candidates whose room changed (a new snapshot, a door that re-cut it,
        growth) or that now lie in another room are queried again."""
        for cid, at in list(self._suspended.items()):
            moved = False
            if at[0] >= 0 and self.variant.segmentation:
                cand = self.world.objects.get(cid)
                if cand is not None:
                    now = self.room_of(cand.rows, cand.cols)
                    moved = now >= 0 and now != at[0]
            if moved or self._room_evidence(at[0]) != at:
                del self._suspended[cid]
                self.stats["requeried"] += 1
                log.debug("candidate %d: room %d changed, spatial query again", cid, at[0])
        for cid, (rid, version) in list(self._awaiting.items()):
            cand = self.world.objects.get(cid)
            now = self.room_of(cand.rows, cand.cols) if cand is not None else rid
            if now != rid or self._record_version(rid) != version:
                del self._awaiting[cid]
                self.stats["requeried"] += 1
                log.debug("candidate %d: room %d has new snapshots, spatial query again", cid, rid)

    def investigated(self, candidate_id: int) -> bool:
        """Whether the agent already went to a candidate to learn its room."""
        return candidate_id in self._investigated

    def mark_investigated(self, candidate_id: int) -> None:
        """The agent went to a candidate of unknown room: the next query decides."""
        self._investigated.add(candidate_id)

    def snapshot_step(
        self, obs: Observation, panorama: Sequence[Observation], perception: PerceptionPort
    ) -> SnapshotStep:
        """One step of S2's room snapshots.

        * The start room: the initial panorama's frames (``v0``) are classified once they
          exist (a tree without a panorama has no start-room snapshot).
        * First entry / expansion (:attr:`pending`): turn to each of the ``N_v`` yaws centred
          on the snapshot heading, capture one frame at each, then classify them together as
          one stitched snapshot. No translation.

        Returns the turn to make, or no action when nothing is due or a snapshot was just
        classified (classification takes no environment step).
        """
        events: list[str] = []
        if not self.initial_done:
            if len(panorama) >= 2:
                types = self.classify_snapshot(
                    None, panorama, "initial", panorama[0].pose.yaw, perception
                )
                events.append(f"start room classified {sorted(types)}")
            else:
                self.initial_done = True  # no panorama in this tree: nothing to reuse
        pending = self.pending
        if pending is None:
            self._frames, self._frame_index, self._snapshot_room = [], 0, None
            return SnapshotStep(None, tuple(events))
        if self._snapshot_room != pending.room_id:
            self._frames, self._frame_index, self._snapshot_room = [], 0, pending.room_id
            events.append(f"room {pending.room_id}: {pending.reason} snapshot")
        target = pending.yaws[self._frame_index]
        err = wrap_angle(target - obs.pose.yaw)
        if abs(err) > self.turn_rad / 2 + 1e-6:
            return SnapshotStep(
                Action.TURN_LEFT if err > 0 else Action.TURN_RIGHT,
                tuple(events),
                f"snapshot of room {pending.room_id}: turning to frame {self._frame_index + 1}",
            )
        self._frames.append(obs)
        self._frame_index += 1
        if self._frame_index < len(pending.yaws):
            nxt = wrap_angle(pending.yaws[self._frame_index] - obs.pose.yaw)
            return SnapshotStep(
                Action.TURN_LEFT if nxt >= 0 else Action.TURN_RIGHT,
                tuple(events),
                f"snapshot of room {pending.room_id}: frame {self._frame_index}/"
                f"{len(pending.yaws)}",
            )
        types = self.classify_snapshot(
            pending.room_id, self._frames, pending.reason, pending.heading, perception
        )
        events.append(f"room {pending.room_id} classified: C_k = {sorted(types)}")
        self._frames, self._frame_index, self._snapshot_room = [], 0, None
        return SnapshotStep(None, tuple(events))

    # -- per step --------------------------------------------------------------------------
    def update(
        self, obs: Observation, detections: Sequence[Detection], perception: PerceptionPort
    ) -> None:
        """Fuse this step's evidence (doors, free space, scene logits)."""
        if self.variant.segmentation:
            doors = [d for d in detections if d.label == "door"]
            self.doors.observe(doors, obs.depth, obs.pose, obs.step)
            upd = self.segmenter.update(self.doors.doors(), (obs.pose.x, obs.pose.y), obs.step)
            self.last_update = upd
            if upd.entered is not None:
                self.entered_rooms.add(upd.entered)
        if self.field is not None:
            self.field.update(perception.encode_scene(obs), obs.depth, obs.pose)
        if self.variant.snapshots and self.pending is None:
            self.pending = self._due(obs.pose)
        if self._suspended or self._awaiting:
            self._release_suspensions()

    def _due(self, pose: Pose) -> PendingSnapshot | None:
        upd = self.last_update
        if upd is None or upd.current_room is None or not self.initial_done:
            return None
        rid = upd.current_room
        try:
            room = self.segmenter.room(rid)
        except KeyError:
            return None
        if room.area_m2 < self.min_snapshot_area_m2:
            return None  # a sliver of a room: wait until it is a room
        trigger = self.memory.pending_trigger(
            rid, room.area_m2, entered=True, has_snapshot=bool(self.memory.record(rid).snapshots)
        )
        if trigger is None:
            return self._coverage_due(rid, pose)
        centroid = None
        if trigger == "expansion":
            rows, cols = self.segmenter.cells_of(rid)
            centroid = self.memory.new_cells_centroid(rid, rows, cols, self.world.maps.spec)
        heading = self.memory.snapshot_heading(room, trigger, pose, centroid)
        yaws = tuple(self.memory.snapshot_yaws(heading, self._turn))
        log.debug("room %d: %s snapshot due, heading %.0f°", rid, trigger, math.degrees(heading))
        return PendingSnapshot(rid, trigger, heading, yaws)

    def _coverage_due(self, rid: int, pose: Pose) -> PendingSnapshot | None:
        """A coverage snapshot when a candidate's unsure region "no" waits for a new look and
        the agent is in the candidate's room or within 2.5 m of it, at least
        ``qssr.coverage_snapshot_min_move_m`` from every earlier snapshot of the room it is in
        (from the same spot it would show the same): centred on the room's unseen part while
        ``V_k`` shows less than three quarters of the room, else on the candidate. At most
        ``qssr.coverage_snapshots`` per candidate."""
        qc = self.config.qssr
        for cid, (room_at, _) in list(self._look.items()):
            if cid not in self._suspended:
                continue
            if self._looks_taken.get(cid, 0) >= qc.coverage_snapshots:
                continue
            cand = self.world.objects.get(cid)
            if cand is None:
                continue
            cx, cy = float(cand.centre[0]), float(cand.centre[1])
            near = math.hypot(cx - pose.x, cy - pose.y) <= 2.5
            if rid != room_at and not near:
                continue
            too_close = any(
                math.hypot(s.frames[0].pose.x - pose.x, s.frames[0].pose.y - pose.y)
                < qc.coverage_snapshot_min_move_m
                for s in self.memory.record(rid).snapshots
            )
            if too_close:
                continue
            cov, unseen = self._coverage_of(rid)
            target = unseen if (cov < 0.75 and unseen is not None) else (cx, cy)
            heading = math.atan2(target[1] - pose.y, target[0] - pose.x)
            yaws = tuple(self.memory.snapshot_yaws(heading, self._turn))
            log.debug(
                "room %d: coverage snapshot for candidate %d (V_k shows %.0f%%)",
                rid,
                cid,
                100 * cov,
            )
            return PendingSnapshot(rid, "coverage", heading, yaws, for_candidate=cid)
        return None

    # -- snapshots -------------------------------------------------------------------------
    def classify_snapshot(
        self,
        room_id: int | None,
        frames: Sequence[Observation],
        reason: str,
        heading: float,
        perception: PerceptionPort,
    ) -> set[str]:
        """Classify a finished snapshot of a room and add the answer to ``C_k``."""
        if room_id is None:
            room_id = self.current_room()
        if room_id is None:
            return set()
        snap = Snapshot(
            frames=tuple(frames),
            step=frames[-1].step,
            reason=reason,  # type: ignore[arg-type]
            heading=heading,
        )
        area = None
        cells = None
        version = None
        try:
            room = self.segmenter.room(room_id)
            area, version = room.area_m2, room.version
            cells = self.segmenter.cells_of(room_id)
        except KeyError:
            pass
        try:
            self.memory.classify(
                room_id,
                snap,
                perception,
                area_m2=area,
                room_version=version,
                cells=cells,
                spec=self.world.maps.spec if cells else None,
            )
        except PerceptionError as exc:  # policy: the room stays unclassified
            log.warning("room %s snapshot could not be classified: %s", room_id, exc)
            self.memory.add_snapshot(room_id, snap)
            self.classification_errors += 1
        if reason == "initial":
            self.initial_done = True
        if reason == "coverage":
            cid = self.pending.for_candidate if self.pending is not None else None
            if cid is not None:
                self._looks_taken[cid] = self._looks_taken.get(cid, 0) + 1
            self.stats["coverage_snapshots"] += 1
        if self.pending is not None and self.pending.room_id == room_id:
            self.pending = None
        return self.memory.types_of(room_id)

    def current_room(self) -> int | None:
        """The room the agent is in (by the last segmentation update)."""
        return self.last_update.current_room if self.last_update is not None else None

    # -- queries -----------------------------------------------------------------------
    def _record_version(self, room_id: int) -> int:
        return self.memory.record(room_id).version if room_id in self.memory else -1

    def _weigh_by_coverage(
        self, verdict: QueryVerdict, rows: npt.ArrayLike, cols: npt.ArrayLike
    ) -> QueryVerdict:
        """A spatial "no" made as sure as ``V_k`` speaks for the candidate's place
        (:func:`no_given_coverage`).

        Region stage: as sure as the share of the room the frames show, halved when no frame
        shows the candidate itself from within ``qssr.region_view_range_m`` (then the snapshots
        may be of another room than the candidate's, or of its far end through a doorway: even
        odds). Room stage: the model's confidence when a frame shows the candidate from close
        by; else the same halved coverage weight — the candidate's segmented room may still
        be two rooms whose door is not confirmed, and the snapshots typed the other one.
        """
        cov = self.view_coverage(verdict.room_id)
        r = np.asarray(rows, dtype=np.int64).ravel()
        c = np.asarray(cols, dtype=np.int64).ravel()
        views = self.memory.views_of(verdict.room_id)
        seen = False
        if r.size and views:
            xs, ys = self.world.maps.spec.cell_to_world(r, c)
            near_m = self.config.qssr.region_view_range_m
            mx, my = float(np.mean(xs)), float(np.mean(ys))
            close = [f for f in views if math.hypot(f.pose.x - mx, f.pose.y - my) <= near_m]
            seen = bool(covered_cells((xs, ys), close, self._intrinsics, self._max_depth).any())
        if verdict.stage == "room" and seen:
            return verdict
        c_eff = cov if seen else 0.5 * cov
        sure = no_given_coverage(verdict.confidence, c_eff)
        shown = "shows the candidate" if seen else "never shows the candidate from close by"
        return replace(
            verdict,
            confidence=sure,
            reason=f"{verdict.reason}; V_k shows {cov:.0%} of the room and {shown}, so the "
            f"no is {sure:.2f} sure",
        )

    def _check_region_on_candidate_views(
        self, candidate_id: int, description: str, perception: PerceptionPort
    ) -> QueryVerdict:
        """The region VQA of a tree without room snapshots (the S3-only ablation): asked on
        the frames in which the candidate was seen (its kept views), once per candidate and
        number of views; ``None`` while there is no such frame."""
        cand = self.world.objects.get(candidate_id)
        views = [cv.observation for cv in (cand.views if cand else []) if cv.observation]
        if not views:
            return QueryVerdict(None, "no frame of the candidate to ask the region about", -1)
        key = (candidate_id, len(views), description)
        match = self._view_region_cache.get(key)
        if match is None:
            match = perception.match_region(views, description)
            self._view_region_cache[key] = match
        return region_verdict(
            match,
            self.config.qssr.region_min_confidence,
            description,
            -1,
            f" on the candidate's {len(views)} view(s)",
        )

    def check(
        self,
        goal: Goal,
        candidate_id: int,
        rows: npt.ArrayLike,
        cols: npt.ArrayLike,
        perception: PerceptionPort,
    ) -> QueryVerdict:
        """Does a candidate satisfy the goal's room (and region) constraint?

        The verdict is a belief that new evidence updates: a "no" less confident than
        ``qssr.reject_min_confidence`` *suspends* the candidate (``suspended=True``) until its
        room's evidence changes — a new snapshot, a door that re-cuts the room, the room
        growing — when it is queried again; after ``qssr.max_suspensions`` suspensions the
        next uncertain "no" is final. Without rooms (the S3-only ablation) there is no room
        evidence to wait for, and every "no" is final.
        """
        qc = self.config.qssr
        if candidate_id in self._reconsidered:
            verdict = QueryVerdict(
                True,
                "reconsidered when nothing was left to explore: its spatial 'no' was the least "
                f"sure ({self._last_no.get(candidate_id, 0.0):.2f}); verification decides",
                self.room_of(rows, cols),
            )
            self.decisions[candidate_id] = (True, verdict.reason)
            return verdict
        verdict = self._check(goal, candidate_id, rows, cols, perception)
        model_confidence = verdict.confidence
        spatial_no = verdict.ok is False and verdict.room_id >= 0
        region_no = spatial_no and verdict.stage == "region"
        weigh = qc.region_no_by_coverage if region_no else qc.room_no_by_view
        if spatial_no and weigh:
            verdict = self._weigh_by_coverage(verdict, rows, cols)
        if (
            verdict.ok is None
            and self.variant.segmentation
            and candidate_id in self._investigated
            and qc.await_room_type
        ):
            # the agent went to it and its room is still untyped (not entered, or too small
            # for the door rule): no evidence either way, so wait for the room's snapshot
            # instead of rejecting a candidate nothing spoke against
            rid = self.room_of(rows, cols)
            if candidate_id not in self._awaiting:
                self.stats["awaiting_room_type"] += 1
            self._awaiting[candidate_id] = (rid, self._record_version(rid))
            self.decisions[candidate_id] = (None, verdict.reason)
            return replace(verdict, suspended=True, reason=f"waiting for room {rid} to be typed")
        was_suspended = self._suspensions.get(candidate_id, 0) > 0
        evidence = (verdict.room_id, self._record_version(verdict.room_id))
        # asked again on the very views it was suspended on (only the map around it changed):
        # no new evidence, so no new answer to count against the candidate
        same_views = spatial_no and self._look.get(candidate_id) == evidence
        used = self._suspensions.get(candidate_id, 0)
        if (
            verdict.ok is False
            and self.variant.segmentation
            and verdict.room_id >= 0
            and verdict.confidence < qc.reject_min_confidence
            and (same_views or used < qc.max_suspensions)
        ):
            if not same_views:
                self._suspensions[candidate_id] = used + 1
                self.stats["suspended"] += 1
            self._suspended[candidate_id] = self._room_evidence(verdict.room_id)
            if region_no or (spatial_no and verdict.confidence < model_confidence):
                # unsure because of what V_k shows (not of what the model saw): look at the
                # candidate's surroundings again
                if model_confidence >= qc.reject_min_confidence and not same_views:
                    self.stats["coverage_suspended"] += 1  # sure of what it saw, not the room
                self._look[candidate_id] = evidence
            verdict = replace(
                verdict,
                suspended=True,
                reason=f"suspended ({verdict.confidence:.2f} < "
                f"{qc.reject_min_confidence:.2f}): {verdict.reason}",
            )
        elif (
            verdict.ok is False
            and self.variant.segmentation
            and verdict.room_id >= 0
            and verdict.confidence < qc.reject_min_confidence
            and qc.park_unsure
        ):
            # re-asks used up, every answer unsure: an unsure "no" still says little, so the
            # candidate is kept aside (skipped, never re-asked) rather than blacklisted
            self._parked.add(candidate_id)
            self.stats["parked"] += 1
            verdict = replace(
                verdict,
                suspended=True,
                reason=f"parked after {used} re-asks ({verdict.confidence:.2f} < "
                f"{qc.reject_min_confidence:.2f}): {verdict.reason}",
            )
        elif verdict.ok is True and was_suspended and candidate_id not in self._overturned:
            self._overturned.add(candidate_id)
            self.stats["overturned"] += 1
        if verdict.ok is False and verdict.suspended:
            self._last_no[candidate_id] = verdict.confidence
        self.decisions[candidate_id] = (verdict.ok, verdict.reason)
        return verdict

    def reconsider(self) -> int | None:
        """When nothing is left to explore: release the kept-aside candidate whose spatial
        "no" was the least sure (one waiting for its room's type counts as no "no" at all),
        so the next query lets it through to verification. Each candidate once; ``None``
        when there is none."""
        if not self.config.qssr.reconsider_at_end:
            return None
        pool = {cid: self._last_no.get(cid, 1.0) for cid in (*self._suspended, *self._parked)}
        pool.update({cid: 0.0 for cid in self._awaiting})
        pool = {c: v for c, v in pool.items() if c not in self._reconsidered}
        if not pool:
            return None
        cid = min(pool, key=lambda c: (pool[c], c))
        self._suspended.pop(cid, None)
        self._awaiting.pop(cid, None)
        self._parked.discard(cid)
        self._reconsidered.add(cid)
        self.stats["reconsidered"] += 1
        log.debug("candidate %d reconsidered (spatial no %.2f)", cid, pool[cid])
        return cid

    def _check(
        self,
        goal: Goal,
        candidate_id: int,
        rows: npt.ArrayLike,
        cols: npt.ArrayLike,
        perception: PerceptionPort,
    ) -> QueryVerdict:
        fp = (rows, cols)
        room_type = goal.room_type or ""
        if goal.granularity == Granularity.REGION and goal.region_description:
            if not (self.variant.segmentation and self.variant.snapshots):
                # without rooms and snapshots there is no V_k: the room type from Φ (S3), then
                # the region VQA on the frames that saw the candidate (a like-for-like row)
                room = self.query.check_room(fp, room_type, candidate_id=candidate_id)
                if room.ok is not True and room_type:
                    return room
                return self._check_region_on_candidate_views(
                    candidate_id, goal.region_description, perception
                )
            return self.query.check_region(
                fp, room_type, goal.region_description, perception, candidate_id=candidate_id
            )
        verdict = self.query.check_room(fp, room_type, candidate_id=candidate_id)
        # a LangMap "Tie: A & B" area (room_type A, other_room_types B) counts as either room
        for other in goal.other_room_types:
            if verdict.ok is not False:
                break
            alt = self.query.check_room(fp, other, candidate_id=candidate_id)
            if alt.ok is not False:
                verdict = alt
        return verdict
