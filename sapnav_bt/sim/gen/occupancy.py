"""Objects being placed and the placement state of one room.

:class:`RoomCtx` holds a room-local occupancy grid built the way the rasteriser builds the
world (walls two cells thick, door gaps cut): free floor eroded by the agent radius must stay
connected from each door to every other door and to the space next to every object.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt
from scipy import ndimage

from ..house import Door
from .config import GeneratorConfig
from .geometry import FRect

FREE_TOP = 0.05  # objects lower than this (rugs) do not block the agent


@dataclass
class Obj:
    category: str
    x: float
    y: float
    width: float
    depth: float
    yaw_q: int  # yaw in quarter turns (front = +x, +y, -x, -y)
    bottom: float
    top: float
    round_fp: bool
    dims_norm: float
    on: Obj | None = None
    wall_mounted: bool = False
    against_wall: bool = False
    colour: str = ""
    material: str = ""
    size: str = ""
    shape: str = ""
    id: str = ""

    @property
    def half(self) -> tuple[float, float]:
        """Half extents along x and y."""
        if self.yaw_q % 2 == 0:
            return self.depth / 2.0, self.width / 2.0
        return self.width / 2.0, self.depth / 2.0

    @property
    def aabb(self) -> FRect:
        hx, hy = self.half
        return (self.x - hx, self.y - hy, self.x + hx, self.y + hy)

    @property
    def front(self) -> tuple[int, int]:
        return _QUARTERS[self.yaw_q % 4]


_QUARTERS = ((1, 0), (0, 1), (-1, 0), (0, -1))


def yaw_of(nx: float, ny: float) -> int:
    return _QUARTERS.index((round(nx), round(ny)))


@dataclass
class RoomCtx:
    """Placement state of one room: its geometry, doors, objects and navigation grid."""

    rect: FRect
    areas: list[tuple[str, FRect]]
    doors: list[Door]
    cfg: GeneratorConfig
    floor: list[Obj] = field(default_factory=list)
    mounted: list[Obj] = field(default_factory=list)
    stacked: list[Obj] = field(default_factory=list)
    keepout: list[FRect] = field(default_factory=list)
    base_free: npt.NDArray[np.bool_] = field(default_factory=lambda: np.zeros((1, 1), bool))
    approaches: list[tuple[int, int]] = field(default_factory=list)
    covered: float = 0.0

    def __post_init__(self) -> None:
        cfg = self.cfg
        x0, y0, x1, y1 = self.rect
        res = cfg.nav_resolution
        nx, ny = round((x1 - x0) / res), round((y1 - y0) / res)
        xs = x0 + (np.arange(nx) + 0.5) * res
        ys = y0 + (np.arange(ny) + 0.5) * res
        half_t = cfg.wall_thickness / 2.0
        band_x = (xs - x0 < half_t) | (x1 - xs < half_t)
        band_y = (ys - y0 < half_t) | (y1 - ys < half_t)
        free = ~(band_y[:, None] | band_x[None, :])
        reach = cfg.door_clearance + half_t + 0.01
        self.base_free = free
        self._xs, self._ys = xs, ys
        for d in self.doors:
            hw = d.width / 2.0
            if d.axis == "x":
                cols = np.abs(xs - d.x) <= hw
                rows = np.abs(ys - d.y) <= 0.2
                self.keepout.append((d.x - hw - 0.1, d.y - reach, d.x + hw + 0.1, d.y + reach))
            else:
                rows = np.abs(ys - d.y) <= hw
                cols = np.abs(xs - d.x) <= 0.2
                self.keepout.append((d.x - reach, d.y - hw - 0.1, d.x + reach, d.y + hw + 0.1))
            free[np.ix_(rows, cols)] = True
            nxn, nyn = d.normal
            px, py = d.x + nxn * 0.45, d.y + nyn * 0.45
            if not (x0 < px < x1 and y0 < py < y1):
                px, py = d.x - nxn * 0.45, d.y - nyn * 0.45
            self.approaches.append(self._cell(px, py))

    @property
    def area_m2(self) -> float:
        return (self.rect[2] - self.rect[0]) * (self.rect[3] - self.rect[1])

    def _cell(self, x: float, y: float) -> tuple[int, int]:
        res = self.cfg.nav_resolution
        r = min(max(int((y - self.rect[1]) / res), 0), self.base_free.shape[0] - 1)
        c = min(max(int((x - self.rect[0]) / res), 0), self.base_free.shape[1] - 1)
        return r, c

    def _mask(self, box: FRect) -> tuple[slice, slice]:
        xs, ys = self._xs, self._ys
        c0 = int(np.searchsorted(xs, box[0] - 1e-9, side="left"))
        c1 = int(np.searchsorted(xs, box[2] + 1e-9, side="right"))
        r0 = int(np.searchsorted(ys, box[1] - 1e-9, side="left"))
        r1 = int(np.searchsorted(ys, box[3] + 1e-9, side="right"))
        return slice(r0, r1), slice(c0, c1)

    def connected_with(self, extra: Obj | None) -> bool:
        """Whether free floor stays connected between doors and next to every object."""
        free = self.base_free.copy()
        blockers = [o for o in self.floor if o.top >= FREE_TOP]
        if extra is not None and extra.top >= FREE_TOP:
            blockers.append(extra)
        for o in blockers:
            free[self._mask(o.aabb)] = False
        padded = np.pad(free, 1, constant_values=False)
        dist = ndimage.distance_transform_edt(padded)[1:-1, 1:-1] * self.cfg.nav_resolution
        walk = dist >= self.cfg.agent_radius + self.cfg.nav_resolution / 2.0
        labels, _ = ndimage.label(walk)
        if not self.approaches:
            return True
        main = int(labels[self.approaches[0]])
        if main == 0 or any(int(labels[a]) != main for a in self.approaches):
            return False
        reach = self.cfg.agent_radius + 0.3
        for o in blockers:
            bx0, by0, bx1, by1 = o.aabb
            near = labels[self._mask((bx0 - reach, by0 - reach, bx1 + reach, by1 + reach))]
            if not bool(np.any(near == main)):
                return False
        return True


def wall_sides(area: FRect, room: FRect) -> list[tuple[float, float, float, float, float]]:
    """The area's edges lying on the room boundary: ``(nx, ny, line, s0, s1)``, inward normal."""
    ax0, ay0, ax1, ay1 = area
    out = []
    if abs(ax0 - room[0]) < 1e-6:
        out.append((1.0, 0.0, ax0, ay0, ay1))
    if abs(ax1 - room[2]) < 1e-6:
        out.append((-1.0, 0.0, ax1, ay0, ay1))
    if abs(ay0 - room[1]) < 1e-6:
        out.append((0.0, 1.0, ay0, ax0, ax1))
    if abs(ay1 - room[3]) < 1e-6:
        out.append((0.0, -1.0, ay1, ax0, ax1))
    return out
