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

    def close(self) -> None:
        """Close the websocket; roslibpy's network thread stays (it cannot restart)."""
        self._closed = True
        try:
            self._ros.factory.stopTrying()
            self._ros.close()
        except Exception as exc:  # closing a dead connection must not mask the real error
            log.debug("closing the rosbridge connection: %s", exc)
