"""Putting a :class:`~sapnav_bt.sim.house.House` together: ``generate_house(seed)``.

Retries floor plans until one gets a connected door tree and every room its required items;
then emits walls, doors, room colours and the furnished objects.  All randomness comes from
one ``numpy.random.default_rng(seed)``, drawn in a fixed order: one seed, one house.
"""

from __future__ import annotations

import logging
import math

import numpy as np

from ...core.errors import SapNavError
from ..house import RGB, Area, Door, House, HouseObject, Room, Wall
from .catalogue import FurnitureTable, load_furniture_table
from .config import GeneratorConfig
from .furnish import Furnisher
from .geometry import DM, dm_to_m, frect
from .layout import RoomPlan, boundaries, door_edges, layout
from .occupancy import RoomCtx

# the façade's logger name, so log configuration keyed on it keeps working
log = logging.getLogger("sapnav_bt.sim.generator")

__all__ = ["generate_house"]

_DOOR_COLOURS: tuple[RGB, ...] = (
    (110, 72, 40),
    (240, 238, 232),
    (80, 52, 32),
    (150, 112, 72),
    (64, 64, 66),
    (190, 160, 120),
)


def _jitter(rng: np.random.Generator, c: RGB, amount: int = 10) -> RGB:
    d = rng.integers(-amount, amount + 1, size=3)
    return (
        int(np.clip(c[0] + d[0], 0, 255)),
        int(np.clip(c[1] + d[1], 0, 255)),
        int(np.clip(c[2] + d[2], 0, 255)),
    )


