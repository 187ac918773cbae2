"""The robot profile: which topics, frames, camera and limits a robot has (one YAML file).

A profile is everything the bridge needs to know about one robot that the ROS messages do
not say: the topic names, the odometry source (an ``nav_msgs/Odometry`` topic, or a TF edge
between two frames), the camera height above the floor and the depth range to trust, the
action mode with its speed limits, and the safety settings. It is a frozen pydantic model
(``extra="forbid"``: a misspelt key is an error naming it), read with ``yaml.safe_load``
only. The documented example ``data/rgbd_base.yaml`` ships as package data
(:func:`example_profile_path`).
"""

from __future__ import annotations

import math
from importlib import resources
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from ..core.errors import ConfigError, format_pydantic_error


class _Section(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)


class Topics(_Section):
    """Topic names (absolute ROS names) and message kinds."""

    color: str = Field("/camera/color/image_raw", min_length=1)
    color_compressed: bool = Field(
        False, description="the colour topic is sensor_msgs/CompressedImage (jpeg / png)"
    )
    depth: str = Field("/camera/aligned_depth_to_color/image_raw", min_length=1)
    depth_compressed: bool = Field(
        False, description="the depth topic is sensor_msgs/CompressedImage (16-bit png)"
    )
    camera_info: str = Field("/camera/color/camera_info", min_length=1)
    odometry: str | None = Field("/odom", description="nav_msgs/Odometry; null: use TF")
    tf: str = Field("/tf", min_length=1)
    cmd_vel: str = Field("/cmd_vel", min_length=1)
    navigate_action: str = Field("/navigate_to_pose", min_length=1)
    estop: str | None = Field("/sapnav/estop", description="std_msgs/Bool; true halts")
    status: str | None = Field(
        "/sapnav/status", description="std_msgs/String the bridge publishes ('stop' on STOP)"
    )


class Frames(_Section):
    """Coordinate frames: the odometry frame the agent maps in, the base, the goal frame."""

    odom: str = Field("odom", min_length=1)
    base: str = Field("base_link", min_length=1)
    goal: str | None = Field(None, description="frame of Nav2 goals (default: odom)")


class Camera(_Section):
    """What the camera messages do not say: the height above the floor and the trusted range."""

    height_m: float = Field(0.88, gt=0.0, lt=3.0)
    min_depth: float = Field(0.5, ge=0.0)
    max_depth: float = Field(5.0, gt=0.0, le=100.0)

    @model_validator(mode="after")
    def _range(self) -> Camera:
        if self.max_depth <= self.min_depth:
            raise ValueError("max_depth must exceed min_depth")
        return self


class Motion(_Section):
    """How discrete actions become motion, and the hard speed limits."""

    mode: Literal["discrete", "waypoint"] = "discrete"
    discrete_control: Literal["timed", "odometry"] = Field(
        "odometry", description="timed: speed × time; odometry: until odometry shows the move"
    )
    forward_step_m: float = Field(0.25, gt=0.0, le=2.0)
    turn_angle_deg: float = Field(30.0, gt=0.0, le=180.0)
    linear_speed: float = Field(0.25, gt=0.0, description="m/s of a forward move")
    angular_speed: float = Field(0.6, gt=0.0, description="rad/s of a turn")
    max_linear_speed: float = Field(0.5, gt=0.0, le=20.0, description="never exceeded")
    max_angular_speed: float = Field(1.2, gt=0.0, le=50.0, description="never exceeded")
    control_rate_hz: float = Field(20.0, gt=0.0, le=200.0, description="cmd_vel rate")
    move_timeout_factor: float = Field(
        3.0, ge=1.0, le=20.0, description="odometry mode: give up after factor × nominal time"
    )
    position_tolerance_m: float = Field(0.02, ge=0.0)
    yaw_tolerance_deg: float = Field(3.0, ge=0.0)
    settle_s: float = Field(0.0, ge=0.0, le=5.0, description="wait after a move before a frame")
    goal_timeout_s: float = Field(30.0, gt=0.0, description="waypoint mode: one goal at most")
    waypoint_target: Literal["path", "action"] = Field(
        "path",
        description="waypoint mode: path: the planner's next waypoint (a point up to "
        "waypoint_lookahead_m along the path the agent follows, on its first straight "
        "segment); action: the pose one discrete action would reach (turns in place always)",
    )
    waypoint_lookahead_m: float = Field(
        0.75, gt=0.0, le=3.0, description="waypoint mode: how far along the path a goal lies"
    )

    @model_validator(mode="after")
    def _limits(self) -> Motion:
        if self.linear_speed > self.max_linear_speed:
            raise ValueError(
                f"linear_speed {self.linear_speed} exceeds max_linear_speed {self.max_linear_speed}"
            )
        if self.angular_speed > self.max_angular_speed:
            raise ValueError(
                f"angular_speed {self.angular_speed} exceeds max_angular_speed "
                f"{self.max_angular_speed}"
            )
        return self

    @property
    def turn_angle(self) -> float:
        """The turn of TURN_LEFT / TURN_RIGHT in radians."""
        return math.radians(self.turn_angle_deg)


