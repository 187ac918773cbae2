"""Tests of the discrete path follower and its stuck recovery (sapnav_bt.mapping.controller)."""

from __future__ import annotations

import math

import pytest

from sapnav_bt.core.config import PlannerConfig
from sapnav_bt.core.types import Action, Pose
from sapnav_bt.mapping.controller import Controller
from sapnav_bt.mapping.planner import Path


def straight(x0: float, y0: float, x1: float, y1: float) -> Path:
    return Path([(x0, y0), (x1, y1)], math.hypot(x1 - x0, y1 - y0), True, 0.0)


def step(pose: Pose, action: Action, turn_deg: float = 30.0, fwd: float = 0.25) -> Pose:
    """Ideal discrete dynamics (no collisions)."""
    if action == Action.MOVE_FORWARD:
        return Pose(x=pose.x + fwd * math.cos(pose.yaw), y=pose.y + fwd * math.sin(pose.yaw),
                    yaw=pose.yaw)  # fmt: skip
    if action == Action.TURN_LEFT:
        return Pose(x=pose.x, y=pose.y, yaw=pose.yaw + math.radians(turn_deg))
    if action == Action.TURN_RIGHT:
        return Pose(x=pose.x, y=pose.y, yaw=pose.yaw - math.radians(turn_deg))
    return pose


@pytest.fixture
def ctrl() -> Controller:
    return Controller(PlannerConfig())


def test_turns_toward_a_waypoint_behind(ctrl: Controller) -> None:
    path = straight(0.0, 0.0, -3.0, 0.1)  # behind, slightly to the left
    assert ctrl.next_action(Pose(x=0.0, y=0.0, yaw=0.0), path) == Action.TURN_LEFT
    path = straight(0.0, 0.0, -3.0, -0.1)  # behind, slightly to the right
    assert ctrl.next_action(Pose(x=0.0, y=0.0, yaw=0.0), path) == Action.TURN_RIGHT
    path = straight(0.0, 0.0, 0.0, 3.0)  # to the left (90° counter-clockwise)
    assert ctrl.next_action(Pose(x=0.0, y=0.0, yaw=0.0), path) == Action.TURN_LEFT


def test_moves_forward_when_aligned_within_threshold(ctrl: Controller) -> None:
    path = straight(0.0, 0.0, 3.0, 0.0)
    for deg in (0.0, 10.0, -14.0):
        pose = Pose(x=0.0, y=0.0, yaw=math.radians(deg))
        assert ctrl.next_action(pose, path) == Action.MOVE_FORWARD
    assert ctrl.next_action(Pose(x=0.0, y=0.0, yaw=math.radians(20.0)), path) == Action.TURN_RIGHT
    assert ctrl.next_action(Pose(x=0.0, y=0.0, yaw=math.radians(-20.0)), path) == Action.TURN_LEFT


def test_never_stops_and_follows_an_l_shaped_path(ctrl: Controller) -> None:
    path = Path([(0.0, 0.0), (3.0, 0.0), (3.0, 3.0)], 6.0, True, 6.0)
    pose = Pose(x=0.0, y=0.0, yaw=math.pi)  # facing away
    for _ in range(60):
        a = ctrl.next_action(pose, path)
        assert a != Action.STOP
        pose = step(pose, a)
        if math.hypot(pose.x - 3.0, pose.y - 3.0) < 0.3:
            break
    assert math.hypot(pose.x - 3.0, pose.y - 3.0) < 0.3
    # the look-ahead point is on the path past the projection
    assert ctrl.lookahead_point(Pose(x=1.0, y=0.2), path) == pytest.approx((1.5, 0.0))
    assert ctrl.lookahead_point(Pose(x=2.9, y=0.0), path) == pytest.approx((3.0, 0.4))


def test_face(ctrl: Controller) -> None:
    pose = Pose(x=1.0, y=1.0, yaw=0.0)
    assert ctrl.face(pose, (5.0, 1.0)) is None
    assert ctrl.face(pose, (5.0, 1.0 + 4.0 * math.tan(math.radians(14.0)))) is None
    assert ctrl.face(pose, (5.0, 1.0 + 4.0 * math.tan(math.radians(16.0)))) == Action.TURN_LEFT
    assert ctrl.face(pose, (1.0, -3.0)) == Action.TURN_RIGHT
    assert ctrl.face(pose, (1.0, 1.0)) is None
    # turning as told converges to facing
    for _ in range(12):
        a = ctrl.face(pose, (-2.0, -2.5))
        if a is None:
            break
        pose = step(pose, a)
    assert ctrl.face(pose, (-2.0, -2.5)) is None


def test_stuck_after_blocked_forward_moves(ctrl: Controller) -> None:
    pose = Pose(x=2.0, y=2.0, yaw=0.3)
    for i in range(ctrl.config.stuck_window):
        assert not ctrl.is_stuck()
        # pressed against a wall: forward does nothing but a little jitter
        ctrl.observe(Pose(x=pose.x + 0.01 * (i % 2), y=pose.y, yaw=pose.yaw), Action.MOVE_FORWARD)
    assert ctrl.is_stuck()


def test_not_stuck_during_progress_or_panorama(ctrl: Controller) -> None:
    pose = Pose(x=0.0, y=0.0, yaw=0.0)
    for _ in range(40):  # normal progress
        ctrl.observe(pose, Action.MOVE_FORWARD)
        pose = step(pose, Action.MOVE_FORWARD)
        assert not ctrl.is_stuck()
    ctrl.reset()
    for _ in range(24):  # in-place panorama: no forward moves at all
        ctrl.observe(pose, Action.TURN_LEFT)
        pose = step(pose, Action.TURN_LEFT)
        assert not ctrl.is_stuck()
    ctrl.reset()
    for i in range(30):  # turning toward a path then walking: one or two forward moves
        a = Action.MOVE_FORWARD if i % 6 == 5 else Action.TURN_LEFT
        ctrl.observe(pose, a)
        pose = step(pose, a)
        assert not ctrl.is_stuck()


def test_recovery_sequence_is_deterministic_and_alternates() -> None:
    def run(c: Controller) -> list[Action]:
        out: list[Action] = []
        for _stick in range(3):
            for _ in range(c.config.stuck_window):
                c.observe(Pose(x=1.0, y=1.0), Action.MOVE_FORWARD)
            assert c.is_stuck()
            out.append(c.recovery_action())
            assert not c.is_stuck()  # history cleared when a recovery starts
            while c.in_recovery:
                out.append(c.recovery_action())
        return out

    a, b = Controller(PlannerConfig()), Controller(PlannerConfig())
    seq = run(a)
    assert seq == run(b)
    left, right, fwd = Action.TURN_LEFT, Action.TURN_RIGHT, Action.MOVE_FORWARD
    assert seq == [left] * 3 + [fwd] * 2 + [right] * 3 + [fwd] * 2 + [left] * 3 + [fwd] * 2
    assert a.sticks == 3
    a.reset()
    assert a.sticks == 0 and not a.in_recovery
    # after a reset the first recovery turns left again
    assert a.recovery_action() == left


def test_turn_step_rounding_and_validation() -> None:
    c = Controller(PlannerConfig(), turn_angle_deg=45.0)
    assert [c.recovery_action() for _ in range(4)] == [Action.TURN_LEFT] * 2 + [
        Action.MOVE_FORWARD
    ] * 2
    with pytest.raises(ValueError, match="turn_angle_deg"):
        Controller(PlannerConfig(), turn_angle_deg=0.0)
    with pytest.raises(ValueError, match="forward_step"):
        Controller(PlannerConfig(), forward_step=-1.0)
