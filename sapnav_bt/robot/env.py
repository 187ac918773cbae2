"""``RobotEnv``: a ROS 2 robot behind rosbridge as a :class:`~sapnav_bt.core.env.NavEnv`.

Each :meth:`RobotEnv.step` turns the agent's discrete action into motion and returns the
next synchronised observation, so the episode runner, the tree agent and the recorder work
unchanged. Motion has two modes (``profile.motion.mode``):

* ``discrete``: ``MOVE_FORWARD`` / ``TURN_*`` as ``geometry_msgs/Twist`` on ``cmd_vel`` at
  ``control_rate_hz``, either timed (speed × time) or odometry-closed (until the odometry
  shows the 0.25 m / 30°, or a timeout: a blocked move), never above the profile's speed
  limits, always ending with a zero twist;
* ``waypoint``: a Nav2 ``NavigateToPose`` goal through rosbridge's action interface, with
  feedback logged and a cancel on timeout. With ``motion.waypoint_target: path`` (the
  default) and a :attr:`RobotEnv.waypoint_source` (``sapnav robot`` connects the agent's
  :attr:`~sapnav_bt.trees.agent.NavAgent.action_path`), an action that follows a planned
  path sends the planner's next waypoint: the point ``waypoint_lookahead_m`` along the
  path's first straight (collision-checked) segment, heading along it
  (:func:`path_waypoint`); turns in place, recovery moves and ``waypoint_target: action``
  send the action's end pose (0.25 m ahead, or the heading ±30°).

``STOP`` publishes zero velocity, cancels any goal and publishes ``"stop"`` on the status
topic (``"end"`` when the step budget runs out). After a move the next observation is the
newest frame received after the move ended (and stamped after the previous observation), so
a lock-step simulator gives exactly the frames of a direct run.

Safety, in this class and not in any tree (a tree only returns actions, it cannot reach
``cmd_vel``): a watchdog thread stops the robot (zero twist, goal cancelled) when sensor
data is older than ``safety.stale_after_s`` or the connection drops while it moves; the
link reconnects with backoff and the step waits up to ``safety.frame_timeout_s`` for fresh
data (then :class:`~sapnav_bt.core.errors.RobotConnectionError`); ``true`` on the e-stop
topic stops the robot and halts the episode (:class:`~sapnav_bt.core.errors.RobotHaltedError`
from the next step); an exception or Ctrl-C inside a move still sends the zero twist, and
:meth:`RobotEnv.close` always leaves the robot stopped.

Malformed messages (an unknown encoding, a size that does not match, a NaN pose) are
rejected with a WARNING naming the topic and field (rate-limited, counted in
:attr:`RobotEnv.rejected`); depth NaN / inf / negative values are sanitised as everywhere
(:mod:`sapnav_bt.core.sanitize`).

There is no ground truth on a robot: :meth:`distance_to_goal` is ``nan``. ``privileged``
(optional) maps a frame stamp to simulator ground truth: only the loopback test server
offers one, so simulated perception can run through the bridge in tests.
"""

from __future__ import annotations

import dataclasses
import logging
import math
import threading
import time
from collections.abc import Callable, Sequence
from typing import Any

from ..core.errors import (
    MessageError,
    ObservationError,
    RobotConnectionError,
    RobotError,
    RobotHaltedError,
)
from ..core.sanitize import sanitize_observation
from ..core.types import (
    Action,
    Episode,
    Goal,
    HouseRef,
    Intrinsics,
    Observation,
    Pose,
    wrap_angle,
)
from . import codecs
from .link import LAUNCH_HINT, RosLink
from .profile import RobotProfile
from .sync import Frame, FrameSynchronizer

log = logging.getLogger(__name__)

IMAGE = "sensor_msgs/msg/Image"
COMPRESSED = "sensor_msgs/msg/CompressedImage"
CAMERA_INFO = "sensor_msgs/msg/CameraInfo"
ODOMETRY = "nav_msgs/msg/Odometry"
TF = "tf2_msgs/msg/TFMessage"
TWIST = "geometry_msgs/msg/Twist"
BOOL = "std_msgs/msg/Bool"
STRING = "std_msgs/msg/String"
NAVIGATE = "nav2_msgs/action/NavigateToPose"

GOAL_SUCCEEDED, GOAL_CANCELED, GOAL_ABORTED = 4, 5, 6
REJECT_LOG_EVERY_S = 5.0
"""A topic's rejections after the first are logged at most this often (with a count)."""


