"""SimEnv: the embedded simulator as a :class:`~sapnav_bt.core.env.NavEnv`.

Discrete dynamics as in Habitat ObjectNav: ``MOVE_FORWARD`` 0.25 m along the heading,
``TURN_LEFT`` / ``TURN_RIGHT`` 30°, ``STOP`` ends the episode, at most ``episode.max_steps``
actions.  A forward move whose straight segment leaves navigable space (the ground-truth
:class:`NavGrid`, walls inflated by the agent radius) leaves the agent in place and counts a
collision (no sliding).

Metrics: the simulator may not import ``sapnav_bt.eval`` (import-linter contract), so it
exposes the raw numbers — ``stop_called``, :meth:`SimEnv.distance_to_goal`, ``path_length``
(summed Euclidean distance between consecutive true positions, as habitat), ``steps`` and
``episode.geodesic_distance`` — and ``sapnav_bt.eval.metrics.episode_result`` scores them.

``Observation.privileged`` holds a :class:`SimPrivileged`: ground truth for simulated
perception and metrics only.
"""

from __future__ import annotations

import functools
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np
import numpy.typing as npt

from ..core.config import CameraConfig, SapNavConfig
from ..core.errors import SimulationError
from ..core.types import Action, Episode, HouseRef, Intrinsics, Observation, Pose
from .house import House, load_house
from .navgrid import DistanceField, NavGrid
from .raster import WorldRaster, rasterize_cached

if TYPE_CHECKING:
    from .render import FrameStats

logger = logging.getLogger(__name__)

_T = TypeVar("_T")

RendererFactory = Callable[[WorldRaster, CameraConfig], Any]
"""Builds a renderer for a raster; the renderer has ``render(pose) -> RenderOutput``."""

START_SNAP_DISTANCE = 0.1
"""How far (m) a start pose may be moved to reach navigable space before reset fails."""


@dataclass(frozen=True)
class SimPrivileged:
    """Simulator ground truth attached to each observation (perception sim and metrics only)."""

    house: House
    raster: WorldRaster
    instance: npt.NDArray[np.int32]
    true_pose: Pose
    episode: Episode
    stats: FrameStats | None = None
    """Per-instance pixel counts and boxes of ``instance`` from the renderer, or ``None``
    (a stand-in renderer): simulated perception then scans the image itself."""


def default_house_loader(ref: HouseRef, furnishing: str = "dense") -> House:
    """Generate a house from its seed, or read it from its file.

    A seed house is furnished as its reference says (``HouseRef.furnishing``: episode files
    record it), else as ``furnishing`` (``SimConfig.furnishing``: ``dense`` or ``classic``).
    """
    if ref.seed is not None:
        furnishing = ref.furnishing or furnishing
        from .generator import (  # type: ignore[import-not-found,unused-ignore]
            GeneratorConfig,
            generate_house,
        )

        house: House = generate_house(ref.seed, GeneratorConfig(furnishing=furnishing))
        return house
    assert ref.path is not None  # HouseRef guarantees exactly one
    if ref.root is None:  # made in code or from a flag: the path as given
        return load_house(ref.path)
    from ..core.errors import EpisodeFileError
    from ..core.loading import resolve_within_root

    return load_house(
        resolve_within_root(
            ref.root, ref.path, path=ref.root, field="house.path", error=EpisodeFileError
        )
    )


