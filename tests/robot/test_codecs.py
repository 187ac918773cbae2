"""The ROS message codecs: exact round trips, every encoding, and hostile input rejected with
a MessageError naming the field (never an array of garbage, never another exception)."""

from __future__ import annotations

import base64
import math
from typing import Any

import cv2
import numpy as np
import pytest

from sapnav_bt.core.errors import MessageError
from sapnav_bt.core.types import Intrinsics, Pose
from sapnav_bt.robot import codecs

RNG = np.random.default_rng(7)
RGB = RNG.integers(0, 256, size=(6, 8, 3), dtype=np.uint8)
DEPTH = RNG.uniform(0.6, 4.5, size=(6, 8)).astype(np.float32)


def _image(arr: np.ndarray[Any, Any], encoding: str, *, pad: int = 0, big: bool = False) -> dict:
    h, w = arr.shape[:2]
    row = arr.reshape(h, -1).view(np.uint8) if arr.dtype != np.uint8 else arr.reshape(h, -1)
    if big:
        row = arr.astype(arr.dtype.newbyteorder(">")).reshape(h, -1).view(np.uint8)
    rows = np.concatenate([row, np.zeros((h, pad), np.uint8)], axis=1)
    return {
        "header": codecs.header(12.5, "cam"),
        "height": h,
        "width": w,
        "encoding": encoding,
        "is_bigendian": int(big),
        "step": rows.shape[1],
        "data": base64.b64encode(rows.tobytes()).decode(),
    }


def test_colour_round_trip_is_exact() -> None:
    out = codecs.decode_color(codecs.encode_color(RGB, 3.0))
    assert out.dtype == np.uint8 and np.array_equal(out, RGB)


@pytest.mark.parametrize("encoding", ["rgb8", "bgr8", "rgba8", "bgra8", "mono8"])
def test_every_colour_encoding_decodes_to_rgb(encoding: str) -> None:
    src = {
        "rgb8": RGB,
        "bgr8": RGB[:, :, ::-1],
        "rgba8": np.dstack([RGB, np.full(RGB.shape[:2], 9, np.uint8)]),
        "bgra8": np.dstack([RGB[:, :, ::-1], np.full(RGB.shape[:2], 9, np.uint8)]),
        "mono8": RGB[:, :, 0],
    }[encoding]
    out = codecs.decode_color(_image(np.ascontiguousarray(src), encoding, pad=4))
    want = np.repeat(RGB[:, :, :1], 3, axis=2) if encoding == "mono8" else RGB
    assert out.shape == (6, 8, 3) and np.array_equal(out, want)


def test_depth_32fc1_and_16uc1_and_big_endian() -> None:
    assert np.array_equal(codecs.decode_depth(codecs.encode_depth(DEPTH, 1.0)), DEPTH)
    mm = codecs.decode_depth(codecs.encode_depth(DEPTH, 1.0, encoding="16UC1"))
    assert np.allclose(mm, DEPTH, atol=0.0006)
    big = codecs.decode_depth(_image(DEPTH, "32FC1", big=True))
    assert np.array_equal(big, DEPTH)
    big16 = codecs.decode_depth(_image((DEPTH * 1000).astype(np.uint16), "16UC1", big=True))
    assert np.allclose(big16, DEPTH, atol=0.0011)


def test_depth_outside_the_trusted_range_is_no_reading_and_nan_is_left_to_the_sanitiser() -> None:
    d = DEPTH.copy()
    d[0, 0], d[0, 1], d[0, 2] = 0.1, 50.0, np.nan
    out = codecs.decode_depth(codecs.encode_depth(d, 1.0), 0.5, 5.0)
    assert out[0, 0] == 0.0 and out[0, 1] == 0.0 and np.isnan(out[0, 2])
    assert np.array_equal(out[1:], DEPTH[1:])


def test_compressed_colour_and_depth() -> None:
    _, png = cv2.imencode(".png", RGB[:, :, ::-1])
    msg = {
        "header": codecs.header(1.0, "c"),
        "format": "rgb8; png compressed bgr8",
        "data": base64.b64encode(png.tobytes()).decode(),
    }
    assert np.array_equal(codecs.decode_compressed_color(msg), RGB)
    mm = (DEPTH * 1000).astype(np.uint16)
    _, dpng = cv2.imencode(".png", mm)
    raw = b"\x00" * 12 + dpng.tobytes()  # compressed_depth_image_transport's header
    dmsg = {
        "header": codecs.header(1.0, "c"),
        "format": "16UC1; compressedDepth png",
        "data": base64.b64encode(raw).decode(),
    }
    assert np.allclose(codecs.decode_compressed_depth(dmsg), mm * 0.001)
    with pytest.raises(MessageError, match="format: unsupported compressed depth format"):
        codecs.decode_compressed_depth({**dmsg, "format": "32FC1; compressedDepth png"})
    with pytest.raises(MessageError, match="data: cannot decode"):
        codecs.decode_compressed_color({**msg, "data": base64.b64encode(b"garbage").decode()})


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"encoding": "yuv422"}, "encoding"),
        ({"encoding": 5}, "encoding"),
        ({"height": 7}, "data"),
        ({"width": 9}, "step"),
        ({"width": -1}, "width"),
        ({"height": 0}, "height"),
        ({"width": 10**6}, "width"),
        ({"width": 8.0}, "width"),
        ({"step": True}, "step"),
        ({"data": "@@@not base64"}, "data"),
        ({"data": 12}, "data"),
        ({"data": [1, 2, 300]}, "data"),
        ({"header": {"stamp": {"sec": "x", "nanosec": 0}}}, "header.stamp.sec"),
        ({"header": {"frame_id": "c"}}, "stamp"),
    ],
)
def test_hostile_images_are_rejected_naming_the_field(change: dict, field: str) -> None:
    msg = {**codecs.encode_color(RGB, 2.0), **change}
    with pytest.raises(MessageError) as err:
        codecs.stamp_seconds(codecs.field(msg, "header"))
        codecs.decode_color(msg)
    assert err.value.field == field