def path_waypoint(
    waypoints: Sequence[tuple[float, float]], lookahead: float, min_m: float = 0.05
) -> Pose | None:
    """The goal of a path-following step: up to ``lookahead`` metres along the path's first
    segment, heading along it; ``None`` when that segment is shorter than ``min_m`` (the
    robot env passes one forward step: a goal closer than that could count as reached
    without moving, and the same short segment would come back every tick).

    The planner's waypoints are corners of a shortcut path whose straight segments it
    checked against the map, so the first segment (from the robot's own position) is free;
    a goal past the first corner could cut it. Nav2 plans its own way to the goal anyway.
    """
    if len(waypoints) < 2:
        return None
    (x0, y0), (x1, y1) = waypoints[0], waypoints[1]
    seg = math.hypot(x1 - x0, y1 - y0)
    if seg < min_m:
        return None
    t = min(1.0, lookahead / seg)
    return Pose(x=x0 + t * (x1 - x0), y=y0 + t * (y1 - y0), yaw=math.atan2(y1 - y0, x1 - x0))


def target_pose(pose: Pose, action: Action, step_m: float, turn: float) -> Pose:
    """Where a discrete action should leave the robot (waypoint mode's goal)."""
    if action == Action.MOVE_FORWARD:
        return Pose(
            x=pose.x + step_m * math.cos(pose.yaw),
            y=pose.y + step_m * math.sin(pose.yaw),
            yaw=pose.yaw,
        )
    if action == Action.TURN_LEFT:
        return Pose(x=pose.x, y=pose.y, yaw=pose.yaw + turn)
    if action == Action.TURN_RIGHT:
        return Pose(x=pose.x, y=pose.y, yaw=pose.yaw - turn)
    return pose


