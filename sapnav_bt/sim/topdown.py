"""Top-down maps and image dumps of the embedded simulator, for debugging and reports.

``draw_topdown`` draws a house with OpenCV: rooms in their floor colours (open-plan areas
tinted and labelled with their type), walls, doors (with a tick across the doorway), objects
as outlined footprints with short labels, and optionally the agent, its trajectory, view
points and highlighted objects.  Image up is world +y.  ``render_views`` turns one rendered
frame into colourised depth and instance images; ``save_png`` writes any of them.
"""

from __future__ import annotations

import logging
import math
from pathlib import Path

import cv2
import numpy as np
import numpy.typing as npt

from ..core.config import CameraConfig
from ..core.errors import SimulationError
from ..core.types import Pose
from .raster import WorldRaster
from .render import Renderer

logger = logging.getLogger(__name__)

U8 = npt.NDArray[np.uint8]
_FONT = cv2.FONT_HERSHEY_SIMPLEX
_WALL = (60, 60, 64)
_OUTLINE = (40, 40, 40)
_AGENT = (220, 30, 30)
_TRAJ = (30, 90, 220)
_VIEW = (20, 160, 60)
_HIGHLIGHT = (255, 0, 200)
TITLE_PX = 34


def _text(
    img: U8, text: str, org: tuple[int, int], scale: float, colour: tuple[int, int, int]
) -> None:
    """Draw legible text: a light halo under dark text."""
    cv2.putText(img, text, org, _FONT, scale, (255, 255, 255), 2, cv2.LINE_AA)
    cv2.putText(img, text, org, _FONT, scale, colour, 1, cv2.LINE_AA)


