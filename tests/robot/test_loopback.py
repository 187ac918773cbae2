"""End to end through the loopback rosbridge server: the same episode as the direct run, in
both action modes, and the safety behaviour (stale sensors, a dropped connection, malformed
messages, the e-stop, an interrupt inside a move)."""

from __future__ import annotations

import logging
import math
import time
from typing import Any

import pytest

from sapnav_bt.core.errors import RobotConnectionError, RobotHaltedError
from sapnav_bt.core.types import Action

pytestmark = pytest.mark.timeout(120)


def _settled(server: Any, quiet_s: float = 0.2, timeout: float = 5.0) -> list[Any]:
    """The twists the server received, once none arrived for ``quiet_s`` (commands travel
    through the client's network thread: one published just now may still be in flight)."""
    deadline = time.monotonic() + timeout
    seen, since = len(server.twists), time.monotonic()
    while time.monotonic() < deadline:
        time.sleep(0.02)
        if len(server.twists) != seen:
            seen, since = len(server.twists), time.monotonic()
        elif time.monotonic() - since >= quiet_s and seen:
            break
    return list(server.twists)


def _sim_result(server: Any) -> Any:
    from sapnav_bt.eval.metrics import episode_result_from_env

    return episode_result_from_env(server.env, server.episode)


@pytest.mark.parametrize(
    "motion",
    [
        {"mode": "discrete", "discrete_control": "odometry"},
        {"mode": "discrete", "discrete_control": "timed", "topics": {"odometry": None}},
        {"mode": "waypoint", "waypoint_target": "action"},
        {"mode": "discrete", "bridge": {"transport": "cbor"}},
        {
            "mode": "waypoint",
            "waypoint_target": "action",
            "bridge": {"transport": "cbor"},
            "topics": {"odometry": None},
        },
    ],
    ids=["discrete-odometry", "discrete-timed-tf", "waypoint", "cbor-discrete", "cbor-waypoint-tf"],
)
def test_episode_through_the_bridge_matches_the_direct_run(
    bridge: Any, profile_for: Any, direct: Any, run_through: Any, motion: dict[str, Any]
) -> None:
    assert direct.result.success and 10 < direct.result.steps < 60  # a short, easy episode
    server, env = bridge(profile_for(**dict(motion)))
    result, actions = run_through(server, env)
    assert result.error is None, result.error
    assert actions == list(direct.actions)  # the same decisions, step by step
    assert server.actions == list(direct.actions)  # and the simulator applied exactly them
    sim = _sim_result(server)
    assert sim.success == direct.result.success
    assert sim.steps == direct.result.steps
    assert math.isclose(sim.path_length, direct.result.path_length)
    assert math.isclose(sim.distance_to_goal, direct.result.distance_to_goal)
    assert result.stop_called and result.steps == direct.result.steps
    assert math.isnan(env.distance_to_goal())  # no ground truth on the robot side
    if motion["mode"] == "waypoint":
        assert len(server.goals) == sum(a != Action.STOP for a in actions)
        assert all(status == 4 or blocked for (_, _, status), blocked in _goal_outcomes(server))
        assert server.twists and all(v == 0 and w == 0 for _, v, w in server.twists)
    else:
        assert not server.goals
        assert any(v > 0 for _, v, _ in server.twists)
        assert max(abs(v) for _, v, _ in server.twists) <= 2.5  # the profile's speed
    assert _settled(server)[-1][1:] == (0.0, 0.0)  # left stopped
    subs = server.subscriptions()
    t = env.profile.topics
    images = "cbor" if env.profile.bridge.transport == "cbor" else "none"
    assert subs[t.color] == [images] and subs[t.depth] == [images]
    assert subs[t.camera_info] == ["none"]  # small messages stay JSON
    assert subs[t.odometry or t.tf] == ["none"]


@pytest.mark.parametrize("transport", ["roslibpy", "cbor"])
def test_waypoint_mode_sends_the_planners_next_waypoints_and_succeeds_like_the_direct_run(
    bridge: Any, profile_for: Any, direct: Any, run_through: Any, transport: str
) -> None:
    """``waypoint_target: path`` (the default): a path step becomes a NavigateToPose goal on
    the path's first straight segment, up to ``waypoint_lookahead_m`` ahead, so the robot
    covers the way in fewer, longer moves; the episode ends with the same success."""
    server, env = bridge(profile_for(mode="waypoint", bridge={"transport": transport}))
    result, actions = run_through(server, env)
    assert result.error is None, result.error
    sim = _sim_result(server)
    assert sim.success == direct.result.success and result.stop_called
    assert env.waypoint_goals > 0  # path waypoints were sent …
    assert len(server.goals) == sum(a != Action.STOP for a in actions)
    reaches = [
        math.hypot(g.x - p.x, g.y - p.y)
        for (_, g, _), p in zip(server.goals, server.goal_starts, strict=True)
    ]
    assert max(reaches) > 0.5  # … farther than one 0.25 m step
    assert max(reaches) <= env.profile.motion.waypoint_lookahead_m + 1e-6  # never past it
    # fewer ticks for the same way (a goal "reached" without moving once made it 500 ticks)
    assert len(actions) < direct.result.steps
    assert _settled(server)[-1][1:] == (0.0, 0.0)