def _build(
    rng: np.random.Generator,
    cfg: GeneratorConfig,
    table: FurnitureTable,
    plans: list[RoomPlan],
    seed: int,
    strict: bool,
) -> House | None:
    """Walls, doors, colours and objects for a floor plan.

    ``None`` if no door tree exists or (when ``strict``) a room misses a required item.
    """
    rects = [p.rect for p in plans]
    segs = boundaries(rects)
    door_segs = door_edges(rng, plans, segs, cfg)
    if door_segs is None:
        return None
    counts: dict[str, int] = {}
    for p in plans:
        base = p.type.replace(" ", "_") if len(p.areas) == 1 else "open_plan"
        counts[base] = counts.get(base, 0) + 1
        p.id = f"{base}_{counts[base]}"
    walls = [
        Wall(
            id=f"wall_{i}",
            x0=dm_to_m(s.s0) if s.axis == "x" else dm_to_m(s.c),
            y0=dm_to_m(s.c) if s.axis == "x" else dm_to_m(s.s0),
            x1=dm_to_m(s.s1) if s.axis == "x" else dm_to_m(s.c),
            y1=dm_to_m(s.c) if s.axis == "x" else dm_to_m(s.s1),
            thickness=cfg.wall_thickness,
        )
        for i, s in enumerate(segs)
    ]
    door_colour = _DOOR_COLOURS[int(rng.integers(0, len(_DOOR_COLOURS)))]
    doors: list[Door] = []
    margin = cfg.door_wall_margin + cfg.wall_thickness / 2.0
    for i, s in enumerate(door_segs):
        assert s.a is not None and s.b is not None
        length = (s.s1 - s.s0) * DM
        w_hi = min(cfg.door_width[1], length - 2.0 * margin - 0.02)
        width = round(float(rng.uniform(cfg.door_width[0], max(w_hi, cfg.door_width[0]))), 2)
        lo = dm_to_m(s.s0) + margin + width / 2.0 + 0.01
        hi = dm_to_m(s.s1) - margin - width / 2.0 - 0.01
        centre = round(float(rng.uniform(lo, max(lo, hi))), 2)
        x, y = (centre, dm_to_m(s.c)) if s.axis == "x" else (dm_to_m(s.c), centre)
        doors.append(
            Door(
                id=f"door_{i}",
                x=x,
                y=y,
                axis=s.axis,
                width=width,
                height=cfg.door_height,
                rooms=(plans[s.a].id, plans[s.b].id),
                colour=door_colour,
            )
        )
    rooms: list[Room] = []
    used_floor: list[RGB] = []
    room_specs = table.room_table(cfg.furnishing)
    for p in plans:
        rspec = room_specs.get(p.type)
        floor_pal = rspec.floor if rspec else ((180, 170, 150),)
        wall_pal = rspec.walls if rspec else ((220, 215, 205),)
        fc = _jitter(rng, floor_pal[int(rng.integers(0, len(floor_pal)))])
        for _ in range(4):
            if all(sum(abs(a - b) for a, b in zip(fc, u, strict=True)) > 12 for u in used_floor):
                break
            fc = _jitter(rng, floor_pal[int(rng.integers(0, len(floor_pal)))], 16)
        used_floor.append(fc)
        wc = _jitter(rng, wall_pal[int(rng.integers(0, len(wall_pal)))], 6)
        rooms.append(
            Room(
                id=p.id,
                areas=[Area(type=t, rects=[frect(r)]) for t, r in p.areas],
                floor_colour=fc,
                wall_colour=wc,
            )
        )
    used_attrs: dict[str, set[tuple[str, str, str, str]]] = {}
    furnisher = Furnisher(rng, table, cfg, used_attrs)
    objects: list[HouseObject] = []
    cat_counts: dict[str, int] = {}
    for p in plans:
        room_doors = [d for d in doors if p.id in d.rooms]
        best: RoomCtx | None = None
        best_failed = 10**9
        for attempt in range(cfg.furnish_attempts):
            furnisher.compact = attempt >= cfg.furnish_attempts // 2
            ctx = RoomCtx(frect(p.rect), [(t, frect(r)) for t, r in p.areas], room_doors, cfg)
            failed = furnisher.furnish(ctx)
            if failed < best_failed:
                best, best_failed = ctx, failed
            if failed == 0:
                break
        assert best is not None
        if best_failed:
            log.debug("house %d: %s misses %d required items", seed, p.id, best_failed)
            if strict:
                return None
        placed = best.floor + best.stacked + best.mounted
        for o in placed:
            furnisher.attributes(o)
        for o in placed:
            key = o.category.replace(" ", "_")
            o.id = f"{key}_{cat_counts.get(key, 0)}"
            cat_counts[key] = cat_counts.get(key, 0) + 1
        for o in placed:
            objects.append(
                HouseObject(
                    id=o.id,
                    category=o.category,
                    room=p.id,
                    x=o.x,
                    y=o.y,
                    width=round(o.width, 3),
                    depth=round(o.depth, 3),
                    front_yaw=round(o.yaw_q * math.pi / 2.0, 6),
                    bottom=round(o.bottom, 3),
                    top=round(o.top, 3),
                    footprint_shape="round" if o.round_fp else "box",
                    colour=o.colour,
                    material=o.material,
                    size=o.size,
                    shape=o.shape,
                    supported_by=o.on.id if o.on is not None else None,
                    wall_mounted=o.wall_mounted,
                )
            )
    return House(
        name=f"house-{seed}",
        seed=seed,
        wall_height=cfg.wall_height,
        rooms=rooms,
        walls=walls,
        doors=doors,
        objects=objects,
    )


def generate_house(seed: int, config: GeneratorConfig | None = None) -> House:
    """Generate the house for ``seed`` (deterministic: one seed, one house).

    Raises ``SapNavError`` if no valid floor plan is found within
    ``config.max_layout_attempts`` tries (never with the default configuration).
    """
    cfg = config if config is not None else GeneratorConfig()
    table = load_furniture_table(cfg.furniture_file)
    rng = np.random.default_rng(seed)
    for attempt in range(cfg.max_layout_attempts):
        plans = layout(rng, cfg)
        if plans is None:
            continue
        strict = attempt < cfg.max_layout_attempts - 1
        house = _build(rng, cfg, table, plans, seed, strict)
        if house is not None:
            if attempt:
                log.debug("house %d: layout found on attempt %d", seed, attempt + 1)
            return house
    raise SapNavError(
        f"generate_house({seed}): no valid layout in {cfg.max_layout_attempts} "
        f"attempts; relax the GeneratorConfig"
    )
