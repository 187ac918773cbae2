"""Builders for synthetic observations: a wall at a given distance, a labelled box, a pose."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..core.types import Intrinsics, Observation, Pose
from ..perception.answers import Detection


def pose(x: float = 0.0, y: float = 0.0, yaw: float = 0.0) -> Pose:
    """A pose (metres, radians)."""
    return Pose(x=x, y=y, yaw=yaw)


def wall_depth(
    distance: float, intrinsics: Intrinsics | None = None, max_depth: float = 5.0
) -> npt.NDArray[np.float32]:
    """Depth of a wall parallel to the image plane at ``distance`` metres (clipped)."""
    k = intrinsics or Intrinsics()
    return np.full((k.height, k.width), min(distance, max_depth), dtype=np.float32)


def make_observation(
    depth: npt.NDArray[np.float32] | None = None,
    rgb: npt.NDArray[np.uint8] | None = None,
    at: Pose | None = None,
    step: int = 0,
    intrinsics: Intrinsics | None = None,
) -> Observation:
    """An observation; missing images become a grey frame and an all-max-range depth."""
    k = intrinsics or Intrinsics()
    d = depth if depth is not None else np.full((k.height, k.width), 5.0, dtype=np.float32)
    c = rgb if rgb is not None else np.full((*d.shape, 3), 128, dtype=np.uint8)
    return Observation(rgb=c, depth=d, pose=at or pose(), step=step)


def wall_observation(
    distance: float, at: Pose | None = None, step: int = 0, intrinsics: Intrinsics | None = None
) -> Observation:
    """An observation facing a flat wall ``distance`` metres ahead."""
    return make_observation(
        wall_depth(distance, intrinsics), at=at, step=step, intrinsics=intrinsics
    )


def box_detection(
    label: str,
    box: tuple[int, int, int, int],
    score: float = 0.9,
    shape: tuple[int, int] = (480, 640),
) -> Detection:
    """A detection whose mask fills its box."""
    mask = np.zeros(shape, dtype=bool)
    mask[box[1] : box[3], box[0] : box[2]] = True
    return Detection(label=label, score=score, box=box, mask=mask)