class SimEnv:
    """The embedded simulator: houses, rendering, discrete dynamics and geodesic distances.

    ``house_loader`` maps a :class:`HouseRef` to a :class:`House` (default: generator for
    seeds, ``load_house`` for paths).  ``renderer_factory`` builds the renderer (default:
    ``sapnav_bt.sim.render.Renderer(raster, camera, config.sim.render_range)``); inject a
    stand-in for tests.  Rasters, nav grids and renderers are cached per house.
    """

    def __init__(
        self,
        config: SapNavConfig | None = None,
        house_loader: Callable[[HouseRef], House] | None = None,
        renderer_factory: RendererFactory | None = None,
    ) -> None:
        self.config = config or SapNavConfig()
        self._load_house = house_loader or functools.partial(
            default_house_loader, furnishing=self.config.sim.furnishing
        )
        self._renderer_factory = renderer_factory or self._default_renderer
        self._worlds: dict[str, tuple[House, WorldRaster, NavGrid, Any]] = {}
        self._episode: Episode | None = None
        self._house: House | None = None
        self._raster: WorldRaster | None = None
        self._navgrid: NavGrid | None = None
        self._renderer: Any = None
        self._field: DistanceField | None = None
        self._pose = Pose(x=0.0, y=0.0)
        self._odom = self._pose
        self._rng = np.random.default_rng(0)
        self._steps = 0
        self._path_length = 0.0
        self._collisions = 0
        self._collided = False
        self._stop_called = False
        self._done = True
        self._trajectory: list[Pose] = []
        self._last_render: tuple[Pose, Any] | None = None
        self._turn = math.radians(self.config.agent.turn_angle_deg)
        self._noise_xy = self.config.sim.odometry_noise_xy
        self._noise_yaw = math.radians(self.config.sim.odometry_noise_yaw_deg)

    def _default_renderer(self, raster: WorldRaster, camera: CameraConfig) -> Any:
        from .render import Renderer  # lazy: keeps navgrid-only users light

        return Renderer(raster, camera, self.config.sim.render_range)

    # -- NavEnv ------------------------------------------------------------------------------
    @property
    def intrinsics(self) -> Intrinsics:
        """Camera intrinsics (Habitat-compatible pinhole, from ``config.camera``)."""
        return self.config.camera.intrinsics

    @property
    def camera_height(self) -> float:
        """Camera height above the floor (m)."""
        return self.config.camera.height_m

    @property
    def depth_range(self) -> tuple[float, float]:
        """``(min_depth, max_depth)`` the depth sensor clips to (m)."""
        return (self.config.camera.min_depth, self.config.camera.max_depth)

    def reset(self, episode: Episode) -> Observation:
        """Load (or reuse) the episode's house, place the agent at the start, render step 0.

        Raises ``SimulationError`` when the start is not within ``START_SNAP_DISTANCE`` of
        navigable space, or when a target id is not an object of the house.
        """
        house, raster, navgrid, renderer = self._world(episode.house)
        known = {o.id for o in house.objects}
        missing = [t for t in episode.target_ids if t not in known]
        if missing:  # a metric against a target that does not exist would read as a failure
            raise SimulationError(
                f"episode {episode.episode_id}: target id(s) {', '.join(map(repr, missing))} "
                f"are not objects of house {episode.house.key()}"
            )
        start = episode.start
        if not navgrid.is_navigable(start.x, start.y):
            p = navgrid.nearest_navigable(start.x, start.y, START_SNAP_DISTANCE)
            if p is None:
                raise SimulationError(
                    f"episode {episode.episode_id}: start ({start.x:.3f}, {start.y:.3f}) in "
                    f"house {episode.house.key()} is not navigable for an agent of radius "
                    f"{self.config.agent.radius} m (nothing navigable within "
                    f"{START_SNAP_DISTANCE} m); move the start away from walls and furniture"
                )
            logger.debug("snapped start of %s to (%.3f, %.3f)", episode.episode_id, *p)
            start = Pose(x=p[0], y=p[1], yaw=start.yaw)
        self._episode = episode
        self._house, self._raster, self._navgrid, self._renderer = house, raster, navgrid, renderer
        self._field = navgrid.distance_field(episode.view_points)
        self._pose = start
        self._odom = start
        self._rng = np.random.default_rng(episode.seed)
        self._steps = 0
        self._path_length = 0.0
        self._collisions = 0
        self._collided = False
        self._stop_called = False
        self._done = False
        self._trajectory = [start]
        self._last_render = None
        return self._observe()

    def step(self, action: Action) -> Observation:
        """Apply one action and return the next observation.

        Raises ``SimulationError`` after the episode is done (STOP or the step cap) or
        before ``reset``.
        """
        if self._done or self._episode is None or self._navgrid is None:
            raise SimulationError(
                "step() called on a finished episode (STOP called or step budget used) or "
                "before reset(); call reset(episode) first"
            )
        action = Action(action)
        self._collided = False
        pose = self._pose
        if action == Action.MOVE_FORWARD:
            step = self.config.agent.forward_step
            c, s = math.cos(pose.yaw), math.sin(pose.yaw)
            nx, ny = pose.x + step * c, pose.y + step * s
            if self._navgrid.segment_navigable(pose.x, pose.y, nx, ny):
                self._pose = Pose.model_construct(x=nx, y=ny, yaw=pose.yaw)
                self._path_length += math.hypot(nx - pose.x, ny - pose.y)
                self._move_odometry(step)
            else:
                self._collided = True
                self._collisions += 1
        elif action in (Action.TURN_LEFT, Action.TURN_RIGHT):
            dyaw = self._turn if action == Action.TURN_LEFT else -self._turn
            self._pose = Pose(x=pose.x, y=pose.y, yaw=pose.yaw + dyaw)
            self._turn_odometry(dyaw)
        else:  # STOP
            self._stop_called = True
            self._done = True
        self._steps += 1
        self._trajectory.append(self._pose)
        if self._steps >= self._episode.max_steps:
            self._done = True
        return self._observe()

    @property
    def done(self) -> bool:
        """Whether the episode has ended (STOP called or step budget used)."""
        return self._done

    @property
    def steps(self) -> int:
        """Actions taken so far (STOP included)."""
        return self._steps

    @property
    def path_length(self) -> float:
        """Summed Euclidean distance between consecutive true positions (m)."""
        return self._path_length

    def distance_to_goal(self) -> float:
        """Geodesic metres from the true position to the nearest view point (inf: unreachable)."""
        if self._field is None:
            return math.inf
        return self._field.value(self._pose.x, self._pose.y)

    # -- extras ------------------------------------------------------------------------------
    @property
    def stop_called(self) -> bool:
        """Whether the agent called STOP in this episode."""
        return self._stop_called

    @property
    def collisions(self) -> int:
        """Blocked forward moves so far."""
        return self._collisions

    @property
    def collided(self) -> bool:
        """Whether the last action was a blocked forward move."""
        return self._collided

    @property
    def pose(self) -> Pose:
        """The true pose (the observation carries the odometry pose)."""
        return self._pose

    @property
    def odometry_pose(self) -> Pose:
        """The pose the agent observes (equals the true pose without odometry noise)."""
        return self._odom

    @property
    def trajectory(self) -> list[Pose]:
        """True poses from the start, one per step (a copy)."""
        return list(self._trajectory)

    @property
    def episode(self) -> Episode:
        """The current episode."""
        return self._require(self._episode, "episode")

    @property
    def house(self) -> House:
        """The current house."""
        return self._require(self._house, "house")

    @property
    def raster(self) -> WorldRaster:
        """The current house's raster."""
        return self._require(self._raster, "raster")

    @property
    def navgrid(self) -> NavGrid:
        """The current house's ground-truth navigable grid."""
        return self._require(self._navgrid, "navgrid")

    @property
    def distance_field(self) -> DistanceField:
        """Geodesic distance to the current episode's view points."""
        return self._require(self._field, "distance_field")

    # -- internals ---------------------------------------------------------------------------
    @staticmethod
    def _require(value: _T | None, name: str) -> _T:
        if value is None:
            raise SimulationError(f"SimEnv.{name} is unavailable before reset(episode)")
        return value

    def house_world(self, ref: HouseRef) -> tuple[House, WorldRaster, NavGrid]:
        """The house, its raster and its ground-truth nav grid, as this environment loads
        (and caches) them: for evaluation code that builds episodes (missions), never for
        the agent."""
        house, raster, navgrid, _ = self._world(ref)
        return house, raster, navgrid

    def _world(self, ref: HouseRef) -> tuple[House, WorldRaster, NavGrid, Any]:
        key = ref.key()
        world = self._worlds.get(key)
        if world is None:
            house = self._load_house(ref)
            raster = rasterize_cached(house, self.config.sim.resolution)
            navgrid = NavGrid.from_raster(raster, agent_radius=self.config.agent.radius)
            renderer = self._renderer_factory(raster, self.config.camera)
            world = (house, raster, navgrid, renderer)
            self._worlds[key] = world
            logger.info("loaded house %s: %s cells", key, raster.spec.shape)
        return world

    def _move_odometry(self, distance: float) -> None:
        if not self.config.sim.odometry_noise:
            self._odom = self._pose
            return
        o = self._odom
        ex, ey = self._rng.normal(0.0, self._noise_xy, size=2)
        self._odom = Pose(
            x=o.x + distance * math.cos(o.yaw) + float(ex),
            y=o.y + distance * math.sin(o.yaw) + float(ey),
            yaw=o.yaw,
        )

    def _turn_odometry(self, dyaw: float) -> None:
        if not self.config.sim.odometry_noise:
            self._odom = self._pose
            return
        o = self._odom
        e = float(self._rng.normal(0.0, self._noise_yaw))
        self._odom = Pose(x=o.x, y=o.y, yaw=o.yaw + dyaw + e)

    def _observe(self) -> Observation:
        assert self._episode is not None and self._house is not None and self._raster is not None
        pose = self._pose
        last = self._last_render
        if last is not None and last[0] is pose:
            out = last[1]  # STOP or a blocked move: same view, skip the render
        else:
            out = self._renderer.render(pose)
            self._last_render = (pose, out)
        instance = np.asarray(out.instance, dtype=np.int32)
        return Observation(
            rgb=out.rgb,
            depth=out.depth,
            pose=self._odom,
            step=self._steps,
            privileged=SimPrivileged(
                house=self._house,
                raster=self._raster,
                instance=instance,
                true_pose=pose,
                episode=self._episode,
                stats=getattr(out, "stats", None),
            ),
        )
