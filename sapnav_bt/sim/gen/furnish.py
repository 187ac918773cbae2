"""Furnishing one room: drawing furniture and small objects and placing them.

:class:`Furnisher` walks a room's areas and places the items of each area's type from the
furniture table (against or along a wall, in a corner, in the centre, beside or on another
object, wall-mounted), checking every floor-standing placement with
:meth:`RoomCtx.connected_with`; it also draws each object's colour, material, size and shape.
"""

from __future__ import annotations

import numpy as np

from .catalogue import CategorySpec, FurnitureTable, ItemSpec
from .config import GeneratorConfig
from .geometry import FRect, inside, overlap
from .occupancy import FREE_TOP, Obj, RoomCtx, wall_sides, yaw_of

_FLOOR_KINDS = ("against_wall", "along_wall", "corner", "centre")
_SIDE_DEFAULTS = {"nightstand": "lateral", "office chair": "front", "coffee table": "front"}


def _grid(sx: float, sy: float, hx: float, hy: float) -> list[tuple[float, float]]:
    """Offsets in ``[-sx, sx] × [-sy, sy]`` about one object width apart (at most 11 × 11)."""

    def axis(span: float, half: float) -> list[float]:
        n = min(int(2.0 * span / max(2.0 * half + 0.01, 0.04)) + 1, 10)
        if n <= 1 or span <= 0.0:
            return [0.0]
        return [-span + 2.0 * span * i / n for i in range(n + 1)]

    return [(gx, gy) for gx in axis(sx, hx) for gy in axis(sy, hy)]


def _clear(
    par: Obj,
    off: tuple[float, float],
    hx: float,
    hy: float,
    inner: FRect,
    taken: list[FRect],
) -> bool:
    """Whether a ``2hx × 2hy`` object at ``off`` from ``par``'s centre fits on its top,
    1 cm clear of the objects already there (``taken``)."""
    x, y = round(par.x + off[0], 3), round(par.y + off[1], 3)
    bb = (x - hx, y - hy, x + hx, y + hy)
    return inside(bb, inner) and not any(overlap(bb, t, 0.01) for t in taken)


