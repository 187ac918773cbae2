"""The rosbridge connection: a small ``RosLink`` protocol and its ``roslibpy`` implementation.

The robot adapter talks to ROS only through :class:`RosLink` (subscribe, publish, send and
cancel an action goal, whether the connection is up), so its safety logic is tested against
the loopback server and could run over another transport. :class:`RoslibpyLink` is the
implementation over ``roslibpy`` (the ``ros`` extra): it connects to a rosbridge websocket,
reconnects with exponential backoff when the connection drops (roslibpy re-subscribes and
re-advertises), and logs each drop and reconnection. Callbacks run on roslibpy's network
thread.
"""

from __future__ import annotations

import logging
import threading
from collections.abc import Callable
from typing import Any, Protocol

from ..core.errors import RobotConnectionError

log = logging.getLogger(__name__)

MessageCallback = Callable[[dict[str, Any]], None]
ResultCallback = Callable[[int, dict[str, Any]], None]
"""``(status, result values)``: status is an ``action_msgs/GoalStatus`` number (4 succeeded,
5 canceled, 6 aborted)."""

LAUNCH_HINT = (
    "is rosbridge running on the robot? "
    "(ros2 launch rosbridge_server rosbridge_websocket_launch.xml)"
)


class RosLink(Protocol):
    """What the robot adapter needs of a ROS connection."""

    @property
    def connected(self) -> bool:
        """Whether the connection is up now."""
        ...

    def subscribe(self, topic: str, msg_type: str, callback: MessageCallback) -> None:
        """Receive every message of ``topic`` (kept across reconnections)."""
        ...

    def publish(self, topic: str, msg_type: str, msg: dict[str, Any]) -> None:
        """Publish one message (advertising the topic first)."""
        ...

    def send_goal(
        self,
        action: str,
        action_type: str,
        goal: dict[str, Any],
        on_result: ResultCallback,
        on_feedback: MessageCallback,
    ) -> str:
        """Send an action goal; returns its id (for :meth:`cancel_goal`)."""
        ...

    def cancel_goal(self, action: str, goal_id: str) -> None:
        """Cancel a goal sent by :meth:`send_goal`."""
        ...

    def close(self) -> None:
        """Disconnect (no reconnection)."""
        ...


def roslibpy_available() -> bool:
    """Whether the ``ros`` extra (roslibpy) is installed."""
    try:
        import roslibpy  # noqa: F401
    except ImportError:
        return False
    return True


