"""A top-down PNG of one episode, for people without a rerun viewer at hand.

It draws the house (ground truth, from the simulator), the agent's explored area and
obstacles as it mapped them, its path from the start marker, its object candidates (rejected
ones crossed out, the accepted/current one double-ringed), the true targets outlined and
always labelled, their view points, and where it stopped; labels never overlap (lower-priority
ones are dropped) and the legend lists exactly what is drawn, with a scale bar
(:class:`~sapnav_bt.sim.topdown.TopdownCanvas`). Evaluation-side code: it may read the
simulator.
"""

from __future__ import annotations

import cv2
import numpy as np
import numpy.typing as npt

from ..core.types import Episode
from ..mapping.world import WorldModel
from ..sim.env import SimEnv
from ..sim.topdown import (
    DEFAULT_SCALE_PX_PER_M,
    PRIORITY_CANDIDATE,
    TopdownCanvas,
    TopdownLayout,
)
from ..trees.agent import NavAgent

U8 = npt.NDArray[np.uint8]


def draw_episode(
    env: SimEnv,
    agent: NavAgent | None,
    episode: Episode,
    scale_px_per_m: float = DEFAULT_SCALE_PX_PER_M,
) -> U8:
    """The episode's top-down picture (RGB uint8)."""
    return draw_episode_layout(env, agent, episode, scale_px_per_m)[0]


def draw_episode_layout(
    env: SimEnv,
    agent: NavAgent | None,
    episode: Episode,
    scale_px_per_m: float = DEFAULT_SCALE_PX_PER_M,
) -> tuple[U8, TopdownLayout]:
    """:func:`draw_episode` and the picture's layout (label boxes, kinds drawn, legend)."""
    canvas = TopdownCanvas(env.raster, scale_px_per_m)
    canvas.draw_house(set(episode.target_ids))
    world = agent.world if agent is not None else None
    if world is not None:
        _shade_map(canvas, world)
    canvas.draw_path([(p.x, p.y) for p in env.trajectory])
    canvas.draw_view_points(list(episode.view_points))
    if world is not None and agent is not None:
        current = agent.blackboard_value("accepted")
        if current is None:
            current = agent.blackboard_value("candidate")
        for cand in world.objects.candidates():
            c = canvas.px(*cand.centre)
            rejected = world.is_blacklisted(cand.id)
            ring = (150, 150, 150) if rejected else (255, 140, 0)
            cv2.circle(canvas.body, c, 7, ring, 2, cv2.LINE_AA)
            canvas.use("rejected" if rejected else "candidate")
            if rejected:
                cv2.line(canvas.body, (c[0] - 6, c[1] - 6), (c[0] + 6, c[1] + 6), ring, 2)
            if cand.id == current:
                cv2.circle(canvas.body, c, 12, (255, 0, 0), 2, cv2.LINE_AA)
                canvas.use("current")
            canvas.label(f"{cand.id}:{cand.label}", c, PRIORITY_CANDIDATE, (120, 60, 0))
    canvas.draw_agent(env.pose)
    canvas.draw_stop(env.pose.x, env.pose.y)
    return canvas.finish(f"{episode.instruction}  [{episode.granularity.value}]")


def _shade_map(canvas: TopdownCanvas, world: WorldModel) -> None:
    """Tint the cells the agent explored (light blue) and mapped as obstacles (dark red)."""
    maps = world.maps
    spec = maps.spec
    explored, obstacle = maps["explored"], maps["obstacle"]
    h, w = canvas.body.shape[:2]
    k = canvas.k
    vv, uu = np.mgrid[0:h, 0:w]
    wx = canvas.x0 + (uu + 0.5) / k
    wy = canvas.y1 - (vv + 0.5) / k
    rr, cc = spec.world_to_cell(wx, wy)
    inside = spec.contains(rr, cc)
    rr = np.clip(rr, 0, spec.rows - 1)
    cc = np.clip(cc, 0, spec.cols - 1)
    seen = inside & explored[rr, cc]
    hit = inside & obstacle[rr, cc]
    body = canvas.body.astype(np.float32)
    tint = np.zeros_like(body)
    tint[seen] = (120, 200, 255)
    tint[hit] = (90, 40, 40)
    mask = (seen | hit)[:, :, None]
    canvas.body[:] = np.where(mask, 0.65 * body + 0.35 * tint, body).astype(np.uint8)
    if seen.any():
        canvas.use("explored")
    if hit.any():
        canvas.use("obstacle")