def test_path_waypoint_stays_on_the_first_segment() -> None:
    from sapnav_bt.robot.env import path_waypoint

    wp = path_waypoint([(0.0, 0.0), (0.5, 0.0), (0.5, 3.0)], lookahead=1.0)
    assert wp is not None and (wp.x, wp.y, wp.yaw) == (0.5, 0.0, 0.0)  # the corner, not past it
    wp = path_waypoint([(1.0, 1.0), (1.0, 4.0)], lookahead=0.75)
    assert wp is not None and (wp.x, wp.y) == (1.0, 1.75) and wp.yaw == pytest.approx(math.pi / 2)
    assert path_waypoint([(0.0, 0.0)], 1.0) is None
    assert path_waypoint([(0.0, 0.0), (0.01, 0.0)], 1.0) is None  # a degenerate segment


def _goal_outcomes(server: Any) -> list[tuple[Any, bool]]:
    """Each goal with whether its move was blocked (a collision aborts the goal)."""
    return [(g, g[2] == 6) for g in server.goals]


def _start(env: Any, episode: Any) -> Any:
    return env.reset(episode)


def test_stale_sensors_stop_the_robot_and_it_resumes(
    bridge: Any, profile_for: Any, episode: Any
) -> None:
    # a slow timed forward move (1 s) so the fault lands inside it
    profile = profile_for(
        discrete_control="timed", linear_speed=0.25, safety={"stale_after_s": 0.3}
    )
    server, env = bridge(profile, heartbeat_hz=20.0)
    _start(env, episode)
    server.pause_sensors(True)
    paused = time.monotonic()
    resumed: list[float] = []

    def resume_later() -> None:
        time.sleep(1.5)
        resumed.append(time.monotonic())
        server.pause_sensors(False)

    import threading

    threading.Thread(target=resume_later, daemon=True).start()
    obs = env.step(Action.MOVE_FORWARD)
    assert env.watchdog_stops == 1
    zero = [t for t, v, w in server.twists if v == 0 and w == 0 and t > paused]
    assert zero, "the watchdog sent no zero twist"
    # stale_after_s after the last frame (up to one 20 Hz heartbeat before the pause), plus
    # the watchdog's period and scheduling slack on a loaded machine
    assert 0.3 - 0.1 < zero[0] - paused < 0.3 + 0.7
    moving_after = [t for t, v, _ in server.twists if v > 0 and zero[0] < t < resumed[0]]
    assert not moving_after  # nothing moved it again while the sensors were stale
    assert obs.step == 1  # the step returned once fresh data came back


def test_sensors_that_never_come_back_end_the_step_with_a_clear_error(
    bridge: Any, profile_for: Any, episode: Any
) -> None:
    profile = profile_for(
        discrete_control="timed",
        linear_speed=0.25,
        safety={"stale_after_s": 0.3, "frame_timeout_s": 1.0},
    )
    server, env = bridge(profile)
    _start(env, episode)
    server.pause_sensors(True)
    with pytest.raises(RobotConnectionError, match="no fresh synchronised RGB-D frame"):
        env.step(Action.MOVE_FORWARD)
    assert _settled(server)[-1][1:] == (0.0, 0.0)


@pytest.mark.parametrize("transport", ["roslibpy", "cbor"])
def test_a_dropped_connection_reconnects_and_the_episode_goes_on(
    bridge: Any,
    profile_for: Any,
    episode: Any,
    caplog: pytest.LogCaptureFixture,
    transport: str,
) -> None:
    server, env = bridge(profile_for(bridge={"transport": transport}))
    first = _start(env, episode)
    with caplog.at_level(logging.INFO, logger="sapnav_bt.robot"):
        assert server.drop_connections() == 1
        deadline = time.monotonic() + 5
        while "lost: reconnecting" not in caplog.text and time.monotonic() < deadline:
            time.sleep(0.01)  # the client noticed the drop
        deadline = time.monotonic() + 10
        while not (server.connections == 1 and env.connected) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert server.connections == 1 and env.connected, "the bridge did not reconnect"
        obs = env.step(Action.TURN_LEFT)
    assert obs.step == 1
    assert obs.pose.yaw == pytest.approx(first.pose.yaw + math.radians(30))
    assert server.actions == [Action.TURN_LEFT]
    assert "connection to" in caplog.text and "lost: reconnecting" in caplog.text
    assert "is up" in caplog.text


