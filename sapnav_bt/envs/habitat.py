"""``HabitatEnv``: habitat-lab's ObjectNav task as a :class:`~sapnav_bt.core.env.NavEnv`.

habitat-lab and habitat-sim are optional (habitat-sim installs from conda, see
``docs/datasets.md``) and imported only when a ``HabitatEnv`` builds its own ``habitat.Env``.
Everything else is testable without them:

* :class:`ObservationConverter` turns habitat's observation dict (``rgb`` uint8 H×W×3,
  ``depth`` float H×W×1, normalised to [0, 1] or metric) into an :class:`Observation`;
* :func:`pose_from_agent_state` / :func:`pose_from_gps_compass` give our z-up pose from the
  simulator's agent state or from the ``gps`` / ``compass`` sensors;
* :data:`HABITAT_ACTIONS` maps :class:`Action` to habitat's action ids;
* :class:`HabitatEnv` accepts any injected object shaped like ``habitat.Env`` (``reset()``,
  ``step(action_id)``, ``get_metrics()``, ``episode_over``, ``episodes``, settable
  ``current_episode``, optionally ``sim.get_agent_state()``), so tests drive it with a fake.

Frame conversion uses :mod:`sapnav_bt.eval.datasets.common` (habitat y-up → our z-up), at
this boundary only.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Callable, Mapping, Sequence
from pathlib import PurePosixPath
from typing import Any, Protocol

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..core.errors import ObservationError, SapNavError, SimulationError
from ..core.sanitize import sanitize_observation
from ..core.types import Action, Episode, Intrinsics, Observation, Pose, wrap_angle
from ..eval.datasets.common import habitat_quat_to_yaw, habitat_to_world

log = logging.getLogger(__name__)

NOT_INSTALLED = "habitat-lab / habitat-sim are not installed: see docs/datasets.md"

HABITAT_ACTIONS: dict[Action, int] = {
    Action.STOP: 0,
    Action.MOVE_FORWARD: 1,
    Action.TURN_LEFT: 2,
    Action.TURN_RIGHT: 3,
}
"""Our actions as habitat ObjectNav action ids (look_up=4 / look_down=5 are unused)."""


def habitat_action(action: Action | int) -> int:
    """The habitat action id of one of our actions."""
    return HABITAT_ACTIONS[Action(action)]


class HabitatLike(Protocol):
    """What :class:`HabitatEnv` needs of a ``habitat.Env`` (tests pass a fake)."""

    @property
    def episode_over(self) -> bool:
        """Whether habitat considers the episode finished."""
        ...

    def reset(self) -> Mapping[str, Any]:
        """Start the current episode; the first observation dict."""
        ...

    def step(self, action: int) -> Mapping[str, Any]:
        """Apply a habitat action id; the next observation dict."""
        ...

    def get_metrics(self) -> Mapping[str, Any]:
        """The task's measures (``distance_to_goal``, ``success``, ``spl``, ``soft_spl``)."""
        ...


