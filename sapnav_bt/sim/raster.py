"""Rasterise a house into the grids the renderer, the dynamics and the metrics share.

The world is a set of floor-standing extrusions: every cell of the raster holds a column
built from up to ``MAX_LAYERS`` stacked intervals ``[previous top, top_k]`` each owned by one
instance (a wall, a door frame, an object).  A lamp on a nightstand is two layers; a picture
flush with a wall splits the wall's layer in three.  Cells with no column are floor (inside a
room) or outside the house.

Instance ids: 0 = nothing, 1 = floor, 2 = ceiling, then walls, doors and objects in file
order.  ``WorldRaster.instances`` maps every id to what it is.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import numpy.typing as npt

from ..core.grid import GridSpec
from ..core.vocabulary import load_vocabulary
from .house import WINDOW_CATEGORY, House, HouseObject

MAX_LAYERS = 4
FLOOR_ID = 1
CEILING_ID = 2
WINDOW_GLASS_COLOUR = (206, 228, 246)
"""What a window shows (bright sky seen through the glass; the renderer has no see-through
walls, so a window is a bright, wall-mounted panel)."""


@dataclass(frozen=True)
class InstanceInfo:
    """What an instance id stands for."""

    iid: int
    kind: str  # "floor" | "ceiling" | "wall" | "door" | "object"
    name: str  # the house id of the wall / door / object ("floor", "ceiling" otherwise)
    category: str  # object category, "door", "wall", "floor" or "ceiling"
    colour: tuple[int, int, int]


@dataclass(frozen=True)
class Overhang:
    """What stands above open space: the slab tops of tables on legs and what rests on them.

    The main layers are floor-standing columns, which cannot hold a gap under a table top, so
    slabs live in a second set of columns over the same grid: ``layer_top`` / ``layer_id`` /
    ``top`` as in :class:`WorldRaster` (columns drawn from the floor), of which only what lies
    at or above ``floor`` (the slab's underside, per cell; ``inf`` where there is no slab) is
    solid.  ``lift[iid]`` is the underside of instance ``iid``'s slab (0 for what rests on
    one, ``inf`` for anything not in these columns): the renderer draws this second set and
    keeps a pixel where it is nearer and its hit is at or above its instance's ``lift``.
    """

    layer_top: npt.NDArray[np.float32]
    layer_id: npt.NDArray[np.int32]
    top: npt.NDArray[np.float32]
    floor: npt.NDArray[np.float32]
    lift: npt.NDArray[np.float32]


@dataclass(frozen=True)
class WorldRaster:
    """A house on a grid.

    ``layer_top[r, c, k]`` is the top of layer ``k`` (ascending; unused layers repeat the last
    top, or hold 0 where the cell is empty); ``layer_id`` the instance owning it; ``top`` the
    column height (0 = no column).  ``room_index`` indexes ``house.rooms`` (-1 outside rooms or
    under a wall); ``area_type`` indexes the vocabulary's room types (-1 where none).
    """

    house: House
    spec: GridSpec
    layer_top: npt.NDArray[np.float32]
    layer_id: npt.NDArray[np.int32]
    top: npt.NDArray[np.float32]
    room_index: npt.NDArray[np.int16]
    area_type: npt.NDArray[np.int16]
    instances: dict[int, InstanceInfo]
    instance_colours: npt.NDArray[np.uint8]
    room_floor_colours: npt.NDArray[np.uint8]
    room_wall_colours: npt.NDArray[np.uint8]
    object_iid: dict[str, int]
    door_iid: dict[str, int]
    overhang: Overhang | None = None

    @property
    def n_layers(self) -> npt.NDArray[np.int8]:
        """Number of occupied layers per cell."""
        diff = np.diff(self.layer_top, axis=2, prepend=0.0) > 0
        out: npt.NDArray[np.int8] = diff.sum(axis=2).astype(np.int8)
        return out

    def instance_at_height(
        self, rows: npt.NDArray[np.int64], cols: npt.NDArray[np.int64], z: npt.NDArray[np.float64]
    ) -> npt.NDArray[np.int32]:
        """Instance id of the column layer at height ``z`` in each given cell (0 if none)."""
        tops = self.layer_top[rows, cols]  # (N, L)
        k = (tops < z[:, None]).sum(axis=1)
        inside = k < MAX_LAYERS
        k = np.minimum(k, MAX_LAYERS - 1)
        ids = self.layer_id[rows, cols, k]
        return np.where(inside & (self.top[rows, cols] > 0), ids, 0).astype(np.int32)


def convex_polygon_mask(
    spec: GridSpec, poly: list[tuple[float, float]]
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """Cells whose centres lie inside a convex polygon (either winding): ``(rows, cols)``."""
    pts = np.asarray(poly, dtype=np.float64)
    x0, y0 = pts.min(axis=0)
    x1, y1 = pts.max(axis=0)
    r0, c0 = spec.cell_of(x0, y0)
    r1, c1 = spec.cell_of(x1, y1)
    r0, c0 = max(r0, 0), max(c0, 0)
    r1, c1 = min(r1, spec.rows - 1), min(c1, spec.cols - 1)
    if r1 < r0 or c1 < c0:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty
    rr, cc = np.mgrid[r0 : r1 + 1, c0 : c1 + 1]
    xs, ys = spec.cell_to_world(rr, cc)
    # signed area to get the winding, then half-plane tests
    area = 0.5 * float(
        np.sum(pts[:, 0] * np.roll(pts[:, 1], -1) - np.roll(pts[:, 0], -1) * pts[:, 1])
    )
    sign = 1.0 if area >= 0 else -1.0
    inside = np.ones(rr.shape, dtype=bool)
    n = len(pts)
    for i in range(n):
        ax, ay = pts[i]
        bx, by = pts[(i + 1) % n]
        cross = (bx - ax) * (ys - ay) - (by - ay) * (xs - ax)
        inside &= sign * cross >= -1e-9
    return rr[inside].astype(np.int64), cc[inside].astype(np.int64)


def _insert(
    stack: list[tuple[float, int]], bottom: float, top: float, iid: int
) -> list[tuple[float, int]]:
    """Insert interval ``[bottom, top]`` owned by ``iid`` into a cell's stack of ``(top, id)``.

    Intervals are contiguous from the floor.  An object floating above the column extends
    down to it (the world is made of floor-standing extrusions).
    """
    col_top = stack[-1][0] if stack else 0.0
    if bottom >= col_top - 1e-9:
        return [*stack, (top, iid)]
    below: list[tuple[float, int]] = []
    above: list[tuple[float, int]] = []
    prev = 0.0
    for t, owner in stack:
        if prev < bottom:
            below.append((min(t, bottom), owner))
        if t > top:
            above.append((t, owner))
        prev = t
    clean: list[tuple[float, int]] = []
    for t, owner in [*below, (top, iid), *above]:
        if clean and t <= clean[-1][0] + 1e-9:
            continue
        if clean and clean[-1][1] == owner:
            clean[-1] = (t, owner)
        else:
            clean.append((t, owner))
    return clean


def object_cells(
    spec: GridSpec, obj: HouseObject
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """The cells of an object's footprint (the union of its parts; at least its centre cell)."""
    parts = [convex_polygon_mask(spec, p) for p in obj.footprint_parts()]
    if len(parts) == 1:
        rr, cc = parts[0]
    else:
        flat = np.unique(np.concatenate([r * spec.cols + c for r, c in parts]))
        rr, cc = np.divmod(flat, spec.cols)
    if rr.size == 0:  # tiny object: at least its centre cell
        r, c = spec.cell_of(obj.x, obj.y)
        rr, cc = np.array([r]), np.array([c])
    return rr.astype(np.int64), cc.astype(np.int64)


