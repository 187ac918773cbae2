"""HabitatEnv without habitat: observation conversion, poses, actions, episode flow on a fake."""

from __future__ import annotations

import math
import sys
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from sapnav_bt.core.env import NavEnv
from sapnav_bt.core.errors import ObservationError, SapNavError, SimulationError
from sapnav_bt.core.types import Action, Episode, Goal, Granularity, HouseRef, Intrinsics, Pose
from sapnav_bt.envs import (
    HABITAT_ACTIONS,
    HabitatConfig,
    HabitatEnv,
    ObservationConverter,
    pose_from_agent_state,
    pose_from_gps_compass,
)
from sapnav_bt.eval.datasets import yaw_to_habitat_quat

W, H = 8, 6
SCENE_ID = "hm3d/val/00800-TEEsavR23oF/TEEsavR23oF.basis.glb"


# -- habitat's own quaternion maths, written out as habitat-lab computes its sensors --------


def qmul(a: tuple[float, ...], b: tuple[float, ...]) -> tuple[float, float, float, float]:
    ax, ay, az, aw = a
    bx, by, bz, bw = b
    return (
        aw * bx + ax * bw + ay * bz - az * by,
        aw * by - ax * bz + ay * bw + az * bx,
        aw * bz + ax * by - ay * bx + az * bw,
        aw * bw - ax * bx - ay * by - az * bz,
    )


def qinv(q: tuple[float, ...]) -> tuple[float, float, float, float]:
    return (-q[0], -q[1], -q[2], q[3])


def qrot(q: tuple[float, ...], v: tuple[float, ...]) -> tuple[float, float, float]:
    r = qmul(qmul(q, (v[0], v[1], v[2], 0.0)), qinv(q))
    return (r[0], r[1], r[2])


def rot_y(theta: float) -> tuple[float, float, float, float]:
    return (0.0, math.sin(theta / 2), 0.0, math.cos(theta / 2))


def habitat_gps(
    pos: tuple[float, ...], start_pos: tuple[float, ...], start_rot: Any
) -> list[float]:
    """habitat-lab EpisodicGPSSensor (2-D): ``[-z, x]`` of the displacement in the start frame."""
    delta = tuple(p - s for p, s in zip(pos, start_pos, strict=True))
    local = qrot(qinv(start_rot), delta)
    return [-local[2], local[0]]


def habitat_compass(rot: Any, start_rot: Any) -> list[float]:
    """habitat-lab EpisodicCompassSensor: ``_quat_to_xy_heading(agent⁻¹ · start)``."""
    heading = qrot(qmul(qinv(rot), start_rot), (0.0, 0.0, -1.0))
    return [math.atan2(heading[0], -heading[2])]


# -- fixtures ----------------------------------------------------------------------------


def episode(source_id: str = "7", **info: Any) -> Episode:
    return Episode(
        episode_id=f"TEEsavR23oF-{source_id}",
        house=HouseRef(path=SCENE_ID),
        start=Pose(x=0.0, y=0.0, yaw=math.pi / 2),
        instruction="Find the chair",
        granularity=Granularity.SCENE,
        goal=Goal(granularity=Granularity.SCENE, category="chair"),
        target_ids=("12",),
        view_points=((1.0, 1.0),),
        geodesic_distance=2.0,
        max_steps=10,
        info={"source_episode_id": source_id, "scene_id": SCENE_ID, **info},
    )


def frame(k: int, *, depth_value: float = 0.5) -> dict[str, Any]:
    """A deterministic 'recorded' habitat observation dict."""
    rgb = (np.arange(H * W * 3, dtype=np.int64).reshape(H, W, 3) * (k + 1) % 256).astype(np.uint8)
    depth = np.full((H, W, 1), depth_value, dtype=np.float32)
    depth[0, 0, 0] = 0.0
    return {
        "rgb": rgb,
        "depth": depth,
        "objectgoal": np.array([3], dtype=np.int64),
        "compass": np.zeros(1, dtype=np.float32),
        "gps": np.zeros(2, dtype=np.float32),
    }