class HabitatConfig(BaseModel):
    """How to build habitat-lab's ObjectNav environment.

    ``config_path`` is a habitat-lab benchmark config (resolved by ``habitat.get_config``);
    ``dataset_path`` the episode file habitat loads (``habitat.dataset.data_path``) — it must
    contain the episodes you reset to, matched by ``episode_id`` and scene; ``scenes_dir``
    the scene folder (``habitat.dataset.scenes_dir``).  The camera fields must match the
    config's sensors (habitat ObjectNav HM3D defaults).  ``overrides`` are extra Hydra
    overrides passed to ``habitat.get_config``.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    config_path: str = "benchmark/nav/objectnav/objectnav_hm3d.yaml"
    dataset_path: str | None = None
    scenes_dir: str | None = None
    split: str | None = None
    depth_normalized: bool = True
    min_depth: float = Field(0.5, ge=0.0)
    max_depth: float = Field(5.0, gt=0.0)
    width: int = Field(640, gt=0)
    height: int = Field(480, gt=0)
    hfov_deg: float = Field(79.0, gt=1.0, lt=179.0)
    camera_height: float = Field(0.88, gt=0.0)
    overrides: tuple[str, ...] = ()

    @model_validator(mode="after")
    def _depth(self) -> HabitatConfig:
        if self.max_depth <= self.min_depth:
            raise ValueError("max_depth must exceed min_depth")
        return self

    @property
    def intrinsics(self) -> Intrinsics:
        """The camera intrinsics."""
        return Intrinsics(width=self.width, height=self.height, hfov_deg=self.hfov_deg)

    def hydra_overrides(self) -> list[str]:
        """The overrides handed to ``habitat.get_config``."""
        out: list[str] = []
        if self.dataset_path is not None:
            out.append(f"habitat.dataset.data_path={self.dataset_path}")
        if self.scenes_dir is not None:
            out.append(f"habitat.dataset.scenes_dir={self.scenes_dir}")
        if self.split is not None:
            out.append(f"habitat.dataset.split={self.split}")
        depth = "habitat.simulator.agents.main_agent.sim_sensors.depth_sensor"
        out.append(f"{depth}.normalize_depth={self.depth_normalized}")
        out.append(f"{depth}.min_depth={self.min_depth}")
        out.append(f"{depth}.max_depth={self.max_depth}")
        return [*out, *self.overrides]


class ObservationConverter:
    """Habitat observation dicts → :class:`Observation` (validated).

    ``rgb``: uint8 H×W×3 (an alpha channel is dropped); ``depth``: float H×W×1 or H×W,
    normalised (``depth_normalized``: metres = ``min + d·(max − min)``) or metric; a habitat
    depth of 0 (no reading / nearer than ``min``) stays 0, our "invalid".  The images must have
    the intrinsics' size.  Anything else raises :class:`ObservationError` naming the field.

    ``sanitize=True`` (what :class:`HabitatEnv` uses) first applies
    :func:`~sapnav_bt.core.sanitize.sanitize_observation`: NaN / inf / negative depth → 0,
    logged, and a pose more than ``max_jump_m`` from ``previous_pose`` logged as a warning.
    """

    def __init__(
        self,
        intrinsics: Intrinsics,
        depth_normalized: bool = True,
        min_depth: float = 0.5,
        max_depth: float = 5.0,
        *,
        sanitize: bool = False,
        max_jump_m: float = 1.0,
    ) -> None:
        if max_depth <= min_depth:
            raise ValueError("max_depth must exceed min_depth")
        self.sanitize = sanitize
        self.max_jump_m = max_jump_m
        self.intrinsics = intrinsics
        self.depth_normalized = depth_normalized
        self.min_depth = float(min_depth)
        self.max_depth = float(max_depth)

    def depth_metres(self, depth: Any) -> np.ndarray[Any, np.dtype[np.float32]]:
        """Habitat's depth array as float32 metres, H×W (0 kept as 0)."""
        if not isinstance(depth, np.ndarray):
            raise ObservationError(
                f"expected a numpy array, got {type(depth).__name__}", field="depth"
            )
        d = depth[..., 0] if depth.ndim == 3 and depth.shape[2] == 1 else depth
        if not np.issubdtype(d.dtype, np.floating):
            raise ObservationError(f"expected a float dtype, got {d.dtype}", field="depth")
        d = d.astype(np.float32, copy=True)
        if self.depth_normalized:
            if d.size and np.isfinite(d).all() and (float(d.min()) < 0.0 or float(d.max()) > 1.0):
                raise ObservationError(
                    f"normalised depth outside [0, 1]: [{float(d.min())}, {float(d.max())}]",
                    field="depth",
                )
            invalid = d <= 0.0
            d = (self.min_depth + d * (self.max_depth - self.min_depth)).astype(np.float32)
            d[invalid] = 0.0
        return d

    def convert(
        self, obs: Mapping[str, Any], step: int, pose: Pose, previous_pose: Pose | None = None
    ) -> Observation:
        """One observation dict as an :class:`Observation` at ``step`` and ``pose``."""
        for key in ("rgb", "depth"):
            if key not in obs:
                raise ObservationError("missing from the habitat observation", field=key)
        rgb = obs["rgb"]
        if isinstance(rgb, np.ndarray) and rgb.ndim == 3 and rgb.shape[2] == 4:
            rgb = np.ascontiguousarray(rgb[..., :3])
        depth = self.depth_metres(obs["depth"])
        if self.sanitize:
            rgb, depth, _ = sanitize_observation(rgb, depth, pose, previous_pose, self.max_jump_m)
        out = Observation(rgb=rgb, depth=depth, pose=pose, step=step)
        want = (self.intrinsics.height, self.intrinsics.width)
        if out.shape != want:
            raise ObservationError(
                f"image size {out.shape} differs from the intrinsics' {want}", field="rgb"
            )
        return out


def quaternion_xyzw(rotation: Any) -> tuple[float, float, float, float]:
    """A habitat rotation as ``(x, y, z, w)``: a numpy-quaternion (``.x .y .z .w``) or 4 numbers.

    A plain sequence is read as ``[x, y, z, w]`` (habitat's episode-file order); note that
    ``quaternion.as_float_array`` is ``[w, x, y, z]``, so pass the quaternion object itself.
    """
    if all(hasattr(rotation, a) for a in ("x", "y", "z", "w")):
        return (float(rotation.x), float(rotation.y), float(rotation.z), float(rotation.w))
    vals = [float(c) for c in rotation]
    if len(vals) != 4:
        raise ObservationError(f"expected 4 quaternion numbers, got {len(vals)}", field="rotation")
    return (vals[0], vals[1], vals[2], vals[3])


