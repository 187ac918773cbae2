"""Discrete path follower: turns a planned path into MOVE_FORWARD / TURN_LEFT / TURN_RIGHT.

The agent only has 30° turns and 0.25 m steps, so following a path means aiming at a point
``lookahead`` metres ahead on it (pure pursuit, discretised): turn while the heading error
exceeds ``turn_threshold_deg``, otherwise step forward.  It never returns ``STOP``: whether
the agent has arrived is the caller's decision.

Stuck detection watches the recent pose history: forward moves attempted but (almost) no net
displacement over ``stuck_window`` steps means the agent is pressed against something the map
does not show; a fixed recovery sequence (turn 90° away, step forward, alternating sides on
repeated sticks) gets it free deterministically.
"""

from __future__ import annotations

import itertools
import logging
import math
from collections import deque

from ..core.config import PlannerConfig
from ..core.errors import InputError
from ..core.types import Action, Pose, wrap_angle
from .planner import Path

log = logging.getLogger(__name__)

XY = tuple[float, float]


class Controller:
    """Follows a :class:`~sapnav_bt.mapping.planner.Path` with discrete actions.

    ``config`` gives ``lookahead``, ``turn_threshold_deg``, ``stuck_window`` and
    ``stuck_min_progress``.  Keywords: ``stuck_min_forward`` (forward moves in the window
    needed to call it stuck; default a third of the window, at least 2) and
    ``recovery_forward_steps`` (forward steps after the recovery turn; 2).
    """

    def __init__(
        self,
        config: PlannerConfig,
        turn_angle_deg: float = 30.0,
        forward_step: float = 0.25,
        *,
        stuck_min_forward: int | None = None,
        recovery_forward_steps: int = 2,
    ) -> None:
        if not 0.0 < turn_angle_deg <= 180.0:
            raise InputError(f"must be in (0, 180], got {turn_angle_deg}", field="turn_angle_deg")
        if not forward_step > 0.0:
            raise InputError(f"must be > 0, got {forward_step}", field="forward_step")
        if recovery_forward_steps < 0:
            raise InputError(
                f"must be >= 0, got {recovery_forward_steps}", field="recovery_forward_steps"
            )
        self.config = config
        self.turn_angle_deg = float(turn_angle_deg)
        self.forward_step = float(forward_step)
        window = config.stuck_window
        self.stuck_min_forward = (
            max(2, window // 3) if stuck_min_forward is None else int(stuck_min_forward)
        )
        self.recovery_forward_steps = int(recovery_forward_steps)
        self._history: deque[tuple[Pose, Action]] = deque(maxlen=window)
        self._recovery: deque[Action] = deque()
        self._sticks = 0

    # -- following ------------------------------------------------------------------------
    def lookahead_point(self, pose: Pose, path: Path) -> XY:
        """The point ``lookahead`` metres along the path past the pose's projection onto it."""
        pts = path.waypoints
        if len(pts) == 1:
            return pts[0]
        best_d = math.inf
        best_s = 0.0
        s_acc = 0.0
        for (x0, y0), (x1, y1) in itertools.pairwise(pts):
            dx, dy = x1 - x0, y1 - y0
            seg2 = dx * dx + dy * dy
            t = 0.0 if seg2 == 0.0 else ((pose.x - x0) * dx + (pose.y - y0) * dy) / seg2
            t = min(max(t, 0.0), 1.0)
            d = math.hypot(x0 + t * dx - pose.x, y0 + t * dy - pose.y)
            if d < best_d - 1e-9:
                best_d = d
                best_s = s_acc + t * math.sqrt(seg2)
            s_acc += math.sqrt(seg2)
        return path.point_at(best_s + self.config.lookahead)

    def next_action(self, pose: Pose, path: Path) -> Action:
        """The action that follows ``path`` from ``pose`` (never ``STOP``).

        At the path's very end (look-ahead point on the agent) it turns in place rather than
        step into whatever lies beyond.
        """
        tx, ty = self.lookahead_point(pose, path)
        if math.hypot(tx - pose.x, ty - pose.y) < 1e-6:
            return Action.TURN_LEFT
        err = self._heading_error(pose, (tx, ty))
        if abs(err) > math.radians(self.config.turn_threshold_deg):
            return Action.TURN_LEFT if err > 0.0 else Action.TURN_RIGHT
        return Action.MOVE_FORWARD

    def face(self, pose: Pose, target_xy: XY) -> Action | None:
        """A turn toward ``target_xy``, or None once within half a turn step of facing it."""
        if math.hypot(target_xy[0] - pose.x, target_xy[1] - pose.y) < 1e-9:
            return None
        err = self._heading_error(pose, target_xy)
        if abs(err) <= math.radians(self.turn_angle_deg) / 2.0 + 1e-9:
            return None
        return Action.TURN_LEFT if err > 0.0 else Action.TURN_RIGHT

    @staticmethod
    def _heading_error(pose: Pose, target: XY) -> float:
        """Counter-clockwise angle (radians, in (-pi, pi]) from the heading to the target."""
        bearing = math.atan2(target[1] - pose.y, target[0] - pose.x)
        return wrap_angle(bearing - pose.yaw)

    # -- stuck detection and recovery ------------------------------------------------------
    def observe(self, pose: Pose, action: Action) -> None:
        """Record the pose at which ``action`` was taken (call once per step)."""
        self._history.append((pose, action))

    def is_stuck(self) -> bool:
        """Whether the last ``stuck_window`` steps tried to move forward but went nowhere.

        Needs a full window, at least ``stuck_min_forward`` forward moves in it, and a net
        displacement (first to last recorded pose) below ``stuck_min_progress``; in-place
        turns (panoramas, snapshots) therefore never count as stuck.
        """
        h = self._history
        if len(h) < self.config.stuck_window:
            return False
        forward = sum(1 for _, a in h if a == Action.MOVE_FORWARD)
        if forward < self.stuck_min_forward:
            return False
        return h[0][0].distance_to(h[-1][0]) < self.config.stuck_min_progress

    @property
    def in_recovery(self) -> bool:
        """Whether a recovery sequence has actions left."""
        return bool(self._recovery)

    def recovery_action(self) -> Action:
        """The next action of the recovery sequence, starting a new sequence if none runs.

        A sequence is: turn 90° (rounded to whole turn steps) to the left on odd sticks and to
        the right on even ones, then ``recovery_forward_steps`` forward moves.  Starting one
        clears the pose history, so stuck detection restarts after the recovery.
        """
        if not self._recovery:
            self._sticks += 1
            turn = Action.TURN_LEFT if self._sticks % 2 == 1 else Action.TURN_RIGHT
            n_turns = max(1, round(90.0 / self.turn_angle_deg))
            self._recovery.extend([turn] * n_turns)
            self._recovery.extend([Action.MOVE_FORWARD] * self.recovery_forward_steps)
            self._history.clear()
            log.info("stuck (%d): recovery %s", self._sticks, [a.name for a in self._recovery])
        return self._recovery.popleft()

    @property
    def sticks(self) -> int:
        """How many recovery sequences have been started since the last reset."""
        return self._sticks

    def reset(self) -> None:
        """Forget the history, any running recovery and the stick count (new episode)."""
        self._history.clear()
        self._recovery.clear()
        self._sticks = 0
