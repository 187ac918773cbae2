"""A loopback rosbridge server around the embedded simulator: the test robot.

``LoopbackRosbridge`` speaks the subset of the rosbridge v2 JSON protocol the robot bridge
uses (``advertise`` / ``unadvertise`` / ``publish`` / ``subscribe`` / ``unsubscribe``,
``call_service`` answered as unsupported, ``send_action_goal`` / ``cancel_action_goal``
answered with ``action_feedback`` / ``action_result``) over a websocket, and wraps a
:class:`~sapnav_bt.sim.env.SimEnv` episode:

* it publishes the simulator's colour (``rgb8``), depth (``32FC1`` metres, exact; or
  ``16UC1`` millimetres), camera info and odometry (``nav_msgs/Odometry``, or TF when the
  profile has no odometry topic) on the profile's topics, all with one stamp per frame;
* ``cmd_vel``: a *motion segment* is a run of non-zero twists ended by a zero twist; its
  first twist applies one discrete action (forward for ``linear.x > 0``, else a turn by the
  sign of ``angular.z``) and publishes the new frame at once (lock-step), the zero twist
  republishes it; so a discrete-mode episode over the bridge sees exactly the frames of the
  direct run;
* ``NavigateToPose`` goals are reached with the simulator's discrete actions (turn to face
  the goal, step forward, turn to its heading; a blocked step aborts), with feedback after
  every action and cancel honoured between actions;
* ``"stop"`` on the status topic calls STOP in the simulator (how a robot run ends the
  simulated episode, so its success can be measured); ``"end"`` (the robot side's budget
  ran out) ends serving without a STOP.

Between actions it republishes the current frame at ``heartbeat_hz`` (same stamp), as a
robot's sensors keep streaming. Fault injection for tests: :meth:`pause_sensors`,
:meth:`drop_connections`, :meth:`publish_raw`. :meth:`privileged` gives the ground truth of
a published frame by its stamp, so simulated perception can run on the robot side of the
bridge in tests; nothing is sent over the wire for it. ``sapnav sim serve --rosbridge PORT``
runs it for users.

It needs the ``websockets`` package (the ``ros`` extra). It lives in ``eval`` because it
wraps the simulator and uses the robot codecs; the simulator itself stays ROS-free.
"""

from __future__ import annotations

import json
import logging
import math
import threading
import time
from collections import OrderedDict
from collections.abc import Iterator
from typing import Any

from ..core.errors import MessageError, SapNavError
from ..core.types import Action, Episode, Observation, Pose, wrap_angle
from ..robot import codecs
from ..robot.profile import RobotProfile
from ..sim.env import SimEnv, SimPrivileged

log = logging.getLogger(__name__)


