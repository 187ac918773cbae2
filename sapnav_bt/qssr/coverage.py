"""How much of a room a set of views shows: the share of its floor cells inside the frames'
depth-limited view cones.

Why: the region VQA answers "does this room have a blue bed?" from ``V_k``, the room's
snapshot frames. A "no" says nothing about the part of the room those frames did not show, so
QSSR weighs it by this coverage before it blacklists a candidate on it
(:func:`no_given_coverage`), and schedules a coverage snapshot of the unseen part.

The estimate is geometric and uses only what the agent has (each frame's pose and depth):
a cell is covered by a frame when its bearing lies inside the horizontal field of view, it is
no farther than the camera's range, and no farther than the farthest reading in the image
column it projects to (a wall or furniture in that column hides what is behind it). It
over-counts cells hidden below the top of low furniture; it is an approximation of what a VLM
could have seen, not of what it did see.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt

from ..core.types import Intrinsics, Observation

COVERAGE_CELL_STRIDE = 2
"""Every n-th cell of the room's grid in each direction is tested (cost ∝ room area / 4)."""


def column_ranges(depth: npt.NDArray[np.floating], max_range: float) -> npt.NDArray[np.float64]:
    """Per image column, how far (z-depth) the camera sees along the floor: the farthest valid
    reading in the lower half of the column (floor and what stands on it), capped at
    ``max_range``; 0 for a column without a valid reading."""
    lower = np.asarray(depth, dtype=np.float64)[depth.shape[0] // 2 :, :]
    valid = np.isfinite(lower) & (lower > 0.0)
    far: npt.NDArray[np.float64] = np.where(valid, lower, 0.0).max(axis=0)
    return np.minimum(far, max_range)


def covered_cells(
    cells_xy: tuple[npt.ArrayLike, npt.ArrayLike],
    views: Sequence[Observation],
    intrinsics: Intrinsics,
    max_range: float,
) -> npt.NDArray[np.bool_]:
    """Which of the cells at ``cells_xy`` (world x, y) lie inside at least one view's cone.

    ``views`` are the frames of ``V_k`` (their ``pose`` and ``depth``).
    """
    x, y = (np.asarray(v, dtype=np.float64).ravel() for v in cells_xy)
    seen = np.zeros(x.size, dtype=bool)
    if x.size == 0 or not views:
        return seen
    half = math.radians(intrinsics.hfov_deg) / 2.0
    fx, cx = intrinsics.fx, intrinsics.cx
    for v in views:
        ranges = column_ranges(v.depth, max_range)
        dx, dy = x - v.pose.x, y - v.pose.y
        dist = np.hypot(dx, dy)
        bearing = np.arctan2(dy, dx) - v.pose.yaw
        bearing = (bearing + np.pi) % (2.0 * np.pi) - np.pi
        inside = np.abs(bearing) < half
        if not inside.any():
            continue
        # a point at bearing b (left positive) projects to column cx - fx tan(b)
        col = np.clip(
            np.rint(cx - fx * np.tan(np.where(inside, bearing, 0.0))), 0, ranges.size - 1
        ).astype(np.intp)
        # depth is z-depth (along the optical axis): compare the cell's forward distance;
        # cells up to 5 cm beyond the reading count as seen (grid quantisation)
        seen |= inside & (dist * np.cos(bearing) <= ranges[col] + 0.05)
    return seen


def view_coverage(
    cells_xy: tuple[npt.ArrayLike, npt.ArrayLike],
    views: Sequence[Observation],
    intrinsics: Intrinsics,
    max_range: float,
) -> float:
    """Share (0–1) of the cells at ``cells_xy`` inside at least one view's cone
    (:func:`covered_cells`); no cells count as fully covered (nothing is unseen)."""
    seen = covered_cells(cells_xy, views, intrinsics, max_range)
    return float(seen.mean()) if seen.size else 1.0


def no_given_coverage(confidence: float, coverage: float) -> float:
    """How sure a region "no" is when the views it rests on show ``coverage`` of the room.

    The model's ``confidence`` q is its belief that what it was asked about is absent *from
    the views*. With an even prior on presence, and a "no" that is as likely as not in the
    unseen part (it could not look there), Bayes gives
    ``P(absent | no) = q / (q (2 − c) + c (1 − q))``: ``q`` at full coverage, ½ at none.
    """
    q = min(max(float(confidence), 0.0), 1.0)
    c = min(max(float(coverage), 0.0), 1.0)
    den = q * (2.0 - c) + c * (1.0 - q)
    return q / den if den > 0.0 else 0.5
