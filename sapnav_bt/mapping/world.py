"""WorldModel: the agent's maps, planner and controller behind one service object.

Leaves reach every map through this facade on the blackboard (key ``world``): it updates the
geometric maps once per step, paints value-map scores, fuses detections into candidates,
extracts frontiers (once per step, cached), plans and turns a plan into one discrete action,
and keeps the blacklist of rejected candidates.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Hashable, Iterable, Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..core.config import SapNavConfig
from ..core.errors import PlanningError
from ..core.types import Action, Intrinsics, Observation, Pose, wrap_angle
from ..perception.answers import Detection
from .blacklist import Blacklist, BlacklistEntry
from .controller import Controller
from .frontiers import Frontier, FrontierTracker
from .grid_maps import MapStack
from .height_map import HeightMap
from .object_map import ObjectCandidate, ObjectMap
from .obstacle_map import ObstacleMap, UpdateInfo
from .planner import Path, Planner
from .value_map import ValueMap

log = logging.getLogger(__name__)

TIGHT_FRONTIER_IDS = 1_000_000
"""First id of a frontier on the navigable layer without the safety margin: apart from the
ids of ordinary frontiers, so blacklists and goal memos keyed by id never mix the two."""


@dataclass
class StepTimings:
    """Milliseconds spent per map phase in the last step (for benchmarks and viz)."""

    phases: dict[str, float] = field(default_factory=dict)


class _Objects:
    """The object map, with ``get`` returning ``None`` for unknown ids (leaf-friendly)."""

    def __init__(self, inner: ObjectMap) -> None:
        self.inner = inner

    def candidates(self, label: str | None = None) -> list[ObjectCandidate]:
        """All candidates, or those of one label."""
        return self.inner.candidates(label)

    def get(self, candidate_id: int) -> ObjectCandidate | None:
        """The candidate, or ``None`` when unknown or removed."""
        return self.inner.get(candidate_id) if candidate_id in self.inner else None

    def project(
        self, cand: ObjectCandidate, depth: npt.NDArray[np.floating], pose: Pose
    ) -> Detection | None:
        """The candidate's projected region in a frame (:meth:`ObjectMap.project`)."""
        return self.inner.project(cand, depth, pose)