def draw_topdown(
    raster: WorldRaster,
    *,
    scale_px_per_m: float = 40,
    agent: Pose | None = None,
    trajectory: list[tuple[float, float]] | None = None,
    view_points: list[tuple[float, float]] | None = None,
    highlight_ids: set[str] | None = None,
    labels: bool = True,
) -> U8:
    """Draw a top-down map of ``raster.house`` (uint8 RGB, world +y is image up)."""
    if not (math.isfinite(scale_px_per_m) and scale_px_per_m > 0):
        raise SimulationError(f"scale_px_per_m must be positive, got {scale_px_per_m}")
    house = raster.house
    x0, y0, x1, y1 = raster.spec.extent
    k = float(scale_px_per_m)
    w = max(1, round((x1 - x0) * k))
    h = max(1, round((y1 - y0) * k))
    img = np.full((h + TITLE_PX, w, 3), 245, dtype=np.uint8)
    body = img[TITLE_PX:]
    highlight = highlight_ids or set()

    def px(x: float, y: float) -> tuple[int, int]:
        return (round((x - x0) * k), round((y1 - y) * k))

    def poly(points: list[tuple[float, float]]) -> npt.NDArray[np.int32]:
        return np.array([px(x, y) for x, y in points], dtype=np.int32).reshape(-1, 1, 2)

    small = max(0.28, min(0.45, k / 110.0))
    # rooms and areas
    for room in house.rooms:
        base = np.array(room.floor_colour, dtype=np.float64)
        for ai, area in enumerate(room.areas):
            tint = base if ai == 0 else np.clip(base * (0.88 if ai % 2 else 1.1), 0, 255)
            colour = tuple(int(c) for c in tint)
            for ax0, ay0, ax1, ay1 in area.rects:
                cv2.fillPoly(body, [poly([(ax0, ay0), (ax1, ay0), (ax1, ay1), (ax0, ay1)])], colour)
    # walls and door frames from the raster (exactly what the renderer sees)
    for wall in house.walls:
        cv2.line(
            body,
            px(wall.x0, wall.y0),
            px(wall.x1, wall.y1),
            _WALL,
            max(1, round(wall.thickness * k)),
            cv2.LINE_AA,
        )
    for door in house.doors:
        hw = door.width / 2.0
        if door.axis == "x":
            a, b = (door.x - hw, door.y), (door.x + hw, door.y)
            t0, t1 = (door.x, door.y - 0.15), (door.x, door.y + 0.15)
        else:
            a, b = (door.x, door.y - hw), (door.x, door.y + hw)
            t0, t1 = (door.x - 0.15, door.y), (door.x + 0.15, door.y)
        cv2.line(body, px(*a), px(*b), door.colour, max(2, round(0.06 * k)), cv2.LINE_AA)
        cv2.line(body, px(*t0), px(*t1), door.colour, 2, cv2.LINE_AA)
    # objects, lowest first so stacked objects stay visible
    iid_colour = raster.instance_colours
    for obj in sorted(house.objects, key=lambda o: (o.bottom, o.wall_mounted)):
        pts = poly(obj.footprint_polygon())
        colour = tuple(int(c) for c in iid_colour[raster.object_iid[obj.id]])
        cv2.fillPoly(body, [pts], colour)
        thick = 3 if obj.id in highlight else 1
        cv2.polylines(
            body, [pts], True, _HIGHLIGHT if obj.id in highlight else _OUTLINE, thick, cv2.LINE_AA
        )
    if labels:
        for room in house.rooms:
            for ai, area in enumerate(room.areas):
                r = max(area.rects, key=lambda q: (q[2] - q[0]) * (q[3] - q[1]))
                cx, cy = px((r[0] + r[2]) / 2.0, (r[1] + r[3]) / 2.0)
                (tw, _), _ = cv2.getTextSize(area.type, _FONT, small * 1.2, 1)
                _text(body, area.type, (cx - tw // 2, cy), small * 1.2, (20, 20, 120))
                if ai == 0:
                    sub = f"({room.id})"
                    (sw, sh), _ = cv2.getTextSize(sub, _FONT, small, 1)
                    _text(body, sub, (cx - sw // 2, cy + sh + 6), small, (20, 20, 120))
        for obj in house.objects:
            if max(obj.width, obj.depth) * k < 14:  # too small to label legibly
                continue
            label = obj.category if len(obj.category) <= 12 else obj.category[:11] + "."
            ox, oy = px(obj.x, obj.y)
            _text(body, label, (ox - 8, oy + 4), small, (20, 20, 20))
    if trajectory and len(trajectory) > 1:
        cv2.polylines(body, [poly(list(trajectory))], False, _TRAJ, 2, cv2.LINE_AA)
    for vx, vy in view_points or []:
        cv2.circle(body, px(vx, vy), 3, _VIEW, -1, cv2.LINE_AA)
    if agent is not None:
        if not (math.isfinite(agent.x) and math.isfinite(agent.y) and math.isfinite(agent.yaw)):
            raise SimulationError(f"cannot draw a non-finite agent pose {agent}")
        centre = px(agent.x, agent.y)
        radius = max(3, round(0.18 * k))
        cv2.circle(body, centre, radius, _AGENT, -1, cv2.LINE_AA)
        tip = px(agent.x + 0.4 * math.cos(agent.yaw), agent.y + 0.4 * math.sin(agent.yaw))
        cv2.line(body, centre, tip, (0, 0, 0), 2, cv2.LINE_AA)
    title = f"{house.name}: {len(house.rooms)} rooms, {len(house.objects)} objects"
    legend = "red: agent  blue: path  green: view points  magenta: highlighted"
    cv2.putText(img, title, (4, 13), _FONT, 0.4, (0, 0, 0), 1, cv2.LINE_AA)
    cv2.putText(img, legend, (4, 28), _FONT, 0.35, (60, 60, 60), 1, cv2.LINE_AA)
    return img


def save_png(path: str | Path, image: U8) -> Path:
    """Write an RGB (or single-channel) uint8 image as PNG; returns the path."""
    p = Path(path)
    p.parent.mkdir(parents=True, exist_ok=True)
    arr = np.ascontiguousarray(image)
    out = cv2.cvtColor(arr, cv2.COLOR_RGB2BGR) if arr.ndim == 3 else arr
    if not cv2.imwrite(str(p), out):
        raise SimulationError(f"{p}: could not write PNG")
    logger.debug("wrote %s", p)
    return p


def instance_palette(ids: npt.NDArray[np.int32]) -> U8:
    """A deterministic colour per instance id (0 black, floor and ceiling greys)."""
    i = ids.astype(np.uint32)
    r = (i * np.uint32(2654435761)) >> np.uint32(24)
    g = (i * np.uint32(2246822519)) >> np.uint32(24)
    b = (i * np.uint32(3266489917)) >> np.uint32(24)
    out = np.stack([r, g, b], axis=-1).astype(np.uint8) | np.uint8(40)
    out[ids == 0] = 0
    out[ids == 1] = (90, 90, 90)
    out[ids == 2] = (200, 200, 200)
    return out


def render_views(raster: WorldRaster, camera: CameraConfig, pose: Pose) -> dict[str, U8]:
    """Render one frame and return PNG-ready images: ``rgb``, ``depth``, ``instance``."""
    out = Renderer(raster, camera).render(pose)
    span = camera.max_depth - camera.min_depth
    d8 = np.clip((out.depth - camera.min_depth) / span * 255.0, 0, 255).astype(np.uint8)
    depth_bgr = cv2.applyColorMap(d8, cv2.COLORMAP_TURBO)
    return {
        "rgb": out.rgb,
        "depth": np.asarray(cv2.cvtColor(depth_bgr, cv2.COLOR_BGR2RGB), dtype=np.uint8),
        "instance": instance_palette(out.instance),
    }
