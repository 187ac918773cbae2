"""Depth back-projection: a subsampled depth image → world points, cheaply, every step.

Per-pixel camera rays are precomputed once for the image size and stride; each step only
scales them by depth and applies the yaw-only pose (the camera's optical axis is
horizontal). Cost follows the number of sampled pixels, never the map.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from ..core.errors import ObservationError
from ..core.types import Intrinsics, Pose

F32 = npt.NDArray[np.float32]


@dataclass(frozen=True)
class ProjectedPoints:
    """World points of the sampled pixels of one depth image.

    ``x, y, z``: world coordinates (z above the floor); ``depth``: the z-depth read;
    ``hit``: the depth is a real return (below the sensor's maximum, within ``tol``) rather
    than "nothing within range"; ``u, v``: the pixel coordinates sampled; ``valid``:
    ``depth > 0``.  Arrays are 1-D over the kept samples.
    """

    x: F32
    y: F32
    z: F32
    depth: F32
    hit: npt.NDArray[np.bool_]
    u: npt.NDArray[np.int32]
    v: npt.NDArray[np.int32]
    pose: Pose
    max_depth: float


class DepthProjector:
    """Back-projects depth images of one camera at a fixed pixel stride."""

    def __init__(
        self,
        intrinsics: Intrinsics,
        camera_height: float,
        min_depth: float,
        max_depth: float,
        stride: int = 4,
    ) -> None:
        if stride < 1:
            raise ValueError("stride must be >= 1")
        self.intrinsics = intrinsics
        self.camera_height = camera_height
        self.min_depth = min_depth
        self.max_depth = max_depth
        self.stride = stride
        vs, us = np.mgrid[
            stride // 2 : intrinsics.height : stride, stride // 2 : intrinsics.width : stride
        ]
        self.u = us.ravel().astype(np.int32)
        self.v = vs.ravel().astype(np.int32)
        # camera frame: forward = 1 per metre of z-depth, left = (cx - u)/fx, up = (cy - v)/fy
        self.left = ((intrinsics.cx - self.u) / intrinsics.fx).astype(np.float32)
        self.up = ((intrinsics.cy - self.v) / intrinsics.fy).astype(np.float32)
        self._hit_tol = 1e-3

    def project(self, depth: F32, pose: Pose) -> ProjectedPoints:
        """World points of the sampled pixels with a reading (``depth > 0``)."""
        h, w = self.intrinsics.height, self.intrinsics.width
        if depth.shape != (h, w):
            raise ObservationError(
                f"expected shape {(h, w)} from the camera intrinsics, got {depth.shape}",
                field="depth",
            )
        d = depth[self.v, self.u]
        keep = d > 0.0
        d = d[keep]
        left = self.left[keep]
        up = self.up[keep]
        c, s = math.cos(pose.yaw), math.sin(pose.yaw)
        # forward (c, s), left (-s, c)
        fx_ = d
        lx_ = d * left
        x = (pose.x + c * fx_ - s * lx_).astype(np.float32)
        y = (pose.y + s * fx_ + c * lx_).astype(np.float32)
        z = (self.camera_height + d * up).astype(np.float32)
        hit = d < self.max_depth - self._hit_tol
        return ProjectedPoints(
            x=x,
            y=y,
            z=z,
            depth=d.astype(np.float32),
            hit=hit,
            u=self.u[keep],
            v=self.v[keep],
            pose=pose,
            max_depth=self.max_depth,
        )