class WorldModel:
    """All agent-side maps of one episode, on one growing grid."""

    def __init__(
        self,
        config: SapNavConfig,
        intrinsics: Intrinsics,
        camera_height: float,
        depth_range: tuple[float, float],
        start: Pose,
    ) -> None:
        mc = config.mapping
        self.config = config
        self.intrinsics = intrinsics
        self.camera_height = camera_height
        self.min_depth, self.max_depth = depth_range
        self.maps = MapStack(mc.resolution, (start.x, start.y), mc.initial_size_m, mc.grow_margin_m)
        radius = config.agent.radius
        self.obstacles = ObstacleMap(
            self.maps,
            intrinsics,
            camera_height,
            self.min_depth,
            self.max_depth,
            radius + mc.obstacles.safety_margin,
            mc.obstacles,
        )
        self.heights = HeightMap(self.maps, min_depth=self.min_depth)
        self.values = ValueMap(self.maps, intrinsics, self.max_depth, mc.values)
        self._objects = ObjectMap(self.maps, intrinsics, camera_height, self.max_depth, mc.objects)
        self.objects = _Objects(self._objects)
        self.planner = Planner(mc.planner, radius)
        self.controller = Controller(
            mc.planner, config.agent.turn_angle_deg, config.agent.forward_step
        )
        self.frontier_tracker = FrontierTracker()
        self.tight_frontier_tracker = FrontierTracker(first_id=TIGHT_FRONTIER_IDS)
        """Frontiers on :meth:`tight_navigable` (ids from ``TIGHT_FRONTIER_IDS``)."""
        self._blacklist = Blacklist()
        self.version = 0
        self.plan_version = 0
        self._plan_bumped_at = 0
        self._last_pose: Pose | None = None
        self._last_action: Action | None = None
        self.collisions_seen = 0
        self.step = 0
        self.last_update: UpdateInfo | None = None
        self.last_path: Path | None = None
        self._tick_path: tuple[Path, Action] | None = None
        self.action_path: Path | None = None
        """The path the last noted action followed (``None``: that action was a turn in
        place, a recovery move, STOP, …, not a step along a planned path). A robot in
        waypoint mode sends the path's next waypoint instead of the action's end pose."""
        self.last_detections: list[Detection] = []
        self.current_detections: dict[int, Detection] = {}
        self.timings = StepTimings()
        self._frontiers: list[Frontier] | None = None
        self._tight_frontiers: list[Frontier] | None = None
        self._goal_memo: dict[Hashable, tuple[int, list[tuple[float, float]]]] = {}
        self._visited_frontiers: list[tuple[float, float]] = []
        self._unreachable_frontiers: set[int] = set()
        self._unreachable_tight: set[int] = set()
        self._tight: tuple[int, npt.NDArray[np.bool_]] | None = None
        self._bump: tuple[float, float, int] | None = None
        self.collision_cells = 0
        """Obstacle cells marked by blocked forward moves (:meth:`_mark_collision`)."""

    def reset_goal(self) -> None:
        """Forget what belonged to the previous goal; keep the maps, candidates and rooms.

        A later subtask of a multi-goal mission (LangMap's protocol) keeps the world but not
        the blacklist (an object rejected for one goal may be the next goal's target), the
        controller's stuck detection, cached plans, or frontiers found unreachable.
        """
        self._blacklist.clear()
        self.controller.reset()
        self.last_path = None
        self._tick_path = None
        self.action_path = None
        self._bump = None
        self._goal_memo = {}
        self._last_pose = None
        self._last_action = None
        self._plan_bumped_at = 0
        self.plan_version += 1  # the step counter restarts: force a replan
        self._frontiers = None
        self._tight_frontiers = None
        self._unreachable_frontiers.clear()
        self._unreachable_tight.clear()

    def invalidate_frontiers(self) -> None:
        """Drop the cached frontier list (recomputed on the next :meth:`frontiers`)."""
        self._frontiers = None
        self._tight_frontiers = None

    @property
    def cached_frontiers(self) -> list[Frontier] | None:
        """The frontiers computed this step, if any were (no computation: for viewers)."""
        return self._frontiers

    @property
    def unreachable_frontiers(self) -> frozenset[int]:
        """Frontiers the planner could not reach for this goal (exploration skips them)."""
        return frozenset(self._unreachable_frontiers)

    @property
    def unreachable_frontiers_tight(self) -> frozenset[int]:
        """Frontiers unreachable even without the safety margin (:meth:`tight_navigable`)."""
        return frozenset(self._unreachable_tight)

    def mark_frontier_unreachable(self, frontier_id: int, tight: bool = False) -> None:
        """Skip a frontier for the rest of the goal: the planner cannot reach it (with the
        safety margin, or, ``tight=True``, even without it)."""
        (self._unreachable_tight if tight else self._unreachable_frontiers).add(frontier_id)

    # -- per-step updates --------------------------------------------------------------
    def update(self, obs: Observation) -> UpdateInfo:
        """Update obstacles, explored area, navigability and heights from one observation."""
        info = self.obstacles.update(obs.depth, obs.pose)
        self.heights.update(info.points, info.window)
        self.last_update = info
        self.version += 1
        self.step = obs.step
        blocked = (
            self._last_action == Action.MOVE_FORWARD
            and self._last_pose is not None
            and math.hypot(obs.pose.x - self._last_pose.x, obs.pose.y - self._last_pose.y) < 1e-3
        )
        if blocked:
            self.collisions_seen += 1
            if self.config.mapping.obstacles.mark_collisions:
                self._mark_collision(obs.pose)
        elif self._last_action == Action.MOVE_FORWARD:
            self._bump = None  # moved: the next collision starts narrow again
        every = self.config.mapping.planner.replan_every
        if blocked or info.grew or obs.step - self._plan_bumped_at >= every:
            self.plan_version += 1
            self._plan_bumped_at = obs.step
        self._last_pose = obs.pose
        self._last_action = None
        self._frontiers = None
        self._tight_frontiers = None
        self.timings.phases = dict(info.timings_ms)
        return info

    def _mark_collision(self, pose: Pose) -> None:
        """A forward move was blocked at ``pose``: mark the spot in front of the body.

        The line starts one cell wide just beyond the footprint and widens by a cell to each
        side (up to the agent's radius) for every further collision at the same place
        without a successful forward move in between (SemExp widens its collision mark the
        same way): the agent may have brushed something at the side of its body.
        """
        res = self.maps.spec.resolution
        bump = self._bump
        if bump is not None and math.hypot(pose.x - bump[0], pose.y - bump[1]) < 2 * res:
            count = bump[2] + 1
        else:
            count = 1
        self._bump = (pose.x, pose.y, count)
        radius = self.config.agent.radius
        half = min((count - 1) * res, radius)
        marked = self.obstacles.mark_collision(pose, radius + res, half)
        self.collision_cells += marked
        log.debug(
            "blocked at %.2f,%.2f (collision %d here): %d obstacle cells marked",
            pose.x,
            pose.y,
            count,
            marked,
        )

    def update_value(self, score: float, obs: Observation) -> None:
        """Paint an image–text score over the view cone."""
        self.values.update(score, obs.depth, obs.pose)

    def add_detections(self, detections: Sequence[Detection], obs: Observation) -> list[int]:
        """Fuse detections into object candidates; returns the ids touched.

        Also remembers which candidate each detection of this step became
        (:attr:`current_detections`), so AVV can score the candidate in the current view.
        """
        self.last_detections = list(detections)
        self.current_detections = {}
        touched: list[int] = []
        for det in detections:
            ids = self._objects.add([det], obs.depth, obs.pose, obs.step, obs)
            for cid in ids:
                prev = self.current_detections.get(cid)
                if prev is None or det.score > prev.score:
                    self.current_detections[cid] = det
                if cid not in touched:
                    touched.append(cid)
        return touched

    def match_detection(self, detection: Detection, obs: Observation) -> int | None:
        """The candidate a detection in ``obs`` would fuse into, without fusing it.

        The same back-projection and association as :meth:`add_detections` (nearest
        same-label candidate within ``objects.merge_distance``); ``None`` when it would start
        a new candidate or has too few valid depth points. Changes nothing (AVV matches a
        re-detection at ``v*`` to its candidate with it).
        """
        return self._objects.match(detection, obs.depth, obs.pose)

    # -- frontiers ---------------------------------------------------------------------
    def frontiers(self) -> list[Frontier]:
        """This step's frontiers (computed once per step)."""
        if self._frontiers is None:
            fr = self.frontier_tracker.extract(
                self.maps, self.config.mapping.obstacles.frontier_min_cells
            )
            self._frontiers = [f for f in fr if not self._visited(f.waypoint)]
        return self._frontiers

    def tight_frontiers(self) -> list[Frontier]:
        """Frontiers where :meth:`tight_navigable` (no safety margin) meets the unknown.

        Asked only when :meth:`frontiers` has none left to pursue: a narrow gap (between a
        dining table and a wall, say) can be explored and free yet lie entirely within the
        margin, so no frontier borders the margin's navigable space although part of the
        house beyond it was never seen. Empty when ``mapping.obstacles.tight_frontiers`` is
        off.
        """
        if not self.config.mapping.obstacles.tight_frontiers:
            return []
        if self._tight_frontiers is None:
            fr = self.tight_frontier_tracker.extract(
                self.maps,
                self.config.mapping.obstacles.frontier_min_cells,
                navigable=self.tight_navigable(),
            )
            self._tight_frontiers = [f for f in fr if not self._visited(f.waypoint)]
        return self._tight_frontiers

    def _visited(self, xy: tuple[float, float], radius: float = 0.3) -> bool:
        return any(math.hypot(xy[0] - a, xy[1] - b) < radius for a, b in self._visited_frontiers)

    def mark_frontier_visited(self, frontier: Frontier) -> None:
        """A frontier whose waypoint was reached without clearing it is not chosen again."""
        self._visited_frontiers.append(frontier.waypoint)
        self._frontiers = None
        self._tight_frontiers = None

    def best_frontier(
        self, previous: int | None, exclude: Iterable[int] = (), *, tight_layer: bool = False
    ) -> Frontier | None:
        """The frontier to pursue (value map + hysteresis), skipping ``exclude``;
        ``tight_layer``: among :meth:`tight_frontiers` instead."""
        skip = set(exclude)
        source = self.tight_frontiers() if tight_layer else self.frontiers()
        pool = [f for f in source if f.id not in skip]
        if not pool:
            return None
        chosen = self.values.best_frontier([(f.id, f.waypoint) for f in pool], previous)
        for f in pool:
            if f.id == chosen:
                return f
        return pool[0]

    # -- motion ------------------------------------------------------------------------
    def tight_navigable(self) -> npt.NDArray[np.bool_]:
        """Known free space farther than the bare agent radius from every obstacle.

        ``navigable`` keeps a safety margin beyond the radius (noisy depth makes obstacle
        edges ragged), which closes gaps the body fits through (a 0.45 m gap between a bed
        and a wardrobe for a 0.36 m-wide agent). This layer, without the margin, is what the
        planner falls back to when nothing is reachable with it. Computed on demand over the
        whole map (it is only needed in that fallback) and cached per map version.
        """
        if self._tight is not None and self._tight[0] == self.version:
            return self._tight[1]
        import cv2

        m = self.maps
        r = self.config.agent.radius / m.spec.resolution
        k = math.ceil(r)
        yy, xx = np.mgrid[-k : k + 1, -k : k + 1]
        kernel = ((xx * xx + yy * yy) <= r * r + 1e-9).astype(np.uint8)
        near = cv2.dilate(m["obstacle"].view(np.uint8), kernel).view(np.bool_)
        tight: npt.NDArray[np.bool_] = (m["explored"] | m["free_seen"]) & ~near
        self._tight = (self.version, tight)
        return tight

    def plan(
        self,
        start: Pose,
        goals: Sequence[tuple[float, float]],
        tolerance: float,
        tight: bool = False,
    ) -> Path:
        """A path to the nearest reachable goal (``PlanningError`` when none).

        ``tight=True`` plans on :meth:`tight_navigable` (no safety margin; not cached).
        """
        m = self.maps
        path = self.planner.plan_to_any(
            m.spec,
            self.tight_navigable() if tight else m["navigable"],
            m["explored"],
            m["obstacle"],
            (start.x, start.y),
            list(goals),
            goal_tolerance=tolerance,
            map_version=None if tight else self.plan_version,
        )
        self.last_path = path
        return path

    def step_toward(
        self,
        pose: Pose,
        goals: Sequence[tuple[float, float]],
        tolerance: float = 0.25,
        goal_key: Hashable | None = None,
        tight: bool = False,
    ) -> Action | None:
        """One action along a path to the nearest goal, or ``None`` when within tolerance.

        ``tight=True`` plans without the safety margin (:meth:`tight_navigable`).

        ``goal_key`` names the target ("frontier 3", "candidate 7"): while the key and the
        plan version stay the same, the goals of the first call are reused, so the planner's
        cost field is too (a frontier's midpoint drifts a little every step as the map
        grows; replanning for each drift would cost a fast-marching pass per step). Runs
        stuck detection: when the last steps made no progress, the controller's recovery
        action is returned instead.
        """
        if goal_key is not None:
            memo = self._goal_memo.get(goal_key)
            if memo is not None and memo[0] == self.plan_version:
                goals = memo[1]
            else:
                self._goal_memo = {goal_key: (self.plan_version, list(goals))}
        if not goals:
            raise PlanningError("no goal to plan to")
        if min(math.hypot(pose.x - gx, pose.y - gy) for gx, gy in goals) <= tolerance:
            return None
        self._tick_path = None
        if self.controller.is_stuck():
            action = self.controller.recovery_action()
        else:
            path = self.plan(pose, goals, tolerance, tight=tight)
            if path.length_m <= tolerance or len(path.waypoints) < 2:
                return None
            action = self.controller.next_action(pose, path)
            self._tick_path = (path, action)
        return action

    def note_action(self, pose: Pose, action: Action) -> None:
        """Record the action taken this step (the agent calls it after every tick).

        Feeds the controller's stuck detection and the collision check of the next update.
        """
        self.controller.observe(pose, action)
        self._last_action = action
        followed = self._tick_path
        # the path counts only when the emitted action is the one the path gave
        self.action_path = followed[0] if followed is not None and followed[1] == action else None
        self._tick_path = None

    def face(self, pose: Pose, target: tuple[float, float]) -> Action | None:
        """A turn toward ``target``, or ``None`` when already facing it."""
        return self.controller.face(pose, target)

    def approach_points(
        self, cand: ObjectCandidate, distance: float, max_points: int = 64
    ) -> list[tuple[float, float]]:
        """Navigable, explored cells within ``distance`` of the candidate's footprint."""
        m = self.maps
        spec = m.spec
        rows, cols = cand.rows, cand.cols
        if rows.size == 0:
            return []
        reach = math.ceil(distance / spec.resolution) + 1
        r0, r1 = max(int(rows.min()) - reach, 0), min(int(rows.max()) + reach + 1, spec.rows)
        c0, c1 = max(int(cols.min()) - reach, 0), min(int(cols.max()) + reach + 1, spec.cols)
        ok = m["navigable"][r0:r1, c0:c1] & m["explored"][r0:r1, c0:c1]
        if not ok.any():
            return []
        from scipy.ndimage import distance_transform_edt

        fp = np.ones(ok.shape, dtype=bool)
        fp[rows - r0, cols - c0] = False
        d = distance_transform_edt(fp) * spec.resolution
        good = ok & (d <= distance)
        rr, cc = np.nonzero(good)
        if rr.size == 0:
            return []
        if rr.size > max_points:
            idx = np.linspace(0, rr.size - 1, max_points).astype(np.int64)
            rr, cc = rr[idx], cc[idx]
        xs, ys = spec.cell_to_world(rr + r0, cc + c0)
        return [(float(x), float(y)) for x, y in zip(xs, ys, strict=True)]

    # -- blacklist ---------------------------------------------------------------------
    def blacklist(self, candidate_id: int, reason: str) -> None:
        """Reject a candidate for the rest of the episode."""
        cand = self.objects.get(candidate_id)
        if cand is None:
            return
        self._blacklist.add(
            candidate_id, cand.label, cand.centre[0], cand.centre[1], reason, self.step
        )
        log.debug("blacklisted candidate %d (%s): %s", candidate_id, cand.label, reason)

    def is_blacklisted(self, candidate_id: int) -> bool:
        """Whether a candidate (or a re-detection near a rejected one) is blacklisted."""
        cand = self.objects.get(candidate_id)
        if cand is None:
            return candidate_id in self._blacklist.entries
        return self._blacklist.contains(candidate_id, cand.label, cand.centre)

    def blacklist_entries(self) -> list[BlacklistEntry]:
        """Every rejected candidate."""
        return list(self._blacklist.entries.values())

    @property
    def blacklist_store(self) -> Blacklist:
        """The underlying blacklist."""
        return self._blacklist


def heading_error(pose: Pose, target: tuple[float, float]) -> float:
    """Signed angle (radians, CCW positive) from the heading to the direction of ``target``."""
    return wrap_angle(math.atan2(target[1] - pose.y, target[0] - pose.x) - pose.yaw)
