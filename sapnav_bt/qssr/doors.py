"""Door tracking for online room segmentation (QSSR S1).

Single views of doors are sparse and biased (a door seen from the side, half out of the
frame, at range), so doors are not trusted from one frame.  Every ``door`` detection is
back-projected to the floor plane and fitted with a *door segment* (centre, direction along
the wall, width, wall normal); segment observations are voted into *door hypotheses*
(observations closer than ``door_merge_distance`` with orientations within 30° are one door),
and a hypothesis becomes a **confirmed** door once it has been seen in ``door_min_votes``
distinct frames within the last ``door_window`` (= the paper's ``m``) frames.  A confirmed door
stays confirmed; an unconfirmed hypothesis whose votes all fall out of the window decays away.

Fitting.  The detector returns the door *frame*: the two jambs, possibly with the opening
between them in the same mask.  Pixels of the opening see whatever lies *behind* the door
plane (the next room), so a plain PCA of all mask points would be dragged backwards.  The fit
therefore reduces the mask to one floor point per image column (its nearest above-floor
point, so a tall jamb does not outweigh the rest), then picks, among lines through pairs of
column points, the one with most inliers and (all but) no points *in front of it* (the frame is the
nearest structure of the mask: nothing of the mask lies between it and the camera); the
direction is the PCA of that line's inliers, the width their extent along it.  Masks touching
the left/right image border are skipped by default (a truncated frame biases the centre).

Agent-side code: no simulator imports, no ground truth.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from ..core.config import QSSRConfig
from ..core.types import Intrinsics, Pose
from ..mapping.grid_maps import MapStack
from ..perception.answers import Detection

log = logging.getLogger(__name__)

F64 = npt.NDArray[np.float64]
Vec2 = tuple[float, float]

DOOR_LABEL = "door"
MIN_WIDTH = 0.5
MAX_WIDTH = 2.0


@dataclass(frozen=True)
class DoorObservation:
    """One frame's fitted door segment.

    ``normal`` points from the door toward the camera's side of the wall (its negation points
    away from it); ``direction`` is the unit vector along the wall; ``n_points`` the number of
    column points supporting the fit.
    """

    centre: Vec2
    direction: Vec2
    width: float
    normal: Vec2
    step: int
    score: float
    n_points: int
    camera_xy: Vec2


@dataclass(frozen=True)
class Door:
    """A door hypothesis (a confirmed door when ``confirmed``).

    ``id`` is stable for the door's lifetime and never reused; ``centre`` the mean of the
    merged observations; ``direction`` the unit vector along the wall; ``normal`` a unit wall
    normal (the camera side of its first observation; which room it points into is decided
    by the room segmenter); ``votes`` the number of frames it was observed in.
    """

    id: int
    centre: Vec2
    direction: Vec2
    width: float
    normal: Vec2
    votes: int
    first_step: int
    last_step: int
    confirmed: bool

    def cut_segment(self, extension: float) -> tuple[Vec2, Vec2]:
        """The line across the doorway separating the two rooms.

        Through the centre, along the wall direction, ``width + 2·extension`` long.
        """
        half = self.width / 2.0 + extension
        cx, cy = self.centre
        dx, dy = self.direction
        return ((cx - half * dx, cy - half * dy), (cx + half * dx, cy + half * dy))


@dataclass
class _Hypothesis:
    """Mutable accumulator behind a :class:`Door`."""

    id: int
    weight: float
    sum_xy: F64
    # doubled-angle vector sum: orientation average without the ± ambiguity
    sum_dir2: F64
    sum_width: float
    normal: Vec2
    steps: list[int] = field(default_factory=list)
    confirmed: bool = False

    @property
    def centre(self) -> Vec2:
        c = self.sum_xy / self.weight
        return (float(c[0]), float(c[1]))

    @property
    def direction(self) -> Vec2:
        a = 0.5 * math.atan2(float(self.sum_dir2[1]), float(self.sum_dir2[0]))
        return (math.cos(a), math.sin(a))

    @property
    def width(self) -> float:
        return self.sum_width / self.weight

    def add(self, obs: DoorObservation, w: float) -> None:
        self.weight += w
        self.sum_xy += w * np.asarray(obs.centre)
        a2 = 2.0 * math.atan2(obs.direction[1], obs.direction[0])
        self.sum_dir2 += w * np.array([math.cos(a2), math.sin(a2)])
        self.sum_width += w * obs.width
        if not self.steps or self.steps[-1] != obs.step:
            self.steps.append(obs.step)

    def absorb(self, other: _Hypothesis) -> None:
        self.weight += other.weight
        self.sum_xy += other.sum_xy
        self.sum_dir2 += other.sum_dir2
        self.sum_width += other.sum_width
        self.steps = sorted(set(self.steps) | set(other.steps))
        self.confirmed = self.confirmed or other.confirmed

    def as_door(self) -> Door:
        d = self.direction
        n = self.normal
        # keep the stored normal's side but make it exactly perpendicular to the direction
        px, py = -d[1], d[0]
        if px * n[0] + py * n[1] < 0.0:
            px, py = -px, -py
        return Door(
            id=self.id,
            centre=self.centre,
            direction=d,
            width=self.width,
            normal=(px, py),
            votes=len(self.steps),
            first_step=self.steps[0],
            last_step=self.steps[-1],
            confirmed=self.confirmed,
        )


def _angle_between_lines(a: Vec2, b: Vec2) -> float:
    """Angle (radians, 0..π/2) between two undirected lines."""
    dot = abs(a[0] * b[0] + a[1] * b[1])
    return math.acos(min(1.0, dot))


class DoorTracker:
    """Fits door segments from ``door`` detections and votes them into confirmed doors.

    ``intrinsics``, ``camera_height`` and ``max_depth`` describe the depth camera (horizontal
    optical axis, as :class:`~sapnav_bt.mapping.projection.DepthProjector`).  Extra knobs:
    ``max_merge_angle_deg`` (orientation compatibility, 30°), ``min_point_height`` /
    ``max_point_height`` (the band of mask points used: above the floor seen through the
    opening, below a lintel's top), ``line_tolerance`` (inlier distance of the frame line),
    ``min_columns`` (column points needed for a fit), ``pixel_stride`` (mask subsampling) and
    ``skip_truncated`` (ignore masks touching the left/right image border).
    ``maps`` gives the grid resolution (and is where a wall-snapping refinement would read
    obstacles); the tracker writes no layer.
    """

    def __init__(
        self,
        maps: MapStack,
        intrinsics: Intrinsics,
        camera_height: float,
        max_depth: float,
        config: QSSRConfig | None = None,
        *,
        max_merge_angle_deg: float = 30.0,
        min_point_height: float = 0.15,
        max_point_height: float = 2.3,
        line_tolerance: float = 0.08,
        min_columns: int = 6,
        pixel_stride: int = 2,
        skip_truncated: bool = True,
    ) -> None:
        self.maps = maps
        self.intrinsics = intrinsics
        self.camera_height = float(camera_height)
        self.max_depth = float(max_depth)
        self.config = config if config is not None else QSSRConfig()
        self.max_merge_angle = math.radians(max_merge_angle_deg)
        self.min_point_height = min_point_height
        self.max_point_height = max_point_height
        self.line_tolerance = line_tolerance
        self.min_columns = min_columns
        self.pixel_stride = max(1, pixel_stride)
        self.skip_truncated = skip_truncated
        self._hyps: list[_Hypothesis] = []
        self._next_id = 0
        self._step = 0

    # -- fitting ----------------------------------------------------------------------------
    def fit(
        self, det: Detection, depth: npt.NDArray[np.float32], pose: Pose, step: int
    ) -> DoorObservation | None:
        """Fit one door segment to one detection; ``None`` when the mask does not support one."""
        intr = self.intrinsics
        if det.mask is not None:
            mask = det.mask
        else:
            mask = np.zeros(depth.shape, dtype=bool)
            x0, y0, x1, y1 = det.box
            mask[y0:y1, x0:x1] = True
        if mask.shape != depth.shape:
            log.warning("door mask shape %s != depth shape %s", mask.shape, depth.shape)
            return None
        s = self.pixel_stride
        sub = mask[::s, ::s]
        vv, uu = np.nonzero(sub)
        if vv.size == 0:
            return None
        vv = vv * s
        uu = uu * s
        if self.skip_truncated and (uu.min() <= s or uu.max() >= intr.width - 1 - s):
            return None
        d = depth[vv, uu].astype(np.float64)
        ok = (d > 0.0) & (d < self.max_depth - 1e-3)
        left = (intr.cx - uu) / intr.fx
        z = self.camera_height + d * (intr.cy - vv) / intr.fy
        ok &= (z >= self.min_point_height) & (z <= self.max_point_height)
        if int(ok.sum()) < self.min_columns:
            return None
        d, left, uu = d[ok], left[ok], uu[ok]
        c, sn = math.cos(pose.yaw), math.sin(pose.yaw)
        x = pose.x + c * d - sn * d * left
        y = pose.y + sn * d + c * d * left
        # one point per image column: its nearest point (a jamb column's nearest point is the
        # jamb; an opening column's is already behind the door plane)
        order = np.lexsort((d, uu))
        first = np.ones(order.size, dtype=bool)
        first[1:] = uu[order][1:] != uu[order][:-1]
        pick = order[first]
        if pick.size < self.min_columns:
            return None
        pts = np.stack([x[pick], y[pick]], axis=1)
        line = self._frame_line(pts, (pose.x, pose.y))
        if line is None:
            return None
        inl = pts[line]
        centre0 = inl.mean(axis=0)
        cov = np.cov((inl - centre0).T)
        w, v = np.linalg.eigh(cov)
        dvec = v[:, int(np.argmax(w))]
        t = (inl - centre0) @ dvec
        t0, t1 = float(t.min()), float(t.max())
        width = min(max(t1 - t0, MIN_WIDTH), MAX_WIDTH)
        centre = centre0 + 0.5 * (t0 + t1) * dvec
        nvec = np.array([-dvec[1], dvec[0]])
        if float(np.dot(np.array([pose.x, pose.y]) - centre, nvec)) < 0.0:
            nvec = -nvec
        return DoorObservation(
            centre=(float(centre[0]), float(centre[1])),
            direction=(float(dvec[0]), float(dvec[1])),
            width=float(width),
            normal=(float(nvec[0]), float(nvec[1])),
            step=step,
            score=float(det.score),
            n_points=int(inl.shape[0]),
            camera_xy=(pose.x, pose.y),
        )

    def _frame_line(self, pts: F64, cam: Vec2) -> npt.NDArray[np.bool_] | None:
        """Inliers of the nearest well-supported line through the column points.

        Candidate lines go through pairs of (at most 48, evenly subsampled) column points;
        a candidate scores its inliers minus twenty times the points lying in front of it
        (between the line and the camera): the frame is the mask's nearest structure.
        """
        n = pts.shape[0]
        idx = np.unique(np.linspace(0, n - 1, min(n, 48)).round().astype(np.int64))
        cand = pts[idx]
        ii, jj = np.triu_indices(cand.shape[0], k=1)
        a, b = cand[ii], cand[jj]
        dv = b - a
        length = np.hypot(dv[:, 0], dv[:, 1])
        keep = length > 0.2
        if not keep.any():
            return None
        a, dv, length = a[keep], dv[keep], length[keep]
        nrm = np.stack([-dv[:, 1], dv[:, 0]], axis=1) / length[:, None]
        camv = np.asarray(cam)
        # orient each normal toward the camera
        side = np.einsum("ij,ij->i", camv[None, :] - a, nrm)
        nrm[side < 0] *= -1.0
        sdist = np.einsum("kj,nj->kn", nrm, pts) - np.einsum("kj,kj->k", nrm, a)[:, None]
        tol = self.line_tolerance
        inliers = np.abs(sdist) <= tol
        front = sdist > tol
        score = inliers.sum(axis=1) - 20 * front.sum(axis=1)
        best = int(np.argmax(score))
        mask = inliers[best]
        if int(mask.sum()) < max(3, self.min_columns // 2):
            return None
        return np.asarray(mask)

    # -- voting -----------------------------------------------------------------------------
    def observe(
        self,
        detections: Sequence[Detection],
        depth: npt.NDArray[np.float32],
        pose: Pose,
        step: int,
    ) -> list[DoorObservation]:
        """Integrate this frame's detections; return the door segments fitted from them."""
        cfg = self.config
        self._step = step
        observations: list[DoorObservation] = []
        for det in detections:
            if det.label != DOOR_LABEL or det.score < cfg.door_min_score:
                continue
            obs = self.fit(det, depth, pose, step)
            if obs is not None:
                observations.append(obs)
        for obs in observations:
            self._vote(obs)
        self._update_states(step)
        return observations

    def _vote(self, obs: DoorObservation) -> None:
        best: _Hypothesis | None = None
        best_d = math.inf
        for h in self._hyps:
            dist = math.dist(h.centre, obs.centre)
            if dist > self.config.door_merge_distance:
                continue
            if _angle_between_lines(h.direction, obs.direction) >= self.max_merge_angle:
                continue
            # prefer confirmed doors, then the nearest
            key = dist - (10.0 if h.confirmed else 0.0)
            if key < best_d:
                best, best_d = h, key
        w = max(obs.score, 1e-3)
        if best is None:
            best = _Hypothesis(
                id=self._next_id,
                weight=0.0,
                sum_xy=np.zeros(2),
                sum_dir2=np.zeros(2),
                sum_width=0.0,
                normal=obs.normal,
            )
            self._next_id += 1
            self._hyps.append(best)
        best.add(obs, w)

    def _update_states(self, step: int) -> None:
        cfg = self.config
        lo = step - cfg.door_window + 1
        kept: list[_Hypothesis] = []
        for h in self._hyps:
            if not h.confirmed:
                h.steps = [s for s in h.steps if s >= lo]
                if not h.steps:
                    continue  # decayed
                if len(h.steps) >= cfg.door_min_votes:
                    h.confirmed = True
                    log.debug("door %d confirmed at step %d: %s", h.id, step, h.as_door())
            kept.append(h)
        self._hyps = self._dedup(kept)

    def _dedup(self, hyps: list[_Hypothesis]) -> list[_Hypothesis]:
        """Merge confirmed doors that drifted onto each other (the older id survives)."""
        conf = sorted((h for h in hyps if h.confirmed), key=lambda h: h.id)
        gone: set[int] = set()
        for i, a in enumerate(conf):
            if a.id in gone:
                continue
            for b in conf[i + 1 :]:
                if b.id in gone:
                    continue
                if (
                    math.dist(a.centre, b.centre) <= self.config.door_merge_distance
                    and _angle_between_lines(a.direction, b.direction) < self.max_merge_angle
                ):
                    a.absorb(b)
                    gone.add(b.id)
        return [h for h in hyps if h.id not in gone]

    def doors(self, confirmed_only: bool = True) -> list[Door]:
        """The current doors (only confirmed ones by default), by id."""
        return [h.as_door() for h in self._hyps if h.confirmed or not confirmed_only]