class LoopbackRosbridge:
    """The embedded simulator behind a rosbridge-protocol websocket (module docstring)."""

    def __init__(
        self,
        env: SimEnv,
        episode: Episode,
        profile: RobotProfile | None = None,
        *,
        host: str = "127.0.0.1",
        port: int = 0,
        heartbeat_hz: float = 5.0,
        depth_encoding: str = "32FC1",
        max_goal_actions: int = 40,
    ) -> None:
        if depth_encoding not in ("32FC1", "16UC1"):
            raise ValueError(f"depth_encoding must be 32FC1 or 16UC1, got {depth_encoding!r}")
        self.env = env
        self.episode = episode
        self.profile = profile or RobotProfile()
        self.host = host
        self._port = port
        self.heartbeat_hz = heartbeat_hz
        self.depth_encoding = depth_encoding
        self.max_goal_actions = max_goal_actions
        self._lock = threading.RLock()
        self._subs: dict[str, list[tuple[Any, str]]] = {}  # topic → (connection, compression)
        self._conns: dict[Any, threading.Lock] = {}
        self._frame: list[tuple[str, str, bytes | None]] = []  # (topic, JSON, CBOR)
        self._stamp = 0.0
        self._clock = time.time()
        self._priv: OrderedDict[float, SimPrivileged] = OrderedDict()
        self._segment = False
        self._last_obs: Observation | None = None
        self._paused = False
        self._cancelled: set[str] = set()
        self.actions: list[Action] = []
        """Actions applied to the simulator, in order."""
        self.twists: list[tuple[float, float, float]] = []
        """``(time.monotonic(), linear.x, angular.z)`` of every ``cmd_vel`` received."""
        self.goals: list[tuple[str, Pose, int]] = []
        """``(goal id, target, final status)`` of every NavigateToPose goal."""
        self.goal_starts: list[Pose] = []
        """Where the robot stood (odometry frame) when each goal of :attr:`goals` began."""
        self.finished = threading.Event()
        """Set when the episode ends (STOP or the step budget)."""
        self._server: Any = None
        self._threads: list[threading.Thread] = []
        self._stop = threading.Event()

    # -- lifecycle ----------------------------------------------------------------------------
    def start(self) -> LoopbackRosbridge:
        """Reset the episode, publish its first frame and start serving (background threads)."""
        try:
            from websockets.sync.server import serve
        except ImportError:
            raise SapNavError(
                "the loopback rosbridge server needs websockets: pip install 'sapnav-bt[ros]'"
            ) from None
        with self._lock:
            obs = self.env.reset(self.episode)
            self._render(obs)
        self._server = serve(self._handle, self.host, self._port, compression=None, max_size=None)
        for target, name in ((self._server.serve_forever, "serve"), (self._heartbeat, "beat")):
            t = threading.Thread(target=target, name=f"loopback-rosbridge-{name}", daemon=True)
            t.start()
            self._threads.append(t)
        log.info("loopback rosbridge serving %s at %s", self.episode.episode_id, self.url)
        return self

    @property
    def port(self) -> int:
        """The bound port (an ephemeral one when constructed with ``port=0``)."""
        if self._server is None:
            return self._port
        return int(self._server.socket.getsockname()[1])

    @property
    def url(self) -> str:
        """``ws://HOST:PORT``."""
        return f"ws://{self.host}:{self.port}"

    def stop(self) -> None:
        """Close every connection and stop serving."""
        self._stop.set()
        if self._server is not None:
            self._server.shutdown()
        for t in self._threads:
            t.join(timeout=5)

    def __enter__(self) -> LoopbackRosbridge:
        return self.start()

    def __exit__(self, *_exc: object) -> None:
        self.stop()

    # -- fault injection ----------------------------------------------------------------------
    def pause_sensors(self, paused: bool = True) -> None:
        """Stop (or resume) publishing sensor data: a stale-sensor fault."""
        self._paused = paused

    def drop_connections(self) -> int:
        """Close every client connection (a network drop); returns how many were closed."""
        with self._lock:
            conns = list(self._conns)
        for ws in conns:
            ws.close()
        return len(conns)

    def publish_raw(self, topic: str, msg: dict[str, Any]) -> None:
        """Publish an arbitrary (e.g. malformed) message to the topic's subscribers."""
        self._send_topic(topic, json.dumps({"op": "publish", "topic": topic, "msg": msg}))

    def subscriptions(self) -> dict[str, list[str]]:
        """Per topic, the compression of each current subscription (``none`` / ``cbor``)."""
        with self._lock:
            return {t: [c for _, c in subs] for t, subs in self._subs.items() if subs}

    @property
    def connections(self) -> int:
        """Open client connections."""
        with self._lock:
            return len(self._conns)

    def privileged(self, stamp: float) -> SimPrivileged | None:
        """The ground truth of the published frame with this stamp (tests' side channel)."""
        with self._lock:
            return self._priv.get(stamp)

    # -- frames -------------------------------------------------------------------------------
    def _render(self, obs: Observation) -> None:
        """Encode the simulator's current view as this frame's messages and publish them."""
        env, p = self.env, self.profile
        self._last_obs = obs
        self._stamp = max(self._stamp + 0.001, time.time() - self._clock + 1.0)
        header = codecs.header(self._stamp, p.frames.odom)
        stamp = codecs.stamp_seconds(header)  # exactly what a client decodes
        priv = obs.privileged
        rgb, depth = obs.rgb, obs.depth
        cam = "camera_color_optical_frame"
        msgs: list[tuple[str, dict[str, Any]]] = [
            (p.topics.camera_info, codecs.encode_camera_info(env.intrinsics, stamp, cam)),
        ]
        pose = env.odometry_pose
        if p.topics.odometry is not None:
            msgs.append(
                (
                    p.topics.odometry,
                    codecs.encode_odometry(pose, stamp, p.frames.odom, p.frames.base),
                )
            )
        else:
            msgs.append((p.topics.tf, codecs.encode_tf(pose, stamp, p.frames.odom, p.frames.base)))
        msgs.append(
            (p.topics.depth, codecs.encode_depth(depth, stamp, cam, encoding=self.depth_encoding))
        )
        msgs.append((p.topics.color, codecs.encode_color(rgb, stamp, cam)))
        self._frame = [
            (t, json.dumps({"op": "publish", "topic": t, "msg": m}), _cbor_publish(t, m))
            for t, m in msgs
        ]
        self._priv[stamp] = priv
        while len(self._priv) > 4096:
            self._priv.popitem(last=False)
        self._publish_frame()

    def _publish_frame(self) -> None:
        if self._paused:
            return
        for topic, text, binary in self._frame:
            self._send_topic(topic, text, binary)

    def _heartbeat(self) -> None:
        period = 1.0 / self.heartbeat_hz if self.heartbeat_hz > 0 else None
        while period is not None and not self._stop.wait(period):
            with self._lock:
                self._publish_frame()

    def _send_topic(self, topic: str, text: str, binary: bytes | None = None) -> None:
        with self._lock:
            targets = list(self._subs.get(topic, []))
        for ws, compression in targets:
            self._send(ws, binary if compression == "cbor" and binary is not None else text)

    def _send(self, ws: Any, text: str | bytes) -> None:
        lock = self._conns.get(ws)
        if lock is None:
            return
        try:
            with lock:
                ws.send(text)
        except Exception as exc:  # a connection closing under us
            log.debug("send failed: %s", exc)

    # -- protocol -----------------------------------------------------------------------------
    def _handle(self, ws: Any) -> None:
        with self._lock:
            self._conns[ws] = threading.Lock()
        log.info("rosbridge client connected")
        try:
            for raw in ws:
                try:
                    msg = json.loads(raw)
                    if not isinstance(msg, dict):
                        raise MessageError("not a JSON object", field="op")
                    self._dispatch(ws, msg)
                except (ValueError, MessageError) as exc:
                    log.warning("loopback rosbridge: rejected a message: %s", exc)
        except Exception as exc:  # the peer went away
            log.debug("connection ended: %s", exc)
        finally:
            with self._lock:
                self._conns.pop(ws, None)
                for topic in list(self._subs):
                    self._subs[topic] = [(w, i) for w, i in self._subs[topic] if w is not ws]
            log.info("rosbridge client disconnected")

    def _dispatch(self, ws: Any, msg: dict[str, Any]) -> None:
        op = msg.get("op")
        if op == "subscribe":
            topic = str(msg.get("topic"))
            compression = str(msg.get("compression") or "none")
            if compression not in ("none", "cbor"):
                log.warning(
                    "loopback rosbridge: compression %r not supported, sending JSON", compression
                )
                compression = "none"
            with self._lock:
                self._subs.setdefault(topic, []).append((ws, compression))
                frame = [(text, b) for t, text, b in self._frame if t == topic]
            for text, binary in frame:  # latest frame right away, as a latched topic would
                if not self._paused:
                    self._send(ws, binary if compression == "cbor" and binary else text)
        elif op == "unsubscribe":
            topic = str(msg.get("topic"))
            with self._lock:
                self._subs[topic] = [(w, i) for w, i in self._subs.get(topic, []) if w is not ws]
        elif op in ("advertise", "unadvertise", "status", "set_level"):
            pass
        elif op == "publish":
            self._on_publish(str(msg.get("topic")), msg.get("msg"))
        elif op == "call_service":
            reply = {
                "op": "service_response",
                "id": msg.get("id"),
                "service": msg.get("service"),
                "values": "the loopback rosbridge has no services",
                "result": False,
            }
            self._send(ws, json.dumps(reply))
        elif op == "send_action_goal":
            t = threading.Thread(target=self._run_goal, args=(ws, msg), daemon=True)
            t.start()
        elif op == "cancel_action_goal":
            self._cancelled.add(str(msg.get("id")))
        else:
            raise MessageError(f"unsupported op {op!r}", field="op")

    def _on_publish(self, topic: str, msg: Any) -> None:
        p = self.profile.topics
        if topic == p.cmd_vel:
            linear, angular = codecs.decode_twist(msg)
            self.twists.append((time.monotonic(), linear, angular))
            self._on_twist(linear, angular)
        elif topic == p.status and isinstance(msg, dict) and msg.get("data") == "stop":
            with self._lock:
                if not self.env.done:
                    self._apply(Action.STOP)
        elif topic == p.status and isinstance(msg, dict) and msg.get("data") == "end":
            self.finished.set()  # the robot side's budget ran out: no STOP

    def _on_twist(self, linear: float, angular: float) -> None:
        moving = abs(linear) > 1e-9 or abs(angular) > 1e-9
        with self._lock:
            if not moving:
                if self._segment:
                    self._segment = False
                    self._publish_frame()  # the lock-step frame after the move
                return
            if self._segment:
                return  # the same motion: one action per segment
            self._segment = True
            if linear > 0:
                action = Action.MOVE_FORWARD
            elif angular != 0:
                action = Action.TURN_LEFT if angular > 0 else Action.TURN_RIGHT
            else:
                log.warning("loopback rosbridge: backward motion is not simulated (ignored)")
                return
            self._apply(action)

    def _apply(self, action: Action) -> bool:
        """One simulator step and its frame; ``False`` when the episode has ended."""
        if self.env.done:
            log.info("loopback rosbridge: %s ignored, the episode has ended", action.name)
            return False
        obs = self.env.step(action)
        self.actions.append(action)
        self._render(obs)
        if self.env.done:
            self.finished.set()
        return True

    # -- NavigateToPose -----------------------------------------------------------------------
    def _next_goal_action(self, goal: Pose) -> Action | None:
        pose = self.env.odometry_pose
        step = self.env.config.agent.forward_step
        turn = math.radians(self.env.config.agent.turn_angle_deg)
        dx, dy = goal.x - pose.x, goal.y - pose.y
        if math.hypot(dx, dy) > step / 2:
            err = wrap_angle(math.atan2(dy, dx) - pose.yaw)
        else:
            err = wrap_angle(goal.yaw - pose.yaw)
            if abs(err) <= turn / 2:
                return None
        if abs(err) > turn / 2:
            return Action.TURN_LEFT if err > 0 else Action.TURN_RIGHT
        return Action.MOVE_FORWARD

    def _run_goal(self, ws: Any, msg: dict[str, Any]) -> None:
        gid, name = str(msg.get("id")), msg.get("action")

        def reply(op: str, values: dict[str, Any], **extra: Any) -> None:
            self._send(
                ws, json.dumps({"op": op, "id": gid, "action": name, "values": values, **extra})
            )

        if name != self.profile.topics.navigate_action:
            log.warning("loopback rosbridge: no action server %r", name)
            reply(
                "action_result",
                {"error_code": 1, "error_msg": "no such action"},
                status=6,
                result=False,
            )
            return
        try:
            goal = codecs.decode_navigate_goal(msg.get("args") or {})
        except MessageError as exc:
            log.warning("loopback rosbridge: rejected a NavigateToPose goal: %s", exc)
            reply("action_result", {"error_code": 1, "error_msg": str(exc)}, status=6, result=False)
            return
        status = 4
        with self._lock:
            start = self.env.odometry_pose
            applied = len(self.actions)
        for _ in range(self.max_goal_actions):
            if gid in self._cancelled:
                status = 5
                break
            with self._lock:
                action = self._next_goal_action(goal)
                if action is None:
                    break
                if not self._apply(action):
                    status = 6
                    break
                blocked = action == Action.MOVE_FORWARD and self.env.collided
                here = self.env.odometry_pose
            reply(
                "action_feedback",
                {
                    "current_pose": {
                        "header": codecs.header(self._stamp, "odom"),
                        "pose": codecs.pose_dict(here),
                    },
                    "distance_remaining": here.distance_to(goal),
                    "number_of_recoveries": 0,
                },
            )
            if blocked:
                status = 6
                break
        else:
            status = 6
        with self._lock:
            self.goal_starts.append(start)
            self.goals.append((gid, goal, status))
            if len(self.actions) == applied and self._last_obs is not None:
                # a goal reached where the robot stands: a real camera keeps streaming, so
                # the client's next frame is this view, newly stamped
                self._render(self._last_obs)
        reply(
            "action_result",
            {"error_code": 0 if status == 4 else 1, "error_msg": ""},
            status=status,
            result=status == 4,
        )

    def frames(self) -> Iterator[tuple[str, str]]:
        """The current frame's ``(topic, JSON message)`` pairs (for benchmarks)."""
        with self._lock:
            yield from [(t, text) for t, text, _ in self._frame]

    def cbor_frames(self) -> Iterator[tuple[str, bytes]]:
        """The current frame's ``(topic, CBOR message)`` pairs (for benchmarks)."""
        with self._lock:
            yield from [(t, b) for t, _, b in self._frame if b is not None]


def _cbor_ready(value: Any, key: str = "") -> Any:
    """A rosbridge JSON message in rosbridge's ``cbor`` form: ``uint8[]`` (base64 text here)
    as bytes, float arrays as RFC 8746 float64 typed arrays."""
    import cbor2
    import numpy as np

    if isinstance(value, dict):
        return {k: _cbor_ready(v, k) for k, v in value.items()}
    if key == "data" and isinstance(value, str):
        return bytes(codecs.message_bytes(value))
    if isinstance(value, list) and value and all(isinstance(v, float) for v in value):
        return cbor2.CBORTag(86, np.asarray(value, dtype="<f8").tobytes())
    if isinstance(value, list):
        return [_cbor_ready(v) for v in value]
    return value


def _cbor_publish(topic: str, msg: dict[str, Any]) -> bytes | None:
    """The CBOR ``publish`` frame of a message (``None`` without cbor2)."""
    try:
        import cbor2
    except ImportError:
        return None
    return bytes(cbor2.dumps({"op": "publish", "topic": topic, "msg": _cbor_ready(msg)}))
