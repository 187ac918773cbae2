"""A top-down PNG of one episode, for people without a rerun viewer at hand.

It draws the house (ground truth, from the simulator), the agent's explored area and
obstacles as it mapped them, its trajectory, its object candidates (blacklisted ones crossed
out, the accepted/current one ringed), the true targets highlighted, their view points, and
where it stopped. Evaluation-side code: it may read the simulator.
"""

from __future__ import annotations

import cv2
import numpy as np
import numpy.typing as npt

from ..core.types import Episode
from ..sim.env import SimEnv
from ..sim.topdown import TITLE_PX, draw_topdown
from ..trees.agent import NavAgent

U8 = npt.NDArray[np.uint8]


def draw_episode(
    env: SimEnv, agent: NavAgent | None, episode: Episode, scale_px_per_m: float = 40.0
) -> U8:
    """The episode's top-down picture (RGB uint8)."""
    raster = env.raster
    traj = [(p.x, p.y) for p in env.trajectory]
    img = draw_topdown(
        raster,
        scale_px_per_m=scale_px_per_m,
        agent=env.pose,
        trajectory=traj,
        view_points=list(episode.view_points),
        highlight_ids=set(episode.target_ids),
    )
    x0, _, _, y1 = raster.spec.extent
    k = scale_px_per_m

    def px(x: float, y: float) -> tuple[int, int]:
        return (round((x - x0) * k), round((y1 - y) * k) + TITLE_PX)

    world = agent.world if agent is not None else None
    if world is not None:
        spec = world.maps.spec
        explored = world.maps["explored"]
        obstacle = world.maps["obstacle"]
        h, w = img.shape[0] - TITLE_PX, img.shape[1]
        vv, uu = np.mgrid[0:h, 0:w]
        wx = x0 + (uu + 0.5) / k
        wy = y1 - (vv + 0.5) / k
        rr, cc = spec.world_to_cell(wx, wy)
        inside = spec.contains(rr, cc)
        rr = np.clip(rr, 0, spec.rows - 1)
        cc = np.clip(cc, 0, spec.cols - 1)
        seen = inside & explored[rr, cc]
        hit = inside & obstacle[rr, cc]
        body = img[TITLE_PX:].astype(np.float32)
        tint = np.zeros_like(body)
        tint[seen] = (120, 200, 255)
        tint[hit] = (90, 40, 40)
        mask = (seen | hit)[:, :, None]
        body = np.where(mask, 0.65 * body + 0.35 * tint, body)
        img[TITLE_PX:] = body.astype(np.uint8)
        current = agent.blackboard_value("accepted") if agent is not None else None
        if current is None and agent is not None:
            current = agent.blackboard_value("candidate")
        for cand in world.objects.candidates():
            c = px(*cand.centre)
            black = world.is_blacklisted(cand.id)
            ring = (150, 150, 150) if black else (255, 140, 0)
            cv2.circle(img, c, 6, ring, 2, cv2.LINE_AA)
            if black:
                cv2.line(img, (c[0] - 5, c[1] - 5), (c[0] + 5, c[1] + 5), ring, 2)
            if cand.id == current:
                cv2.circle(img, c, 10, (255, 0, 0), 2, cv2.LINE_AA)
            cv2.putText(
                img,
                f"{cand.id}:{cand.label}",
                (c[0] + 8, c[1] - 6),
                cv2.FONT_HERSHEY_SIMPLEX,
                0.32,
                (20, 20, 20),
                1,
                cv2.LINE_AA,
            )
    end = px(env.pose.x, env.pose.y)
    cv2.drawMarker(img, end, (200, 0, 0), cv2.MARKER_TILTED_CROSS, 14, 2)
    band = np.full((20, img.shape[1], 3), 255, dtype=np.uint8)
    cv2.putText(
        band,
        f"{episode.instruction}  [{episode.granularity.value}]",
        (6, 14),
        cv2.FONT_HERSHEY_SIMPLEX,
        0.42,
        (0, 0, 0),
        1,
        cv2.LINE_AA,
    )
    out: U8 = np.vstack([band, img])
    return out
