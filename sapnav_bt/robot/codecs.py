"""ROS messages ↔ numpy and core types: pure, vectorised, strict.

Decoders take a message as rosbridge delivers it (a JSON dict whose ``uint8[]`` fields are
base64 strings) or as ``rosbags`` deserialises it (an object with attributes and numpy
arrays), and return arrays or core types. Everything a decoder cannot trust raises
:class:`~sapnav_bt.core.errors.MessageError` naming the field — an unknown encoding, a size
that does not match the data, a NaN pose — and is never turned into data. Depth NaN / inf
(what real cameras emit for "no reading") is left to the run-time sanitiser
(:mod:`sapnav_bt.core.sanitize`) which makes it 0.

Encoders build rosbridge JSON dicts (base64 data) for the loopback test server, the
benchmark and bag writers. No Python loops over pixels: ``base64`` + ``np.frombuffer``.
"""

from __future__ import annotations

import base64
import binascii
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from ..core.errors import MessageError
from ..core.types import FloatArray, Intrinsics, Pose, UInt8Array

MAX_SIDE = 8192
"""Largest accepted image side (as :class:`~sapnav_bt.core.types.Intrinsics` allows)."""

COLOR_ENCODINGS = {"rgb8": 3, "bgr8": 3, "rgba8": 4, "bgra8": 4, "mono8": 1}
"""Colour encodings and their channel counts (8 bits each)."""

DEPTH_ENCODINGS = {"16UC1": 2, "mono16": 2, "32FC1": 4}
"""Depth encodings and their bytes per pixel: 16UC1 / mono16 millimetres, 32FC1 metres."""


def field(msg: Any, name: str) -> Any:
    """``msg[name]`` for a dict, ``msg.name`` for a rosbags object; ``MessageError`` if absent."""
    if isinstance(msg, Mapping):
        if name in msg:
            return msg[name]
    elif hasattr(msg, name):
        return getattr(msg, name)
    raise MessageError("missing", field=name)


def _opt(msg: Any, *names: str) -> Any:
    """The first of ``names`` the message has with a value other than ``None``."""
    for n in names:
        v = msg.get(n) if isinstance(msg, Mapping) else getattr(msg, n, None)
        if v is not None:
            return v
    return None


def _number(value: Any, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.floating, np.integer)):
        raise MessageError(f"expected a number, got {type(value).__name__}", field=name)
    v = float(value)
    if not math.isfinite(v):
        raise MessageError(f"not finite ({v})", field=name)
    return v