@pytest.mark.parametrize(
    ("topic", "bad", "expected"),
    [
        ("color", {"encoding": "yuv422"}, "unsupported colour encoding 'yuv422'"),
        ("color", {"height": 121}, "bytes, expected step × height"),
        ("color", {"width": 161}, "less than width × bytes per pixel"),
        ("depth", {"data": "not base64!"}, "not valid base64"),
        ("odometry", {"nan_pose": True}, "not finite"),
    ],
)
def test_malformed_messages_are_rejected_with_a_clear_log_line(
    bridge: Any,
    profile_for: Any,
    episode: Any,
    caplog: pytest.LogCaptureFixture,
    topic: str,
    bad: dict[str, Any],
    expected: str,
) -> None:
    import json

    server, env = bridge(profile_for())
    _start(env, episode)
    frame = dict(server.frames())
    name = getattr(env.profile.topics, topic)
    msg = json.loads(frame[name])["msg"]
    if bad.get("nan_pose"):
        msg["pose"]["pose"]["position"]["x"] = math.nan
        msg["header"]["stamp"]["sec"] += 100  # newer than everything: would be used
    else:
        msg.update(bad)
    with caplog.at_level(logging.WARNING, logger="sapnav_bt.robot"):
        server.publish_raw(name, msg)
        deadline = time.monotonic() + 5
        while not env.rejected.get(name) and time.monotonic() < deadline:
            time.sleep(0.02)
    assert env.rejected.get(name) == 1
    assert f"rejected a message on {name}" in caplog.text and expected in caplog.text
    obs = env.step(Action.TURN_RIGHT)  # and the bridge goes on
    assert obs.step == 1 and math.isfinite(obs.pose.x)


def test_the_estop_halts_the_tree_and_stops_the_robot(
    bridge: Any, profile_for: Any, episode: Any
) -> None:
    server, env = bridge(profile_for())
    _start(env, episode)
    server.publish_raw(env.profile.topics.estop, {"data": True})
    deadline = time.monotonic() + 5
    while env.halted is None and time.monotonic() < deadline:
        time.sleep(0.02)
    with pytest.raises(RobotHaltedError, match="e-stop"):
        env.step(Action.MOVE_FORWARD)
    assert env.done
    assert server.actions == []  # the move never reached the robot
    twists = _settled(server)
    assert twists and twists[-1][1:] == (0.0, 0.0)
    with pytest.raises(RobotHaltedError, match="release it"):
        env.reset(episode)  # still pressed: no new episode


def test_an_interrupt_inside_a_move_leaves_the_robot_stopped(
    bridge: Any, profile_for: Any, episode: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    server, env = bridge(profile_for(discrete_control="timed", linear_speed=0.25))
    _start(env, episode)
    sent = {"n": 0}
    real_sleep = time.sleep

    def interrupting_sleep(seconds: float) -> None:  # Ctrl-C during the move
        sent["n"] += 1
        if sent["n"] == 3:
            raise KeyboardInterrupt
        real_sleep(seconds)

    monkeypatch.setattr("sapnav_bt.robot.env.time.sleep", interrupting_sleep)
    with pytest.raises(KeyboardInterrupt):
        env.step(Action.MOVE_FORWARD)
    monkeypatch.undo()
    deadline = time.monotonic() + 5
    while time.monotonic() < deadline and (not server.twists or server.twists[-1][1] != 0):
        time.sleep(0.02)
    assert any(v > 0 for _, v, _ in server.twists)
    assert server.twists[-1][1:] == (0.0, 0.0)
    env.close()
    assert server.twists[-1][1:] == (0.0, 0.0)


def test_no_motion_command_is_sent_or_queued_while_the_link_is_down(profile_for: Any) -> None:
    from sapnav_bt.robot.env import RobotEnv

    class DeadLink:
        """A link that is down: records what the bridge tried to publish."""

        def __init__(self) -> None:
            self.published: list[tuple[str, dict[str, Any]]] = []
            self.goals: list[dict[str, Any]] = []

        connected = False

        def subscribe(self, *_a: Any) -> None:
            pass

        def publish(self, topic: str, _t: str, msg: dict[str, Any]) -> None:
            self.published.append((topic, msg))

        def send_goal(self, _a: str, _t: str, goal: dict[str, Any], *_cb: Any) -> str:
            self.goals.append(goal)
            return "g"

        def cancel_goal(self, *_a: Any) -> None:
            pass

        def close(self) -> None:
            pass

    link = DeadLink()
    env = RobotEnv(profile_for(), link)
    env._twist(1.0, 0.0)
    env._twist(0.0, 0.0)
    assert [m["linear"]["x"] for t, m in link.published if t == "/cmd_vel"] == [0.0]
    env.close()
    assert all(m["linear"]["x"] == 0 for t, m in link.published if t == "/cmd_vel")