def test_hostile_depth_is_rejected() -> None:
    msg = codecs.encode_depth(DEPTH, 1.0)
    with pytest.raises(MessageError, match="unsupported depth encoding 'rgb8'"):
        codecs.decode_depth({**msg, "encoding": "rgb8"})
    with pytest.raises(MessageError, match="bytes, expected"):
        codecs.decode_depth({**msg, "data": msg["data"][:-8]})
    with pytest.raises(MessageError, match="missing"):
        codecs.decode_depth({k: v for k, v in msg.items() if k != "data"})


def test_camera_info_round_trip_and_hostile() -> None:
    intr = Intrinsics(width=160, height=120, hfov_deg=79.0)
    info = codecs.encode_camera_info(intr, 1.0)
    assert codecs.intrinsics_from_camera_info(info) == intr  # exact, fov rounded to 1e-6°
    assert codecs.intrinsics_from_camera_info({**info, "K": info["k"], "k": None}) == intr
    k = list(info["k"])
    for bad, match in [
        ({"k": [1.0] * 8}, "9 finite"),
        ({"k": [math.nan, *k[1:]]}, "9 finite"),
        ({"k": [-1.0, *k[1:]]}, "> 0"),
        ({"k": [k[0], 0, k[2], 0, k[4] * 1.5, *k[5:]]}, "non-square"),
        ({"k": [k[0], 0, 5.0, *k[3:]]}, "far off centre"),
        ({"width": 0}, "width"),
    ]:
        with pytest.raises(MessageError, match=match):
            codecs.intrinsics_from_camera_info({**info, **bad})


def test_odometry_tf_and_twist() -> None:
    pose = Pose(x=1.5, y=-2.25, yaw=2.8)
    back = codecs.pose_from_odometry(codecs.encode_odometry(pose, 4.0))
    assert (back.x, back.y) == (1.5, -2.25) and back.yaw == pytest.approx(2.8, abs=1e-12)
    tf = codecs.encode_tf(pose, 4.0, "odom", "base_link")
    found = codecs.find_transform(tf, "/odom", "base_link")
    assert found is not None and found[0] == 4.0 and found[1].x == 1.5
    assert codecs.find_transform(tf, "map", "base_link") is None
    assert codecs.decode_twist(codecs.encode_twist(0.3, -0.5)) == (0.3, -0.5)


@pytest.mark.parametrize(
    "bad",
    [
        {"position": {"x": math.nan, "y": 0.0, "z": 0.0}},
        {"position": {"x": math.inf, "y": 0.0, "z": 0.0}},
        {"position": {"x": "1", "y": 0.0, "z": 0.0}},
        {"orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 0.0}},
        {"orientation": {"x": 0.0, "y": 0.0, "z": math.nan, "w": 1.0}},
    ],
)
def test_hostile_poses_are_rejected(bad: dict) -> None:
    msg = codecs.encode_odometry(Pose(x=0.0, y=0.0), 1.0)
    msg["pose"]["pose"].update(bad)
    with pytest.raises(MessageError):
        codecs.pose_from_odometry(msg)
    with pytest.raises(MessageError, match=r"linear\.x"):
        codecs.decode_twist({"linear": {"x": math.nan}, "angular": {"z": 0.0}})
    with pytest.raises(MessageError, match="transforms"):
        codecs.find_transform({"transforms": "odom"}, "odom", "base")


def test_stamps_ros1_and_ros2_and_header_round_trip() -> None:
    assert codecs.stamp_seconds({"stamp": {"secs": 3, "nsecs": 500_000_000}}) == 3.5
    for t in (0.0, 1.999999999, 1234.5678):
        assert codecs.stamp_seconds(codecs.header(t, "x")) == pytest.approx(t, abs=1e-9)
    assert codecs.message_bytes(np.array([1, 2], np.uint8)).tobytes() == b"\x01\x02"
    with pytest.raises(MessageError, match="uint8"):
        codecs.message_bytes(np.array([1.0]))
