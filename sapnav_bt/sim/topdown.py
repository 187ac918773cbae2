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
from dataclasses import dataclass, field
from pathlib import Path
from typing import ClassVar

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
Colour = tuple[int, int, int]
Box = tuple[int, int, int, int]
_FONT = cv2.FONT_HERSHEY_SIMPLEX
_WALL = (60, 60, 64)
_OUTLINE = (40, 40, 40)
_AGENT = (220, 30, 30)
_TRAJ = (30, 90, 220)
_VIEW = (20, 160, 60)
_HIGHLIGHT = (255, 0, 200)
_START = (0, 150, 0)
_STOP = (200, 0, 0)
TITLE_PX = 34
DEFAULT_SCALE_PX_PER_M = 80.0
"""Top-down pictures are drawn at 80 px per metre by default (a 20 × 15 m house is
1600 × 1200 px): twice the earlier 40, so object labels are readable at 1:1."""

# label priorities: lower is placed first; MUST labels are always drawn (moved, with a leader
# line, when their place is taken)
PRIORITY_TARGET = 0
PRIORITY_CANDIDATE = 1
PRIORITY_ROOM = 2
PRIORITY_OBJECT = 3


@dataclass
class _Label:
    text: str
    anchor: tuple[int, int]
    priority: int
    colour: Colour
    scale: float
    must: bool


@dataclass
class TopdownLayout:
    """What a top-down picture holds, for tests and callers: the placed label boxes (image
    pixels, ``x0, y0, x1, y1``), the labels dropped for want of room, the marker kinds drawn
    and the kinds its legend explains, and where the map body starts (``body_origin``: the
    image row and column of the map's top-left pixel)."""

    label_boxes: list[Box] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    dropped: list[str] = field(default_factory=list)
    used_kinds: set[str] = field(default_factory=set)
    legend_kinds: set[str] = field(default_factory=set)
    body_origin: tuple[int, int] = (TITLE_PX, 0)


def _overlaps(a: Box, b: Box, pad: int = 2) -> bool:
    return not (
        a[2] + pad <= b[0] or b[2] + pad <= a[0] or a[3] + pad <= b[1] or b[3] + pad <= a[1]
    )