def _rim(rr: npt.NDArray[np.int64], cc: npt.NDArray[np.int64]) -> npt.NDArray[np.bool_]:
    """Which cells of a set have a 4-neighbour outside it (the rim of an open-top container)."""
    cells = set(zip(rr.tolist(), cc.tolist(), strict=True))
    return np.array(
        [
            any((r + dr, c + dc) not in cells for dr, dc in ((0, 1), (0, -1), (1, 0), (-1, 0)))
            for r, c in zip(rr.tolist(), cc.tolist(), strict=True)
        ],
        dtype=bool,
    )


def _layers(
    stacks: dict[tuple[int, int], list[tuple[float, int]]], rows: int, cols: int
) -> tuple[npt.NDArray[np.float32], npt.NDArray[np.int32]]:
    """Per-cell stacks as ``(layer_top, layer_id)`` arrays (unused layers repeat the last)."""
    layer_top = np.zeros((rows, cols, MAX_LAYERS), dtype=np.float32)
    layer_id = np.zeros((rows, cols, MAX_LAYERS), dtype=np.int32)
    for (r, c), stack in stacks.items():
        if len(stack) > MAX_LAYERS:  # keep the lowest layers, merge the rest into the last
            stack = [*stack[: MAX_LAYERS - 1], (stack[-1][0], stack[MAX_LAYERS - 1][1])]
        for k, (t, owner) in enumerate(stack):
            layer_top[r, c, k] = t
            layer_id[r, c, k] = owner
        for k in range(len(stack), MAX_LAYERS):
            layer_top[r, c, k] = stack[-1][0]
            layer_id[r, c, k] = stack[-1][1]
    return layer_top, layer_id