def pose_from_agent_state(state: Any) -> Pose:
    """Our pose from a habitat ``AgentState`` (``position`` [x, y, z], ``rotation``)."""
    pos = [float(c) for c in state.position]
    x, y = habitat_to_world(pos)
    try:
        yaw = habitat_quat_to_yaw(quaternion_xyzw(state.rotation))
    except ValueError as exc:
        raise ObservationError(str(exc), field="rotation") from exc
    return Pose(x=x, y=y, yaw=yaw)


def pose_from_gps_compass(gps: Sequence[float] | Any, compass: Any, start_pose: Pose) -> Pose:
    """Our world pose from habitat's episodic ``gps`` and ``compass`` sensors.

    ``gps`` is ``[−z, x]`` of the agent's displacement in the start's local frame (habitat's
    local −z is forward, x is right), i.e. ``[forward, right]`` metres; ``compass`` the
    heading change since the start, radians, counter-clockwise positive.  So
    ``xy = start + forward·(cos ψ, sin ψ) + right·(sin ψ, −cos ψ)`` and
    ``yaw = ψ + compass`` with ``ψ`` the start yaw.
    """
    g = np.asarray(gps, dtype=np.float64).ravel()
    c = np.asarray(compass, dtype=np.float64).ravel()
    if g.size != 2 or not np.isfinite(g).all():
        raise ObservationError(f"expected 2 finite numbers, got {g.tolist()}", field="gps")
    if c.size != 1 or not np.isfinite(c).all():
        raise ObservationError(f"expected 1 finite number, got {c.tolist()}", field="compass")
    fwd, right = float(g[0]), float(g[1])
    psi = start_pose.yaw
    x = start_pose.x + fwd * math.cos(psi) + right * math.sin(psi)
    y = start_pose.y + fwd * math.sin(psi) - right * math.cos(psi)
    return Pose(x=x, y=y, yaw=wrap_angle(psi + float(c[0])))


def _scene_name(scene_id: Any) -> str | None:
    if not isinstance(scene_id, str) or not scene_id:
        return None
    return PurePosixPath(scene_id.replace("\\", "/")).name


def _make_habitat_env(config: HabitatConfig) -> Any:
    """Build ``habitat.Env`` from the config (imports habitat; raises when it is missing)."""
    try:
        import habitat  # type: ignore[import-not-found,unused-ignore]
    except ImportError as exc:
        raise SapNavError(NOT_INSTALLED) from exc
    cfg = habitat.get_config(config.config_path, overrides=config.hydra_overrides())
    log.info("habitat: %s with %s", config.config_path, config.dataset_path)
    return habitat.Env(config=cfg)


EpisodeFactory = Callable[[Episode], Any]
"""Builds a habitat episode for one of our episodes that habitat's dataset lacks."""


