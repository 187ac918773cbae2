"""Synchronising colour, depth and odometry streams by timestamp into RGB-D + pose frames.

ROS sensors publish independently; an observation needs a colour image, the depth image
taken with it and the pose at that moment. :class:`FrameSynchronizer` keeps a short history
of each stream (already decoded) and pairs the newest colour image with the depth image
nearest in stamp (within ``slop``) and the pose at that stamp: the exact odometry message
when one has the same stamp, else linearly interpolated between the two around it, else the
nearest within ``odom_slop``. It is thread-safe (the bridge's callbacks add, the tick loop
waits) and stores receive times (``time.monotonic()``) for the staleness watchdog.
"""

from __future__ import annotations

import bisect
import math
import threading
import time
from collections import deque
from dataclasses import dataclass
from typing import Generic, TypeVar

from ..core.types import FloatArray, Pose, UInt8Array, wrap_angle

_T = TypeVar("_T")


@dataclass(frozen=True, slots=True)
class Frame:
    """One synchronised RGB-D frame with its pose (odometry frame)."""

    stamp: float
    """The colour image's stamp (seconds, the robot's clock)."""
    rgb: UInt8Array
    depth: FloatArray
    pose: Pose
    received: float
    """``time.monotonic()`` when the last of its parts arrived."""


class _Stream(Generic[_T]):
    """A bounded, stamp-sorted history of one stream."""

    def __init__(self, size: int) -> None:
        self.stamps: deque[float] = deque(maxlen=size)
        self.items: deque[tuple[_T, float]] = deque(maxlen=size)
        self.last_received: float | None = None

    def add(self, stamp: float, item: _T, received: float) -> None:
        self.last_received = received
        if self.stamps and stamp < self.stamps[-1]:  # out of order: insert in place
            i = bisect.bisect_right(list(self.stamps), stamp)
            if len(self.stamps) == self.stamps.maxlen and i == 0:
                return  # older than everything kept
            s, it = list(self.stamps), list(self.items)
            s.insert(i, stamp)
            it.insert(i, (item, received))
            self.stamps = deque(s, maxlen=self.stamps.maxlen)
            self.items = deque(it, maxlen=self.items.maxlen)
            return
        self.stamps.append(stamp)
        self.items.append((item, received))

    def nearest(self, stamp: float, slop: float) -> tuple[float, _T, float] | None:
        if not self.stamps:
            return None
        s = list(self.stamps)
        i = bisect.bisect_left(s, stamp)
        best: tuple[float, int] | None = None
        for j in (i - 1, i):
            if 0 <= j < len(s):
                d = abs(s[j] - stamp)
                if d <= slop and (best is None or d < best[0]):
                    best = (d, j)
        if best is None:
            return None
        item, rec = self.items[best[1]]
        return s[best[1]], item, rec