def _over_slab(house: House) -> set[str]:
    """Ids of the objects resting on a slab table, directly or on something resting on one
    (they go into the overhang columns with it)."""
    by_id = {o.id: o for o in house.objects}
    memo: dict[str, bool] = {}

    def over(o: HouseObject) -> bool:
        if o.id not in memo:
            memo[o.id] = False  # cycles are refused by the house model; be safe anyway
            p = by_id.get(o.on) if o.on is not None else None
            memo[o.id] = (
                p is not None and o.bottom >= p.top - 1e-6 and (p.slab is not None or over(p))
            )
        return memo[o.id]

    return {o.id for o in house.objects if over(o)}


LEG_M = 0.05
"""Side of a table leg under a slab (one raster cell at the default resolution)."""


def _leg_cells(spec: GridSpec, obj: HouseObject) -> list[tuple[int, int]]:
    """Cells of the legs under a slab: one inside each corner of a box, the centre of a round
    footprint."""
    if obj.footprint_shape == "round":
        return [spec.cell_of(obj.x, obj.y)]
    c, s = math.cos(obj.front_yaw), math.sin(obj.front_yaw)
    hd, hw = obj.depth / 2.0 - LEG_M / 2.0, obj.width / 2.0 - LEG_M / 2.0
    out = []
    for a, b in ((hd, hw), (-hd, hw), (-hd, -hw), (hd, -hw)):
        out.append(spec.cell_of(obj.x + c * a - s * b, obj.y + s * a + c * b))
    return out


