"""Timestamp synchronisation of colour, depth and odometry."""

from __future__ import annotations

import math
import threading
import time

import numpy as np
import pytest

from sapnav_bt.core.types import Pose
from sapnav_bt.robot.sync import FrameSynchronizer

RGB = np.zeros((2, 2, 3), np.uint8)


def _depth(v: float) -> np.ndarray:
    return np.full((2, 2), v, np.float32)


def test_pairs_the_newest_colour_with_the_nearest_depth_and_the_exact_pose() -> None:
    s = FrameSynchronizer(slop=0.02, odom_slop=0.1)
    s.add_pose(1.0, Pose(x=1.0, y=0.0), received=1.0)
    s.add_depth(0.99, _depth(1.0), received=1.0)
    s.add_depth(1.015, _depth(2.0), received=1.0)
    assert s.latest() is None  # no colour yet
    s.add_color(1.0, RGB, received=2.0)
    f = s.latest()
    assert f is not None and f.stamp == 1.0 and f.depth[0, 0] == 1.0 and f.pose.x == 1.0
    assert f.received == 2.0


def test_no_depth_within_slop_means_no_frame() -> None:
    s = FrameSynchronizer(slop=0.01)
    s.add_pose(1.0, Pose(x=0.0, y=0.0))
    s.add_depth(1.05, _depth(1.0))
    s.add_color(1.0, RGB)
    assert s.latest() is None


def test_pose_is_interpolated_between_odometry_messages() -> None:
    s = FrameSynchronizer(slop=0.01, odom_slop=0.1)
    s.add_pose(1.0, Pose(x=0.0, y=0.0, yaw=math.pi - 0.1))
    s.add_pose(1.1, Pose(x=1.0, y=2.0, yaw=-math.pi + 0.1))  # across the ±π seam
    s.add_depth(1.05, _depth(1.0))
    s.add_color(1.05, RGB)
    f = s.latest()
    assert f is not None
    assert f.pose.x == pytest.approx(0.5) and f.pose.y == pytest.approx(1.0)
    assert abs(abs(f.pose.yaw) - math.pi) < 1e-6  # through π, not through 0


def test_out_of_order_messages_and_filters() -> None:
    s = FrameSynchronizer(slop=0.0, odom_slop=0.0)
    for t in (2.0, 1.0, 3.0):  # 1.0 arrives late
        s.add_pose(t, Pose(x=t, y=0.0), received=t)
        s.add_depth(t, _depth(t), received=t)
        s.add_color(t, RGB, received=t)
    assert s.latest().stamp == 3.0  # type: ignore[union-attr]
    assert s.latest(newer_than=3.0) is None
    assert s.latest(received_after=3.0) is None
    s.add_color(0.5, RGB)  # older than all: never the latest
    assert s.latest().stamp == 3.0  # type: ignore[union-attr]


def test_wait_returns_when_a_frame_completes_and_times_out_otherwise() -> None:
    s = FrameSynchronizer(slop=0.0, odom_slop=0.0)
    t0 = time.monotonic()
    assert s.wait(0.1) is None and time.monotonic() - t0 >= 0.09

    def later() -> None:
        time.sleep(0.05)
        s.add_pose(5.0, Pose(x=0.0, y=0.0))
        s.add_depth(5.0, _depth(1.0))
        s.add_color(5.0, RGB)

    threading.Thread(target=later).start()
    f = s.wait(2.0)
    assert f is not None and f.stamp == 5.0


def test_last_received_is_the_stalest_stream() -> None:
    s = FrameSynchronizer()
    s.add_color(1.0, RGB, received=10.0)
    s.add_depth(1.0, _depth(1.0), received=11.0)
    assert s.last_received() is None  # odometry never arrived
    s.add_pose(1.0, Pose(x=0.0, y=0.0), received=12.0)
    assert s.last_received() == 10.0
    s.clear()
    assert s.last_received() is None and s.latest() is None