class FrameSynchronizer:
    """Approximate-time synchronisation of colour, depth and pose (see the module docstring)."""

    def __init__(self, slop: float = 0.05, odom_slop: float = 0.1, history: int = 32) -> None:
        if slop < 0 or odom_slop < 0 or history < 2:
            raise ValueError("slop and odom_slop must be >= 0, history >= 2")
        self.slop = slop
        self.odom_slop = odom_slop
        self._color: _Stream[UInt8Array] = _Stream(history)
        self._depth: _Stream[FloatArray] = _Stream(history)
        self._pose: _Stream[Pose] = _Stream(max(history, 64))
        self._cond = threading.Condition()

    def add_color(self, stamp: float, rgb: UInt8Array, received: float | None = None) -> None:
        """A decoded colour image."""
        self._add(self._color, stamp, rgb, received)

    def add_depth(self, stamp: float, depth: FloatArray, received: float | None = None) -> None:
        """A decoded depth image (metres)."""
        self._add(self._depth, stamp, depth, received)

    def add_pose(self, stamp: float, pose: Pose, received: float | None = None) -> None:
        """An odometry pose."""
        self._add(self._pose, stamp, pose, received)

    def _add(self, stream: _Stream[_T], stamp: float, item: _T, received: float | None) -> None:
        with self._cond:
            stream.add(stamp, item, time.monotonic() if received is None else received)
            self._cond.notify_all()

    def last_received(self) -> float | None:
        """When the *stalest* of the three streams last delivered (``None``: one never did)."""
        with self._cond:
            times = [s.last_received for s in (self._color, self._depth, self._pose)]
        if any(t is None for t in times):
            return None
        return min(t for t in times if t is not None)

    def latest_pose(self) -> tuple[float, Pose, float] | None:
        """The newest pose as ``(stamp, pose, received)``."""
        with self._cond:
            if not self._pose.stamps:
                return None
            pose, rec = self._pose.items[-1]
            return self._pose.stamps[-1], pose, rec

    def _pose_at(self, stamp: float) -> tuple[Pose, float] | None:
        s = list(self._pose.stamps)
        if not s:
            return None
        i = bisect.bisect_left(s, stamp)
        if i < len(s) and s[i] == stamp:
            pose, rec = self._pose.items[i]
            return pose, rec
        if 0 < i < len(s) and s[i] - s[i - 1] <= 2 * self.odom_slop:
            (p0, r0), (p1, r1) = self._pose.items[i - 1], self._pose.items[i]
            a = (stamp - s[i - 1]) / (s[i] - s[i - 1])
            yaw = p0.yaw + a * wrap_angle(p1.yaw - p0.yaw)
            return (
                Pose(x=p0.x + a * (p1.x - p0.x), y=p0.y + a * (p1.y - p0.y), yaw=yaw),
                max(r0, r1),
            )
        near = self._pose.nearest(stamp, self.odom_slop)
        return None if near is None else (near[1], near[2])

    def _latest(self, newer_than: float, received_after: float) -> Frame | None:
        for k in range(len(self._color.stamps) - 1, -1, -1):
            stamp = self._color.stamps[k]
            rgb, rec_c = self._color.items[k]
            if stamp <= newer_than:
                return None  # history is sorted: nothing newer below
            depth = self._depth.nearest(stamp, self.slop)
            pose = self._pose_at(stamp)
            if depth is None or pose is None:
                continue
            received = max(rec_c, depth[2], pose[1])
            if received <= received_after:
                return None
            return Frame(stamp, rgb, depth[1], pose[0], received)
        return None

    def latest(
        self, *, newer_than: float = -math.inf, received_after: float = -math.inf
    ) -> Frame | None:
        """The newest complete frame with a stamp after ``newer_than`` whose parts all arrived
        after ``received_after`` (monotonic seconds), or ``None``."""
        with self._cond:
            return self._latest(newer_than, received_after)

    def wait(
        self,
        timeout: float,
        *,
        newer_than: float = -math.inf,
        received_after: float = -math.inf,
    ) -> Frame | None:
        """Block until :meth:`latest` has a frame (or ``timeout`` seconds pass: ``None``)."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while True:
                frame = self._latest(newer_than, received_after)
                left = deadline - time.monotonic()
                if frame is not None or left <= 0:
                    return frame
                self._cond.wait(min(left, 0.05))

    def wait_pose(self, timeout: float, *, received_after: float) -> None:
        """Block until a pose arrives after ``received_after`` or ``timeout`` passes."""
        deadline = time.monotonic() + timeout
        with self._cond:
            while True:
                last = self._pose.last_received
                left = deadline - time.monotonic()
                if (last is not None and last > received_after) or left <= 0:
                    return
                self._cond.wait(min(left, 0.05))

    def clear(self) -> None:
        """Forget everything (a new episode, a reconnection)."""
        with self._cond:
            for s in (self._color, self._depth, self._pose):
                s.stamps.clear()
                s.items.clear()
                s.last_received = None
