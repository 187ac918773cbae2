"""SimEnv dynamics, bookkeeping and observations on a hand-built corridor house."""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

from sapnav_bt.core.config import CameraConfig, SapNavConfig
from sapnav_bt.core.env import NavEnv
from sapnav_bt.core.errors import SimulationError
from sapnav_bt.core.types import (
    Action,
    Episode,
    Goal,
    Granularity,
    HouseRef,
    Observation,
    Pose,
)
from sapnav_bt.sim.env import SimEnv, SimPrivileged
from sapnav_bt.sim.house import Area, House, HouseObject, Room, Wall
from sapnav_bt.sim.raster import WorldRaster

W, H = 64, 48


def corridor_house() -> House:
    """A straight 10 × 1.2 m hallway enclosed by 0.1 m walls (inner faces y = 0.05, 1.15)."""
    room = Room(id="hall", areas=[Area(type="hallway", rects=[(0.0, 0.0, 10.0, 1.2)])])
    t = 0.1
    walls = [
        Wall(id="s", x0=0.0, y0=0.0, x1=10.0, y1=0.0, thickness=t),
        Wall(id="n", x0=0.0, y0=1.2, x1=10.0, y1=1.2, thickness=t),
        Wall(id="w", x0=0.0, y0=0.0, x1=0.0, y1=1.2, thickness=t),
        Wall(id="e", x0=10.0, y0=0.0, x1=10.0, y1=1.2, thickness=t),
    ]
    # the episodes' target: a picture on the east wall (wall-mounted: it blocks no floor)
    picture = HouseObject(
        id="picture_0",
        category="picture",
        room="hall",
        x=9.9,
        y=0.6,
        width=0.6,
        depth=0.1,
        front_yaw=3.141593,
        bottom=1.2,
        top=1.7,
        colour="red",
        material="wood",
        size="medium",
        shape="rectangular",
        wall_mounted=True,
    )
    return House(rooms=[room], walls=walls, objects=[picture])


@dataclass(frozen=True)
class FakeOutput:
    rgb: np.ndarray[Any, np.dtype[np.uint8]]
    depth: np.ndarray[Any, np.dtype[np.float32]]
    depth_raw: np.ndarray[Any, np.dtype[np.float32]]
    instance: np.ndarray[Any, np.dtype[np.int32]]


class FakeRenderer:
    """Stand-in renderer: images that depend deterministically on the pose."""

    def __init__(self, raster: WorldRaster, camera: CameraConfig) -> None:
        self.shape = (camera.height, camera.width)
        self.calls = 0

    def render(self, pose: Pose) -> FakeOutput:
        self.calls += 1
        v = int(abs(pose.x * 100 + pose.y * 10 + pose.yaw * 7)) % 256
        rgb = np.full((*self.shape, 3), v, dtype=np.uint8)
        depth = np.full(self.shape, 1.0 + pose.x / 10.0, dtype=np.float32)
        return FakeOutput(rgb, depth, depth.copy(), np.ones(self.shape, dtype=np.int32))


def make_env(**sim: Any) -> SimEnv:
    cfg = SapNavConfig.from_dict({"camera": {"width": W, "height": H}, "sim": sim})
    return SimEnv(cfg, house_loader=lambda ref: corridor_house(), renderer_factory=FakeRenderer)


START = Pose(x=1.0, y=0.6, yaw=0.0)


def episode(start: Pose = START, max_steps: int = 500, seed: int = 7) -> Episode:
    return Episode(
        episode_id="e0",
        house=HouseRef(path="corridor.yaml"),
        start=start,
        instruction="Find the picture",
        granularity=Granularity.SCENE,
        goal=Goal(granularity=Granularity.SCENE, category="picture"),
        target_ids=("picture_0",),
        view_points=((9.0, 0.6),),
        geodesic_distance=8.0,
        max_steps=max_steps,
        seed=seed,
    )


def test_reset_returns_valid_observation() -> None:
    env = make_env()
    assert isinstance(env, NavEnv)
    obs = env.reset(episode())
    assert isinstance(obs, Observation)
    assert obs.rgb.shape == (H, W, 3) and obs.depth.shape == (H, W)
    assert obs.step == 0 and obs.pose == Pose(x=1.0, y=0.6, yaw=0.0)
    priv = obs.privileged
    assert isinstance(priv, SimPrivileged)
    assert priv.instance.dtype == np.int32 and priv.instance.shape == (H, W)
    assert priv.true_pose == env.pose and priv.episode.episode_id == "e0"
    assert env.intrinsics.width == W and env.camera_height == pytest.approx(0.88)
    assert env.depth_range == (0.5, 5.0)
    assert not env.done and env.steps == 0 and env.path_length == 0.0
    assert env.distance_to_goal() == pytest.approx(8.0, abs=0.1)


def test_forward_and_turns() -> None:
    env = make_env()
    env.reset(episode())
    obs = env.step(Action.MOVE_FORWARD)
    assert env.pose.x == pytest.approx(1.25) and env.pose.y == pytest.approx(0.6)
    assert obs.step == 1 and not env.collided
    env.step(Action.TURN_LEFT)
    assert env.pose.yaw == pytest.approx(math.radians(30))
    env.step(Action.TURN_RIGHT)
    env.step(Action.TURN_RIGHT)
    assert env.pose.yaw == pytest.approx(math.radians(-30))
    assert (env.pose.x, env.pose.y) == pytest.approx((1.25, 0.6))
    assert env.path_length == pytest.approx(0.25)
    assert len(env.trajectory) == 5


