"""Object map: open-vocabulary detections → persistent 3-D object candidates.

For every detection the (eroded) mask — or the box when the detector gives none — is
back-projected through the depth image to world points (VLFM's object clouds).  Depth edges
and background pixels leak into masks, so only the largest spatial cluster is kept (VLFM keeps
the largest DBSCAN cluster at eps = 0.2 m).  The cloud then merges into a same-label candidate
whose points lie within ``merge_distance``, or starts a new candidate with a fresh id.

A candidate is what the later stages reason about: its BEV footprint ``U(o)`` (cells on the
shared ``MapStack`` grid, shifted when the grid grows), the centre ``c`` (coordinatewise median
of the footprint cells' world coordinates; AVV samples viewpoints on rings around it), its top
height (for the viewpoint distance bound), its closest point (for the approach), detection
statistics, and its best views (for sufficiency scoring and verification).

Clustering: points are voxelised at ``cluster_eps`` and the largest 26-connected component of
occupied voxels is kept (``scipy.ndimage.label``), counted in points.  Any two points closer
than ``eps`` land in the same or adjacent voxels, so this never splits what DBSCAN with
``eps`` (one sample per core) would join; it may join pieces up to ``2·eps`` apart along an
axis (``2√3·eps`` diagonally).  It costs ~0.1 ms for 500 points, against ~1.5 ms for an exact
radius graph.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import cv2
import numpy as np
import numpy.typing as npt
from scipy import ndimage
from scipy.spatial import cKDTree

from ..core.config import ObjectMapConfig
from ..core.errors import InputError, ObservationError
from ..core.grid import GridSpec
from ..core.types import Intrinsics, Observation, Pose
from ..perception.answers import Detection
from .grid_maps import MapStack

log = logging.getLogger(__name__)

F64 = npt.NDArray[np.float64]
I64 = npt.NDArray[np.int64]

_STRUCTURE_26 = np.ones((3, 3, 3), dtype=bool)


@dataclass(slots=True)
class CandidateView:
    """One view of a candidate: when and where it was seen, and the detection that saw it.

    ``score`` is the detection score; ``quality`` (score × mask pixels) ranks views, so the
    kept views are the confident and large ones. ``observation`` is the frame when the caller
    handed it in (for sufficiency scoring and verification crops).
    """

    step: int
    pose: Pose
    detection: Detection
    score: float
    observation: Observation | None = None
    quality: float = 0.0


@dataclass(slots=True, eq=False)
class ObjectCandidate:
    """A persistent object hypothesis built from one or more detections of one label.

    ``points``: N×3 world points (x, y, z), capped deterministically.  ``rows``/``cols``: the
    footprint cells ``U(o)`` on the owning ``MapStack``'s current grid (unique; kept in step
    with grid growth by the ``ObjectMap``).  ``centre``: coordinatewise median of the
    footprint cells' world coordinates.  ``top_height``: the 98th percentile of z.
    """

    id: int
    label: str
    points: F64
    rows: I64
    cols: I64
    centre: tuple[float, float]
    top_height: float
    max_score: float
    score_sum: float
    n_detections: int
    first_seen: int
    last_seen: int
    views: list[CandidateView] = field(default_factory=list)
    _tree: cKDTree | None = field(default=None, repr=False)
    _bounds: tuple[float, float, float, float] | None = field(default=None, repr=False)

    @property
    def mean_score(self) -> float:
        """Mean detection score over every detection merged into this candidate."""
        return self.score_sum / max(self.n_detections, 1)

    @property
    def footprint(self) -> tuple[I64, I64]:
        """``U(o)`` as ``(rows, cols)`` on the map's current grid."""
        return self.rows, self.cols

    @property
    def bounds_xy(self) -> tuple[float, float, float, float]:
        """``(x_min, y_min, x_max, y_max)`` of the points (cached when the points change)."""
        if self._bounds is None:
            lo = self.points[:, :2].min(axis=0)
            hi = self.points[:, :2].max(axis=0)
            self._bounds = (float(lo[0]), float(lo[1]), float(hi[0]), float(hi[1]))
        return self._bounds

    def tree(self) -> cKDTree:
        """A k-d tree over the points' floor coordinates (built lazily, dropped on change)."""
        if self._tree is None:
            self._tree = cKDTree(self.points[:, :2])
        return self._tree

    def closest_point(self, x: float, y: float) -> tuple[float, float]:
        """The candidate's point nearest ``(x, y)`` in the floor plane (VLFM's goal point)."""
        _, i = self.tree().query((x, y))
        p = self.points[int(i)]
        return float(p[0]), float(p[1])

    def distance_to(self, x: float, y: float) -> float:
        """Floor-plane distance from ``(x, y)`` to the nearest point."""
        d, _ = self.tree().query((x, y))
        return float(d)

    @property
    def best_view(self) -> CandidateView | None:
        """The highest-quality view so far."""
        return self.views[0] if self.views else None