class FakeSim:
    def __init__(self, owner: FakeHabitat) -> None:
        self.owner = owner

    def get_agent_state(self) -> SimpleNamespace:
        pos, rot = self.owner.states[self.owner.t]
        return SimpleNamespace(position=np.array(pos, dtype=np.float32), rotation=list(rot))


class FakeHabitat:
    """Replays recorded observations, agent states and distance_to_goal values."""

    def __init__(
        self,
        states: list[tuple[tuple[float, float, float], tuple[float, ...]]],
        distances: list[float],
        *,
        with_sim: bool = True,
        frames: list[dict[str, Any]] | None = None,
    ) -> None:
        self.states = states
        self.distances = distances
        self.frames = frames
        self.t = 0
        self.actions: list[int] = []
        self.episode_over = False
        self.episodes = [
            SimpleNamespace(episode_id="3", scene_id=SCENE_ID),
            SimpleNamespace(episode_id="7", scene_id="hm3d/val/00801-other/other.basis.glb"),
            SimpleNamespace(episode_id="7", scene_id="/data/scene_datasets/" + SCENE_ID),
        ]
        self.current_episode: Any = None
        self.resets = 0
        if with_sim:
            self.sim = FakeSim(self)

    def _obs(self) -> dict[str, Any]:
        obs = self.frames[self.t] if self.frames else frame(self.t)
        pos, rot = self.states[self.t]
        start_pos, start_rot = self.states[0]
        obs["gps"] = np.array(habitat_gps(pos, start_pos, start_rot), dtype=np.float32)
        obs["compass"] = np.array(habitat_compass(rot, start_rot), dtype=np.float32)
        return obs

    def reset(self) -> dict[str, Any]:
        self.t, self.actions, self.episode_over = 0, [], False
        self.resets += 1
        return self._obs()

    def step(self, action: int) -> dict[str, Any]:
        self.actions.append(action)
        self.t += 1
        if action == 0:
            self.episode_over = True
        return self._obs()

    def get_metrics(self) -> dict[str, Any]:
        return {
            "distance_to_goal": self.distances[self.t],
            "success": 0.0,
            "spl": 0.0,
            "soft_spl": 0.25,
        }


def trajectory() -> list[tuple[tuple[float, float, float], tuple[float, ...]]]:
    """forward, turn left 30°, forward, stop — from (0, 0.1, 0) facing habitat −z."""
    a30 = math.radians(30)
    p1 = (0.0, 0.1, -0.25)
    p2 = (p1[0] - 0.25 * math.sin(a30), 0.1, p1[2] - 0.25 * math.cos(a30))
    return [
        ((0.0, 0.1, 0.0), rot_y(0.0)),
        (p1, rot_y(0.0)),
        (p1, rot_y(a30)),
        (p2, rot_y(a30)),
        (p2, rot_y(a30)),
    ]


def config() -> HabitatConfig:
    return HabitatConfig(width=W, height=H, dataset_path="data/objectnav/val/val.json.gz")


# -- observation conversion --------------------------------------------------------------


def test_normalised_depth_to_metres() -> None:
    conv = ObservationConverter(Intrinsics(width=W, height=H), True, 0.5, 5.0)
    obs = frame(0)
    obs["depth"][1, 1, 0] = 1.0
    out = conv.convert(obs, 3, Pose(x=1.0, y=2.0, yaw=0.3))
    assert out.depth.shape == (H, W) and out.depth.dtype == np.float32
    assert out.rgb.shape == (H, W, 3) and out.rgb.dtype == np.uint8
    assert out.depth[0, 0] == 0.0  # habitat's 0 stays "no reading"
    assert out.depth[1, 1] == pytest.approx(5.0)
    assert out.depth[2, 2] == pytest.approx(0.5 + 0.5 * 4.5)
    assert out.step == 3 and out.pose.xy == (1.0, 2.0)
    np.testing.assert_array_equal(out.rgb, obs["rgb"])


