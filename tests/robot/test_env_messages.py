"""RobotEnv's message handling without a network: sanitising NaN depth, rejecting frames
whose sizes disagree, TF as the pose source, and the intrinsics wait."""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from sapnav_bt.core.errors import RobotConnectionError
from sapnav_bt.core.types import Intrinsics, Pose
from sapnav_bt.robot import codecs
from sapnav_bt.robot.env import RobotEnv

INTR = Intrinsics(width=8, height=6, hfov_deg=79.0)
RGB = np.full((6, 8, 3), 7, np.uint8)


class InProcessLink:
    """A RosLink fed by the test."""

    connected = True

    def __init__(self) -> None:
        self.callbacks: dict[str, Callable[[dict[str, Any]], None]] = {}
        self.published: list[tuple[str, dict[str, Any]]] = []

    def subscribe(self, topic: str, _t: str, callback: Callable[[dict[str, Any]], None]) -> None:
        self.callbacks[topic] = callback

    def publish(self, topic: str, _t: str, msg: dict[str, Any]) -> None:
        self.published.append((topic, msg))

    def send_goal(self, *_a: Any) -> str:
        raise NotImplementedError

    def cancel_goal(self, *_a: Any) -> None:
        pass

    def close(self) -> None:
        pass


def _feed(env: Any, link: InProcessLink, stamp: float, depth: Any, pose: Pose) -> None:
    t = env.profile.topics
    link.callbacks[t.camera_info](codecs.encode_camera_info(INTR, stamp))
    if t.odometry:
        link.callbacks[t.odometry](codecs.encode_odometry(pose, stamp))
    else:
        link.callbacks[t.tf](codecs.encode_tf(pose, stamp))
    link.callbacks[t.depth](codecs.encode_depth(depth, stamp))
    link.callbacks[t.color](codecs.encode_color(RGB, stamp))


def test_nan_depth_is_sanitised_not_rejected(
    profile_for: Any, episode: Any, caplog: pytest.LogCaptureFixture
) -> None:
    link = InProcessLink()
    env = RobotEnv(profile_for(), link)
    depth = np.full((6, 8), 2.0, np.float32)
    depth[0, :3] = np.nan
    depth[1, 0] = np.inf
    with caplog.at_level(logging.INFO, logger="sapnav_bt.core.sanitize"):
        _feed(env, link, 3.0, depth, Pose(x=1.0, y=2.0, yaw=0.5))
        obs = env.reset(episode)
    assert env.rejected == {}
    assert obs.depth[0, :3].tolist() == [0.0, 0.0, 0.0] and obs.depth[1, 0] == 0.0
    assert obs.depth[2, 2] == 2.0 and obs.rgb.flags.writeable
    assert obs.pose.x == 1.0 and obs.pose.yaw == pytest.approx(0.5)
    assert "depth 3 NaN, 1 inf" in caplog.text
    env.close()
    stops = [m for t, m in link.published if t == "/cmd_vel"]
    assert stops and all(m["linear"]["x"] == 0.0 for m in stops)  # close() stops the robot


def test_images_of_another_size_than_camera_info_are_rejected(
    profile_for: Any, episode: Any, caplog: pytest.LogCaptureFixture
) -> None:
    link = InProcessLink()
    env = RobotEnv(profile_for(safety={"frame_timeout_s": 0.3}), link)
    t = env.profile.topics
    link.callbacks[t.camera_info](codecs.encode_camera_info(INTR, 1.0))
    with caplog.at_level(logging.WARNING, logger="sapnav_bt.robot"):
        link.callbacks[t.depth](codecs.encode_depth(np.ones((5, 8), np.float32), 1.0))
    assert env.rejected == {t.depth: 1}
    assert "image 8×5 differs from camera_info's 8×6" in caplog.text
    with pytest.raises(RobotConnectionError, match="no fresh synchronised RGB-D frame"):
        env.reset(episode)


def test_tf_is_the_pose_source_when_there_is_no_odometry_topic(
    profile_for: Any, episode: Any
) -> None:
    link = InProcessLink()
    env = RobotEnv(profile_for(topics={"odometry": None}), link)
    assert set(link.callbacks) >= {"/tf"} and "/odom" not in link.callbacks
    _feed(env, link, 4.0, np.ones((6, 8), np.float32), Pose(x=-1.0, y=0.5, yaw=3.0))
    obs = env.reset(episode)
    assert (obs.pose.x, obs.pose.y) == (-1.0, 0.5) and obs.pose.yaw == pytest.approx(3.0)


def test_without_camera_info_the_error_names_the_topic(profile_for: Any) -> None:
    env = RobotEnv(profile_for(safety={"frame_timeout_s": 0.2}), InProcessLink())
    with pytest.raises(RobotConnectionError, match="no valid CameraInfo on /camera/color"):
        _ = env.intrinsics