class RoslibpyLink:
    """A :class:`RosLink` over ``roslibpy`` (twisted transport).

    ``url`` is ``ws://HOST:PORT``; ``connect_timeout`` bounds the first connection;
    ``reconnect_initial`` / ``reconnect_max`` the backoff after a drop (seconds).
    """

    def __init__(
        self,
        url: str,
        *,
        connect_timeout: float = 10.0,
        reconnect_initial: float = 0.5,
        reconnect_max: float = 10.0,
    ) -> None:
        try:
            import roslibpy
        except ImportError:
            raise RobotConnectionError(
                "the robot bridge needs roslibpy: pip install 'sapnav-bt[ros]'"
            ) from None
        if not url.startswith(("ws://", "wss://")):
            raise RobotConnectionError(f"--rosbridge: expected ws://HOST:PORT, got {url!r}")
        self.url = url
        self._roslibpy: Any = roslibpy
        self._ros: Any = roslibpy.Ros(url)
        factory = self._ros.factory
        factory.initialDelay = reconnect_initial
        factory.delay = reconnect_initial
        factory.maxDelay = reconnect_max
        self._topics: dict[str, Any] = {}
        self._actions: dict[str, Any] = {}
        self._lock = threading.Lock()
        self._closed = False
        self._ros.on("close", self._on_close)
        self._ros.on("ready", self._on_ready)
        try:
            self._ros.run(timeout=connect_timeout)
        except Exception as exc:
            factory.stopTrying()
            raise RobotConnectionError(
                f"cannot connect to rosbridge at {url} within {connect_timeout:g} s "
                f"({type(exc).__name__}); {LAUNCH_HINT}"
            ) from None
        log.info("connected to rosbridge at %s", url)

    def _on_close(self, *_args: Any) -> None:
        if not self._closed:
            log.warning("rosbridge connection to %s lost: reconnecting with backoff", self.url)

    def _on_ready(self, *_args: Any) -> None:
        if not self._closed:
            log.info("rosbridge connection to %s is up", self.url)

    @property
    def connected(self) -> bool:
        """Whether the websocket is open now."""
        return bool(self._ros.is_connected)

    def _topic(self, topic: str, msg_type: str) -> Any:
        with self._lock:
            t = self._topics.get(topic)
            if t is None:
                t = self._roslibpy.Topic(self._ros, topic, msg_type, queue_length=1)
                self._topics[topic] = t
            return t

    def subscribe(self, topic: str, msg_type: str, callback: MessageCallback) -> None:
        """Subscribe (roslibpy re-subscribes after a reconnection)."""
        self._topic(topic, msg_type).subscribe(callback)

    def publish(self, topic: str, msg_type: str, msg: dict[str, Any]) -> None:
        """Publish (queued by roslibpy until the connection is up)."""
        self._topic(topic, msg_type).publish(self._roslibpy.Message(msg))

    def send_goal(
        self,
        action: str,
        action_type: str,
        goal: dict[str, Any],
        on_result: ResultCallback,
        on_feedback: MessageCallback,
    ) -> str:
        """Send a goal through rosbridge's ``send_action_goal``."""
        with self._lock:
            client = self._actions.get(action)
            if client is None:
                client = self._roslibpy.ActionClient(self._ros, action, action_type)
                self._actions[action] = client

        def code(status: Any, default: int) -> int:
            value = getattr(status, "value", status)
            return int(value) if isinstance(value, int) else default

        def result(res: Any) -> None:
            on_result(code(res.get("status"), 0), dict(res.get("values") or {}))

        def failed(res: Any) -> None:
            if isinstance(res, dict) or hasattr(res, "get"):
                on_result(code(res.get("status"), 6), dict(res.get("values") or {}))
            else:
                on_result(6, {"error": str(res)})

        def feedback(fb: Any) -> None:
            on_feedback(dict(fb))

        goal_id = client.send_goal(self._roslibpy.Goal(goal), result, feedback, failed)
        return str(goal_id)

    def cancel_goal(self, action: str, goal_id: str) -> None:
        """Cancel through rosbridge's ``cancel_action_goal``."""
        with self._lock:
            client = self._actions.get(action)
        if client is not None:
            client.cancel_goal(goal_id)

    def close(self, timeout: float = 2.0) -> None:
        """Close the websocket after everything published so far has gone out.

        roslibpy sends from its network thread: ``publish`` and ``Ros.close`` only queue work
        there and return. A process that exits right after ``close`` (Ctrl-C) would kill that
        daemon thread with the last zero-velocity commands still queued, leaving the robot
        on its previous command. So this waits (up to ``timeout`` seconds) for the closing
        handshake: the close frame is queued after every earlier message, and the server
        answers it only after reading them. roslibpy's network thread itself stays (it
        cannot restart).
        """
        self._closed = True
        gone = threading.Event()
        try:
            self._ros.factory.stopTrying()
            if not self._ros.is_connected:
                return
            self._ros.on("close", lambda *_a: gone.set())
            self._ros.close()
            if not gone.wait(timeout):
                log.warning(
                    "rosbridge at %s did not confirm the close within %g s: the last "
                    "commands may not have reached the robot",
                    self.url,
                    timeout,
                )
        except Exception as exc:  # closing a dead connection must not mask the real error
            log.debug("closing the rosbridge connection: %s", exc)


# -- a rosbridge client with CBOR subscriptions ----------------------------------------------
CBOR_TYPED_ARRAYS = {
    64: "u1",
    69: "<u2",
    70: "<u4",
    71: "<u8",
    72: "i1",
    77: "<i2",
    78: "<i4",
    79: "<i8",
    85: "<f4",
    86: "<f8",
}
"""RFC 8746 typed-array tags rosbridge's ``cbor`` compression uses for numeric arrays
(``uint8[]`` travels as a plain byte string)."""


CBOR_MESSAGE_TYPES = frozenset(
    {"sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage", "sensor_msgs/Image"}
)
"""Message types subscribed with ``compression: "cbor"``: the images, where the bytes are.
The small messages (odometry, TF, camera info) stay JSON: they carry fixed-size float arrays
(``double[36]`` covariances, ``double[9]`` intrinsics) that some rosbridge releases fail to
CBOR-encode, silently dropping the message (rosbridge_suite PR #1161)."""