def test_metric_depth_and_alpha() -> None:
    conv = ObservationConverter(Intrinsics(width=W, height=H), depth_normalized=False)
    obs = frame(1)
    obs["depth"] = np.full((H, W, 1), 3.25, dtype=np.float64)
    obs["rgb"] = np.concatenate([obs["rgb"], np.full((H, W, 1), 255, np.uint8)], axis=2)
    out = conv.convert(obs, 0, Pose(x=0.0, y=0.0))
    assert out.depth.dtype == np.float32 and out.depth.shape == (H, W)
    assert float(out.depth[3, 3]) == 3.25
    assert out.rgb.shape == (H, W, 3)
    out2d = conv.convert({**frame(1), "depth": np.ones((H, W), np.float32)}, 0, Pose(x=0, y=0))
    assert out2d.depth.shape == (H, W)


@pytest.mark.parametrize(
    ("change", "field"),
    [
        (lambda o: o.__setitem__("rgb", o["rgb"][..., 0]), "rgb"),
        (lambda o: o.__setitem__("rgb", o["rgb"].astype(np.float32)), "rgb"),
        (lambda o: o.__setitem__("depth", np.zeros((H, W, 2), np.float32)), "depth"),
        (lambda o: o.__setitem__("depth", np.zeros((H, W + 1, 1), np.float32)), "depth"),
        (lambda o: o["depth"].__setitem__((2, 2, 0), np.nan), "depth"),
        (lambda o: o["depth"].__setitem__((2, 2, 0), 1.5), "depth"),
        (lambda o: o.__setitem__("depth", np.zeros((H, W, 1), np.uint16)), "depth"),
        (lambda o: o.pop("depth"), "depth"),
        (
            lambda o: o.update(
                rgb=np.zeros((4, 4, 3), np.uint8), depth=np.zeros((4, 4), np.float32)
            ),
            "rgb",
        ),
    ],
)
def test_malformed_observations(change: Any, field: str) -> None:
    conv = ObservationConverter(Intrinsics(width=W, height=H), True)
    obs = frame(0)
    change(obs)
    with pytest.raises(ObservationError) as err:
        conv.convert(obs, 0, Pose(x=0.0, y=0.0))
    assert err.value.field == field


# -- poses and actions -------------------------------------------------------------------


def test_action_ids() -> None:
    assert HABITAT_ACTIONS == {
        Action.STOP: 0,
        Action.MOVE_FORWARD: 1,
        Action.TURN_LEFT: 2,
        Action.TURN_RIGHT: 3,
    }


def test_pose_from_agent_state_known_values() -> None:
    p = pose_from_agent_state(SimpleNamespace(position=[1.0, 0.2, -3.0], rotation=[0, 0, 0, 1]))
    assert (p.x, p.y, p.yaw) == pytest.approx((1.0, 3.0, math.pi / 2))
    s45 = math.sin(math.pi / 4)
    quat_obj = SimpleNamespace(x=0.0, y=s45, z=0.0, w=s45)  # numpy-quaternion style
    p = pose_from_agent_state(SimpleNamespace(position=[0.0, 0.0, 2.0], rotation=quat_obj))
    assert (p.x, p.y, p.yaw) == pytest.approx((0.0, -2.0, math.pi))


def test_pose_from_gps_compass_known_values() -> None:
    start = Pose(x=1.0, y=2.0, yaw=math.pi / 2)  # facing +y
    p = pose_from_gps_compass([1.0, 0.0], [0.0], start)  # 1 m forward
    assert (p.x, p.y, p.yaw) == pytest.approx((1.0, 3.0, math.pi / 2))
    p = pose_from_gps_compass([0.0, 2.0], [math.pi / 2], start)  # 2 m right, turned left 90°
    assert (p.x, p.y, p.yaw) == pytest.approx((3.0, 2.0, math.pi))
    with pytest.raises(ObservationError):
        pose_from_gps_compass([1.0], [0.0], start)
    with pytest.raises(ObservationError):
        pose_from_gps_compass([1.0, 0.0], [math.nan], start)


