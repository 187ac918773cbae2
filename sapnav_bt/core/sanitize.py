"""Run-time sanitisation of observations from a real sensor or simulator bridge.

:func:`~sapnav_bt.core.types.validate_images` is strict: any NaN, inf or negative depth
raises.  That is right for files and tests, but a real depth camera (or habitat at the edge of
its range) routinely produces such pixels, and an episode must not die of them.  A bridge
therefore calls :func:`sanitize_observation` on each frame *before* building the
:class:`~sapnav_bt.core.types.Observation`.  The policy, documented in
``docs/reliability.md``:

* depth NaN, +inf, −inf and negative values become 0 — the framework's "no reading" — so the
  mapper ignores them; the counts are logged (INFO) and returned in the report;
* a pose more than ``max_jump_m`` from the previous one (a relocalisation, odometry glitch or
  teleport no single action can produce) is logged as a WARNING and reported, the pose is
  kept as is (the sanitiser cannot know the true one);
* everything it cannot repair without inventing data still raises
  :class:`~sapnav_bt.core.errors.ObservationError` naming the field: a non-array, a wrong
  dtype (rgb must be uint8, depth float32), a wrong shape, an empty image, mismatched sizes,
  a pose that is not a :class:`~sapnav_bt.core.types.Pose`.

The inputs are never modified: repaired depth is a new array.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from .errors import ObservationError
from .types import FloatArray, Pose, UInt8Array, validate_images

log = logging.getLogger(__name__)


@dataclass(frozen=True, slots=True)
class SanitizeReport:
    """What :func:`sanitize_observation` changed or noticed in one frame."""

    nan_depth: int = 0
    """Depth pixels that were NaN (now 0)."""
    inf_depth: int = 0
    """Depth pixels that were +inf or −inf (now 0)."""
    negative_depth: int = 0
    """Finite depth pixels below 0 (now 0)."""
    pose_jump_m: float | None = None
    """Distance from the previous pose when it exceeded ``max_jump_m``, else ``None``."""

    @property
    def depth_fixed(self) -> int:
        """Depth pixels set to 0."""
        return self.nan_depth + self.inf_depth + self.negative_depth

    @property
    def clean(self) -> bool:
        """Nothing was changed or noticed."""
        return self.depth_fixed == 0 and self.pose_jump_m is None

    def describe(self) -> str:
        """A one-line summary for logs."""
        parts: list[str] = []
        if self.depth_fixed:
            parts.append(
                f"depth: {self.nan_depth} NaN, {self.inf_depth} inf, "
                f"{self.negative_depth} negative → 0"
            )
        if self.pose_jump_m is not None:
            parts.append(f"pose jumped {self.pose_jump_m:.2f} m")
        return "; ".join(parts) or "clean"


def sanitize_observation(
    rgb: Any,
    depth: Any,
    pose: Any,
    previous_pose: Pose | None = None,
    max_jump_m: float = 1.0,
) -> tuple[UInt8Array, FloatArray, SanitizeReport]:
    """Repair what can be repaired in one RGB-D frame; raise on what cannot.

    Returns ``(rgb, depth, report)``; ``rgb`` is returned unchanged and ``depth`` is a new
    array when any pixel was repaired (else the input).  ``max_jump_m`` is the largest
    physically possible move between two consecutive frames (a forward step is 0.25 m; the
    default leaves room for odometry noise).  See the module docstring for the policy.
    """
    if not (isinstance(max_jump_m, (int, float)) and math.isfinite(max_jump_m) and max_jump_m > 0):
        raise ValueError(f"max_jump_m must be a finite number > 0, got {max_jump_m!r}")
    if not isinstance(pose, Pose):
        raise ObservationError(f"expected a Pose, got {type(pose).__name__}", field="pose")
    if previous_pose is not None and not isinstance(previous_pose, Pose):
        raise ObservationError(
            f"expected a Pose or None, got {type(previous_pose).__name__}", field="previous_pose"
        )
    nan = inf = neg = 0
    if (
        isinstance(depth, np.ndarray)
        and depth.dtype == np.float32
        and depth.ndim == 2
        and depth.size > 0
    ):
        nan_mask = np.isnan(depth)
        inf_mask = np.isinf(depth)
        neg_mask = depth < 0.0  # False for NaN; True for −inf, counted as inf below
        neg_mask &= ~inf_mask
        nan, inf, neg = int(nan_mask.sum()), int(inf_mask.sum()), int(neg_mask.sum())
        if nan or inf or neg:
            depth = depth.copy()
            depth[nan_mask | inf_mask | neg_mask] = 0.0
    validate_images(rgb, depth)  # raises ObservationError naming the field on the rest
    jump: float | None = None
    if previous_pose is not None:
        d = pose.distance_to(previous_pose)
        if d > max_jump_m:
            jump = d
    report = SanitizeReport(nan_depth=nan, inf_depth=inf, negative_depth=neg, pose_jump_m=jump)
    if report.depth_fixed:
        log.info(
            "observation sanitised: depth %d NaN, %d inf, %d negative pixel(s) set to 0 (invalid)",
            nan,
            inf,
            neg,
        )
    if jump is not None:
        log.warning(
            "observation pose jumped %.2f m since the previous frame (more than %.2f m possible "
            "in one step): kept as reported",
            jump,
            max_jump_m,
        )
    return rgb, depth, report