def cbor_tag_hook(*args: Any) -> Any:
    """cbor2 tag hook: typed arrays as lists of numbers (rosbridge's ``cbor`` encoding).

    cbor2 passes ``(decoder, tag)`` or ``(tag, immutable)`` depending on its version and
    build; the tag is the argument with ``tag`` and ``value``.
    """
    import numpy as np

    tag = next(a for a in args if hasattr(a, "tag") and hasattr(a, "value"))
    dtype = CBOR_TYPED_ARRAYS.get(int(tag.tag))
    if dtype is None or not isinstance(tag.value, bytes | bytearray):
        return tag
    return np.frombuffer(tag.value, dtype=dtype).tolist()


class WebsocketLink:
    """A :class:`RosLink` that speaks rosbridge v2 itself over ``websockets``, subscribing to
    image topics with ``compression: "cbor"`` (binary frames, no base64: what the 5 ms
    per-tick budget needs at 640×480; ``docs/benchmarks.md``; see
    :data:`CBOR_MESSAGE_TYPES` for why only images).

    Everything else is JSON as in roslibpy. A dropped connection is retried with
    exponential backoff (``reconnect_initial`` doubling up to ``reconnect_max``);
    subscriptions and advertisements are renewed on reconnection. Commands published while
    the connection is down are dropped (never queued and replayed later onto a robot).
    ``compression="none"`` subscribes with plain JSON.
    """

    def __init__(
        self,
        url: str,
        *,
        connect_timeout: float = 10.0,
        reconnect_initial: float = 0.5,
        reconnect_max: float = 10.0,
        compression: str = "cbor",
    ) -> None:
        try:
            import cbor2
            from websockets.sync.client import connect
        except ImportError:
            raise RobotConnectionError(
                "the cbor transport needs websockets and cbor2: pip install 'sapnav-bt[ros]'"
            ) from None
        if not url.startswith(("ws://", "wss://")):
            raise RobotConnectionError(f"--rosbridge: expected ws://HOST:PORT, got {url!r}")
        if compression not in ("cbor", "none"):
            raise ValueError(f"compression must be cbor or none, got {compression!r}")
        self.url = url
        self.compression = compression
        self._connect_fn: Any = connect
        self._cbor: Any = cbor2
        self._timeout = connect_timeout
        self._initial = reconnect_initial
        self._max = reconnect_max
        self._ws: Any = None
        self._send_lock = threading.Lock()
        self._state = threading.Lock()
        self._subs: dict[str, tuple[str, list[MessageCallback]]] = {}
        self._adverts: dict[str, str] = {}
        self._goals: dict[str, tuple[ResultCallback, MessageCallback]] = {}
        self._counter = 0
        self._closed = threading.Event()
        self._up = threading.Event()
        try:
            self._ws = self._open()
        except Exception as exc:
            raise RobotConnectionError(
                f"cannot connect to rosbridge at {url} within {connect_timeout:g} s "
                f"({type(exc).__name__}); {LAUNCH_HINT}"
            ) from None
        self._up.set()
        log.info("connected to rosbridge at %s (%s subscriptions)", url, compression)
        self._reader = threading.Thread(target=self._run, name="rosbridge-reader", daemon=True)
        self._reader.start()

    def _open(self) -> Any:
        ws = self._connect_fn(self.url, open_timeout=self._timeout, max_size=None, compression=None)
        return ws.__enter__()  # websockets >= 17 wants the context-manager form

    def _next_id(self, kind: str) -> str:
        with self._state:
            self._counter += 1
            return f"{kind}:{self._counter}"

    def _send(self, msg: dict[str, Any]) -> bool:
        import json

        ws = self._ws
        if ws is None or not self._up.is_set():
            return False
        try:
            with self._send_lock:
                ws.send(json.dumps(msg))
        except Exception as exc:
            log.debug("rosbridge send failed: %s", exc)
            return False
        return True

    def _subscribe_msg(self, topic: str, msg_type: str) -> dict[str, Any]:
        binary = self.compression == "cbor" and msg_type in CBOR_MESSAGE_TYPES
        return {
            "op": "subscribe",
            "id": self._next_id(f"subscribe:{topic}"),
            "topic": topic,
            "type": msg_type,
            "compression": "cbor" if binary else "none",
            "queue_length": 1,
        }

    def _run(self) -> None:
        delay = self._initial
        while not self._closed.is_set():
            ws = self._ws
            try:
                for raw in ws:
                    self._dispatch(raw)
            except Exception as exc:
                log.debug("rosbridge connection ended: %s", exc)
            self._up.clear()
            if self._closed.is_set():
                return
            log.warning("rosbridge connection to %s lost: reconnecting with backoff", self.url)
            while not self._closed.is_set():
                if self._closed.wait(delay):
                    return
                try:
                    self._ws = self._open()
                except Exception as exc:
                    delay = min(delay * 2.0, self._max)
                    log.info(
                        "reconnecting to %s failed (%s); next try in %.1f s",
                        self.url,
                        type(exc).__name__,
                        delay,
                    )
                    continue
                delay = self._initial
                self._up.set()
                with self._state:
                    subs = [(t, mt) for t, (mt, _) in self._subs.items()]
                    adverts = list(self._adverts.items())
                for topic, msg_type in subs:
                    self._send(self._subscribe_msg(topic, msg_type))
                for topic, msg_type in adverts:
                    self._send({"op": "advertise", "topic": topic, "type": msg_type})
                log.info("rosbridge connection to %s is up again", self.url)
                break

    def _dispatch(self, raw: str | bytes) -> None:
        import json

        try:
            if isinstance(raw, bytes):
                msg = self._cbor.loads(raw, tag_hook=cbor_tag_hook)
            else:
                msg = json.loads(raw)
        except Exception as exc:
            log.warning("rosbridge sent an undecodable frame (%s): skipped", exc)
            return
        if not isinstance(msg, dict):
            return
        op = msg.get("op")
        if op == "publish":
            with self._state:
                entry = self._subs.get(str(msg.get("topic")))
            if entry is not None and isinstance(msg.get("msg"), dict):
                for cb in list(entry[1]):
                    cb(msg["msg"])
        elif op in ("action_feedback", "action_result"):
            gid = str(msg.get("id"))
            with self._state:
                handlers = self._goals.get(gid)
                if op == "action_result":
                    self._goals.pop(gid, None)
            if handlers is None:
                return
            values = msg.get("values")
            values = values if isinstance(values, dict) else {"values": values}
            if op == "action_feedback":
                handlers[1](values)
            else:
                status = msg.get("status")
                handlers[0](int(status) if isinstance(status, int) else 0, values)
        elif op == "status":
            log.info("rosbridge status: %s", msg.get("msg"))

    @property
    def connected(self) -> bool:
        """Whether the websocket is open now."""
        return self._up.is_set()

    def subscribe(self, topic: str, msg_type: str, callback: MessageCallback) -> None:
        """Subscribe (renewed after a reconnection)."""
        with self._state:
            entry = self._subs.get(topic)
            if entry is not None:
                entry[1].append(callback)
                return
            self._subs[topic] = (msg_type, [callback])
        self._send(self._subscribe_msg(topic, msg_type))

    def publish(self, topic: str, msg_type: str, msg: dict[str, Any]) -> None:
        """Publish now, or drop the message while the connection is down (logged)."""
        with self._state:
            new = topic not in self._adverts
            self._adverts[topic] = msg_type
        if new:
            self._send({"op": "advertise", "topic": topic, "type": msg_type})
        if not self._send({"op": "publish", "topic": topic, "msg": msg}):
            log.debug("dropped a message on %s: the connection is down", topic)

    def send_goal(
        self,
        action: str,
        action_type: str,
        goal: dict[str, Any],
        on_result: ResultCallback,
        on_feedback: MessageCallback,
    ) -> str:
        """``send_action_goal``; a goal that cannot be sent fails at once (status 6)."""
        gid = self._next_id(f"send_action_goal:{action}")
        with self._state:
            self._goals[gid] = (on_result, on_feedback)
        msg = {
            "op": "send_action_goal",
            "id": gid,
            "action": action,
            "action_type": action_type,
            "args": goal,
            "feedback": True,
        }
        if not self._send(msg):
            with self._state:
                self._goals.pop(gid, None)
            on_result(6, {"error": "the rosbridge connection is down"})
        return gid

    def cancel_goal(self, action: str, goal_id: str) -> None:
        """``cancel_action_goal``."""
        self._send({"op": "cancel_action_goal", "id": goal_id, "action": action})

    def close(self) -> None:
        """Close the websocket and stop reconnecting."""
        self._closed.set()
        self._up.clear()
        ws = self._ws
        if ws is not None:
            try:
                ws.close()
            except Exception as exc:
                log.debug("closing the rosbridge connection: %s", exc)


def make_link(url: str, transport: str, **kwargs: Any) -> RosLink:
    """The link of a profile's ``bridge.transport``: ``roslibpy`` (JSON) or ``cbor``."""
    if transport == "cbor":
        return WebsocketLink(url, **kwargs)
    return RoslibpyLink(url, **kwargs)