class Furnisher:
    """Draws and places the objects of one room, area by area."""

    def __init__(
        self,
        rng: np.random.Generator,
        table: FurnitureTable,
        cfg: GeneratorConfig,
        used_attrs: dict[str, set[tuple[str, str, str, str]]],
    ) -> None:
        self.rng = rng
        self.table = table
        self.rooms = table.room_table(cfg.furnishing)
        self.dense = cfg.furnishing == "dense"
        self.cfg = cfg
        self.used_attrs = used_attrs
        self.wall_off = cfg.wall_thickness / 2.0 + cfg.wall_clearance + 0.01
        self.compact = False  # draw the smallest sizes (a retry for a crowded room)

    # -- drawing -------------------------------------------------------------------------
    def _dims(self, cat: str) -> tuple[float, float, float, float]:
        spec = self.table.categories[cat]
        tier = int(self.rng.integers(0, 3))
        if self.compact:
            tier = 0
        t = float(self.rng.uniform(tier / 3.0, (tier + 1) / 3.0))
        vals = []
        norms = []
        for lo, hi in (spec.w, spec.d, spec.h):
            u = min(max(t + float(self.rng.normal(0.0, 0.08)), 0.0), 1.0)
            vals.append(round(lo + u * (hi - lo), 3))
            if hi > lo:
                norms.append(u)
        # sum / len: numpy's mean of these two or three floats, bit for bit, without its overhead
        return vals[0], vals[1], vals[2], (sum(norms) / len(norms) if norms else 0.5)

    def _round(self, cat: str) -> bool:
        fp = self.table.categories[cat].footprint
        return fp == "round" or (fp == "any" and self.rng.random() < 0.4)

    def attributes(self, o: Obj) -> None:
        spec = self.table.categories[o.category]
        o.size = "small" if o.dims_norm < 1 / 3 else "medium" if o.dims_norm < 2 / 3 else "large"
        h = o.top - o.bottom
        if o.wall_mounted:
            if o.round_fp:
                o.shape = "round"
            elif h >= 1.4 * o.width:
                o.shape = "tall"
            elif min(o.width, h) / max(o.width, h) >= 0.85:
                o.shape = "square"
            else:
                o.shape = "rectangular"
        else:
            horiz = max(o.width, o.depth)
            if h >= 2.0 * horiz and h >= 0.8:
                o.shape = "tall"
            elif o.round_fp:
                o.shape = "round"
            elif h >= 1.5 * horiz and h >= 0.5:
                o.shape = "tall"
            elif h <= 0.35 * horiz:
                o.shape = "low"
            elif min(o.width, o.depth) / horiz >= 0.85:
                o.shape = "square"
            else:
                o.shape = "rectangular"
        used = self.used_attrs.setdefault(o.category, set())
        for _ in range(10):
            o.colour = str(spec.colours[int(self.rng.integers(0, len(spec.colours)))])
            o.material = str(spec.materials[int(self.rng.integers(0, len(spec.materials)))])
            if (o.colour, o.material, o.size, o.shape) not in used:
                break
        used.add((o.colour, o.material, o.size, o.shape))

    # -- checks --------------------------------------------------------------------------
    def _floor_ok(
        self,
        ctx: RoomCtx,
        o: Obj,
        box: FRect,
        required: bool,
        gap: float = 0.03,
        ignore: Obj | None = None,
    ) -> bool:
        bb = o.aabb
        if not inside(bb, box):
            return False
        if any(overlap(bb, k) for k in ctx.keepout):
            return False
        if any(overlap(bb, f.aabb, gap) for f in ctx.floor if f is not ignore):
            return False
        blocks = o.top >= FREE_TOP
        if blocks:  # required items may exceed the coverage cap a little
            area = (bb[2] - bb[0]) * (bb[3] - bb[1])
            cap = self.cfg.max_floor_coverage + (0.1 if required else 0.0)
            if ctx.covered + area > cap * ctx.area_m2:
                return False
        return not blocks or ctx.connected_with(o)

    def _usable(self, ctx: RoomCtx, area: FRect) -> FRect:
        walls = {(nx, ny) for nx, ny, *_ in wall_sides(area, ctx.rect)}
        inner = 0.05
        return (
            area[0] + (self.wall_off if (1.0, 0.0) in walls else inner),
            area[1] + (self.wall_off if (0.0, 1.0) in walls else inner),
            area[2] - (self.wall_off if (-1.0, 0.0) in walls else inner),
            area[3] - (self.wall_off if (0.0, -1.0) in walls else inner),
        )

    # -- placements ----------------------------------------------------------------------
    def _new(self, cat: str, yaw_q: int = 0) -> Obj:
        w, d, h, norm = self._dims(cat)
        return Obj(cat, 0.0, 0.0, w, d, yaw_q, 0.0, h, self._round(cat), norm)

    def _against_wall(
        self, ctx: RoomCtx, area: FRect, cat: str, required: bool, side_on: bool = False
    ) -> Obj | None:
        """Back against a wall, front to the room (``side_on``: a long side to the wall)."""
        sides = wall_sides(area, ctx.rect)
        if not sides:
            return None
        box = self._usable(ctx, area)
        for _ in range(24 if required else 7):
            nx, ny, _line, _s0, _s1 = sides[int(self.rng.integers(0, len(sides)))]
            yaw_q = yaw_of(nx, ny)
            if side_on:
                yaw_q = (yaw_q + (1 if self.rng.random() < 0.5 else 3)) % 4
            o = self._new(cat, yaw_q)
            hx, hy = o.half
            if nx != 0.0:
                o.x = box[0] + hx if nx > 0 else box[2] - hx
                lo, hi = box[1] + hy, box[3] - hy
                if hi < lo:
                    continue
                o.y = round(float(self.rng.uniform(lo, hi)), 3)
            else:
                o.y = box[1] + hy if ny > 0 else box[3] - hy
                lo, hi = box[0] + hx, box[2] - hx
                if hi < lo:
                    continue
                o.x = round(float(self.rng.uniform(lo, hi)), 3)
            o.against_wall = True
            if self._floor_ok(ctx, o, box, required):
                return o
        return None

    def _corner(self, ctx: RoomCtx, area: FRect, cat: str, required: bool) -> Obj | None:
        sides = wall_sides(area, ctx.rect)
        xs = [s for s in sides if s[0] != 0.0]
        ys = [s for s in sides if s[1] != 0.0]
        if not xs or not ys:
            return None
        box = self._usable(ctx, area)
        for _ in range(8 if required else 4):
            sx = xs[int(self.rng.integers(0, len(xs)))]
            sy = ys[int(self.rng.integers(0, len(ys)))]
            facing = sx if self.rng.random() < 0.5 else sy
            o = self._new(cat, yaw_of(facing[0], facing[1]))
            hx, hy = o.half
            o.x = box[0] + hx if sx[0] > 0 else box[2] - hx
            o.y = box[1] + hy if sy[1] > 0 else box[3] - hy
            o.against_wall = True
            if self._floor_ok(ctx, o, box, required):
                return o
        return None

    def _centre(self, ctx: RoomCtx, area: FRect, cat: str, required: bool) -> Obj | None:
        box = self._usable(ctx, area)
        for _ in range(14 if required else 7):
            o = self._new(cat, int(self.rng.integers(0, 4)))
            hx, hy = o.half
            m = 0.45
            if box[2] - box[0] < 2 * (hx + m) or box[3] - box[1] < 2 * (hy + m):
                m = 0.0
            lo_x, hi_x = box[0] + hx + m, box[2] - hx - m
            lo_y, hi_y = box[1] + hy + m, box[3] - hy - m
            if hi_x < lo_x or hi_y < lo_y:
                continue
            o.x = round(float(self.rng.uniform(lo_x, hi_x)), 3)
            o.y = round(float(self.rng.uniform(lo_y, hi_y)), 3)
            if self._floor_ok(ctx, o, box, required):
                return o
        return None

    def _beside(
        self, ctx: RoomCtx, area: FRect, item: ItemSpec, parents: list[str], required: bool
    ) -> Obj | None:
        cands = [f for f in ctx.floor if f.category in parents]
        if not cands:
            return None
        box = self._usable(ctx, (ctx.rect[0], ctx.rect[1], ctx.rect[2], ctx.rect[3]))
        side_mode = item.side if item.side != "any" else _SIDE_DEFAULTS.get(item.category, "any")
        for _ in range(12 if required else 6):
            par = cands[int(self.rng.integers(0, len(cands)))]
            fx, fy = par.front
            lateral = [(-fy, fx), (fy, -fx)]
            if side_mode == "front":
                options = [(fx, fy)]
            elif side_mode == "lateral":
                options = lateral
            else:
                options = [(fx, fy), *lateral, (-fx, -fy)]
            ux, uy = options[int(self.rng.integers(0, len(options)))]
            is_lat = (ux, uy) in lateral
            if is_lat and par.against_wall:
                o = self._new(item.category, par.yaw_q)
            else:
                o = self._new(item.category, yaw_of(-ux, -uy))
            phx, phy = par.half
            hx, hy = o.half
            gap = float(self.rng.uniform(*item.gap))
            if ux != 0:
                o.x = par.x + ux * (phx + gap + hx + 0.001)
                if is_lat and par.against_wall:  # align the backs against the wall
                    o.y = par.y - fy * (phy - hy)
                else:
                    span = max(phy - hy * 0.5, 0.0)
                    o.y = par.y + float(self.rng.uniform(-span, span))
            else:
                o.y = par.y + uy * (phy + gap + hy + 0.001)
                if is_lat and par.against_wall:
                    o.x = par.x - fx * (phx - hx)
                else:
                    span = max(phx - hx * 0.5, 0.0)
                    o.x = par.x + float(self.rng.uniform(-span, span))
            o.x, o.y = round(o.x, 3), round(o.y, 3)
            o.against_wall = is_lat and par.against_wall
            if self._floor_ok(ctx, o, box, required, gap=0.0):
                return o
        return None

    def _on(self, ctx: RoomCtx, cat: str, parents: list[str], required: bool) -> Obj | None:
        cands = [f for f in ctx.floor if f.category in parents and f.top >= FREE_TOP]
        if not cands:
            return None
        spec = self.table.categories[cat]
        for _ in range(10 if required else 5):
            par = cands[int(self.rng.integers(0, len(cands)))]
            o = self._new(cat, par.yaw_q)
            phx, phy = par.half
            scale = 0.7 if par.round_fp else 1.0
            ihx, ihy = phx * scale - 0.02, phy * scale - 0.02
            if not _shrink_to_fit(o, ihx, ihy, spec):
                continue
            hx, hy = o.half
            o.x = round(par.x + float(self.rng.uniform(-(ihx - hx), ihx - hx)), 3)
            o.y = round(par.y + float(self.rng.uniform(-(ihy - hy), ihy - hy)), 3)
            h = o.top
            o.bottom = par.top
            o.top = round(par.top + h, 3)
            o.on = par
            if o.top > self.cfg.wall_height - 0.05:
                continue
            bb = o.aabb
            inner = (par.x - ihx, par.y - ihy, par.x + ihx, par.y + ihy)
            if not inside(bb, inner):
                continue
            if any(overlap(bb, s.aabb, 0.01) for s in ctx.stacked if s.on is par):
                continue
            return o
        return None

    def _on_dense(self, ctx: RoomCtx, cat: str, parents: list[str]) -> Obj | None:
        """On top of a parent, next to what already stands there (``dense`` furnishing).

        Real surfaces carry several things (books, a lamp and a mug on one nightstand): every
        candidate parent is tried, in random order; on each, a few random spots and then the
        points of a grid over its top, in random order, find a spot clear of the objects already
        on it (1 cm apart), so a surface fills up before an item is dropped.  The object
        shrinks to fit a small top, within reason, as in :meth:`_on`.
        """
        cands = [f for f in ctx.floor if f.category in parents and f.top >= FREE_TOP]
        if not cands:
            return None
        spec = self.table.categories[cat]
        for k in self.rng.permutation(len(cands)):
            par = cands[int(k)]
            o = self._new(cat, par.yaw_q)
            phx, phy = par.half
            scale = 0.7 if par.round_fp else 1.0
            ihx, ihy = phx * scale - 0.02, phy * scale - 0.02
            if ihx <= 0.0 or ihy <= 0.0:
                continue
            if not _shrink_to_fit(o, ihx, ihy, spec):
                continue
            hx, hy = o.half
            h = o.top
            if par.top + h > self.cfg.wall_height - 0.05:
                continue
            sx, sy = max(ihx - hx, 0.0), max(ihy - hy, 0.0)
            taken = [s.aabb for s in ctx.stacked if s.on is par]
            u = self.rng.uniform(-1.0, 1.0, size=(4, 2))
            spots = [(float(a) * sx, float(b) * sy) for a, b in u]
            inner = (par.x - ihx, par.y - ihy, par.x + ihx, par.y + ihy)
            spot = next((p for p in spots if _clear(par, p, hx, hy, inner, taken)), None)
            if spot is None:
                if not taken:
                    continue
                grid = _grid(sx, sy, hx, hy)
                order = self.rng.permutation(len(grid))
                spot = next(
                    (grid[i] for i in order if _clear(par, grid[i], hx, hy, inner, taken)), None
                )
                if spot is None:
                    continue
            o.x, o.y = round(par.x + spot[0], 3), round(par.y + spot[1], 3)
            o.bottom = par.top
            o.top = round(par.top + h, 3)
            o.on = par
            return o
        return None

    def _wall_mounted(self, ctx: RoomCtx, area: FRect, cat: str, required: bool) -> Obj | None:
        sides = wall_sides(area, ctx.rect)
        spec = self.table.categories[cat]
        if not sides or spec.mount is None:
            return None
        half_t = self.cfg.wall_thickness / 2.0
        for _ in range(10 if required else 6):
            nx, ny, line, s0, s1 = sides[int(self.rng.integers(0, len(sides)))]
            o = self._new(cat, yaw_of(nx, ny))
            o.depth = 0.1
            o.wall_mounted = True
            h = o.top
            o.bottom = round(float(self.rng.uniform(*spec.mount)), 3)
            o.top = round(o.bottom + h, 3)
            if o.top > self.cfg.wall_height - 0.05:
                continue
            hw = o.width / 2.0
            lo, hi = s0 + 0.1 + hw, s1 - 0.1 - hw
            if hi < lo:
                continue
            along = round(float(self.rng.uniform(lo, hi)), 3)
            blocked = False
            for d in ctx.doors:
                same_line = (d.axis == "y" and nx != 0.0 and abs(d.x - line) < 1e-6) or (
                    d.axis == "x" and ny != 0.0 and abs(d.y - line) < 1e-6
                )
                if same_line:
                    dc = d.y if d.axis == "y" else d.x
                    if abs(along - dc) < d.width / 2.0 + 0.15 + hw:
                        blocked = True
            if blocked:
                continue
            perp = line + (nx + ny) * (half_t + 0.01)
            if nx != 0.0:
                o.x, o.y = round(perp, 3), along
                reach = (min(perp, perp + nx * 0.5), o.y - hw, max(perp, perp + nx * 0.5), o.y + hw)
            else:
                o.x, o.y = along, round(perp, 3)
                reach = (o.x - hw, min(perp, perp + ny * 0.5), o.x + hw, max(perp, perp + ny * 0.5))
            bb = o.aabb
            if any(overlap(bb, m.aabb, 0.05) for m in ctx.mounted):
                continue
            if any(overlap(reach, f.aabb) and f.top > o.bottom for f in ctx.floor):
                continue
            return o
        return None

    # -- driver --------------------------------------------------------------------------
    def _place(self, ctx: RoomCtx, area: FRect, item: ItemSpec, required: bool) -> Obj | None:
        for pl in item.place:
            o: Obj | None = None
            if pl == "against_wall":
                o = self._against_wall(ctx, area, item.category, required)
            elif pl == "along_wall":
                o = self._against_wall(ctx, area, item.category, required, side_on=True)
            elif pl == "corner":
                o = self._corner(ctx, area, item.category, required)
            elif pl == "centre":
                o = self._centre(ctx, area, item.category, required)
            elif pl == "wall_mounted":
                o = self._wall_mounted(ctx, area, item.category, required)
            elif pl.startswith("on:"):
                if self.dense:
                    o = self._on_dense(ctx, item.category, pl[3:].split("/"))
                else:
                    o = self._on(ctx, item.category, pl[3:].split("/"), required)
            elif pl.startswith("beside:"):
                o = self._beside(ctx, area, item, pl[7:].split("/"), required)
            if o is not None:
                return o
        return None

    def furnish(self, ctx: RoomCtx) -> int:
        """Place every drawn item in ``ctx``; returns how many required items failed."""
        failed = 0
        for atype, area in ctx.areas:
            spec = self.rooms.get(atype)
            if spec is None:
                continue
            entries: list[tuple[int, int, int, ItemSpec]] = []
            for idx, item in enumerate(spec.items):
                first = item.place[0]
                phase = (
                    0
                    if first in _FLOOR_KINDS
                    else 1
                    if first.startswith("beside:")
                    else 2
                    if first.startswith("on:")
                    else 3
                )
                if item.category == "rug":
                    phase = 1
                elif self.dense and self.table.categories[item.category].h[1] < FREE_TOP:
                    phase = 1  # mats, like rugs, go down after the furniture

                entries.append((phase, 0 if item.required else 1, idx, item))
            entries.sort(key=lambda e: (e[0], e[1], e[2]))
            for _, _, _, item in entries:
                if self.rng.random() >= item.p:
                    continue
                n = int(self.rng.integers(item.count[0], item.count[1] + 1))
                placed = 0
                for _ in range(n):
                    o = self._place(ctx, area, item, item.required)
                    if o is None:
                        continue
                    placed += 1
                    if o.wall_mounted:
                        ctx.mounted.append(o)
                    elif o.on is not None:
                        ctx.stacked.append(o)
                    else:
                        ctx.floor.append(o)
                        if o.top >= FREE_TOP:
                            bb = o.aabb
                            ctx.covered += (bb[2] - bb[0]) * (bb[3] - bb[1])
                if item.required and n > 0 and placed == 0:
                    failed += 1
        return failed


def _shrink_to_fit(o: Obj, ihx: float, ihy: float, spec: CategorySpec) -> bool:
    """Shrink ``o`` (in place) to fit half extents ``ihx`` × ``ihy`` on a parent's top, within
    reason: False when that would take it below 60 % of its size or of its category's
    smallest (then it is not placed there)."""
    hx, hy = o.half
    if hx > ihx or hy > ihy:
        f = min(ihx / hx, ihy / hy)
        if f < 0.6 or min(o.width, o.depth) * f < 0.6 * min(spec.w[0], spec.d[0]):
            return False
        o.width, o.depth = round(o.width * f - 1e-3, 3), round(o.depth * f - 1e-3, 3)
    return True
