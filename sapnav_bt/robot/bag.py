"""ROS 2 bags (sqlite3 or MCAP, via ``rosbags``): reading frames, writing them, open-loop replay.

:func:`read_frames` reads a bag with a robot profile's topics (colour, depth, camera info,
odometry or TF), decodes each message with the same codecs as the live bridge and
synchronises them with the same :class:`~sapnav_bt.robot.sync.FrameSynchronizer`, yielding
one :class:`~sapnav_bt.robot.sync.Frame` per colour image that has a matching depth image
and pose. :func:`replay` runs an agent open loop over those frames (its actions are
recorded, never executed): what it would have decided. :class:`BagWriter` writes frames as
the bridge would receive them (tests write a simulator episode and replay it).

``rosbags`` is the ``ros`` extra; it is imported when a bag is opened.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from types import TracebackType
from typing import Any, Literal

from ..core.env import Agent
from ..core.errors import FileFormatError, MessageError, ObservationError, RobotError
from ..core.sanitize import sanitize_observation
from ..core.types import Action, Episode, FloatArray, Intrinsics, Observation, Pose, UInt8Array
from . import codecs
from .env import CAMERA_INFO, COMPRESSED, IMAGE, ODOMETRY, TF
from .profile import RobotProfile
from .sync import Frame, FrameSynchronizer

log = logging.getLogger(__name__)

NOT_INSTALLED = "reading and writing ROS 2 bags needs rosbags: pip install 'sapnav-bt[ros]'"


def _rosbags() -> tuple[Any, Any, Any]:
    try:
        from rosbags.highlevel import AnyReader
        from rosbags.rosbag2 import StoragePlugin, Writer
    except ImportError:
        raise RobotError(NOT_INSTALLED) from None
    return AnyReader, Writer, StoragePlugin


def _typestore() -> Any:
    from rosbags.typesys import Stores, get_typestore

    return get_typestore(Stores.ROS2_HUMBLE)


@dataclass(frozen=True, slots=True)
class BagFrames:
    """What :func:`read_frames` found: the intrinsics and the frames."""

    intrinsics: Intrinsics
    frames: list[Frame]


def read_frames(path: str | Path, profile: RobotProfile) -> BagFrames:
    """Every synchronised frame of a bag, in stamp order, with the camera's intrinsics.

    Malformed messages are skipped with a WARNING (counted per topic, like the live bridge);
    a bag without a valid camera_info, or without any complete frame, raises
    :class:`~sapnav_bt.core.errors.FileFormatError` naming the topics it looked for.
    """
    any_reader, _, _ = _rosbags()
    p = Path(path)
    if not p.exists():
        raise FileFormatError("no such bag (a rosbag2 folder or .mcap / .db3 file)", path=str(p))
    t, c = profile.topics, profile.camera
    pose_topic = t.odometry or t.tf
    wanted = {t.color, t.depth, t.camera_info, pose_topic}
    sync = FrameSynchronizer(profile.safety.sync_slop_s, profile.safety.odom_slop_s, 64)
    intrinsics: Intrinsics | None = None
    frames: list[Frame] = []
    rejected: dict[str, int] = {}
    last = -math.inf

    def emit(final: bool) -> None:
        nonlocal last
        frame = sync.latest(newer_than=last)
        if frame is None:
            return
        newest = sync.latest_pose()
        if final or (newest is not None and newest[0] >= frame.stamp):
            frames.append(frame)
            last = frame.stamp

    try:
        reader_cm = any_reader([p], default_typestore=_typestore())
        reader = reader_cm.__enter__()
    except Exception as exc:
        raise FileFormatError(f"not a readable ROS 2 bag: {exc}", path=str(p)) from None
    try:
        conns = [x for x in reader.connections if x.topic in wanted]
        for conn, stamp_ns, raw in reader.messages(connections=conns):
            topic = conn.topic
            try:
                msg = reader.deserialize(raw, conn.msgtype)
                received = stamp_ns * 1e-9
                if topic == t.camera_info:
                    intrinsics = intrinsics or codecs.intrinsics_from_camera_info(msg)
                    continue
                if topic == pose_topic:
                    if t.odometry is not None:
                        stamp = codecs.stamp_seconds(codecs.field(msg, "header"))
                        sync.add_pose(stamp, codecs.pose_from_odometry(msg), received)
                    else:
                        found = codecs.find_transform(msg, profile.frames.odom, profile.frames.base)
                        if found is not None:
                            sync.add_pose(found[0], found[1], received)
                elif topic == t.color:
                    stamp = codecs.stamp_seconds(codecs.field(msg, "header"))
                    rgb = (
                        codecs.decode_compressed_color(msg)
                        if t.color_compressed
                        else codecs.decode_color(msg)
                    )
                    sync.add_color(stamp, rgb, received)
                elif topic == t.depth:
                    stamp = codecs.stamp_seconds(codecs.field(msg, "header"))
                    depth = (
                        codecs.decode_compressed_depth(msg, c.min_depth, c.max_depth)
                        if t.depth_compressed
                        else codecs.decode_depth(msg, c.min_depth, c.max_depth)
                    )
                    sync.add_depth(stamp, depth, received)
                emit(final=False)
            except MessageError as exc:
                rejected[topic] = rejected.get(topic, 0) + 1
                if rejected[topic] == 1:
                    log.warning("bag %s: rejected a message on %s: %s", p, topic, exc)
        emit(final=True)
    finally:
        reader_cm.__exit__(None, None, None)
    for topic, n in rejected.items():
        if n > 1:
            log.warning("bag %s: %d messages rejected on %s in all", p, n, topic)
    if intrinsics is None:
        raise FileFormatError(f"no valid sensor_msgs/CameraInfo on {t.camera_info}", path=str(p))
    if not frames:
        raise FileFormatError(
            f"no synchronised frame (colour {t.color}, depth {t.depth}, pose {pose_topic})",
            path=str(p),
        )
    return BagFrames(intrinsics, frames)


def frame_observations(
    frames: list[Frame],
    intrinsics: Intrinsics,
    *,
    privileged: Callable[[float], Any] | None = None,
    max_jump_m: float = 1.0,
) -> Iterator[tuple[Frame, Observation]]:
    """The frames with their sanitised observations (step = index); bad frames are skipped
    with a WARNING."""
    prev: Pose | None = None
    step = 0
    for frame in frames:
        try:
            rgb, depth, _ = sanitize_observation(
                frame.rgb, frame.depth, frame.pose, prev, max_jump_m
            )
            if depth.shape != (intrinsics.height, intrinsics.width):
                raise ObservationError(
                    f"image size {depth.shape} differs from camera_info's "
                    f"{(intrinsics.height, intrinsics.width)}",
                    field="depth",
                )
        except ObservationError as exc:
            log.warning("frame at %.3f s skipped: %s", frame.stamp, exc)
            continue
        priv = privileged(frame.stamp) if privileged is not None else None
        yield frame, Observation(rgb=rgb, depth=depth, pose=frame.pose, step=step, privileged=priv)
        prev = frame.pose
        step += 1


@dataclass(frozen=True, slots=True)
class ReplayStep:
    """One decision of an open-loop replay."""

    step: int
    stamp: float
    pose: Pose
    action: Action


def replay(
    frames: list[Frame],
    intrinsics: Intrinsics,
    agent: Agent,
    episode: Episode,
    *,
    privileged: Callable[[float], Any] | None = None,
    on_step: Callable[[int, Observation, Action, Agent], None] | None = None,
    stop_at_stop: bool = True,
    max_jump_m: float = 1.0,
) -> list[ReplayStep]:
    """Run ``agent`` open loop over recorded frames: one decision per frame.

    The agent starts at the first frame; each frame's decision is recorded (and passed to
    ``on_step``, where a recorder logs it) but never executed, so from the first decision
    that differs from what the robot did, the agent sees views its own actions would not
    have produced. ``stop_at_stop``: end at the agent's first STOP.
    """
    out: list[ReplayStep] = []
    started = False
    pairs = frame_observations(frames, intrinsics, privileged=privileged, max_jump_m=max_jump_m)
    for frame, obs in pairs:
        if not started:
            agent.start(episode, obs)
            started = True
        action = agent.act(obs)
        if on_step is not None:
            on_step(obs.step, obs, action, agent)
        out.append(ReplayStep(obs.step, frame.stamp, obs.pose, action))
        if stop_at_stop and action == Action.STOP:
            break
    return out


# -- writing ---------------------------------------------------------------------------------
_NDARRAY = re.compile(r"np\.dtype\[np\.(\w+)\]")


def _typed(store: Any, msgtype: str, value: Any) -> Any:
    """A rosbridge-style dict as a ``rosbags`` message object of ``msgtype`` (recursively)."""
    import numpy as np

    cls = store.types[msgtype]
    kwargs: dict[str, Any] = {}
    for f in dataclasses.fields(cls):
        if f.name.startswith("__"):
            continue  # __msgtype__ and other class-level markers
        v = value[f.name]
        ann = str(f.type)
        m = _NDARRAY.search(ann)
        if m is not None:
            if m.group(1) == "uint8" and isinstance(v, str):
                kwargs[f.name] = np.frombuffer(codecs.message_bytes(v), dtype=np.uint8).copy()
            else:
                kwargs[f.name] = np.asarray(v, dtype=getattr(np, m.group(1)))
        elif ann.strip("'\"").startswith("list["):
            inner = ann.strip("'\"")[5:-1].strip("'\"").replace("__", "/")
            kwargs[f.name] = [_typed(store, inner, x) for x in v]
        elif "__msg__" in ann:
            kwargs[f.name] = _typed(store, ann.strip("'\"").replace("__", "/"), v)
        else:
            kwargs[f.name] = v
    return cls(**kwargs)


class BagWriter:
    """Write RGB-D + pose frames to a new ROS 2 bag, on a profile's topics.

    ``storage``: ``"sqlite3"`` (a ``.db3`` in a rosbag2 folder) or ``"mcap"``. Depth is
    ``32FC1`` metres (exact) or ``16UC1`` millimetres. Use as a context manager.
    """

    def __init__(
        self,
        path: str | Path,
        profile: RobotProfile,
        *,
        storage: Literal["sqlite3", "mcap"] = "sqlite3",
        depth_encoding: str = "32FC1",
    ) -> None:
        _, writer_cls, plugin = _rosbags()
        self.profile = profile
        self.depth_encoding = depth_encoding
        self._store = _typestore()
        kind = plugin.MCAP if storage == "mcap" else plugin.SQLITE3
        self._writer = writer_cls(Path(path), version=8, storage_plugin=kind)
        self._writer.open()
        t = profile.topics
        pose_topic, pose_type = (t.odometry, ODOMETRY) if t.odometry else (t.tf, TF)
        self._conns = {
            name: self._writer.add_connection(topic, msgtype, typestore=self._store)
            for name, topic, msgtype in (
                ("info", t.camera_info, CAMERA_INFO),
                ("pose", pose_topic, pose_type),
                ("depth", t.depth, IMAGE),
                ("color", t.color, IMAGE),
            )
        }
        if t.color_compressed or t.depth_compressed:
            log.warning("BagWriter writes raw images (%s), not %s", IMAGE, COMPRESSED)

    def _write(self, name: str, msgtype: str, msg: dict[str, Any], stamp: float) -> None:
        typed = _typed(self._store, msgtype, msg)
        data = self._store.serialize_cdr(typed, msgtype)
        self._writer.write(self._conns[name], round(stamp * 1e9), data)

    def write_frame(
        self,
        stamp: float,
        rgb: UInt8Array,
        depth: FloatArray,
        pose: Pose,
        intrinsics: Intrinsics,
    ) -> float:
        """Write one frame (camera info, pose, depth, colour) at ``stamp``; returns the stamp
        exactly as a reader decodes it."""
        f = self.profile.frames
        hdr = codecs.header(stamp, f.odom)
        exact = codecs.stamp_seconds(hdr)
        cam = "camera_color_optical_frame"
        self._write("info", CAMERA_INFO, codecs.encode_camera_info(intrinsics, exact, cam), exact)
        if self.profile.topics.odometry:
            self._write(
                "pose", ODOMETRY, codecs.encode_odometry(pose, exact, f.odom, f.base), exact
            )
        else:
            self._write("pose", TF, codecs.encode_tf(pose, exact, f.odom, f.base), exact)
        self._write(
            "depth", IMAGE, codecs.encode_depth(depth, exact, cam, self.depth_encoding), exact
        )
        self._write("color", IMAGE, codecs.encode_color(rgb, exact, cam), exact)
        return exact

    def close(self) -> None:
        """Finish the bag (writes its metadata)."""
        self._writer.close()

    def __enter__(self) -> BagWriter:
        return self

    def __exit__(
        self,
        exc_type: type[BaseException] | None,
        exc: BaseException | None,
        tb: TracebackType | None,
    ) -> None:
        self.close()