def rasterize(house: House, resolution: float = 0.05, margin: float = 0.5) -> WorldRaster:
    """Rasterise ``house`` on a grid of ``resolution`` metres covering it plus ``margin``."""
    x0, y0, x1, y1 = house.bounds
    spec = GridSpec.covering(x0 - margin, y0 - margin, x1 + margin, y1 + margin, resolution)
    voc = load_vocabulary()
    rows, cols = spec.shape

    room_index = np.full((rows, cols), -1, dtype=np.int16)
    area_type = np.full((rows, cols), -1, dtype=np.int16)
    type_idx = {t: i for i, t in enumerate(voc.room_types)}
    for ri, room in enumerate(house.rooms):
        for area in room.areas:
            for ax0, ay0, ax1, ay1 in area.rects:
                rr, cc = convex_polygon_mask(spec, [(ax0, ay0), (ax1, ay0), (ax1, ay1), (ax0, ay1)])
                room_index[rr, cc] = ri
                area_type[rr, cc] = type_idx[area.type]

    instances: dict[int, InstanceInfo] = {
        0: InstanceInfo(0, "none", "none", "none", (0, 0, 0)),
        FLOOR_ID: InstanceInfo(FLOOR_ID, "floor", "floor", "floor", (170, 160, 140)),
        CEILING_ID: InstanceInfo(CEILING_ID, "ceiling", "ceiling", "ceiling", (238, 238, 235)),
    }
    stacks: dict[tuple[int, int], list[tuple[float, int]]] = {}
    next_id = 3
    wall_cells = np.zeros((rows, cols), dtype=bool)
    for wall in house.walls:
        iid = next_id
        next_id += 1
        instances[iid] = InstanceInfo(iid, "wall", wall.id, "wall", (220, 215, 205))
        dx, dy = wall.x1 - wall.x0, wall.y1 - wall.y0
        length = math.hypot(dx, dy)
        ux, uy = dx / length, dy / length
        h = wall.thickness / 2.0
        ax, ay = wall.x0 - ux * h, wall.y0 - uy * h
        bx, by = wall.x1 + ux * h, wall.y1 + uy * h
        poly = [
            (ax - uy * h, ay + ux * h),
            (bx - uy * h, by + ux * h),
            (bx + uy * h, by - ux * h),
            (ax + uy * h, ay - ux * h),
        ]
        rr, cc = convex_polygon_mask(spec, poly)
        for r, c in zip(rr.tolist(), cc.tolist(), strict=True):
            stacks[(r, c)] = [(house.wall_height, iid)]
        wall_cells[rr, cc] = True

    door_iid: dict[str, int] = {}
    jamb = max(resolution, 0.05)
    for door in house.doors:
        iid = next_id
        next_id += 1
        door_iid[door.id] = iid
        instances[iid] = InstanceInfo(iid, "door", door.id, "door", door.colour)
        hw = door.width / 2.0
        t = 0.2  # cut deep enough to clear any wall thickness
        if door.axis == "x":
            gap = [
                (door.x - hw, door.y - t),
                (door.x + hw, door.y - t),
                (door.x + hw, door.y + t),
                (door.x - hw, door.y + t),
            ]
            jambs = [
                [
                    (door.x - hw - jamb, door.y - t),
                    (door.x - hw, door.y - t),
                    (door.x - hw, door.y + t),
                    (door.x - hw - jamb, door.y + t),
                ],
                [
                    (door.x + hw, door.y - t),
                    (door.x + hw + jamb, door.y - t),
                    (door.x + hw + jamb, door.y + t),
                    (door.x + hw, door.y + t),
                ],
            ]
        else:
            gap = [
                (door.x - t, door.y - hw),
                (door.x + t, door.y - hw),
                (door.x + t, door.y + hw),
                (door.x - t, door.y + hw),
            ]
            jambs = [
                [
                    (door.x - t, door.y - hw - jamb),
                    (door.x + t, door.y - hw - jamb),
                    (door.x + t, door.y - hw),
                    (door.x - t, door.y - hw),
                ],
                [
                    (door.x - t, door.y + hw),
                    (door.x + t, door.y + hw),
                    (door.x + t, door.y + hw + jamb),
                    (door.x - t, door.y + hw + jamb),
                ],
            ]
        rr, cc = convex_polygon_mask(spec, gap)
        for r, c in zip(rr.tolist(), cc.tolist(), strict=True):
            if wall_cells[r, c]:
                wall_stack = stacks.pop((r, c), None)
                if not door.is_open and wall_stack is not None:
                    # a closed door: its leaf fills the gap below the lintel
                    stacks[(r, c)] = _insert(wall_stack, 0.0, door.height, iid)
                wall_cells[r, c] = False
                # the doorway floor belongs to one of the joined rooms
                if room_index[r, c] < 0:
                    _xw, _yw = spec.cell_to_world(r, c)
                    for ri, room in enumerate(house.rooms):
                        if room.id in door.rooms:
                            room_index[r, c] = ri
                            a = room.areas[0]
                            area_type[r, c] = type_idx[a.type]
                            break
        for jp in jambs:
            rr, cc = convex_polygon_mask(spec, jp)
            for r, c in zip(rr.tolist(), cc.tolist(), strict=True):
                if wall_cells[r, c]:
                    stacks[(r, c)] = _insert(stacks[(r, c)], 0.0, door.height, iid)

    object_iid: dict[str, int] = {}
    over_ids = _over_slab(house)
    over_stacks: dict[tuple[int, int], list[tuple[float, int]]] = {}
    slab_floor: dict[tuple[int, int], float] = {}
    lift: dict[int, float] = {}
    # floor-standing first, then stacked objects parent-before-child, then wall-mounted
    order = sorted(
        range(len(house.objects)),
        key=lambda i: (house.objects[i].wall_mounted, house.objects[i].bottom),
    )
    for i in order:
        obj = house.objects[i]
        iid = next_id + i
        object_iid[obj.id] = iid
        colour = WINDOW_GLASS_COLOUR if obj.category == WINDOW_CATEGORY else voc.colours[obj.colour]
        instances[iid] = InstanceInfo(iid, "object", obj.id, obj.category, colour)
        rr, cc = object_cells(spec, obj)
        if obj.slab is not None or obj.id in over_ids:
            under = obj.top - obj.slab if obj.slab is not None else 0.0
            lift[iid] = under
            for r, c in zip(rr.tolist(), cc.tolist(), strict=True):
                over_stacks[(r, c)] = _insert(over_stacks.get((r, c), []), obj.bottom, obj.top, iid)
                if obj.slab is not None:
                    slab_floor[(r, c)] = min(slab_floor.get((r, c), math.inf), under)
            if obj.slab is not None:
                for r, c in _leg_cells(spec, obj):
                    stacks[(r, c)] = _insert(stacks.get((r, c), []), obj.bottom, under, iid)
            continue
        rim = _rim(rr, cc) if obj.open_top is not None else None
        for k, (r, c) in enumerate(zip(rr.tolist(), cc.tolist(), strict=True)):
            if obj.wall_mounted and not wall_cells[r, c]:
                continue
            z_top = obj.top if rim is None or rim[k] or obj.open_top is None else obj.open_top
            stacks[(r, c)] = _insert(stacks.get((r, c), []), obj.bottom, z_top, iid)
    next_id += len(house.objects)

    layer_top, layer_id = _layers(stacks, rows, cols)
    top = layer_top[:, :, -1].copy()
    overhang = None
    if over_stacks:
        o_top, o_id = _layers(over_stacks, rows, cols)
        o_floor = np.full((rows, cols), np.inf, dtype=np.float32)
        for (r, c), z in slab_floor.items():
            o_floor[r, c] = z
        o_lift = np.full(next_id, np.inf, dtype=np.float32)
        for iid, z in lift.items():
            o_lift[iid] = z
        overhang = Overhang(o_top, o_id, o_top[:, :, -1].copy(), o_floor, o_lift)

    colours = np.zeros((next_id, 3), dtype=np.uint8)
    for iid, info in instances.items():
        colours[iid] = info.colour
    floor_c = np.array([r.floor_colour for r in house.rooms], dtype=np.uint8)
    wall_c = np.array([r.wall_colour for r in house.rooms], dtype=np.uint8)
    return WorldRaster(
        house=house,
        spec=spec,
        layer_top=layer_top,
        layer_id=layer_id,
        top=top,
        room_index=room_index,
        area_type=area_type,
        instances=instances,
        instance_colours=colours,
        room_floor_colours=floor_c,
        room_wall_colours=wall_c,
        object_iid=object_iid,
        door_iid=door_iid,
        overhang=overhang,
    )


@lru_cache(maxsize=8)
def _cached(house_json: str, resolution: float) -> WorldRaster:
    return rasterize(House.model_validate_json(house_json), resolution)


def rasterize_cached(house: House, resolution: float = 0.05) -> WorldRaster:
    """``rasterize`` with a small cache keyed by the house's content."""
    return _cached(house.model_dump_json(), resolution)
