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
from ..sim.topdown import _TITLE_PX, draw_topdown
from ..trees.agent import NavAgent

U8 = npt.NDArray[np.uint8]


def draw_episode(env: SimEnv, agent: NavAgent | None, episode: Episode,
                 scale_px_per_m: float = 40.0) -> U8:
    """The episode's top-down picture (RGB uint8)."""
    raster = env.raster
    traj = [(p.x, p.y) for p in env.trajectory]
    img = draw_topdown(
        raster, scale_px_per_m=scale_px_per_m, agent=env.pose, trajectory=traj,
        view_points=list(episode.view_points), highlight_ids=set(episode.target_ids),
    )
    x0, _, _, y1 = raster.spec.extent
    k = scale_px_per_m

    def px(x: float, y: float) -> tuple[int, int]:
        return (round((x - x0) * k), round((y1 - y) * k) + _TITLE_PX)

    world = agent.world if agent is not None else None
    if world is not None:
        spec = world.maps.spec
        explored = world.maps["explored"]
        obstacle = world.maps["obstacle"]
        rr, cc = np.nonzero(explored | obstacle)
        if rr.size:
            xs, ys = spec.cell_to_world(rr, cc)
            u = np.round((xs - x0) * k).astype(np.int64)
            v = np.round((y1 - ys) * k).astype(np.int64) + _TITLE_PX
            ok = (u >= 0) & (u < img.shape[1]) & (v >= _TITLE_PX) & (v < img.shape[0])
            overlay = img.copy()
            obs_cells = obstacle[rr, cc]
            colour = np.where(obs_cells[:, None], [[90, 40, 40]], [[120, 200, 255]])
            r = max(1, int(round(spec.resolution * k / 2)))
            for (uu, vv, col) in zip(u[ok][::1], v[ok][::1], colour[ok], strict=True):
                cv2.rectangle(overlay, (int(uu) - r, int(vv) - r), (int(uu) + r, int(vv) + r),
                              tuple(int(c) for c in col), -1)
            img = cv2.addWeighted(overlay, 0.35, img, 0.65, 0.0)
        current = agent.blackboard_value("accepted") if agent is not None else None
        if current is None and agent is not None:
            current = agent.blackboard_value("candidate")
        for cand in world.objects.candidates():
            c = px(*cand.centre)
            black = world.is_blacklisted(cand.id)
            colour = (150, 150, 150) if black else (255, 140, 0)
            cv2.circle(img, c, 6, colour, 2, cv2.LINE_AA)
            if black:
                cv2.line(img, (c[0] - 5, c[1] - 5), (c[0] + 5, c[1] + 5), colour, 2)
            if cand.id == current:
                cv2.circle(img, c, 10, (255, 0, 0), 2, cv2.LINE_AA)
            cv2.putText(img, f"{cand.id}:{cand.label}", (c[0] + 8, c[1] - 6),
                        cv2.FONT_HERSHEY_SIMPLEX, 0.32, (20, 20, 20), 1, cv2.LINE_AA)
    end = px(env.pose.x, env.pose.y)
    cv2.drawMarker(img, end, (200, 0, 0), cv2.MARKER_TILTED_CROSS, 14, 2)
    band = np.full((20, img.shape[1], 3), 255, dtype=np.uint8)
    cv2.putText(band, f"{episode.instruction}  [{episode.granularity.value}]", (6, 14),
                cv2.FONT_HERSHEY_SIMPLEX, 0.42, (0, 0, 0), 1, cv2.LINE_AA)
    out: U8 = np.vstack([band, img])
    return out