class TopdownCanvas:
    """A top-down picture under construction: the house, overlays, labels and a legend.

    Drawing calls register the *kind* of mark they make (``"door"``, ``"path"``, ...) with its
    legend entry; :meth:`finish` places every label without overlaps (by priority: targets,
    candidates, rooms, objects; a label that finds no free place is dropped, except the
    targets', which move away with a leader line), then adds a title band on top and a legend
    band below (every kind drawn, and a scale bar).
    """

    LEGEND: ClassVar[dict[str, tuple[str, str, Colour]]] = {
        # kind: (text, swatch shape, colour)
        "door": ("door (bar across the doorway)", "door", (160, 110, 60)),
        "closed door": ("closed door (thick bar, no tick)", "line", (110, 72, 40)),
        "target": ("target object (outlined)", "outline", _HIGHLIGHT),
        "view point": ("view point of a target", "dot", _VIEW),
        "path": ("agent's path", "line", _TRAJ),
        "start": ("start", "triangle", _START),
        "agent": ("agent (line: heading)", "disc", _AGENT),
        "stop": ("where the agent stopped", "cross", _STOP),
        "explored": ("explored (agent's map)", "fill", (120, 200, 255)),
        "obstacle": ("obstacle (agent's map)", "fill", (90, 40, 40)),
        "candidate": ("object candidate (id:label)", "ring", (255, 140, 0)),
        "rejected": ("rejected candidate", "crossed ring", (150, 150, 150)),
        "current": ("accepted / current candidate", "double ring", (255, 0, 0)),
    }

    def __init__(self, raster: WorldRaster, scale_px_per_m: float = DEFAULT_SCALE_PX_PER_M) -> None:
        if not (math.isfinite(scale_px_per_m) and scale_px_per_m > 0):
            raise SimulationError(f"scale_px_per_m must be positive, got {scale_px_per_m}")
        self.raster = raster
        self.k = float(scale_px_per_m)
        x0, y0, x1, y1 = raster.spec.extent
        self.x0, self.y1 = x0, y1
        w = max(1, round((x1 - x0) * self.k))
        h = max(1, round((y1 - y0) * self.k))
        self.body: U8 = np.full((h, w, 3), 245, dtype=np.uint8)
        self.small = max(0.34, min(0.5, self.k / 160.0))
        self._labels: list[_Label] = []
        self.used: list[str] = []
        self.title = ""

    # -- coordinates ---------------------------------------------------------------------
    def px(self, x: float, y: float) -> tuple[int, int]:
        """Body pixel ``(col, row)`` of a world point (image up is +y)."""
        return (round((x - self.x0) * self.k), round((self.y1 - y) * self.k))

    def poly(self, points: list[tuple[float, float]]) -> npt.NDArray[np.int32]:
        """Body pixels of a world polygon, as OpenCV wants them."""
        return np.array([self.px(x, y) for x, y in points], dtype=np.int32).reshape(-1, 1, 2)

    def use(self, kind: str) -> None:
        """Record that a mark of ``kind`` was drawn (its legend entry will be shown)."""
        if kind not in self.LEGEND:
            raise SimulationError(f"no legend entry for mark kind {kind!r}")
        if kind not in self.used:
            self.used.append(kind)

    def label(
        self,
        text: str,
        anchor: tuple[int, int],
        priority: int,
        colour: Colour = (20, 20, 20),
        scale: float | None = None,
        must: bool = False,
    ) -> None:
        """Ask for a label near body pixel ``anchor`` (placed in :meth:`finish`)."""
        self._labels.append(
            _Label(text, anchor, priority, colour, scale or self.small, must or priority == 0)
        )

    # -- the house -----------------------------------------------------------------------
    def draw_house(self, highlight_ids: set[str] | None = None, labels: bool = True) -> None:
        """Rooms (floor colours, open-plan areas tinted), walls, doors, objects; labels for
        room areas and for objects large enough to carry one."""
        house = self.raster.house
        body, k = self.body, self.k
        highlight = highlight_ids or set()
        for room in house.rooms:
            base = np.array(room.floor_colour, dtype=np.float64)
            for ai, area in enumerate(room.areas):
                tint = base if ai == 0 else np.clip(base * (0.88 if ai % 2 else 1.1), 0, 255)
                colour = tuple(int(c) for c in tint)
                for ax0, ay0, ax1, ay1 in area.rects:
                    cv2.fillPoly(
                        body, [self.poly([(ax0, ay0), (ax1, ay0), (ax1, ay1), (ax0, ay1)])], colour
                    )
        for wall in house.walls:
            cv2.line(
                body,
                self.px(wall.x0, wall.y0),
                self.px(wall.x1, wall.y1),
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
            if not door.is_open:  # a closed door: a thick bar, no tick
                cv2.line(
                    body,
                    self.px(*a),
                    self.px(*b),
                    door.colour,
                    max(3, round(0.14 * k)),
                    cv2.LINE_AA,
                )
                self.use("closed door")
                continue
            cv2.line(
                body, self.px(*a), self.px(*b), door.colour, max(2, round(0.06 * k)), cv2.LINE_AA
            )
            cv2.line(body, self.px(*t0), self.px(*t1), door.colour, 2, cv2.LINE_AA)
            self.use("door")
        iid_colour = self.raster.instance_colours
        for obj in sorted(house.objects, key=lambda o: (o.bottom, o.wall_mounted)):
            polys = [self.poly(p) for p in obj.footprint_parts()]  # an L sofa: two parts
            colour = tuple(int(c) for c in iid_colour[self.raster.object_iid[obj.id]])
            cv2.fillPoly(body, polys, colour)
            hit = obj.id in highlight
            cv2.polylines(
                body, polys, True, _HIGHLIGHT if hit else _OUTLINE, 3 if hit else 1, cv2.LINE_AA
            )
            if hit:
                self.use("target")
        if not labels:
            return
        for room in house.rooms:
            for ai, area in enumerate(room.areas):
                r = max(area.rects, key=lambda q: (q[2] - q[0]) * (q[3] - q[1]))
                centre = self.px((r[0] + r[2]) / 2.0, (r[1] + r[3]) / 2.0)
                name = area.type if ai else f"{area.type} ({room.id})"
                self.label(name, centre, PRIORITY_ROOM, (20, 20, 120), self.small * 1.15)
        for obj in house.objects:
            hit = obj.id in highlight
            if not hit and max(obj.width, obj.depth) * k < 20:  # too small to label legibly
                continue
            self.label(
                obj.category,
                self.px(obj.x, obj.y),
                PRIORITY_TARGET if hit else PRIORITY_OBJECT,
                _HIGHLIGHT if hit else (20, 20, 20),
            )

    # -- overlays ------------------------------------------------------------------------
    def draw_path(self, trajectory: list[tuple[float, float]]) -> None:
        """The agent's path, with a start marker at its first point."""
        if len(trajectory) > 1:
            cv2.polylines(self.body, [self.poly(list(trajectory))], False, _TRAJ, 2, cv2.LINE_AA)
            self.use("path")
        if trajectory:
            self.draw_start(*trajectory[0])

    def draw_start(self, x: float, y: float) -> None:
        """A triangle where the episode started."""
        c = self.px(x, y)
        r = max(6, round(0.2 * self.k))
        tri = np.array([(c[0], c[1] - r), (c[0] - r, c[1] + r), (c[0] + r, c[1] + r)], np.int32)
        cv2.fillPoly(self.body, [tri.reshape(-1, 1, 2)], _START, cv2.LINE_AA)
        self.use("start")

    def draw_view_points(self, points: list[tuple[float, float]]) -> None:
        """Small green dots at the targets' view points."""
        for vx, vy in points:
            cv2.circle(self.body, self.px(vx, vy), 3, _VIEW, -1, cv2.LINE_AA)
        if points:
            self.use("view point")

    def draw_agent(self, pose: Pose) -> None:
        """A red disc with a heading line."""
        if not (math.isfinite(pose.x) and math.isfinite(pose.y) and math.isfinite(pose.yaw)):
            raise SimulationError(f"cannot draw a non-finite agent pose {pose}")
        centre = self.px(pose.x, pose.y)
        radius = max(3, round(0.18 * self.k))
        cv2.circle(self.body, centre, radius, _AGENT, -1, cv2.LINE_AA)
        tip = self.px(pose.x + 0.4 * math.cos(pose.yaw), pose.y + 0.4 * math.sin(pose.yaw))
        cv2.line(self.body, centre, tip, (0, 0, 0), 2, cv2.LINE_AA)
        self.use("agent")

    def draw_stop(self, x: float, y: float) -> None:
        """A tilted cross where the agent stopped."""
        cv2.drawMarker(
            self.body,
            self.px(x, y),
            _STOP,
            cv2.MARKER_TILTED_CROSS,
            max(14, round(0.35 * self.k)),
            3,
        )
        self.use("stop")

    # -- finishing -----------------------------------------------------------------------
    def _place(self, layout: TopdownLayout) -> None:
        h, w = self.body.shape[:2]
        placed: list[Box] = []
        for lab in sorted(self._labels, key=lambda q: (q.priority, q.text)):
            (tw, th), base = cv2.getTextSize(lab.text, _FONT, lab.scale, 1)
            bw, bh = tw + 6, th + base + 4
            ax, ay = lab.anchor
            spots = [
                (ax + 8, ay - bh // 2),
                (ax - 8 - bw, ay - bh // 2),
                (ax - bw // 2, ay - 8 - bh),
                (ax - bw // 2, ay + 8),
                (ax - bw // 2, ay - bh // 2),
                (ax + 8, ay - 8 - bh),
                (ax - 8 - bw, ay + 8),
            ]
            if lab.must:
                for r in (24, 40, 60, 90, 130):
                    for t in range(12):
                        a = 2 * math.pi * t / 12
                        spots.append(
                            (
                                round(ax + r * math.cos(a) - bw / 2),
                                round(ay + r * math.sin(a) - bh / 2),
                            )
                        )
            box = None
            for sx, sy in spots:
                sx, sy = min(max(sx, 0), w - bw), min(max(sy, 0), h - bh)
                cand = (sx, sy, sx + bw, sy + bh)
                if cand[0] < 0 or cand[1] < 0:
                    continue  # wider than the picture
                if not any(_overlaps(cand, b) for b in placed):
                    box = cand
                    break
            if box is None:
                layout.dropped.append(lab.text)
                continue
            placed.append(box)
            cx, cy = (box[0] + box[2]) // 2, (box[1] + box[3]) // 2
            if math.hypot(cx - ax, cy - ay) > max(bw, bh):  # moved away: a leader line
                cv2.line(self.body, (ax, ay), (cx, cy), lab.colour, 1, cv2.LINE_AA)
            sub = self.body[box[1] : box[3], box[0] : box[2]].astype(np.float32)
            self.body[box[1] : box[3], box[0] : box[2]] = (0.2 * sub + 0.8 * 255).astype(np.uint8)
            cv2.putText(
                self.body,
                lab.text,
                (box[0] + 3, box[3] - base - 2),
                _FONT,
                lab.scale,
                lab.colour,
                1,
                cv2.LINE_AA,
            )
            layout.label_boxes.append(box)
            layout.labels.append(lab.text)

    def _legend(self, width: int, layout: TopdownLayout) -> U8:
        scale = 0.42
        rows: list[list[tuple[str, int]]] = [[]]
        x = 6
        items = [kind for kind in self.LEGEND if kind in self.used]
        for kind in items:
            text = self.LEGEND[kind][0]
            (tw, _), _ = cv2.getTextSize(text, _FONT, scale, 1)
            need = 28 + tw + 14
            if x + need > width and rows[-1]:
                rows.append([])
                x = 6
            rows[-1].append((kind, x))
            x += need
        bar_m = 1.0 if self.k >= 40 else 5.0
        bar_px = round(bar_m * self.k)
        line_h = 20
        band = np.full((line_h * len(rows) + 30, width, 3), 255, dtype=np.uint8)
        for i, row in enumerate(rows):
            y = 14 + i * line_h
            for kind, x0 in row:
                text, shape, colour = self.LEGEND[kind]
                self._swatch(band, shape, colour, (x0, y - 8, x0 + 22, y + 4))
                cv2.putText(
                    band, text, (x0 + 28, y + 3), _FONT, scale, (30, 30, 30), 1, cv2.LINE_AA
                )
                layout.legend_kinds.add(kind)
        y = band.shape[0] - 10
        cv2.line(band, (6, y), (6 + bar_px, y), (0, 0, 0), 3)
        for xx in (6, 6 + bar_px):
            cv2.line(band, (xx, y - 5), (xx, y + 5), (0, 0, 0), 2)
        cv2.putText(
            band, f"{bar_m:g} m", (12 + bar_px, y + 4), _FONT, scale, (0, 0, 0), 1, cv2.LINE_AA
        )
        return band

    @staticmethod
    def _swatch(img: U8, shape: str, colour: Colour, box: Box) -> None:
        x0, y0, x1, y1 = box
        c = ((x0 + x1) // 2, (y0 + y1) // 2)
        if shape == "fill":
            cv2.rectangle(img, (x0, y0), (x1, y1), colour, -1)
        elif shape == "outline":
            cv2.rectangle(img, (x0 + 2, y0), (x1 - 2, y1), colour, 2)
        elif shape == "line":
            cv2.line(img, (x0, c[1]), (x1, c[1]), colour, 2, cv2.LINE_AA)
        elif shape == "door":
            cv2.line(img, (x0, c[1]), (x1, c[1]), colour, 3)
            cv2.line(img, (c[0], y0), (c[0], y1), colour, 2)
        elif shape == "dot":
            cv2.circle(img, c, 3, colour, -1, cv2.LINE_AA)
        elif shape == "disc":
            cv2.circle(img, c, 5, colour, -1, cv2.LINE_AA)
            cv2.line(img, c, (c[0] + 9, c[1]), (0, 0, 0), 2)
        elif shape == "triangle":
            tri = np.array([(c[0], y0), (c[0] - 6, y1), (c[0] + 6, y1)], np.int32)
            cv2.fillPoly(img, [tri.reshape(-1, 1, 2)], colour)
        elif shape == "cross":
            cv2.drawMarker(img, c, colour, cv2.MARKER_TILTED_CROSS, 12, 2)
        elif shape in ("ring", "crossed ring", "double ring"):
            cv2.circle(img, c, 5, colour, 2, cv2.LINE_AA)
            if shape == "crossed ring":
                cv2.line(img, (c[0] - 4, c[1] - 4), (c[0] + 4, c[1] + 4), colour, 2)
            if shape == "double ring":
                cv2.circle(img, c, 8, colour, 2, cv2.LINE_AA)

    def finish(self, title: str | None = None) -> tuple[U8, TopdownLayout]:
        """Place the labels, add the title band and the legend; the picture and its layout."""
        layout = TopdownLayout(used_kinds=set(self.used))
        self._place(layout)
        w = self.body.shape[1]
        band = np.full((TITLE_PX, w, 3), 255, dtype=np.uint8)
        house = self.raster.house
        head = title or f"{house.name}: {len(house.rooms)} rooms, {len(house.objects)} objects"
        cv2.putText(band, head[: max(8, w // 7)], (4, 22), _FONT, 0.5, (0, 0, 0), 1, cv2.LINE_AA)
        legend = self._legend(w, layout)
        layout.body_origin = (TITLE_PX, 0)
        return np.vstack([band, self.body, legend]), layout


def draw_topdown(
    raster: WorldRaster,
    *,
    scale_px_per_m: float = DEFAULT_SCALE_PX_PER_M,
    agent: Pose | None = None,
    trajectory: list[tuple[float, float]] | None = None,
    view_points: list[tuple[float, float]] | None = None,
    highlight_ids: set[str] | None = None,
    labels: bool = True,
) -> U8:
    """A top-down map of ``raster.house`` (uint8 RGB, world +y is image up): a title band,
    the map, and a legend of exactly what was drawn with a scale bar
    (:class:`TopdownCanvas`)."""
    return draw_topdown_layout(
        raster,
        scale_px_per_m=scale_px_per_m,
        agent=agent,
        trajectory=trajectory,
        view_points=view_points,
        highlight_ids=highlight_ids,
        labels=labels,
    )[0]


def draw_topdown_layout(
    raster: WorldRaster,
    *,
    scale_px_per_m: float = DEFAULT_SCALE_PX_PER_M,
    agent: Pose | None = None,
    trajectory: list[tuple[float, float]] | None = None,
    view_points: list[tuple[float, float]] | None = None,
    highlight_ids: set[str] | None = None,
    labels: bool = True,
) -> tuple[U8, TopdownLayout]:
    """:func:`draw_topdown` and the picture's :class:`TopdownLayout`."""
    canvas = TopdownCanvas(raster, scale_px_per_m)
    canvas.draw_house(highlight_ids, labels)
    if trajectory:
        canvas.draw_path(list(trajectory))
    canvas.draw_view_points(list(view_points or []))
    if agent is not None:
        canvas.draw_agent(agent)
    return canvas.finish()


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