class Safety(_Section):
    """The watchdog, reconnection and sync settings."""

    stale_after_s: float = Field(0.5, gt=0.0, le=10.0, description="sensor age that stops")
    frame_timeout_s: float = Field(10.0, gt=0.0, description="wait for a fresh frame at most")
    reconnect_initial_s: float = Field(0.5, gt=0.0, le=60.0)
    reconnect_max_s: float = Field(10.0, gt=0.0, le=600.0)
    sync_slop_s: float = Field(0.05, ge=0.0, le=1.0, description="colour/depth stamp mismatch")
    odom_slop_s: float = Field(0.1, ge=0.0, le=2.0, description="odometry stamp mismatch")
    max_pose_jump_m: float = Field(1.0, gt=0.0, description="sanitiser's pose jump warning")


class Bridge(_Section):
    """How to talk to rosbridge."""

    transport: Literal["roslibpy", "cbor"] = Field(
        "roslibpy",
        description="roslibpy: JSON (base64 images); cbor: binary CBOR sensor messages "
        "(rosbridge's compression 'cbor'; several times faster at 640×480)",
    )


class RobotProfile(_Section):
    """One robot: topics, frames, camera, motion and safety (see ``docs/robot.md``)."""

    name: str = Field("robot", min_length=1)
    topics: Topics = Topics()
    frames: Frames = Frames()
    camera: Camera = Camera()
    motion: Motion = Motion()
    safety: Safety = Safety()
    bridge: Bridge = Bridge()

    @property
    def goal_frame(self) -> str:
        """The frame Nav2 goals are sent in (the odometry frame unless set)."""
        return self.frames.goal or self.frames.odom

    @classmethod
    def from_dict(cls, data: Any, *, source: str = "<dict>") -> RobotProfile:
        """Validate a mapping; a ``ConfigError`` names the source and each bad field."""
        if not isinstance(data, dict):
            raise ConfigError(f"{source}: a robot profile is a mapping, got {type(data).__name__}")
        try:
            return cls.model_validate(data)
        except ValidationError as exc:
            raise ConfigError(f"{source}: {format_pydantic_error(exc)}") from None

    @classmethod
    def from_yaml(cls, path: str | Path) -> RobotProfile:
        """Read a profile file (``yaml.safe_load``); errors name the file and the field."""
        p = Path(path)
        try:
            text = p.read_text(encoding="utf-8")
        except OSError as exc:
            raise ConfigError(f"{p}: cannot read the robot profile: {exc.strerror}") from None
        try:
            data = yaml.safe_load(text)
        except yaml.YAMLError as exc:
            raise ConfigError(f"{p}: not valid YAML: {exc}") from None
        return cls.from_dict(data if data is not None else {}, source=str(p))


def example_profile_path() -> Path:
    """The shipped, documented example profile (a typical RGB-D base with Nav2)."""
    return Path(str(resources.files("sapnav_bt.robot") / "data" / "rgbd_base.yaml"))


def load_profile(path: str | Path | None) -> RobotProfile:
    """A profile file, or the shipped example when ``path`` is ``None``."""
    return RobotProfile.from_yaml(example_profile_path() if path is None else path)
