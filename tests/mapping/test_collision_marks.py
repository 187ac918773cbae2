"""Blocked forward moves leave a mark in the map; narrow seen-free gaps still give frontiers."""

from __future__ import annotations

import math

import numpy as np

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Action, Intrinsics, Observation, Pose
from sapnav_bt.mapping.world import TIGHT_FRONTIER_IDS, WorldModel


def _world(**obstacles: object) -> WorldModel:
    cfg = SapNavConfig.from_dict({"mapping": {"obstacles": obstacles}})
    return WorldModel(cfg, Intrinsics(), 0.88, (0.5, 5.0), Pose(x=0.0, y=0.0, yaw=0.0))


def _blind(pose: Pose, step: int) -> Observation:
    """An observation whose depth shows nothing (every pixel invalid)."""
    intr = Intrinsics()
    return Observation(
        rgb=np.zeros((intr.height, intr.width, 3), np.uint8),
        depth=np.zeros((intr.height, intr.width), np.float32),
        pose=pose,
        step=step,
    )


def _obstacle_at(world: WorldModel, x: float, y: float) -> bool:
    r, c = world.maps.spec.cell_of(x, y)
    return bool(world.maps["obstacle"][r, c])


def test_a_blocked_forward_move_marks_the_spot_in_front_and_widens_when_repeated() -> None:
    world = _world()
    res = world.maps.spec.resolution
    pose = Pose(x=1.0, y=1.0, yaw=0.0)
    world.update(_blind(pose, 0))
    assert not world.maps["obstacle"].any()
    ahead = world.config.agent.radius + res
    widths = []
    for step in (1, 2, 3):
        world.note_action(pose, Action.MOVE_FORWARD)
        world.update(_blind(pose, step))  # the pose did not change: blocked
        widths.append(int(world.maps["obstacle"].sum()))
    assert world.collisions_seen == 3 and world.collision_cells == widths[-1]
    assert _obstacle_at(world, pose.x + ahead, pose.y)  # just beyond the footprint
    assert widths[0] == 1 and widths[0] < widths[1] < widths[2]  # one cell, then wider
    # navigable space keeps its clearance from the mark
    r, c = world.maps.spec.cell_of(pose.x + ahead - 0.1, pose.y)
    assert not world.maps["navigable"][r, c]
    # a move that succeeds resets the width: the next collision elsewhere starts narrow
    moved = Pose(x=1.0, y=3.0, yaw=math.pi / 2)
    world.note_action(pose, Action.MOVE_FORWARD)
    world.update(_blind(moved, 4))
    before = int(world.maps["obstacle"].sum())
    world.note_action(moved, Action.MOVE_FORWARD)
    world.update(_blind(moved, 5))
    assert int(world.maps["obstacle"].sum()) == before + 1
    assert _obstacle_at(world, moved.x, moved.y + ahead)


def test_turns_and_collision_marking_switched_off_mark_nothing() -> None:
    world = _world(mark_collisions=False)
    pose = Pose(x=0.0, y=0.0, yaw=0.3)
    world.update(_blind(pose, 0))
    world.note_action(pose, Action.MOVE_FORWARD)
    world.update(_blind(pose, 1))
    assert world.collisions_seen == 1 and not world.maps["obstacle"].any()
    on = _world()
    on.update(_blind(pose, 0))
    on.note_action(pose, Action.TURN_LEFT)  # a turn never moves the agent: not a collision
    on.update(_blind(pose, 1))
    assert on.collisions_seen == 0 and not on.maps["obstacle"].any()


def _gap_world(**obstacles: object) -> WorldModel:
    """Explored free floor west of x = 1 m; eastwards only a 0.44 m-wide seen-free gap
    between two obstacle rows leads on to unknown space. The body (0.36 m) fits; with the
    0.07 m safety margin the gap closes."""
    world = _world(**obstacles)
    m = world.maps
    spec = m.spec
    res = spec.resolution
    xs = spec.origin_x + (np.arange(spec.cols) + 0.5) * res
    ys = spec.origin_y + (np.arange(spec.rows) + 0.5) * res
    gx, gy = np.meshgrid(xs, ys)
    room = (gx > -2.0) & (gx < 1.0) & (np.abs(gy) < 2.0)
    gap = (gx >= 1.0) & (gx < 2.0) & (np.abs(gy) < 0.22)
    walls = (gx >= 1.0) & (gx < 2.0) & (np.abs(gy) >= 0.22) & (np.abs(gy) < 0.27)
    m["explored"][...] = room | gap
    m["free_seen"][...] = room | gap
    m["obstacle"][...] = walls
    world.obstacles._update_navigable(slice(0, spec.rows), slice(0, spec.cols))
    world.invalidate_frontiers()
    return world


def test_a_gap_inside_the_margin_gives_a_frontier_on_the_layer_without_it() -> None:
    # the gap's end is as wide as the body's free play (2 cells): count frontiers that short
    world = _gap_world(frontier_min_cells=2)
    east = [f for f in world.frontiers() if f.waypoint[0] > 1.5]
    assert east == []  # the margin closed the gap: no ordinary frontier beyond it
    tight = [f for f in world.tight_frontiers() if f.waypoint[0] > 1.5]
    assert len(tight) == 1 and tight[0].id >= TIGHT_FRONTIER_IDS
    assert abs(tight[0].waypoint[1]) < 0.1 and tight[0].waypoint[0] > 1.9  # the gap's end
    assert world.best_frontier(None, tight_layer=True) is not None
    assert _gap_world(frontier_min_cells=2, tight_frontiers=False).tight_frontiers() == []
