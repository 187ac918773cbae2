"""Benchmark the robot bridge's per-tick overhead: decode + sync + convert of one 640×480
RGB-D frame, from the rosbridge wire messages the loopback server publishes.

Usage: ``python benchmarks/bench_robot_bridge.py [--frames 200] [--size 640x480]``
(needs the ``ros`` extra).

1. Starts the loopback rosbridge server (``sapnav_bt.eval.rosbridge_server``) on a
   simulator episode and takes its wire messages (camera info, odometry, depth, colour: the
   JSON text rosbridge sends), for ``32FC1`` and ``16UC1`` depth.
2. Per tick, times exactly what the bridge does with them: parsing each message
   (``json.loads``, roslibpy's step; or ``cbor2.loads`` for the ``cbor`` transport, rosbridge's
   binary ``compression: cbor``), the ``RobotEnv`` message callbacks (decode with base64 +
   ``np.frombuffer``, size checks, the synchroniser) and building the sanitised
   ``Observation`` (``RobotEnv.reset`` waits for the synchronised frame and converts it) —
   fed through an in-process link so the network's latency is not counted.
3. For context, runs a few discrete actions live through roslibpy and the websocket against
   the same server (the simulator's render included) and reports the whole step time.

Prints median / p90 / mean in milliseconds. Pinned to one core.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from collections.abc import Callable
from typing import Any

import cbor2
import numpy as np

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Action, Granularity
from sapnav_bt.eval.rosbridge_server import LoopbackRosbridge, _cbor_publish
from sapnav_bt.robot.env import RobotEnv
from sapnav_bt.robot.link import cbor_tag_hook, make_link
from sapnav_bt.robot.profile import RobotProfile
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house


class InProcessLink:
    """A RosLink whose messages are fed by the benchmark (no network)."""

    def __init__(self) -> None:
        self.callbacks: dict[str, Callable[[dict[str, Any]], None]] = {}

    @property
    def connected(self) -> bool:
        return True

    def subscribe(
        self, topic: str, msg_type: str, callback: Callable[[dict[str, Any]], None]
    ) -> None:
        self.callbacks[topic] = callback

    def publish(self, topic: str, msg_type: str, msg: dict[str, Any]) -> None:
        pass

    def send_goal(self, *args: Any) -> str:
        raise NotImplementedError

    def cancel_goal(self, action: str, goal_id: str) -> None:
        pass

    def close(self) -> None:
        pass


def _stats(ms: list[float]) -> str:
    a = np.asarray(ms)
    return f"{np.median(a):.2f} / {np.percentile(a, 90):.2f} / {a.mean():.2f}"


def _profile(cfg: SapNavConfig) -> RobotProfile:
    return RobotProfile.from_dict(
        {
            "camera": {"min_depth": cfg.camera.min_depth, "max_depth": cfg.camera.max_depth},
            "motion": {
                "linear_speed": 2.5,
                "angular_speed": 10,
                "max_linear_speed": 5,
                "max_angular_speed": 20,
            },
        }
    )


def overhead(
    server: LoopbackRosbridge, profile: RobotProfile, frames: int, transport: str
) -> list[float]:
    """Per tick: parsing the wire frames (JSON, or CBOR) + the RobotEnv callbacks (decode,
    checks, sync) + the synchronised, sanitised Observation."""
    link = InProcessLink()
    env = RobotEnv(profile, link)
    episode = server.episode
    out: list[float] = []
    wire_json = list(server.frames())
    for i in range(frames + 10):
        stamp = {"sec": 2000 + i, "nanosec": 0}
        payloads: list[tuple[str, Any]] = []
        for topic, text in wire_json:  # a new stamp per tick, outside the timed region
            msg = json.loads(text)
            msg["msg"]["header"]["stamp"] = stamp
            if transport == "cbor" and topic in (profile.topics.color, profile.topics.depth):
                payloads.append((topic, _cbor_publish(topic, msg["msg"])))  # images only
            else:
                payloads.append((topic, json.dumps(msg)))
        t0 = time.perf_counter()
        for topic, payload in payloads:
            if isinstance(payload, bytes):
                msg = cbor2.loads(payload, tag_hook=cbor_tag_hook)
            else:
                msg = json.loads(payload)
            link.callbacks[topic](msg["msg"])
        obs = env.reset(episode)
        dt = (time.perf_counter() - t0) * 1000
        assert obs.rgb.shape[:2] == obs.depth.shape
        if i >= 10:  # warm-up
            out.append(dt)
    env.close()
    return out


def live_steps(
    server: LoopbackRosbridge, profile: RobotProfile, steps: int, transport: str
) -> list[float]:
    """Whole discrete steps through the link + websocket + the simulator (render included)."""
    link = make_link(server.url, transport, connect_timeout=10)
    env = RobotEnv(profile, link)
    env.reset(server.episode)
    out = []
    for i in range(steps):
        t0 = time.perf_counter()
        env.step(Action.TURN_LEFT if i % 2 else Action.TURN_RIGHT)
        out.append((time.perf_counter() - t0) * 1000)
    env.close()
    return out


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--frames", type=int, default=200)
    p.add_argument("--size", default="640x480")
    p.add_argument("--live-steps", type=int, default=20)
    args = p.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    w, h = (int(v) for v in args.size.split("x"))
    cfg = SapNavConfig.from_dict({"camera": {"width": w, "height": h}})
    ep = generate_episodes(generate_house(1), 1, seed=1, config=cfg, levels=(Granularity.SCENE,))[0]
    profile = _profile(cfg)
    print(f"bridge overhead per tick at {w}x{h}, median / p90 / mean ms ({args.frames} frames)")
    for enc in ("32FC1", "16UC1"):
        server = LoopbackRosbridge(SimEnv(cfg), ep, profile, depth_encoding=enc, heartbeat_hz=0)
        server.start()
        try:
            for transport in ("roslibpy", "cbor"):
                wire = server.frames() if transport == "roslibpy" else server.cbor_frames()
                size = sum(len(t) for _, t in wire) / 1e6
                ms = overhead(server, profile, args.frames, transport)
                kind = "JSON (roslibpy)" if transport == "roslibpy" else "CBOR"
                print(f"  depth {enc}, {kind}: {_stats(ms)}   ({size:.2f} MB per frame)")
            if enc == "32FC1" and args.live_steps:
                for transport in ("roslibpy", "cbor"):
                    live = live_steps(server, profile, args.live_steps, transport)
                    print(
                        f"  live discrete turn over the websocket, {transport} "
                        f"(simulator render included): {_stats(live)}"
                    )
        finally:
            server.stop()


if __name__ == "__main__":
    main()