@pytest.mark.parametrize("seed", range(5))
def test_gps_compass_agrees_with_agent_state(seed: int) -> None:
    rng = np.random.default_rng(seed)
    start_pos = tuple(float(v) for v in rng.uniform(-5, 5, 3))
    start_rot = rot_y(float(rng.uniform(-math.pi, math.pi)))
    pos = tuple(float(v) for v in rng.uniform(-5, 5, 3))
    rot = rot_y(float(rng.uniform(-math.pi, math.pi)))
    start = pose_from_agent_state(SimpleNamespace(position=start_pos, rotation=start_rot))
    truth = pose_from_agent_state(SimpleNamespace(position=pos, rotation=rot))
    got = pose_from_gps_compass(
        habitat_gps(pos, start_pos, start_rot), habitat_compass(rot, start_rot), start
    )
    assert (got.x, got.y) == pytest.approx((truth.x, truth.y), abs=1e-9)
    assert math.cos(got.yaw - truth.yaw) == pytest.approx(1.0, abs=1e-12)


def test_yaw_quat_inverse_matches_agent_state() -> None:
    for yaw in (0.0, 0.7, -2.0, math.pi):
        p = pose_from_agent_state(
            SimpleNamespace(position=[0, 0, 0], rotation=yaw_to_habitat_quat(yaw))
        )
        assert math.cos(p.yaw - yaw) == pytest.approx(1.0)


# -- episode flow ------------------------------------------------------------------------


def test_episode_flow_with_fake_simulator() -> None:
    fake = FakeHabitat(trajectory(), [2.0, 1.8, 1.8, 1.6, 1.6])
    env = HabitatEnv(config(), env=fake)
    assert isinstance(env, NavEnv)
    assert env.done  # nothing reset yet
    obs = env.reset(episode("7"))
    # the matching id in the matching scene (by file name), not the other scene's "7"
    assert fake.current_episode is fake.episodes[2]
    assert fake.resets == 1
    assert obs.step == 0 and obs.pose.xy == pytest.approx((0.0, 0.0))
    assert obs.pose.yaw == pytest.approx(math.pi / 2)
    assert env.distance_to_goal() == 2.0 and env.path_length == 0.0 and not env.done

    obs = env.step(Action.MOVE_FORWARD)
    assert obs.step == 1 and obs.pose.xy == pytest.approx((0.0, 0.25))
    assert env.path_length == pytest.approx(0.25)
    obs = env.step(Action.TURN_LEFT)
    assert obs.pose.yaw == pytest.approx(math.pi / 2 + math.radians(30))
    assert env.path_length == pytest.approx(0.25)
    obs = env.step(Action.MOVE_FORWARD)
    assert env.path_length == pytest.approx(0.5)
    assert obs.pose.xy == pytest.approx((-0.125, 0.25 + 0.25 * math.cos(math.radians(30))))
    assert env.distance_to_goal() == 1.6
    assert not env.done
    env.step(Action.STOP)
    assert env.done and env.stop_called and env.steps == 4
    assert fake.actions == [1, 2, 1, 0]
    assert env.metrics() == {"distance_to_goal": 1.6, "success": 0.0, "spl": 0.0, "soft_spl": 0.25}
    with pytest.raises(SimulationError):
        env.step(Action.MOVE_FORWARD)
    # a second reset starts afresh
    env.reset(episode("3"))
    assert fake.current_episode is fake.episodes[0]
    assert env.steps == 0 and env.path_length == 0.0 and not env.stop_called