def test_wall_blocks_and_counts_collision() -> None:
    env = make_env()
    env.reset(episode(start=Pose(x=5.0, y=0.6, yaw=math.pi / 2)))
    env.step(Action.MOVE_FORWARD)  # 0.6 -> 0.85: still clear of the north wall (y < 0.97)
    assert env.pose.y == pytest.approx(0.85) and env.collisions == 0
    before = env.pose
    env.step(Action.MOVE_FORWARD)  # 0.85 -> 1.10 would hit the inflated wall
    assert env.collided and env.collisions == 1
    assert env.pose == before
    assert env.path_length == pytest.approx(0.25)  # the blocked move adds nothing
    assert env.steps == 2


def test_stop_ends_and_step_after_done_raises() -> None:
    env = make_env()
    env.reset(episode())
    env.step(Action.STOP)
    assert env.done and env.stop_called and env.steps == 1
    with pytest.raises(SimulationError):
        env.step(Action.MOVE_FORWARD)


def test_step_cap_ends_episode() -> None:
    env = make_env()
    env.reset(episode(max_steps=3))
    for _ in range(3):
        env.step(Action.TURN_LEFT)
    assert env.done and not env.stop_called and env.steps == 3
    with pytest.raises(SimulationError):
        env.step(Action.TURN_LEFT)


def test_distance_decreases_walking_to_goal() -> None:
    env = make_env()
    env.reset(episode())
    d = [env.distance_to_goal()]
    for _ in range(30):
        env.step(Action.MOVE_FORWARD)
        d.append(env.distance_to_goal())
    assert all(b < a for a, b in itertools.pairwise(d))
    assert d[-1] == pytest.approx(0.5, abs=0.05)  # 1.0 + 30 · 0.25 = 8.5; goal at 9.0
    assert env.path_length == pytest.approx(7.5)


def test_start_not_navigable_raises_or_snaps() -> None:
    env = make_env()
    with pytest.raises(SimulationError):
        env.reset(episode(start=Pose(x=5.0, y=0.02)))  # inside the wall
    obs = env.reset(episode(start=Pose(x=5.0, y=0.2)))  # 0.05 m from navigable space
    assert env.navgrid.is_navigable(env.pose.x, env.pose.y)
    assert obs.pose.distance_to(Pose(x=5.0, y=0.2)) <= 0.1


def test_same_seed_same_observations() -> None:
    actions = [Action.MOVE_FORWARD, Action.TURN_LEFT, Action.MOVE_FORWARD, Action.TURN_RIGHT]

    def run() -> list[tuple[Pose, bytes]]:
        env = make_env(odometry_noise=True)
        obs = env.reset(episode(seed=3))
        out = [(obs.pose, obs.rgb.tobytes())]
        for a in actions:
            obs = env.step(a)
            out.append((obs.pose, obs.rgb.tobytes()))
        return out

    assert run() == run()


def test_odometry_noise_moves_observed_pose_only() -> None:
    env = make_env(odometry_noise=True)
    env.reset(episode())
    for a in [Action.MOVE_FORWARD, Action.TURN_LEFT, Action.MOVE_FORWARD, Action.MOVE_FORWARD]:
        obs = env.step(a)
    true = env.pose
    assert obs.privileged.true_pose == true
    assert obs.pose != true
    assert obs.pose.distance_to(true) < 0.2
    # the true pose is exact dead reckoning of the actions
    yaw = math.radians(30)
    assert true.x == pytest.approx(1.25 + 0.5 * math.cos(yaw))
    assert true.y == pytest.approx(0.6 + 0.5 * math.sin(yaw))
    quiet = make_env()
    quiet.reset(episode())
    assert quiet.step(Action.MOVE_FORWARD).pose == quiet.pose


def test_blocked_move_reuses_render() -> None:
    env = make_env()
    env.reset(episode(start=Pose(x=5.0, y=0.85, yaw=math.pi / 2)))
    renderer = env._worlds["file:corridor.yaml"][3]
    calls = renderer.calls
    env.step(Action.MOVE_FORWARD)
    assert env.collided and renderer.calls == calls


def test_default_renderer_path() -> None:
    pytest.importorskip("sapnav_bt.sim.render")
    cfg = SapNavConfig.from_dict({"camera": {"width": 80, "height": 60}})
    env = SimEnv(cfg, house_loader=lambda ref: corridor_house())
    obs = env.reset(episode())
    assert obs.rgb.shape == (60, 80, 3) and obs.depth.dtype == np.float32
    assert obs.privileged.instance.shape == (60, 80)
    assert float(obs.depth.max()) > 0.0
    env.step(Action.MOVE_FORWARD)
    assert env.pose.x == pytest.approx(1.25)


def test_an_episode_whose_target_is_not_in_the_house_is_refused() -> None:
    from sapnav_bt.core.errors import SimulationError

    env = make_env()
    bad = episode().model_copy(update={"target_ids": ("picture_0", "nope_7")})
    with pytest.raises(SimulationError, match="target id\\(s\\) 'nope_7' are not objects"):
        env.reset(bad)