class ObjectMap:
    """Object candidates from detections + depth + pose, on the shared ``MapStack`` grid.

    Extra keywords: ``max_points_per_detection`` (back-projected pixels kept per detection,
    evenly subsampled), ``max_points`` (points kept per candidate), ``point_voxel`` (metres;
    merged clouds are de-duplicated on this voxel before capping, so repeated views of the
    same surface do not crowd out the rest), ``top_percentile`` (of z for ``top_height``) and
    ``depth_tolerance`` (readings within this of ``max_depth`` are "nothing seen").
    """

    def __init__(
        self,
        maps: MapStack,
        intrinsics: Intrinsics,
        camera_height: float,
        max_depth: float,
        config: ObjectMapConfig,
        *,
        max_points_per_detection: int = 500,
        max_points: int = 3000,
        point_voxel: float = 0.025,
        top_percentile: float = 98.0,
        depth_tolerance: float = 1e-3,
    ) -> None:
        if not max_depth > 0.0:
            raise InputError(f"must be > 0, got {max_depth}", field="max_depth")
        if max_points_per_detection < 1 or max_points < 1:
            raise InputError("point caps must be >= 1", field="max_points")
        self.maps = maps
        self.intrinsics = intrinsics
        self.camera_height = float(camera_height)
        self.max_depth = float(max_depth)
        self.config = config
        self.max_points_per_detection = max_points_per_detection
        self.max_points = max_points
        self.point_voxel = point_voxel
        self.top_percentile = top_percentile
        self.depth_tolerance = depth_tolerance
        self._candidates: dict[int, ObjectCandidate] = {}
        self._next_id = 0
        k = config.mask_erosion_px
        self._kernel = np.ones((2 * k + 1, 2 * k + 1), np.uint8) if k > 0 else None
        maps.on_grow(self._on_grow)

    # -- public API ----------------------------------------------------------------------
    def candidates(self, label: str | None = None) -> list[ObjectCandidate]:
        """Candidates (of one label when given), in id order."""
        return [c for c in self._candidates.values() if label is None or c.label == label]

    def get(self, candidate_id: int) -> ObjectCandidate:
        """The candidate with this id; ``KeyError`` when there is none (or it was removed)."""
        try:
            return self._candidates[candidate_id]
        except KeyError:
            raise KeyError(f"no object candidate with id {candidate_id}") from None

    def __contains__(self, candidate_id: object) -> bool:
        return candidate_id in self._candidates

    def __len__(self) -> int:
        return len(self._candidates)

    def remove(self, candidate_id: int) -> ObjectCandidate:
        """Forget a candidate (its id is never reused); returns it."""
        cand = self.get(candidate_id)
        del self._candidates[candidate_id]
        return cand

    def add(
        self,
        detections: Sequence[Detection],
        depth: npt.NDArray[np.floating],
        pose: Pose,
        step: int,
        observation: Observation | None = None,
    ) -> list[int]:
        """Fuse one frame's detections; returns the ids of the candidates touched (in order).

        Detections without enough valid 3-D points (fewer than ``min_points`` after erosion,
        depth filtering and clustering) are skipped.
        """
        h, w = self.intrinsics.height, self.intrinsics.width
        if depth.shape != (h, w):
            raise ObservationError(
                f"expected shape {(h, w)} from the camera intrinsics, got {depth.shape}",
                field="depth",
            )
        touched: list[int] = []
        for det in detections:
            cloud, area = self._cloud(det, depth, pose)
            if cloud is None:
                continue
            cid = self._merge(det, cloud, area, pose, step, observation)
            if cid not in touched:
                touched.append(cid)
        return touched

    def match(
        self, detection: Detection, depth: npt.NDArray[np.floating], pose: Pose
    ) -> int | None:
        """The id of the candidate ``detection`` would fuse into, without fusing it.

        The detection is back-projected exactly as :meth:`add` does and matched by the same
        rule (the nearest same-label candidate whose points lie within ``merge_distance``);
        ``None`` when it has too few valid 3-D points or would start a new candidate. The map
        is not changed.
        """
        h, w = self.intrinsics.height, self.intrinsics.width
        if depth.shape != (h, w):
            raise ObservationError(
                f"expected shape {(h, w)} from the camera intrinsics, got {depth.shape}",
                field="depth",
            )
        cloud, _ = self._cloud(detection, depth, pose)
        if cloud is None:
            return None
        best = self._nearest(detection.label, cloud)
        return best.id if best is not None else None

    # -- per detection -------------------------------------------------------------------
    def project(
        self,
        cand: ObjectCandidate,
        depth: npt.NDArray[np.floating],
        pose: Pose,
        *,
        min_pixels: int = 30,
        min_unoccluded: float = 0.5,
        margin: float = 0.15,
    ) -> Detection | None:
        """The candidate's region in a frame whose detections missed it (``None`` if unseen).

        Its world points are projected through the pinhole camera at ``pose``; a point is
        unoccluded when the depth reading at its pixel lies within the candidate's own depth
        range (± ``margin``): nothing nearer hides it, and a surface is there (the
        candidate's back points, hidden by its front, still count). When at least
        ``min_unoccluded`` of the in-frame points are unoccluded, the region is their pixels'
        convex hull, kept where the depth lies within the candidate's depth range; it needs
        ``min_pixels`` pixels. The detection carries
        the candidate's label and mean score, its box and that mask: the crop a VLM is shown
        when the agent knows where the object is but the detector did not fire (the paper's
        "candidate crop").
        Cost: the candidate's points plus the box's pixels, never the whole image.
        """
        k = self.intrinsics
        h, w = k.height, k.width
        if depth.shape != (h, w):
            raise ObservationError(
                f"expected shape {(h, w)} from the camera intrinsics, got {depth.shape}",
                field="depth",
            )
        p = cand.points
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        dx, dy = p[:, 0] - pose.x, p[:, 1] - pose.y
        fwd = c * dx + s * dy
        front = fwd > 0.1
        if not front.any():
            return None
        fwd = fwd[front]
        left = (-s * dx + c * dy)[front]
        up = p[front, 2] - self.camera_height
        us = np.rint(k.cx - k.fx * left / fwd).astype(np.int64)
        vs = np.rint(k.cy - k.fy * up / fwd).astype(np.int64)
        inside = (us >= 0) & (us < w) & (vs >= 0) & (vs < h)
        if np.count_nonzero(inside) < self.config.min_points:
            return None
        us, vs, fwd = us[inside], vs[inside], fwd[inside]
        seen_d = depth[vs, us].astype(np.float64)
        near, far = float(fwd.min()), float(fwd.max())
        unoccluded = (seen_d >= near - margin) & (seen_d <= far + margin)
        if np.count_nonzero(unoccluded) < max(self.config.min_points, min_unoccluded * fwd.size):
            return None
        us, vs = us[unoccluded], vs[unoccluded]
        x0, x1 = int(us.min()), int(us.max()) + 1
        y0, y1 = int(vs.min()), int(vs.max()) + 1
        crop = np.zeros((y1 - y0, x1 - x0), np.uint8)
        hull = cv2.convexHull(np.stack([us - x0, vs - y0], axis=1).astype(np.int32))
        cv2.fillConvexPoly(crop, hull, 1)
        d = depth[y0:y1, x0:x1]
        region = crop.astype(bool) & (d >= near - margin) & (d <= far + margin)
        if int(np.count_nonzero(region)) < min_pixels:
            return None
        mask = np.zeros((h, w), bool)
        mask[y0:y1, x0:x1] = region
        rows, cols = np.nonzero(region)
        box = (
            x0 + int(cols.min()),
            y0 + int(rows.min()),
            x0 + int(cols.max()) + 1,
            y0 + int(rows.max()) + 1,
        )
        score = float(min(1.0, max(0.0, cand.mean_score)))
        return Detection(label=cand.label, score=score, box=box, mask=mask)

    def _pixels(self, det: Detection) -> tuple[I64, I64, int]:
        """Pixel rows/cols of the eroded mask (or box) and the mask's pixel count."""
        h, w = self.intrinsics.height, self.intrinsics.width
        x0, y0, x1, y1 = det.box
        x0, y0 = max(0, x0), max(0, y0)
        x1, y1 = min(w, x1), min(h, y1)
        if x1 <= x0 or y1 <= y0:
            return np.empty(0, np.int64), np.empty(0, np.int64), 0
        if det.mask is not None:
            if det.mask.shape != (h, w):
                raise InputError(
                    f"mask shape {det.mask.shape} differs from the image's {(h, w)}",
                    field="mask",
                )
            crop = det.mask[y0:y1, x0:x1].astype(np.uint8)
        else:
            crop = np.ones((y1 - y0, x1 - x0), np.uint8)
        area = int(np.count_nonzero(crop))
        if area == 0:
            return np.empty(0, np.int64), np.empty(0, np.int64), 0
        sel: npt.NDArray[np.uint8] = crop
        n_sel = area
        if self._kernel is not None:
            eroded = np.asarray(
                cv2.erode(crop, self._kernel, borderType=cv2.BORDER_CONSTANT, borderValue=0),
                dtype=np.uint8,
            )
            n_eroded = int(np.count_nonzero(eroded))
            # tiny (far) objects vanish under erosion: keep the raw mask rather than nothing
            if n_eroded >= self.config.min_points:
                sel, n_sel = eroded, n_eroded
        # an even pixel lattice keeps about ``max_points_per_detection`` of a large mask
        # without visiting all its pixels
        stride = max(1, math.ceil(math.sqrt(n_sel / self.max_points_per_detection)))
        if stride > 1:
            off = stride // 2
            sel = sel[off::stride, off::stride]
            vs, us = np.nonzero(sel)
            return vs * stride + (y0 + off), us * stride + (x0 + off), area
        vs, us = np.nonzero(sel)
        return vs.astype(np.int64) + y0, us.astype(np.int64) + x0, area

    def _cloud(
        self, det: Detection, depth: npt.NDArray[np.floating], pose: Pose
    ) -> tuple[F64 | None, int]:
        """World points of one detection's largest cluster (``None`` when too few)."""
        vs, us, area = self._pixels(det)
        if vs.size == 0:
            return None, area
        d = depth[vs, us].astype(np.float64)
        ok = (d > 0.0) & (d < self.max_depth - self.depth_tolerance)
        if np.count_nonzero(ok) < self.config.min_points:
            return None, area
        vs, us, d = vs[ok], us[ok], d[ok]
        n = d.size
        if n > self.max_points_per_detection:
            idx = np.linspace(0, n - 1, self.max_points_per_detection).astype(np.intp)
            vs, us, d = vs[idx], us[idx], d[idx]
        k = self.intrinsics
        left = d * ((k.cx - us) / k.fx)
        up = d * ((k.cy - vs) / k.fy)
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        pts = np.empty((d.size, 3), np.float64)
        pts[:, 0] = pose.x + c * d - s * left
        pts[:, 1] = pose.y + s * d + c * left
        pts[:, 2] = self.camera_height + up
        pts = largest_cluster(pts, self.config.cluster_eps)
        if pts.shape[0] < self.config.min_points:
            return None, area
        return pts, area

    def _merge(
        self,
        det: Detection,
        cloud: F64,
        area: int,
        pose: Pose,
        step: int,
        observation: Observation | None,
    ) -> int:
        """Merge ``cloud`` into the nearest same-label candidate in reach, or start one."""
        best = self._nearest(det.label, cloud)
        view = CandidateView(
            step=step,
            pose=pose,
            detection=det,
            score=det.score,
            observation=observation,
            quality=det.score * area,
        )
        if best is None:
            cand = ObjectCandidate(
                id=self._next_id,
                label=det.label,
                points=self._cap(cloud),
                rows=np.empty(0, np.int64),
                cols=np.empty(0, np.int64),
                centre=(0.0, 0.0),
                top_height=0.0,
                max_score=det.score,
                score_sum=det.score,
                n_detections=1,
                first_seen=step,
                last_seen=step,
                views=[view],
            )
            self._next_id += 1
            self._candidates[cand.id] = cand
            log.debug("new %s candidate %d (%d points)", det.label, cand.id, cloud.shape[0])
        else:
            cand = best
            cand.points = self._cap(np.concatenate([cand.points, cloud]))
            cand._tree = None
            cand._bounds = None
            cand.max_score = max(cand.max_score, det.score)
            cand.score_sum += det.score
            cand.n_detections += 1
            cand.first_seen = min(cand.first_seen, step)
            cand.last_seen = max(cand.last_seen, step)
            cand.views.append(view)
            cand.views.sort(key=lambda v: -v.quality)  # stable: earlier views win ties
            del cand.views[self.config.max_views :]
        self._refresh(cand)
        return cand.id

    def _nearest(self, label: str, cloud: F64) -> ObjectCandidate | None:
        """The ``label`` candidate nearest ``cloud`` with a point within ``merge_distance``."""
        md = self.config.merge_distance
        x0, y0 = cloud[:, :2].min(axis=0)
        x1, y1 = cloud[:, :2].max(axis=0)
        best: ObjectCandidate | None = None
        best_d = math.inf
        for cand in self._candidates.values():
            if cand.label != label:
                continue
            bx0, by0, bx1, by1 = cand.bounds_xy
            if bx0 > x1 + md or bx1 < x0 - md or by0 > y1 + md or by1 < y0 - md:
                continue
            dist, _ = cand.tree().query(cloud[:, :2], k=1, distance_upper_bound=md)
            dmin = float(np.min(dist))
            if dmin <= md and dmin < best_d:
                best, best_d = cand, dmin
        return best

    def _cap(self, pts: F64) -> F64:
        """De-duplicate on ``point_voxel`` (first point per voxel), then subsample evenly."""
        if self.point_voxel > 0.0 and pts.shape[0] > 1:
            key = np.floor(pts / self.point_voxel).astype(np.int64)
            key -= key.min(axis=0)
            span = key.max(axis=0) + 1
            flat = (key[:, 0] * span[1] + key[:, 1]) * span[2] + key[:, 2]
            _, first = np.unique(flat, return_index=True)
            if first.size < pts.shape[0]:
                pts = pts[np.sort(first)]
        if pts.shape[0] > self.max_points:
            idx = np.linspace(0, pts.shape[0] - 1, self.max_points).astype(np.intp)
            pts = pts[idx]
        return pts

    def _refresh(self, cand: ObjectCandidate) -> None:
        """Recompute footprint cells, centre and top height from the points."""
        x0, y0, x1, y1 = cand.bounds_xy
        self.maps.ensure_covers(x0, y0, x1, y1)
        spec = self.maps.spec
        rows, cols = spec.world_to_cell(cand.points[:, 0], cand.points[:, 1])
        flat = np.unique(rows * spec.cols + cols)
        cand.rows, cand.cols = flat // spec.cols, flat % spec.cols
        wx, wy = spec.cell_to_world(cand.rows, cand.cols)
        cand.centre = (float(np.median(wx)), float(np.median(wy)))
        cand.top_height = float(np.percentile(cand.points[:, 2], self.top_percentile))

    def _on_grow(self, old: GridSpec, new: GridSpec) -> None:
        """Shift every candidate's footprint cells onto the grown grid."""
        dr, dc = old.offset_in(new)
        for cand in self._candidates.values():
            cand.rows = cand.rows + dr
            cand.cols = cand.cols + dc


def largest_cluster(points: F64, eps: float) -> F64:
    """The points of the largest spatial cluster (voxels of ``eps``, 26-connected).

    See the module docstring for how this relates to DBSCAN.
    """
    if points.shape[0] <= 1:
        return points
    key = np.floor(points / eps).astype(np.int64)
    key -= key.min(axis=0)
    shape = tuple(int(s) + 1 for s in key.max(axis=0))
    grid = np.zeros(shape, dtype=bool)
    grid[key[:, 0], key[:, 1], key[:, 2]] = True
    labels, n = ndimage.label(grid, structure=_STRUCTURE_26)
    if n <= 1:
        return points
    lab: I64 = np.asarray(labels, dtype=np.int64)[key[:, 0], key[:, 1], key[:, 2]]
    counts = np.bincount(lab, minlength=n + 1)
    counts[0] = 0
    kept: F64 = points[lab == int(np.argmax(counts))]
    return kept