class HabitatEnv:
    """habitat-lab's ObjectNav as a :class:`~sapnav_bt.core.env.NavEnv`.

    ``env``: an object shaped like ``habitat.Env`` (default: built from ``config``, which needs
    habitat-lab and habitat-sim).  ``reset(episode)`` finds the habitat episode whose
    ``episode_id`` is ``episode.info["source_episode_id"]`` (the loaders set it; else our
    ``episode_id``) and whose scene file name matches ``episode.info["scene_id"]`` (else
    ``episode.house.path``) in ``env.episodes``, sets ``env.current_episode`` to it and calls
    ``env.reset()``; an episode habitat's dataset lacks goes to ``episode_factory`` when one
    is given, otherwise reset raises :class:`SapNavError`.

    Poses come from ``env.sim.get_agent_state()`` when the simulator offers it, else from the
    ``gps`` / ``compass`` observations relative to the episode's start.  ``path_length`` sums
    the Euclidean distances between consecutive agent positions (3-D when the agent state is
    available), as habitat's SPL does; ``distance_to_goal()`` is habitat's
    ``distance_to_goal`` measure (nan when absent).
    """

    def __init__(
        self,
        config: HabitatConfig | None = None,
        *,
        env: HabitatLike | None = None,
        episode_factory: EpisodeFactory | None = None,
    ) -> None:
        self.config = config or HabitatConfig()
        self._env: Any = env if env is not None else _make_habitat_env(self.config)
        self._episode_factory = episode_factory
        self.converter = ObservationConverter(
            self.config.intrinsics,
            self.config.depth_normalized,
            self.config.min_depth,
            self.config.max_depth,
            sanitize=True,
        )
        self._last_pose: Pose | None = None
        self.episode: Episode | None = None
        self.stop_called = False
        self._steps = 0
        self._path_length = 0.0
        self._last_position: tuple[float, ...] | None = None
        self._last_metrics: dict[str, Any] = {}

    # -- NavEnv properties ---------------------------------------------------------------
    @property
    def intrinsics(self) -> Intrinsics:
        """Camera intrinsics (from the config; they must match habitat's sensors)."""
        return self.config.intrinsics

    @property
    def camera_height(self) -> float:
        """Camera height above the floor, metres."""
        return self.config.camera_height

    @property
    def depth_range(self) -> tuple[float, float]:
        """``(min_depth, max_depth)`` of the depth sensor, metres."""
        return (self.config.min_depth, self.config.max_depth)

    @property
    def habitat_env(self) -> Any:
        """The wrapped ``habitat.Env`` (or stand-in)."""
        return self._env

    @property
    def steps(self) -> int:
        """Actions taken in this episode."""
        return self._steps

    @property
    def path_length(self) -> float:
        """Summed Euclidean length of the agent's moves, metres."""
        return self._path_length

    @property
    def done(self) -> bool:
        """STOP called, the step budget used, or habitat says the episode is over."""
        if self.episode is None:
            return True
        return (
            self.stop_called
            or self._steps >= self.episode.max_steps
            or bool(getattr(self._env, "episode_over", False))
        )

    # -- episode flow --------------------------------------------------------------------
    def _select(self, episode: Episode) -> None:
        source = str(episode.info.get("source_episode_id", episode.episode_id))
        scene = _scene_name(episode.info.get("scene_id", episode.house.path))
        match: Any = None
        for cand in getattr(self._env, "episodes", None) or ():
            if str(getattr(cand, "episode_id", "")) != source:
                continue
            cand_scene = _scene_name(getattr(cand, "scene_id", None))
            if scene is None or cand_scene is None or cand_scene == scene:
                match = cand
                break
        if match is None and self._episode_factory is not None:
            match = self._episode_factory(episode)
        if match is None:
            raise SapNavError(
                f"episode {source!r} of scene {scene!r} ({episode.episode_id}) is not in "
                f"habitat's dataset {self.config.dataset_path!r}: set HabitatConfig.dataset_path "
                "to the file the episode was loaded from, or pass episode_factory"
            )
        self._env.current_episode = match

    def _agent_position_and_pose(
        self, obs: Mapping[str, Any]
    ) -> tuple[tuple[float, ...] | None, Pose]:
        sim = getattr(self._env, "sim", None)
        get_state = getattr(sim, "get_agent_state", None)
        if callable(get_state):
            state = get_state()
            pos = tuple(float(c) for c in state.position)
            return pos, pose_from_agent_state(state)
        if "gps" in obs and "compass" in obs:
            assert self.episode is not None
            return None, pose_from_gps_compass(obs["gps"], obs["compass"], self.episode.start)
        raise ObservationError(
            "no pose: the simulator has no get_agent_state() and the observation no gps/compass",
            field="pose",
        )

    def _observe(self, obs: Mapping[str, Any]) -> Observation:
        pos3, pose = self._agent_position_and_pose(obs)
        here: tuple[float, ...] = pos3 if pos3 is not None else pose.xy
        if self._last_position is not None and len(self._last_position) == len(here):
            self._path_length += math.dist(self._last_position, here)
        self._last_position = here
        previous, self._last_pose = self._last_pose, pose
        return self.converter.convert(obs, self._steps, pose, previous)

    def reset(self, episode: Episode) -> Observation:
        """Select ``episode`` in habitat, reset, and return the step-0 observation."""
        self._select(episode)
        self.episode = episode
        self.stop_called = False
        self._steps = 0
        self._path_length = 0.0
        self._last_position = None
        self._last_pose = None
        self._last_metrics = {}
        obs = self._env.reset()
        log.debug("habitat reset: %s", episode.episode_id)
        return self._observe(obs)

    def step(self, action: Action) -> Observation:
        """Apply one action; ``STOP`` ends the episode."""
        if self.episode is None:
            raise SimulationError("step() before reset()")
        if self.done:
            raise SimulationError(f"episode {self.episode.episode_id} is over: call reset()")
        a = Action(action)
        obs = self._env.step(HABITAT_ACTIONS[a])
        self._steps += 1
        if a == Action.STOP:
            self.stop_called = True
        return self._observe(obs)

    # -- metrics -------------------------------------------------------------------------
    def metrics(self) -> dict[str, float]:
        """Habitat's ``distance_to_goal``, ``success``, ``spl``, ``soft_spl`` (nan if absent)."""
        raw = dict(self._env.get_metrics() or {})
        self._last_metrics = raw
        out: dict[str, float] = {}
        for key in ("distance_to_goal", "success", "spl", "soft_spl"):
            value = raw.get(key)
            out[key] = float(value) if isinstance(value, (int, float, np.number)) else math.nan
        return out

    def distance_to_goal(self) -> float:
        """Habitat's ``distance_to_goal`` (geodesic to the nearest view point; nan if absent)."""
        return self.metrics()["distance_to_goal"]