def test_gps_compass_fallback_without_simulator() -> None:
    fake = FakeHabitat(trajectory(), [2.0] * 5, with_sim=False)
    env = HabitatEnv(config(), env=fake)
    env.reset(episode("7"))
    env.step(Action.MOVE_FORWARD)
    env.step(Action.TURN_LEFT)
    obs = env.step(Action.MOVE_FORWARD)
    assert obs.pose.xy == pytest.approx(
        (-0.125, 0.25 + 0.25 * math.cos(math.radians(30))), abs=1e-6
    )
    assert obs.pose.yaw == pytest.approx(math.pi / 2 + math.radians(30), abs=1e-6)
    assert env.path_length == pytest.approx(0.5, abs=1e-6)


def test_step_budget_ends_the_episode() -> None:
    states = [((0.0, 0.0, -0.25 * k), rot_y(0.0)) for k in range(12)]
    env = HabitatEnv(config(), env=FakeHabitat(states, [1.0] * 12))
    env.reset(episode("7"))
    for _ in range(10):
        env.step(Action.MOVE_FORWARD)
    assert env.done and not env.stop_called
    assert env.path_length == pytest.approx(2.5)


def test_unknown_episode_and_factory() -> None:
    fake = FakeHabitat(trajectory(), [2.0] * 5)
    env = HabitatEnv(config(), env=fake)
    with pytest.raises(SapNavError, match="not in habitat's dataset"):
        env.reset(episode("99"))
    made = SimpleNamespace(episode_id="99", scene_id=SCENE_ID)
    requested: list[str] = []

    def factory(ep: Episode) -> Any:
        requested.append(ep.episode_id)
        return made

    env = HabitatEnv(config(), env=fake, episode_factory=factory)
    env.reset(episode("99"))
    assert requested == ["TEEsavR23oF-99"] and fake.current_episode is made


def test_wrong_shaped_recorded_observation_raises() -> None:
    bad = frame(0)
    bad["depth"] = np.zeros((H, W, 3), np.float32)
    fake = FakeHabitat(trajectory(), [2.0] * 5, frames=[bad] * 5)
    env = HabitatEnv(config(), env=fake)
    with pytest.raises(ObservationError):
        env.reset(episode("7"))


def test_runner_drives_the_adapter() -> None:
    from sapnav_bt.eval.runner import run_episode

    class Scripted:
        """A scripted agent: the runner's Agent protocol (name, start, act, model_calls)."""

        name = "scripted"

        def __init__(self) -> None:
            self.plan: list[Action] = []

        def start(self, ep: Episode, first: Any, *, keep_world: bool = False) -> None:
            self.plan = [Action.MOVE_FORWARD, Action.TURN_LEFT, Action.MOVE_FORWARD, Action.STOP]

        def act(self, observation: Any) -> Action:
            return self.plan.pop(0)

        def model_calls(self) -> dict[str, int]:
            return {}

        def model_errors(self) -> dict[str, int]:
            return {}

    fake = FakeHabitat(trajectory(), [2.0, 1.8, 1.8, 0.2, 0.2])
    result = run_episode(HabitatEnv(config(), env=fake), Scripted(), episode("7"))
    assert result.error is None
    assert result.stop_called and result.success and result.steps == 4
    assert result.path_length == pytest.approx(0.5)
    assert result.distance_to_goal == pytest.approx(0.2)


def test_missing_habitat_is_a_clear_error(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "habitat", None)  # import habitat → ImportError
    with pytest.raises(SapNavError, match="habitat-lab / habitat-sim are not installed"):
        HabitatEnv(config())


def test_config_overrides() -> None:
    cfg = HabitatConfig(dataset_path="d.json.gz", scenes_dir="scenes", depth_normalized=False)
    ov = cfg.hydra_overrides()
    assert "habitat.dataset.data_path=d.json.gz" in ov
    assert "habitat.dataset.scenes_dir=scenes" in ov
    assert any(o.endswith("normalize_depth=False") for o in ov)
    assert cfg.intrinsics == Intrinsics()
    with pytest.raises(ValueError):
        HabitatConfig(min_depth=5.0, max_depth=1.0)