def _int(value: Any, name: str, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise MessageError(f"expected an integer, got {type(value).__name__}", field=name)
    v = int(value)
    if not lo <= v <= hi:
        raise MessageError(f"{v} outside [{lo}, {hi}]", field=name)
    return v


def stamp_seconds(header: Any) -> float:
    """A header's stamp in seconds (ROS 2 ``sec``/``nanosec`` or ROS 1 ``secs``/``nsecs``)."""
    stamp = field(header, "stamp")
    sec = _opt(stamp, "sec", "secs")
    nsec = _opt(stamp, "nanosec", "nsecs")
    if sec is None or nsec is None:
        raise MessageError("expected sec and nanosec", field="header.stamp")
    return _number(sec, "header.stamp.sec") + _number(nsec, "header.stamp.nanosec") * 1e-9


def message_bytes(data: Any, name: str = "data") -> bytes | memoryview:
    """The bytes of a ``uint8[]`` field: base64 text (rosbridge), bytes, a uint8 array, ints."""
    if isinstance(data, str):
        try:
            return base64.b64decode(data, validate=True)
        except (binascii.Error, ValueError) as exc:
            raise MessageError(f"not valid base64: {exc}", field=name) from None
    if isinstance(data, (bytes, bytearray)):
        return bytes(data)
    if isinstance(data, np.ndarray):
        if data.dtype != np.uint8:
            raise MessageError(f"expected uint8 data, got {data.dtype}", field=name)
        return np.ascontiguousarray(data).reshape(-1).data
    if isinstance(data, list):
        try:
            arr = np.asarray(data, dtype=np.int64)
        except (TypeError, ValueError):
            raise MessageError("expected a list of byte values", field=name) from None
        if arr.ndim != 1 or (arr.size and (arr.min() < 0 or arr.max() > 255)):
            raise MessageError("expected byte values 0..255", field=name)
        return arr.astype(np.uint8).tobytes()
    raise MessageError(f"expected base64 text or bytes, got {type(data).__name__}", field=name)


def _raw_image(msg: Any, bpp: int) -> np.ndarray[Any, np.dtype[np.uint8]]:
    """The pixel rows of an Image message as an H×(W·bpp) uint8 view (row padding dropped)."""
    h = _int(field(msg, "height"), "height", 1, MAX_SIDE)
    w = _int(field(msg, "width"), "width", 1, MAX_SIDE)
    step = _int(field(msg, "step"), "step", 1, w * bpp * 4 + 64)
    if step < w * bpp:
        raise MessageError(
            f"row length {step} bytes is less than width × bytes per pixel = {w} × {bpp}",
            field="step",
        )
    buf = message_bytes(field(msg, "data"))
    if len(buf) != step * h:
        raise MessageError(
            f"{len(buf)} bytes, expected step × height = {step} × {h} = {step * h}", field="data"
        )
    rows = np.frombuffer(buf, dtype=np.uint8).reshape(h, step)
    return rows[:, : w * bpp]


def _encoding(msg: Any) -> str:
    enc = field(msg, "encoding")
    if not isinstance(enc, str):
        raise MessageError(f"expected text, got {type(enc).__name__}", field="encoding")
    return enc


def decode_color(msg: Any) -> UInt8Array:
    """A ``sensor_msgs/Image`` colour image as uint8 H×W×3 RGB (a new, writable array)."""
    enc = _encoding(msg)
    ch = COLOR_ENCODINGS.get(enc)
    if ch is None:
        raise MessageError(
            f"unsupported colour encoding {enc!r}; expected one of {', '.join(COLOR_ENCODINGS)}",
            field="encoding",
        )
    rows = _raw_image(msg, ch)
    img = rows.reshape(rows.shape[0], -1, ch)
    if enc == "mono8":
        return np.repeat(img, 3, axis=2)
    if enc.startswith("bgr"):
        return np.ascontiguousarray(img[:, :, 2::-1])
    out = np.ascontiguousarray(img[:, :, :3])
    return out if out.flags.writeable else out.copy()  # a view of the message's bytes


def _clip_range(depth: FloatArray, min_depth: float, max_depth: float) -> FloatArray:
    """Readings outside ``[min_depth, max_depth]`` become 0, the framework's "no reading"."""
    with np.errstate(invalid="ignore"):
        out_of_range = (depth < min_depth) | (depth > max_depth)
    out_of_range &= np.isfinite(depth)  # NaN / inf stay for the sanitiser to count
    depth[out_of_range] = 0.0
    return depth


def decode_depth(msg: Any, min_depth: float = 0.0, max_depth: float = math.inf) -> FloatArray:
    """A ``sensor_msgs/Image`` depth image as float32 H×W metres.

    ``16UC1`` / ``mono16`` are millimetres (0 = no reading), ``32FC1`` metres; big-endian data
    is honoured. Finite readings outside ``[min_depth, max_depth]`` become 0; NaN / inf are
    kept for :func:`~sapnav_bt.core.sanitize.sanitize_observation`.
    """
    enc = _encoding(msg)
    bpp = DEPTH_ENCODINGS.get(enc)
    if bpp is None:
        raise MessageError(
            f"unsupported depth encoding {enc!r}; expected one of {', '.join(DEPTH_ENCODINGS)}",
            field="encoding",
        )
    big = bool(_opt(msg, "is_bigendian") or False)
    rows = _raw_image(msg, bpp)
    h = rows.shape[0]
    if bpp == 2:
        mm = np.ascontiguousarray(rows).view(">u2" if big else "<u2").reshape(h, -1)
        depth = mm.astype(np.float32) * np.float32(0.001)
    else:
        m = np.ascontiguousarray(rows).view(">f4" if big else "<f4").reshape(h, -1)
        depth = m.astype(np.float32, copy=True)
    return _clip_range(depth, min_depth, max_depth)


def _image_format(msg: Any) -> str:
    fmt = field(msg, "format")
    if not isinstance(fmt, str):
        raise MessageError(f"expected text, got {type(fmt).__name__}", field="format")
    return fmt.lower()


def decode_compressed_color(msg: Any) -> UInt8Array:
    """A ``sensor_msgs/CompressedImage`` (jpeg / png) as uint8 H×W×3 RGB."""
    import cv2

    fmt = _image_format(msg)
    buf = np.frombuffer(message_bytes(field(msg, "data")), dtype=np.uint8)
    if not any(k in fmt for k in ("jpeg", "jpg", "png")):
        raise MessageError(f"unsupported compressed format {fmt!r} (jpeg or png)", field="format")
    img = cv2.imdecode(buf, cv2.IMREAD_COLOR) if buf.size else None
    if img is None:
        raise MessageError(f"cannot decode the {fmt!r} image ({buf.size} bytes)", field="data")
    if img.shape[0] > MAX_SIDE or img.shape[1] > MAX_SIDE:
        raise MessageError(f"image {img.shape[:2]} larger than {MAX_SIDE}", field="data")
    rgb: UInt8Array = np.ascontiguousarray(img[:, :, ::-1])
    return rgb


_PNG_MAGIC = b"\x89PNG"


def decode_compressed_depth(
    msg: Any, min_depth: float = 0.0, max_depth: float = math.inf
) -> FloatArray:
    """A ``sensor_msgs/CompressedImage`` 16-bit png depth (millimetres) as float32 metres.

    Accepts a plain 16-bit png and ``compressed_depth_image_transport``'s ``16UC1;
    compressedDepth png`` (a 12-byte header before the png). Its quantised 32FC1 variant is
    not supported (republish as 16UC1).
    """
    import cv2

    fmt = _image_format(msg)
    raw = bytes(message_bytes(field(msg, "data")))
    if "32fc1" in fmt:
        raise MessageError(
            f"unsupported compressed depth format {fmt!r}: use 16UC1 png", field="format"
        )
    if "png" not in fmt:
        raise MessageError(f"unsupported compressed depth format {fmt!r} (png)", field="format")
    start = raw.find(_PNG_MAGIC, 0, 64)
    if start < 0:
        raise MessageError("no png data", field="data")
    img = cv2.imdecode(np.frombuffer(raw[start:], dtype=np.uint8), cv2.IMREAD_UNCHANGED)
    if img is None or img.ndim != 2 or img.dtype != np.uint16:
        raise MessageError("expected a single-channel 16-bit png", field="data")
    depth = img.astype(np.float32) * np.float32(0.001)
    return _clip_range(depth, min_depth, max_depth)


def intrinsics_from_camera_info(msg: Any) -> Intrinsics:
    """``sensor_msgs/CameraInfo`` as :class:`Intrinsics` (``k`` / ``K``: fx, cx, fy, cy).

    The framework's pinhole has square pixels and a centred principal point; the horizontal
    field of view comes from ``fx`` (rounded to 1e-6°, so a round trip is exact). A camera
    that breaks those assumptions badly (fx, fy 5 % apart, or a principal point 10 % of the
    image off centre) is rejected: the mapper would misplace every point.
    """
    w = _int(field(msg, "width"), "width", 1, MAX_SIDE)
    h = _int(field(msg, "height"), "height", 1, MAX_SIDE)
    k = _opt(msg, "k", "K")
    if k is None:
        raise MessageError("missing", field="k")
    kv = np.asarray(k, dtype=np.float64).ravel() if not isinstance(k, str) else np.zeros(0)
    if kv.size != 9 or not np.isfinite(kv).all():
        raise MessageError("expected 9 finite numbers", field="k")
    fx, cx, fy, cy = float(kv[0]), float(kv[2]), float(kv[4]), float(kv[5])
    if fx <= 0 or fy <= 0:
        raise MessageError(f"focal lengths must be > 0, got fx={fx}, fy={fy}", field="k")
    if abs(fx - fy) > 0.05 * fx:
        raise MessageError(f"non-square pixels (fx={fx:.1f}, fy={fy:.1f})", field="k")
    if abs(cx - (w - 1) / 2) > 0.1 * w or abs(cy - (h - 1) / 2) > 0.1 * h:
        raise MessageError(f"principal point ({cx:.1f}, {cy:.1f}) far off centre", field="k")
    hfov = round(math.degrees(2.0 * math.atan(w / (2.0 * fx))), 6)
    if not 1.0 < hfov < 179.0:
        raise MessageError(f"horizontal field of view {hfov:.1f}° out of range", field="k")
    return Intrinsics(width=w, height=h, hfov_deg=hfov)


def yaw_from_quaternion(x: float, y: float, z: float, w: float) -> float:
    """The yaw (rotation about +z) of a quaternion; ``MessageError`` for a zero / NaN one."""
    n = math.sqrt(x * x + y * y + z * z + w * w)
    if not math.isfinite(n) or n < 1e-6:
        raise MessageError(f"not a rotation (norm {n})", field="orientation")
    x, y, z, w = x / n, y / n, z / n, w / n
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def quaternion_from_yaw(yaw: float) -> dict[str, float]:
    """A rotation about +z as a ``geometry_msgs/Quaternion`` dict."""
    return {"x": 0.0, "y": 0.0, "z": math.sin(yaw / 2.0), "w": math.cos(yaw / 2.0)}


def _pose2d(position: Any, orientation: Any, where: str) -> Pose:
    px = _number(field(position, "x"), f"{where}.position.x")
    py = _number(field(position, "y"), f"{where}.position.y")
    q = [_number(field(orientation, c), f"{where}.orientation.{c}") for c in "xyzw"]
    return Pose(x=px, y=py, yaw=yaw_from_quaternion(*q))


def pose_from_odometry(msg: Any) -> Pose:
    """``nav_msgs/Odometry`` (``pose.pose``) as a planar :class:`Pose` in its frame."""
    pose = field(field(msg, "pose"), "pose")
    return _pose2d(field(pose, "position"), field(pose, "orientation"), "pose.pose")


def pose_from_transform(transform: Any) -> Pose:
    """A ``geometry_msgs/Transform`` (translation, rotation) as a planar :class:`Pose`."""
    return _pose2d(field(transform, "translation"), field(transform, "rotation"), "transform")


def find_transform(msg: Any, parent: str, child: str) -> tuple[float, Pose] | None:
    """The ``parent → child`` edge of a ``tf2_msgs/TFMessage`` as ``(stamp, pose)``, if there.

    Only a direct edge is read (the usual ``odom → base_link`` of a base driver); frame names
    compare without a leading ``/``.
    """
    transforms = field(msg, "transforms")
    if not isinstance(transforms, Sequence) or isinstance(transforms, str):
        raise MessageError("expected a list", field="transforms")
    p, c = parent.lstrip("/"), child.lstrip("/")
    for t in transforms:
        header = field(t, "header")
        frame = field(header, "frame_id")
        child_id = field(t, "child_frame_id")
        if str(frame).lstrip("/") == p and str(child_id).lstrip("/") == c:
            return stamp_seconds(header), pose_from_transform(field(t, "transform"))
    return None


# -- encoders (rosbridge JSON) ---------------------------------------------------------------
def header(stamp: float, frame_id: str) -> dict[str, Any]:
    """A ``std_msgs/Header`` dict (ROS 2 stamp)."""
    sec = math.floor(stamp)
    nsec = round((stamp - sec) * 1e9)
    if nsec >= 1_000_000_000:
        sec, nsec = sec + 1, nsec - 1_000_000_000
    return {"stamp": {"sec": int(sec), "nanosec": int(nsec)}, "frame_id": frame_id}


def _b64(arr: np.ndarray[Any, Any]) -> str:
    return base64.b64encode(np.ascontiguousarray(arr).tobytes()).decode("ascii")


def encode_color(rgb: UInt8Array, stamp: float, frame_id: str = "camera") -> dict[str, Any]:
    """An RGB image as a ``sensor_msgs/Image`` dict (``rgb8``)."""
    h, w = int(rgb.shape[0]), int(rgb.shape[1])
    return {
        "header": header(stamp, frame_id),
        "height": h,
        "width": w,
        "encoding": "rgb8",
        "is_bigendian": 0,
        "step": w * 3,
        "data": _b64(rgb),
    }


def encode_depth(
    depth: FloatArray, stamp: float, frame_id: str = "camera", encoding: str = "32FC1"
) -> dict[str, Any]:
    """A metric depth image as a ``sensor_msgs/Image`` dict (``32FC1`` m or ``16UC1`` mm)."""
    h, w = int(depth.shape[0]), int(depth.shape[1])
    if encoding == "32FC1":
        data, bpp = np.asarray(depth, dtype="<f4"), 4
    elif encoding == "16UC1":
        mm = np.clip(np.nan_to_num(depth, nan=0.0, posinf=0.0, neginf=0.0) * 1000.0, 0, 65535)
        data, bpp = np.rint(mm).astype("<u2"), 2
    else:
        raise ValueError(f"encoding must be 32FC1 or 16UC1, got {encoding!r}")
    return {
        "header": header(stamp, frame_id),
        "height": h,
        "width": w,
        "encoding": encoding,
        "is_bigendian": 0,
        "step": w * bpp,
        "data": _b64(data),
    }


def encode_camera_info(
    intrinsics: Intrinsics, stamp: float, frame_id: str = "camera"
) -> dict[str, Any]:
    """:class:`Intrinsics` as a ``sensor_msgs/CameraInfo`` dict (no distortion)."""
    i = intrinsics
    return {
        "header": header(stamp, frame_id),
        "height": i.height,
        "width": i.width,
        "distortion_model": "plumb_bob",
        "d": [0.0] * 5,
        "k": [i.fx, 0.0, i.cx, 0.0, i.fy, i.cy, 0.0, 0.0, 1.0],
        "r": [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0],
        "p": [i.fx, 0.0, i.cx, 0.0, 0.0, i.fy, i.cy, 0.0, 0.0, 0.0, 1.0, 0.0],
        "binning_x": 0,
        "binning_y": 0,
        "roi": {"x_offset": 0, "y_offset": 0, "height": 0, "width": 0, "do_rectify": False},
    }


def pose_dict(pose: Pose) -> dict[str, Any]:
    """A planar pose as a ``geometry_msgs/Pose`` dict."""
    return {
        "position": {"x": pose.x, "y": pose.y, "z": 0.0},
        "orientation": quaternion_from_yaw(pose.yaw),
    }


def encode_odometry(
    pose: Pose, stamp: float, odom_frame: str = "odom", base_frame: str = "base_link"
) -> dict[str, Any]:
    """A planar pose as a ``nav_msgs/Odometry`` dict (zero twist, zero covariance)."""
    zero3 = {"x": 0.0, "y": 0.0, "z": 0.0}
    return {
        "header": header(stamp, odom_frame),
        "child_frame_id": base_frame,
        "pose": {"pose": pose_dict(pose), "covariance": [0.0] * 36},
        "twist": {"twist": {"linear": zero3, "angular": zero3}, "covariance": [0.0] * 36},
    }


def encode_tf(
    pose: Pose, stamp: float, parent: str = "odom", child: str = "base_link"
) -> dict[str, Any]:
    """A planar pose as a one-edge ``tf2_msgs/TFMessage`` dict."""
    q = quaternion_from_yaw(pose.yaw)
    return {
        "transforms": [
            {
                "header": header(stamp, parent),
                "child_frame_id": child,
                "transform": {"translation": {"x": pose.x, "y": pose.y, "z": 0.0}, "rotation": q},
            }
        ]
    }


def encode_twist(linear_x: float, angular_z: float) -> dict[str, Any]:
    """A planar velocity command as a ``geometry_msgs/Twist`` dict."""
    return {
        "linear": {"x": float(linear_x), "y": 0.0, "z": 0.0},
        "angular": {"x": 0.0, "y": 0.0, "z": float(angular_z)},
    }


def decode_twist(msg: Any) -> tuple[float, float]:
    """``geometry_msgs/Twist`` as ``(linear.x, angular.z)``; ``MessageError`` when not finite."""
    return (
        _number(field(field(msg, "linear"), "x"), "linear.x"),
        _number(field(field(msg, "angular"), "z"), "angular.z"),
    )


def encode_navigate_goal(pose: Pose, stamp: float, frame_id: str) -> dict[str, Any]:
    """A ``nav2_msgs/action/NavigateToPose`` goal dict (the default behaviour tree)."""
    return {
        "pose": {"header": header(stamp, frame_id), "pose": pose_dict(pose)},
        "behavior_tree": "",
    }


def decode_navigate_goal(goal: Any) -> Pose:
    """A NavigateToPose goal's target as a planar :class:`Pose` in its frame."""
    pose = field(field(goal, "pose"), "pose")
    return _pose2d(field(pose, "position"), field(pose, "orientation"), "pose.pose")