class RobotEnv:
    """A robot over a :class:`RosLink` (see the module docstring)."""

    def __init__(
        self,
        profile: RobotProfile,
        link: RosLink,
        *,
        privileged: Callable[[float], Any] | None = None,
        watchdog_period_s: float = 0.05,
    ) -> None:
        self.profile = profile
        self._link = link
        self._privileged = privileged
        s = profile.safety
        self._sync = FrameSynchronizer(s.sync_slop_s, s.odom_slop_s)
        self._intrinsics: Intrinsics | None = None
        self._info_ready = threading.Event()
        self.rejected: dict[str, int] = {}
        """Rejected messages per topic."""
        self._reject_logged: dict[str, float] = {}
        self._cmd_lock = threading.Lock()
        self._moving = threading.Event()
        self._abort = threading.Event()
        self._abort_reason = ""
        self._halted: str | None = None
        self._estop_active = False
        self._goal: str | None = None
        self._feedback: dict[str, Any] = {}
        self.watchdog_stops = 0
        """How often the watchdog stopped a move."""
        self._steps = 0
        self._max_steps = 500
        self._path_length = 0.0
        self._stop_called = False
        self._done = True
        self._last_obs: Observation | None = None
        self._last_stamp = -math.inf
        self._closed = threading.Event()
        self.waypoint_source: Callable[[], Sequence[tuple[float, float]] | None] | None = None
        """Waypoint mode: returns the waypoints of the path the agent's last action followed
        (``None``: that action was not a path step); see :func:`path_waypoint`."""
        self.waypoint_goals = 0
        """Waypoint mode: goals sent at a path waypoint (the rest were action end poses)."""
        self._subscribe()
        self._watchdog = threading.Thread(
            target=self._watch, args=(watchdog_period_s,), name="sapnav-watchdog", daemon=True
        )
        self._watchdog.start()

    # -- subscriptions ------------------------------------------------------------------------
    def _subscribe(self) -> None:
        t = self.profile.topics
        self._link.subscribe(t.camera_info, CAMERA_INFO, self._on_info)
        self._link.subscribe(t.color, COMPRESSED if t.color_compressed else IMAGE, self._on_color)
        self._link.subscribe(t.depth, COMPRESSED if t.depth_compressed else IMAGE, self._on_depth)
        if t.odometry is not None:
            self._link.subscribe(t.odometry, ODOMETRY, self._on_odom)
        else:
            self._link.subscribe(t.tf, TF, self._on_tf)
        if t.estop is not None:
            self._link.subscribe(t.estop, BOOL, self._on_estop)

    def _reject(self, topic: str, exc: Exception) -> None:
        # the log line first, then the count: whoever sees the count (another thread, a test
        # waiting on it) also finds the line
        n = self.rejected.get(topic, 0) + 1
        now = time.monotonic()
        last = self._reject_logged.get(topic)
        if last is None or now - last >= REJECT_LOG_EVERY_S:
            self._reject_logged[topic] = now
            log.warning("rejected a message on %s (%d so far): %s", topic, n, exc)
        self.rejected[topic] = n

    def _guarded(self, topic: str, handle: Callable[[dict[str, Any]], None]) -> Any:
        def callback(msg: dict[str, Any]) -> None:
            try:
                handle(msg)
            except (MessageError, ObservationError) as exc:
                self._reject(topic, exc)
            except Exception as exc:  # a defect must not kill the network thread
                log.exception("handling a message on %s failed", topic)
                self._reject(topic, exc)

        return callback

    def _on_info(self, msg: dict[str, Any]) -> None:
        self._guarded(self.profile.topics.camera_info, self._handle_info)(msg)

    def _handle_info(self, msg: dict[str, Any]) -> None:
        intr = codecs.intrinsics_from_camera_info(msg)
        if self._intrinsics is not None and intr != self._intrinsics:
            log.warning(
                "camera intrinsics changed: %s -> %s (kept the first)", self._intrinsics, intr
            )
            return
        self._intrinsics = intr
        self._info_ready.set()

    def _check_size(self, shape: tuple[int, ...], what: str) -> None:
        intr = self._intrinsics
        if intr is not None and (shape[0], shape[1]) != (intr.height, intr.width):
            raise MessageError(
                f"image {shape[1]}×{shape[0]} differs from camera_info's "
                f"{intr.width}×{intr.height}",
                field=what,
            )

    def _on_color(self, msg: dict[str, Any]) -> None:
        self._guarded(self.profile.topics.color, self._handle_color)(msg)

    def _handle_color(self, msg: dict[str, Any]) -> None:
        stamp = codecs.stamp_seconds(codecs.field(msg, "header"))
        if self.profile.topics.color_compressed:
            rgb = codecs.decode_compressed_color(msg)
        else:
            rgb = codecs.decode_color(msg)
        self._check_size(rgb.shape, "color")
        self._sync.add_color(stamp, rgb)

    def _on_depth(self, msg: dict[str, Any]) -> None:
        self._guarded(self.profile.topics.depth, self._handle_depth)(msg)

    def _handle_depth(self, msg: dict[str, Any]) -> None:
        stamp = codecs.stamp_seconds(codecs.field(msg, "header"))
        c = self.profile.camera
        if self.profile.topics.depth_compressed:
            depth = codecs.decode_compressed_depth(msg, c.min_depth, c.max_depth)
        else:
            depth = codecs.decode_depth(msg, c.min_depth, c.max_depth)
        self._check_size(depth.shape, "depth")
        self._sync.add_depth(stamp, depth)

    def _on_odom(self, msg: dict[str, Any]) -> None:
        self._guarded(str(self.profile.topics.odometry), self._handle_odom)(msg)

    def _handle_odom(self, msg: dict[str, Any]) -> None:
        stamp = codecs.stamp_seconds(codecs.field(msg, "header"))
        self._sync.add_pose(stamp, codecs.pose_from_odometry(msg))

    def _on_tf(self, msg: dict[str, Any]) -> None:
        self._guarded(self.profile.topics.tf, self._handle_tf)(msg)

    def _handle_tf(self, msg: dict[str, Any]) -> None:
        f = self.profile.frames
        found = codecs.find_transform(msg, f.odom, f.base)
        if found is not None:
            self._sync.add_pose(found[0], found[1])

    def _on_estop(self, msg: dict[str, Any]) -> None:
        data = msg.get("data") if isinstance(msg, dict) else None
        if data is True:
            if not self._estop_active:
                log.warning("e-stop pressed: stopping the robot and halting the tree")
            self._estop_active = True
            self._halted = "e-stop pressed"
            self._emergency_stop("e-stop")
        elif data is False:
            if self._estop_active:
                log.warning("e-stop released (the halted episode stays halted)")
            self._estop_active = False
        else:
            self._reject(
                str(self.profile.topics.estop), MessageError("expected a bool", field="data")
            )

    # -- safety -------------------------------------------------------------------------------
    def _watch(self, period: float) -> None:
        stale_after = self.profile.safety.stale_after_s
        while not self._closed.wait(period):
            if not self._moving.is_set() or self._abort.is_set():
                continue
            if not self._link.connected:
                self._emergency_stop("the rosbridge connection dropped")
                continue
            last = self._sync.last_received()
            age = math.inf if last is None else time.monotonic() - last
            if age > stale_after:
                self._emergency_stop(
                    f"sensor data stale for {age:.2f} s (more than {stale_after:g} s)"
                )

    def _emergency_stop(self, reason: str) -> None:
        """Abort the current move: zero twist, goal cancelled (any thread)."""
        first = not self._abort.is_set()
        self._abort_reason = reason
        self._abort.set()
        if first and self._moving.is_set():
            self.watchdog_stops += 1
            log.warning("watchdog: stopping the robot: %s", reason)
        self._halt_motion()

    def _twist(self, linear: float, angular: float) -> None:
        m = self.profile.motion
        linear = max(-m.max_linear_speed, min(m.max_linear_speed, linear))
        angular = max(-m.max_angular_speed, min(m.max_angular_speed, angular))
        with self._cmd_lock:
            if (linear or angular) and (self._abort.is_set() or not self._link.connected):
                # the watchdog stopped this move: never undo it; and never queue a motion
                # command on a dead link (a client library would replay it on reconnection)
                return
            try:
                self._link.publish(
                    self.profile.topics.cmd_vel, TWIST, codecs.encode_twist(linear, angular)
                )
            except Exception as exc:  # a dead link: the robot's own cmd_vel timeout applies
                log.warning("could not publish on %s: %s", self.profile.topics.cmd_vel, exc)

    def _halt_motion(self) -> None:
        """Zero velocity and cancel the goal in flight (safe to call any time)."""
        self._twist(0.0, 0.0)
        goal = self._goal
        if goal is not None:
            self._goal = None
            try:
                self._link.cancel_goal(self.profile.topics.navigate_action, goal)
            except Exception as exc:
                log.warning("could not cancel goal %s: %s", goal, exc)

    # -- NavEnv -------------------------------------------------------------------------------
    @property
    def intrinsics(self) -> Intrinsics:
        """From ``camera_info`` (waits up to ``safety.frame_timeout_s`` for the first one)."""
        if not self._info_ready.wait(self.profile.safety.frame_timeout_s):
            raise RobotConnectionError(
                f"no valid CameraInfo on {self.profile.topics.camera_info} within "
                f"{self.profile.safety.frame_timeout_s:g} s; {LAUNCH_HINT}"
            )
        assert self._intrinsics is not None
        return self._intrinsics

    @property
    def camera_height(self) -> float:
        """From the profile (``camera.height_m``)."""
        return self.profile.camera.height_m

    @property
    def depth_range(self) -> tuple[float, float]:
        """From the profile (``camera.min_depth``, ``camera.max_depth``)."""
        return (self.profile.camera.min_depth, self.profile.camera.max_depth)

    def reset(self, episode: Episode) -> Observation:
        """Begin an episode where the robot stands: the first synchronised observation."""
        if self._estop_active:
            raise RobotHaltedError("the e-stop is pressed: release it to start an episode")
        self._halted = None
        self._abort.clear()
        self._steps = 0
        self._max_steps = episode.max_steps
        self._path_length = 0.0
        self._stop_called = False
        self._last_obs = None
        self._last_stamp = -math.inf
        _ = self.intrinsics  # camera_info first: images are checked against it
        obs = self._next_observation(received_after=-math.inf)
        self._done = False
        return obs

    def step(self, action: Action) -> Observation:
        """Execute one action on the robot and return the next observation."""
        if self._done or self._last_obs is None:
            raise RobotError("step() on a finished episode or before reset(); call reset first")
        action = Action(action)
        if self._halted is not None:
            self._stop_robot()
            self._done = True
            raise RobotHaltedError(f"the robot was halted: {self._halted}")
        self._steps += 1
        if action == Action.STOP:
            self._stop_robot()
            self._stop_called = True
            self._done = True
            self._status("stop")
            obs = self._last_obs
            fresh = self._sync.latest(newer_than=self._last_stamp)
            if fresh is not None:
                obs = self._try_observe(fresh) or obs
            return dataclasses.replace(obs, step=self._steps)
        self._abort.clear()
        self._moving.set()
        try:
            if self.profile.motion.mode == "waypoint":
                self._move_waypoint(action)
            else:
                self._move_discrete(action)
        finally:  # an exception or Ctrl-C inside a move still stops the robot
            self._moving.clear()
            self._halt_motion()
        done_at = time.monotonic()
        if self._abort.is_set():
            log.warning("move %s interrupted: %s", action.name, self._abort_reason)
        if self._halted is not None:
            self._done = True
            raise RobotHaltedError(f"the robot was halted: {self._halted}")
        if self.profile.motion.settle_s:
            time.sleep(self.profile.motion.settle_s)
        obs = self._next_observation(received_after=done_at)
        if self._steps >= self._max_steps:
            self._done = True
            self._status("end")
        return obs

    def _status(self, text: str) -> None:
        """Tell whoever listens on the status topic: ``stop`` (STOP called) or ``end`` (the
        budget ran out). A simulator behind the bridge ends its episode on them."""
        topic = self.profile.topics.status
        if topic is not None:
            try:
                self._link.publish(topic, STRING, {"data": text})
            except Exception as exc:
                log.warning("could not publish on %s: %s", topic, exc)

    @property
    def done(self) -> bool:
        """Whether the episode ended (STOP, the step budget, a halt)."""
        return self._done

    @property
    def steps(self) -> int:
        """Actions executed in this episode."""
        return self._steps

    @property
    def path_length(self) -> float:
        """Summed distance between consecutive observed (odometry) positions."""
        return self._path_length

    def distance_to_goal(self) -> float:
        """Unknown on a robot: ``nan``."""
        return math.nan

    @property
    def stop_called(self) -> bool:
        """Whether the agent called STOP."""
        return self._stop_called

    @property
    def connected(self) -> bool:
        """Whether the rosbridge connection is up now."""
        return self._link.connected

    @property
    def halted(self) -> str | None:
        """Why the robot was halted in this episode (``None``: it was not)."""
        return self._halted

    @property
    def last_feedback(self) -> dict[str, Any]:
        """The last NavigateToPose feedback (waypoint mode)."""
        return dict(self._feedback)

    def close(self) -> None:
        """Stop the robot, end the watchdog, close the link. Safe to call twice."""
        if self._closed.is_set():
            return
        self._stop_robot()
        self._closed.set()
        self._link.close()

    def __enter__(self) -> RobotEnv:
        return self

    def __exit__(self, *_exc: object) -> None:
        self.close()

    # -- motion -------------------------------------------------------------------------------
    def _stop_robot(self) -> None:
        for _ in range(3):  # a dropped message must not leave the robot moving
            self._halt_motion()

    def _move_discrete(self, action: Action) -> None:
        m = self.profile.motion
        if action == Action.MOVE_FORWARD:
            linear, angular, amount = m.linear_speed, 0.0, m.forward_step_m
            nominal = amount / m.linear_speed
        else:
            sign = 1.0 if action == Action.TURN_LEFT else -1.0
            linear, angular, amount = 0.0, sign * m.angular_speed, m.turn_angle
            nominal = amount / m.angular_speed
        period = 1.0 / m.control_rate_hz
        if m.discrete_control == "timed":
            end = time.monotonic() + nominal
            while not self._abort.is_set():
                left = end - time.monotonic()
                if left <= 0:
                    break
                self._twist(linear, angular)
                time.sleep(min(period, left))
            return
        start = self._sync.latest_pose()
        if start is None:
            raise RobotConnectionError("no odometry to close the move on")
        p0 = start[1]
        tol = m.position_tolerance_m if linear else math.radians(m.yaw_tolerance_deg)
        deadline = time.monotonic() + m.move_timeout_factor * nominal + 2 * period
        while not self._abort.is_set():
            cur = self._sync.latest_pose()
            pose = p0 if cur is None else cur[1]
            progress = pose.distance_to(p0) if linear else abs(wrap_angle(pose.yaw - p0.yaw))
            if progress >= amount - tol:
                return
            if time.monotonic() > deadline:
                log.info(
                    "%s: odometry shows %.3f of %.3f after %.2f s: stopping (blocked?)",
                    action.name,
                    progress,
                    amount,
                    m.move_timeout_factor * nominal,
                )
                return
            sent = time.monotonic()
            self._twist(linear, angular)
            self._sync.wait_pose(period, received_after=sent)

    def _move_waypoint(self, action: Action) -> None:
        m = self.profile.motion
        assert self._last_obs is not None
        goal_pose = None
        if m.waypoint_target == "path" and self.waypoint_source is not None:
            path = self.waypoint_source()
            if path is not None:
                # a first segment shorter than one step would be a goal Nav2 calls reached
                # where the robot stands (its goal tolerance): the action's pose instead
                goal_pose = path_waypoint(path, m.waypoint_lookahead_m, min_m=m.forward_step_m)
        if goal_pose is None:
            goal_pose = target_pose(self._last_obs.pose, action, m.forward_step_m, m.turn_angle)
        else:
            self.waypoint_goals += 1
        finished = threading.Event()
        outcome: dict[str, Any] = {}

        def on_result(status: int, values: dict[str, Any]) -> None:
            outcome["status"] = status
            outcome["values"] = values
            finished.set()

        def on_feedback(values: dict[str, Any]) -> None:
            self._feedback = values
            log.debug("NavigateToPose feedback: %s", values.get("distance_remaining"))

        goal = codecs.encode_navigate_goal(goal_pose, self._last_stamp, self.profile.goal_frame)
        if not self._link.connected:  # never queue a goal for a reconnection to replay
            self._emergency_stop("the rosbridge connection is down")
            return
        self._goal = self._link.send_goal(
            self.profile.topics.navigate_action, NAVIGATE, goal, on_result, on_feedback
        )
        deadline = time.monotonic() + m.goal_timeout_s
        while not finished.wait(0.02):
            if self._abort.is_set():
                return  # _emergency_stop cancelled the goal
            if time.monotonic() > deadline:
                log.warning("NavigateToPose goal not reached in %g s: cancelling", m.goal_timeout_s)
                return
        self._goal = None
        status = outcome.get("status")
        if status != GOAL_SUCCEEDED:
            log.info("NavigateToPose for %s ended with status %s", action.name, status)

    # -- observations -------------------------------------------------------------------------
    def _try_observe(self, frame: Frame) -> Observation | None:
        prev = self._last_obs.pose if self._last_obs is not None else None
        try:
            rgb, depth, _ = sanitize_observation(
                frame.rgb, frame.depth, frame.pose, prev, self.profile.safety.max_pose_jump_m
            )
            intr = self.intrinsics
            if depth.shape != (intr.height, intr.width):
                raise ObservationError(
                    f"image size {depth.shape} differs from camera_info's "
                    f"{(intr.height, intr.width)}",
                    field="depth",
                )
        except ObservationError as exc:
            self._reject("frame", exc)
            return None
        priv = self._privileged(frame.stamp) if self._privileged is not None else None
        obs = Observation(rgb=rgb, depth=depth, pose=frame.pose, step=self._steps, privileged=priv)
        if prev is not None:
            self._path_length += frame.pose.distance_to(prev)
        self._last_obs = obs
        self._last_stamp = frame.stamp
        return obs

    def _next_observation(self, *, received_after: float) -> Observation:
        timeout = self.profile.safety.frame_timeout_s
        deadline = time.monotonic() + timeout
        newer_than = self._last_stamp
        while True:
            left = deadline - time.monotonic()
            frame = self._sync.wait(
                max(left, 0.0), newer_than=newer_than, received_after=received_after
            )
            if frame is None:
                up = "up" if self._link.connected else "down"
                raise RobotConnectionError(
                    f"no fresh synchronised RGB-D frame with odometry within {timeout:g} s "
                    f"(connection {up}; topics {self.profile.topics.color}, "
                    f"{self.profile.topics.depth}, "
                    f"{self.profile.topics.odometry or self.profile.topics.tf}); the robot is "
                    f"stopped"
                )
            obs = self._try_observe(frame)
            if obs is not None:
                return obs
            newer_than = frame.stamp


def robot_episode(
    instruction: str,
    goal: Goal,
    start: Pose,
    *,
    max_steps: int = 500,
    episode_id: str = "robot",
) -> Episode:
    """An :class:`Episode` for a robot run or a replay: no house, no known targets.

    The runner and the agent need an episode; on a robot nothing about the targets is
    known, so ``target_ids`` / ``view_points`` are placeholders (the start position) that
    nothing reads (``distance_to_goal`` is ``nan``), marked ``info["robot"] = True``.
    """
    return Episode(
        episode_id=episode_id,
        house=HouseRef(path="robot"),
        start=start,
        instruction=instruction,
        granularity=goal.granularity,
        goal=goal,
        target_ids=("unknown",),
        view_points=((start.x, start.y),),
        geodesic_distance=0.0,
        max_steps=max_steps,
        info={"robot": True},
    )
