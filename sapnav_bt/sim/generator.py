"""The seeded house generator of the embedded simulator.

``generate_house(seed)`` builds a :class:`~sapnav_bt.sim.house.House` that exercises every
phenomenon the navigation method exists for: 5–14 axis-aligned rectangular rooms of real
types (several bedrooms or bathrooms that differ by contents), an open-plan room holding two
or three functional areas with no wall between them in many houses, explicit walls on every
boundary, doors that join every room to every other, and furniture and small objects drawn
from per-room-type tables (``sim/data/furniture.yaml``) with attributes, front directions,
objects on other objects and items flush with walls.

Why the structure is as it is:

* The layout is computed in integer decimetres (a BSP split of a rectangular footprint), so
  boundaries are exact multiples of the raster resolution and shared walls are found exactly.
* The open-plan room is reserved first as a strip of the footprint, so it is large enough to
  hold two or three areas of at least the minimum room side.
* Objects are placed axis-aligned with simple rectangle tests, and every floor-standing
  placement is checked on a room-local occupancy grid built the same way the rasteriser
  builds the world (walls two cells thick, door gaps cut): free floor eroded by the agent
  radius must stay connected from each door to every other door and to the space next to
  every object, otherwise the object is dropped.

All randomness comes from ``numpy.random.default_rng(seed)``: one seed, one house.
"""

from __future__ import annotations

import itertools
import logging
import math
import re
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Literal

import numpy as np
import numpy.typing as npt
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator
from scipy import ndimage

from ..core.errors import SapNavError, UnknownCategoryError, format_pydantic_error
from ..core.vocabulary import load_vocabulary
from .house import RGB, Area, Door, House, HouseObject, Room, Wall

log = logging.getLogger(__name__)

__all__ = [
    "CategorySpec",
    "FurnitureTable",
    "GeneratorConfig",
    "ItemSpec",
    "RoomSpec",
    "generate_house",
    "load_furniture_table",
]

_DM = 0.1  # layout unit: one decimetre
IRect = tuple[int, int, int, int]
"""A rectangle in decimetres ``(x0, y0, x1, y1)``."""

_FLOOR_KINDS = ("against_wall", "along_wall", "corner", "centre")
_PLACE_RE = re.compile(r"^(against_wall|along_wall|corner|centre|wall_mounted|(on|beside):[^:]+)$")
_DOOR_COLOURS: tuple[RGB, ...] = (
    (110, 72, 40),
    (240, 238, 232),
    (80, 52, 32),
    (150, 112, 72),
    (64, 64, 66),
    (190, 160, 120),
)
_FREE_TOP = 0.05  # objects lower than this (rugs) do not block the agent


# -- configuration ----------------------------------------------------------------------------


class GeneratorConfig(BaseModel):
    """Every knob of the house generator, with defaults that give plausible homes.

    Ranges are inclusive ``(min, max)`` pairs.  Lengths are in metres.
    """

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

    room_count: tuple[int, int] = (5, 14)
    total_area_m2: tuple[float, float] = (50.0, 250.0)
    area_per_room_m2: tuple[float, float] = (9.5, 17.5)
    aspect_ratio: tuple[float, float] = (1.0, 1.8)
    min_room_side: float = Field(2.2, ge=1.2, le=5.0)
    wall_thickness: float = Field(0.1, gt=0.0, le=0.3)
    wall_height: float = Field(2.5, gt=2.1, le=5.0)
    door_width: tuple[float, float] = (0.8, 1.0)
    door_height: float = Field(2.05, gt=1.5, le=2.4)
    door_wall_margin: float = Field(0.3, ge=0.0, le=1.0)
    door_clearance: float = Field(0.7, ge=0.0, le=2.0)
    p_open_plan: float = Field(0.55, ge=0.0, le=1.0)
    p_three_areas: float = Field(0.4, ge=0.0, le=1.0)
    p_living_room: float = Field(0.9, ge=0.0, le=1.0)
    p_extra_door: float = Field(0.15, ge=0.0, le=1.0)
    p_hallway_door: float = Field(0.85, ge=0.0, le=1.0)
    wall_clearance: float = Field(0.02, ge=0.0, le=0.5)
    agent_radius: float = Field(0.18, gt=0.0, le=0.5)
    max_floor_coverage: float = Field(0.35, gt=0.0, le=0.9)
    nav_resolution: float = Field(0.05, gt=0.0, le=0.2)
    max_layout_attempts: int = Field(60, ge=1)
    furnish_attempts: int = Field(4, ge=1)
    furniture_file: str | None = None

    @model_validator(mode="after")
    def _ranges(self) -> GeneratorConfig:
        for name in (
            "room_count",
            "total_area_m2",
            "area_per_room_m2",
            "aspect_ratio",
            "door_width",
        ):
            lo, hi = getattr(self, name)
            if not 0 < lo <= hi:
                raise ValueError(f"{name} must satisfy 0 < min <= max, got ({lo}, {hi})")
        if self.room_count[0] < 3:
            raise ValueError("room_count must allow at least 3 rooms (kitchen, bathroom, bedroom)")
        if self.door_width[1] > 3.0 or self.door_width[0] <= 0.3:
            raise ValueError("door_width must lie in (0.3, 3.0]")
        return self


# -- furniture table ---------------------------------------------------------------------------


class _Frozen(BaseModel):
    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)


class CategorySpec(_Frozen):
    """Sizes (metres), attribute choices and footprint of one object category."""

    w: tuple[float, float]
    d: tuple[float, float]
    h: tuple[float, float]
    colours: tuple[str, ...] = Field(min_length=1)
    materials: tuple[str, ...] = Field(min_length=1)
    footprint: Literal["box", "round", "any"] = "box"
    mount: tuple[float, float] | None = None


class ItemSpec(_Frozen):
    """One line of a room table: a category, how likely, how many and where it goes."""

    category: str
    p: float = Field(ge=0.0, le=1.0)
    count: tuple[int, int] = (1, 1)
    place: tuple[str, ...] = Field(min_length=1)
    gap: tuple[float, float] = (0.02, 0.08)
    side: Literal["any", "front", "lateral"] = "any"

    @property
    def required(self) -> bool:
        """Whether the item always appears."""
        return self.p >= 1.0


class RoomSpec(_Frozen):
    """Colour palettes and items of one room type."""

    floor: tuple[RGB, ...] = Field(min_length=1)
    walls: tuple[RGB, ...] = Field(min_length=1)
    items: tuple[ItemSpec, ...] = ()


class FurnitureTable(_Frozen):
    """The whole furniture table: categories and per-room-type items."""

    categories: dict[str, CategorySpec]
    rooms: dict[str, RoomSpec]


_SIDE_DEFAULTS = {"nightstand": "lateral", "office chair": "front", "coffee table": "front"}


def _validate_table(table: FurnitureTable, source: str) -> FurnitureTable:
    """Check every name against the vocabulary; raise ``SapNavError`` naming the entry."""
    voc = load_vocabulary()

    def canonical(name: str, where: str) -> str:
        try:
            c = voc.canonical_category(name)
        except UnknownCategoryError as exc:
            raise SapNavError(f"{source}: {where}: {exc}") from exc
        if c != name:
            raise SapNavError(f"{source}: {where}: use the canonical name {c!r}, not {name!r}")
        if c == "door":
            raise SapNavError(f"{source}: {where}: 'door' is never placed as an object")
        return c

    for name, spec in table.categories.items():
        where = f"categories.{name}"
        canonical(name, where)
        for dim in ("w", "d", "h"):
            lo, hi = getattr(spec, dim)
            if not 0.0 < lo <= hi <= 3.0:
                raise SapNavError(
                    f"{source}: {where}.{dim}: need 0 < min <= max <= 3, got ({lo}, {hi})"
                )
        bad_c = [c for c in spec.colours if c not in voc.colours]
        if bad_c:
            raise SapNavError(f"{source}: {where}.colours: unknown colours {bad_c}")
        bad_m = [m for m in spec.materials if m not in voc.materials]
        if bad_m:
            raise SapNavError(f"{source}: {where}.materials: unknown materials {bad_m}")
        if spec.mount is not None and not 0.0 <= spec.mount[0] <= spec.mount[1]:
            raise SapNavError(f"{source}: {where}.mount: need 0 <= min <= max")
    for rtype, rspec in table.rooms.items():
        try:
            canon = voc.canonical_room_type(rtype)
        except UnknownCategoryError as exc:
            raise SapNavError(f"{source}: rooms.{rtype}: {exc}") from exc
        if canon != rtype:
            raise SapNavError(f"{source}: rooms.{rtype}: use the canonical name {canon!r}")
        for i, item in enumerate(rspec.items):
            where = f"rooms.{rtype}.items[{i}] ({item.category})"
            canonical(item.category, where)
            if item.category not in table.categories:
                raise SapNavError(f"{source}: {where}: category has no entry in 'categories'")
            if not 0 <= item.count[0] <= item.count[1]:
                raise SapNavError(f"{source}: {where}.count: need 0 <= min <= max")
            if not 0.0 <= item.gap[0] <= item.gap[1]:
                raise SapNavError(f"{source}: {where}.gap: need 0 <= min <= max")
            for pl in item.place:
                if not _PLACE_RE.match(pl):
                    raise SapNavError(f"{source}: {where}: unknown placement {pl!r}")
                if pl == "wall_mounted" and table.categories[item.category].mount is None:
                    raise SapNavError(
                        f"{source}: {where}: wall_mounted needs a 'mount' range "
                        f"in categories.{item.category}"
                    )
                if ":" in pl:
                    for parent in pl.split(":", 1)[1].split("/"):
                        canonical(parent, f"{where} placement {pl!r}")
                        if parent not in table.categories:
                            raise SapNavError(
                                f"{source}: {where}: parent {parent!r} has no entry in 'categories'"
                            )
    return table


def _parse_table(text: str, source: str) -> FurnitureTable:
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise SapNavError(f"{source}: not valid YAML: {exc}") from exc
    if not isinstance(raw, dict):
        raise SapNavError(f"{source}: expected a mapping with 'categories' and 'rooms'")
    try:
        table = FurnitureTable.model_validate(raw)
    except ValidationError as exc:
        raise SapNavError(f"{source}: {format_pydantic_error(exc)}") from exc
    return _validate_table(table, source)


@cache
def _default_table() -> FurnitureTable:
    text = resources.files("sapnav_bt.sim").joinpath("data/furniture.yaml").read_text("utf-8")
    return _parse_table(text, "sapnav_bt/sim/data/furniture.yaml")


def load_furniture_table(path: str | Path | None = None) -> FurnitureTable:
    """The furniture table: the packaged one (cached) or a YAML file at ``path``.

    Raises ``SapNavError`` naming the file and the bad entry.
    """
    if path is None:
        return _default_table()
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise SapNavError(f"{p}: cannot read: {exc.strerror}") from exc
    return _parse_table(text, str(p))


# -- layout -----------------------------------------------------------------------------------


@dataclass
class _RoomPlan:
    rect: IRect
    areas: list[tuple[str, IRect]]
    id: str = ""

    @property
    def type(self) -> str:
        return self.areas[0][0]


@dataclass(frozen=True)
class _Seg:
    """A boundary segment: ``axis`` is the direction the wall runs; ``c`` the fixed coord.

    ``a`` is the room on the low side (below / left), ``b`` on the high side, ``None`` outside.
    """

    axis: Literal["x", "y"]
    c: int
    s0: int
    s1: int
    a: int | None
    b: int | None


def _split_rect(r: IRect, cut: int, along_x: bool) -> tuple[IRect, IRect]:
    x0, y0, x1, y1 = r
    if along_x:  # cut at x = cut
        return (x0, y0, cut, y1), (cut, y0, x1, y1)
    return (x0, y0, x1, cut), (x0, cut, x1, y1)


def _bsp(rng: np.random.Generator, rect: IRect, n: int, min_side: int) -> list[IRect] | None:
    """Split ``rect`` into ``n`` leaves, each side ≥ ``min_side``; ``None`` if impossible."""
    leaves = [rect]
    while len(leaves) < n:
        cands = [
            i for i, (x0, y0, x1, y1) in enumerate(leaves) if max(x1 - x0, y1 - y0) >= 2 * min_side
        ]
        if not cands:
            return None
        weights = (
            np.array(
                [
                    float((leaves[i][2] - leaves[i][0]) * (leaves[i][3] - leaves[i][1]))
                    for i in cands
                ]
            )
            ** 1.5
        )
        i = cands[int(rng.choice(len(cands), p=weights / weights.sum()))]
        x0, y0, x1, y1 = leaves[i]
        along_x = (x1 - x0) >= (y1 - y0)
        lo, hi = (x0, x1) if along_x else (y0, y1)
        cut = lo + round(float(rng.uniform(0.33, 0.67)) * (hi - lo))
        cut = min(max(cut, lo + min_side), hi - min_side)
        a, b = _split_rect(leaves[i], cut, along_x)
        leaves[i : i + 1] = [a, b]
    return leaves


def _boundaries(rects: list[IRect]) -> list[_Seg]:
    """Every maximal boundary segment between two rooms or a room and the outside."""
    segs: list[_Seg] = []
    for axis in ("x", "y"):
        # axis "x": horizontal lines y = c; the low side has its top edge there
        lo_i, hi_i, s_lo, s_hi = (1, 3, 0, 2) if axis == "x" else (0, 2, 1, 3)
        lines = sorted({r[lo_i] for r in rects} | {r[hi_i] for r in rects})
        for c in lines:
            low = [(r[s_lo], r[s_hi], i) for i, r in enumerate(rects) if r[hi_i] == c]
            high = [(r[s_lo], r[s_hi], i) for i, r in enumerate(rects) if r[lo_i] == c]
            pts = sorted({p for s0, s1, _ in low + high for p in (s0, s1)})
            cur: tuple[int | None, int | None] | None = None
            start = 0
            for p, q in itertools.pairwise(pts):
                a = next((i for s0, s1, i in low if s0 <= p and s1 >= q), None)
                b = next((i for s0, s1, i in high if s0 <= p and s1 >= q), None)
                pair = (a, b) if (a is not None or b is not None) else None
                if pair != cur:
                    if cur is not None:
                        segs.append(_Seg(axis, c, start, p, cur[0], cur[1]))
                    cur, start = pair, p
            if cur is not None:
                segs.append(_Seg(axis, c, start, pts[-1], cur[0], cur[1]))
    return segs


_OPEN_PLAN_COMBOS: dict[int, list[tuple[tuple[str, ...], float]]] = {
    2: [
        (("living room", "dining room"), 0.32),
        (("kitchen", "dining room"), 0.3),
        (("living room", "kitchen"), 0.23),
        (("living room", "office"), 0.1),
        (("living room", "playroom"), 0.05),
    ],
    3: [
        (("living room", "dining room", "kitchen"), 0.75),
        (("living room", "dining room", "office"), 0.15),
        (("living room", "kitchen", "playroom"), 0.1),
    ],
}
# nominal floor area per type, used to give big rooms to types that need space
_NOMINAL_M2 = {
    "living room": 22.0,
    "garage": 20.0,
    "kitchen": 12.0,
    "dining room": 13.0,
    "bedroom": 13.0,
    "playroom": 12.0,
    "library": 11.0,
    "gym": 11.0,
    "office": 9.0,
    "nursery": 9.0,
    "hallway": 8.0,
    "laundry room": 5.0,
    "bathroom": 5.5,
    "closet": 3.5,
}
# rooms whose furniture needs more than the minimum room side
_MIN_SHORT_M = {
    "living room": 3.0,
    "bedroom": 2.7,
    "dining room": 2.7,
    "garage": 2.7,
    "kitchen": 2.4,
    "gym": 2.6,
    "nursery": 2.4,
    "library": 2.4,
    "playroom": 2.4,
}
_OPTIONAL_TYPES: tuple[tuple[str, float], ...] = (
    ("dining room", 0.55),
    ("hallway", 0.55),
    ("office", 0.45),
    ("laundry room", 0.4),
    ("closet", 0.4),
    ("nursery", 0.15),
    ("gym", 0.12),
    ("playroom", 0.12),
    ("library", 0.1),
    ("garage", 0.08),
)
_FILLER_TYPES = (
    "bedroom",
    "office",
    "closet",
    "bathroom",
    "dining room",
    "laundry room",
    "hallway",
    "playroom",
    "library",
    "gym",
    "nursery",
)


def _choose_types(
    rng: np.random.Generator,
    n_slots: int,
    taken: tuple[str, ...],
    cfg: GeneratorConfig,
    n_rooms: int,
) -> list[str]:
    """Types for ``n_slots`` ordinary rooms, given the open-plan room's ``taken`` types."""
    small = n_rooms <= 6
    bedrooms = int(rng.integers(1, 3)) if small else int(rng.integers(2, 4 if n_rooms < 10 else 5))
    bathrooms = (
        1 + int(n_rooms >= 7 and rng.random() < 0.6) + int(n_rooms >= 11 and rng.random() < 0.4)
    )
    required: list[str] = []
    if "kitchen" not in taken:
        required.append("kitchen")
    required += ["bathroom", "bedroom"]
    extra = ["bedroom"] * (bedrooms - 1) + ["bathroom"] * (bathrooms - 1)
    if "living room" not in taken and rng.random() < cfg.p_living_room:
        extra.insert(0, "living room")
    types = required + extra
    while len(types) > n_slots:  # drop from the end of the optional part, never the required
        types.pop()
    optional = [t for t, p in _OPTIONAL_TYPES if t not in taken and rng.random() < p]
    order = rng.permutation(len(optional))
    for j in order:
        if len(types) >= n_slots:
            break
        if optional[int(j)] not in types:
            types.append(optional[int(j)])
    caps = {"bedroom": 4, "bathroom": 3, "closet": 2}
    while len(types) < n_slots:
        cands = [
            t for t in _FILLER_TYPES if types.count(t) < caps.get(t, 1) and t not in taken
        ] or ["closet"]
        types.append(cands[int(rng.integers(0, min(len(cands), 5)))])
    return types


def _layout(rng: np.random.Generator, cfg: GeneratorConfig) -> list[_RoomPlan] | None:
    """One attempt at a floor plan: rooms (rect + areas) with types; ``None`` to retry."""
    n = int(rng.integers(cfg.room_count[0], cfg.room_count[1] + 1))
    min_side = round(cfg.min_room_side / _DM)
    k = 1
    if rng.random() < cfg.p_open_plan:
        k = 3 if rng.random() < cfg.p_three_areas else 2
    per_room = float(rng.uniform(*cfg.area_per_room_m2))
    eff = n + 0.8 * (k - 1)
    lo_a, hi_a = cfg.total_area_m2
    area = min(max(eff * per_room, lo_a + 1.5), hi_a - 3.0)
    ar = float(rng.uniform(*cfg.aspect_ratio))
    W = max(round(math.sqrt(area * 100.0 * ar)), 2 * min_side)
    H = max(round(area * 100.0 / W), min_side)
    if rng.random() < 0.5:
        W, H = H, W
    foot: IRect = (0, 0, W, H)
    plans: list[_RoomPlan] = []
    rest = foot
    if k > 1:
        along_x = W >= H
        long_len = W if along_x else H
        frac = (1.0 + 0.8 * (k - 1)) / eff * float(rng.uniform(0.95, 1.25))
        strip = min(max(round(frac * long_len), min_side), long_len - min_side)
        if rng.random() < 0.5:
            op, rest = _split_rect(foot, strip, along_x)
        else:
            rest, op = _split_rect(foot, long_len - strip, along_x)
        ox0, oy0, ox1, oy1 = op
        op_along_x = (ox1 - ox0) >= (oy1 - oy0)
        op_len = (ox1 - ox0) if op_along_x else (oy1 - oy0)
        area_min = max(min_side, 20)
        k = min(k, op_len // area_min)
        if k >= 2:
            names = _OPEN_PLAN_COMBOS[k]
            probs = np.array([p for _, p in names])
            combo = names[int(rng.choice(len(names), p=probs / probs.sum()))][0]
            weights = np.array([1.35 if t == "living room" else 1.0 for t in combo])
            weights *= rng.uniform(0.85, 1.15, size=k)
            cuts = np.cumsum(weights / weights.sum())[:-1] * op_len
            base = ox0 if op_along_x else oy0
            pos = [base]
            for j, cpos in enumerate(cuts):
                lo_c = pos[-1] + area_min
                hi_c = base + op_len - area_min * (k - 1 - j)
                pos.append(int(min(max(round(base + float(cpos)), lo_c), hi_c)))
            pos.append(base + op_len)
            rects: list[IRect] = [
                (pos[j], oy0, pos[j + 1], oy1) if op_along_x else (ox0, pos[j], ox1, pos[j + 1])
                for j in range(k)
            ]
            areas = sorted(
                zip(combo, rects, strict=True),
                key=lambda a: -(a[1][2] - a[1][0]) * (a[1][3] - a[1][1]),
            )
            plans.append(_RoomPlan(op, [(t, r) for t, r in areas]))
        else:
            rest = foot  # the strip was too short for two areas: no open-plan room
    n_rest = n - len(plans)
    leaves = _bsp(rng, rest, n_rest, min_side)
    if leaves is None:
        return None
    taken = tuple(plans[0].areas[j][0] for j in range(len(plans[0].areas))) if plans else ()
    types = _choose_types(rng, n_rest, taken, cfg, n)
    all_rects = [p.rect for p in plans] + leaves
    segs = _boundaries(all_rects)
    degree = [0] * len(all_rects)
    for s in segs:
        if s.a is not None and s.b is not None and s.s1 - s.s0 >= 16:
            degree[s.a] += 1
            degree[s.b] += 1
    offset = len(plans)
    free = list(range(len(leaves)))
    assigned: dict[int, str] = {}
    if "hallway" in types:
        best = max(free, key=lambda i: (degree[i + offset], -_rect_area(leaves[i])))
        assigned[best] = "hallway"
        free.remove(best)
        types.remove("hallway")
    noisy = [(t, _NOMINAL_M2[t] * float(rng.uniform(0.75, 1.3))) for t in types]
    noisy.sort(key=lambda tv: -tv[1])
    free.sort(key=lambda i: -_rect_area(leaves[i]))
    for t, _ in noisy:  # biggest types first, each to the biggest leaf wide enough for it
        need = round(_MIN_SHORT_M.get(t, 0.0) / _DM)
        fits = [i for i in free if _short(leaves[i]) >= need]
        i = fits[0] if fits else max(free, key=lambda j: (_short(leaves[j]), _rect_area(leaves[j])))
        assigned[i] = t
        free.remove(i)
    for i, leaf in enumerate(leaves):
        plans.append(_RoomPlan(leaf, [(assigned[i], leaf)]))
    return plans


def _rect_area(r: IRect) -> int:
    return (r[2] - r[0]) * (r[3] - r[1])


def _short(r: IRect) -> int:
    return min(r[2] - r[0], r[3] - r[1])


# -- objects ----------------------------------------------------------------------------------

FRect = tuple[float, float, float, float]


@dataclass
class _Obj:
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
    on: _Obj | None = None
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


def _yaw_of(nx: float, ny: float) -> int:
    return _QUARTERS.index((round(nx), round(ny)))


def _overlap(a: FRect, b: FRect, gap: float = 0.0) -> bool:
    return a[0] < b[2] + gap and b[0] < a[2] + gap and a[1] < b[3] + gap and b[1] < a[3] + gap


def _inside(a: FRect, box: FRect) -> bool:
    return (
        box[0] - 1e-9 <= a[0]
        and a[2] <= box[2] + 1e-9
        and box[1] - 1e-9 <= a[1]
        and a[3] <= box[3] + 1e-9
    )


@dataclass
class _RoomCtx:
    """Placement state of one room: its geometry, doors, objects and navigation grid."""

    rect: FRect
    areas: list[tuple[str, FRect]]
    doors: list[Door]
    cfg: GeneratorConfig
    floor: list[_Obj] = field(default_factory=list)
    mounted: list[_Obj] = field(default_factory=list)
    stacked: list[_Obj] = field(default_factory=list)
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

    def connected_with(self, extra: _Obj | None) -> bool:
        """Whether free floor stays connected between doors and next to every object."""
        free = self.base_free.copy()
        blockers = [o for o in self.floor if o.top >= _FREE_TOP]
        if extra is not None and extra.top >= _FREE_TOP:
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


def _wall_sides(area: FRect, room: FRect) -> list[tuple[float, float, float, float, float]]:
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


class _Furnisher:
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
        return vals[0], vals[1], vals[2], (float(np.mean(norms)) if norms else 0.5)

    def _round(self, cat: str) -> bool:
        fp = self.table.categories[cat].footprint
        return fp == "round" or (fp == "any" and self.rng.random() < 0.4)

    def _attributes(self, o: _Obj) -> None:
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
        ctx: _RoomCtx,
        o: _Obj,
        box: FRect,
        required: bool,
        gap: float = 0.03,
        ignore: _Obj | None = None,
    ) -> bool:
        bb = o.aabb
        if not _inside(bb, box):
            return False
        if any(_overlap(bb, k) for k in ctx.keepout):
            return False
        if any(_overlap(bb, f.aabb, gap) for f in ctx.floor if f is not ignore):
            return False
        blocks = o.top >= _FREE_TOP
        if blocks:  # required items may exceed the coverage cap a little
            area = (bb[2] - bb[0]) * (bb[3] - bb[1])
            cap = self.cfg.max_floor_coverage + (0.1 if required else 0.0)
            if ctx.covered + area > cap * ctx.area_m2:
                return False
        return not blocks or ctx.connected_with(o)

    def _usable(self, ctx: _RoomCtx, area: FRect) -> FRect:
        walls = {(nx, ny) for nx, ny, *_ in _wall_sides(area, ctx.rect)}
        inner = 0.05
        return (
            area[0] + (self.wall_off if (1.0, 0.0) in walls else inner),
            area[1] + (self.wall_off if (0.0, 1.0) in walls else inner),
            area[2] - (self.wall_off if (-1.0, 0.0) in walls else inner),
            area[3] - (self.wall_off if (0.0, -1.0) in walls else inner),
        )

    # -- placements ----------------------------------------------------------------------
    def _new(self, cat: str, yaw_q: int = 0) -> _Obj:
        w, d, h, norm = self._dims(cat)
        return _Obj(cat, 0.0, 0.0, w, d, yaw_q, 0.0, h, self._round(cat), norm)

    def _against_wall(
        self, ctx: _RoomCtx, area: FRect, cat: str, required: bool, side_on: bool = False
    ) -> _Obj | None:
        """Back against a wall, front to the room (``side_on``: a long side to the wall)."""
        sides = _wall_sides(area, ctx.rect)
        if not sides:
            return None
        box = self._usable(ctx, area)
        for _ in range(24 if required else 7):
            nx, ny, _line, _s0, _s1 = sides[int(self.rng.integers(0, len(sides)))]
            yaw_q = _yaw_of(nx, ny)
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

    def _corner(self, ctx: _RoomCtx, area: FRect, cat: str, required: bool) -> _Obj | None:
        sides = _wall_sides(area, ctx.rect)
        xs = [s for s in sides if s[0] != 0.0]
        ys = [s for s in sides if s[1] != 0.0]
        if not xs or not ys:
            return None
        box = self._usable(ctx, area)
        for _ in range(8 if required else 4):
            sx = xs[int(self.rng.integers(0, len(xs)))]
            sy = ys[int(self.rng.integers(0, len(ys)))]
            facing = sx if self.rng.random() < 0.5 else sy
            o = self._new(cat, _yaw_of(facing[0], facing[1]))
            hx, hy = o.half
            o.x = box[0] + hx if sx[0] > 0 else box[2] - hx
            o.y = box[1] + hy if sy[1] > 0 else box[3] - hy
            o.against_wall = True
            if self._floor_ok(ctx, o, box, required):
                return o
        return None

    def _centre(self, ctx: _RoomCtx, area: FRect, cat: str, required: bool) -> _Obj | None:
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
        self, ctx: _RoomCtx, area: FRect, item: ItemSpec, parents: list[str], required: bool
    ) -> _Obj | None:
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
                o = self._new(item.category, _yaw_of(-ux, -uy))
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

    def _on(self, ctx: _RoomCtx, cat: str, parents: list[str], required: bool) -> _Obj | None:
        cands = [f for f in ctx.floor if f.category in parents and f.top >= _FREE_TOP]
        if not cands:
            return None
        spec = self.table.categories[cat]
        for _ in range(10 if required else 5):
            par = cands[int(self.rng.integers(0, len(cands)))]
            o = self._new(cat, par.yaw_q)
            phx, phy = par.half
            scale = 0.7 if par.round_fp else 1.0
            ihx, ihy = phx * scale - 0.02, phy * scale - 0.02
            hx, hy = o.half
            if hx > ihx or hy > ihy:  # shrink to fit, within reason
                f = min(ihx / hx, ihy / hy)
                if f < 0.6 or min(o.width, o.depth) * f < 0.6 * min(spec.w[0], spec.d[0]):
                    continue
                o.width, o.depth = round(o.width * f - 1e-3, 3), round(o.depth * f - 1e-3, 3)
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
            if not _inside(bb, inner):
                continue
            if any(_overlap(bb, s.aabb, 0.01) for s in ctx.stacked if s.on is par):
                continue
            return o
        return None

    def _wall_mounted(self, ctx: _RoomCtx, area: FRect, cat: str, required: bool) -> _Obj | None:
        sides = _wall_sides(area, ctx.rect)
        spec = self.table.categories[cat]
        if not sides or spec.mount is None:
            return None
        half_t = self.cfg.wall_thickness / 2.0
        for _ in range(10 if required else 6):
            nx, ny, line, s0, s1 = sides[int(self.rng.integers(0, len(sides)))]
            o = self._new(cat, _yaw_of(nx, ny))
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
            if any(_overlap(bb, m.aabb, 0.05) for m in ctx.mounted):
                continue
            if any(_overlap(reach, f.aabb) and f.top > o.bottom for f in ctx.floor):
                continue
            return o
        return None

    # -- driver --------------------------------------------------------------------------
    def _place(self, ctx: _RoomCtx, area: FRect, item: ItemSpec, required: bool) -> _Obj | None:
        for pl in item.place:
            o: _Obj | None = None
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
                o = self._on(ctx, item.category, pl[3:].split("/"), required)
            elif pl.startswith("beside:"):
                o = self._beside(ctx, area, item, pl[7:].split("/"), required)
            if o is not None:
                return o
        return None

    def furnish(self, ctx: _RoomCtx) -> int:
        """Place every drawn item in ``ctx``; returns how many required items failed."""
        failed = 0
        for atype, area in ctx.areas:
            spec = self.table.rooms.get(atype)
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
                        if o.top >= _FREE_TOP:
                            bb = o.aabb
                            ctx.covered += (bb[2] - bb[0]) * (bb[3] - bb[1])
                if item.required and n > 0 and placed == 0:
                    failed += 1
        return failed


# -- house assembly ---------------------------------------------------------------------------


def _jitter(rng: np.random.Generator, c: RGB, amount: int = 10) -> RGB:
    d = rng.integers(-amount, amount + 1, size=3)
    return (
        int(np.clip(c[0] + d[0], 0, 255)),
        int(np.clip(c[1] + d[1], 0, 255)),
        int(np.clip(c[2] + d[2], 0, 255)),
    )


def _m(v: int) -> float:
    return round(v * _DM, 3)


def _frect(r: IRect) -> FRect:
    return (_m(r[0]), _m(r[1]), _m(r[2]), _m(r[3]))


def _door_edges(
    rng: np.random.Generator, plans: list[_RoomPlan], segs: list[_Seg], cfg: GeneratorConfig
) -> list[_Seg] | None:
    """Choose the segments that get a door: a spanning tree plus extra loops."""
    lo_w = cfg.door_width[0]
    min_len = lo_w + 2.0 * (cfg.door_wall_margin + cfg.wall_thickness / 2.0) + 0.02
    cand = [
        s for s in segs if s.a is not None and s.b is not None and (s.s1 - s.s0) * _DM >= min_len
    ]
    types = [p.type for p in plans]

    def weight(s: _Seg) -> float:
        assert s.a is not None and s.b is not None
        ta, tb = {types[s.a], types[s.b]}, types[s.a] + types[s.b]
        w = float(rng.uniform(0.0, 1.0))
        if "hallway" in ta:
            w -= 1.0
        if "closet" in ta and not ({"bedroom", "hallway"} & (ta - {"closet"})):
            w += 1.0
        if "bathroom" in ta and ("kitchen" in ta or "dining room" in ta):
            w += 1.5
        if "garage" in ta and not ({"hallway", "kitchen", "laundry room"} & ta):
            w += 0.5
        if "living room" in ta:
            w -= 0.3
        del tb
        return w

    weights = [weight(s) for s in cand]
    order = sorted(range(len(cand)), key=lambda i: weights[i])
    parent = list(range(len(plans)))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    chosen: list[_Seg] = []
    rest: list[_Seg] = []
    for i in order:
        s = cand[i]
        assert s.a is not None and s.b is not None
        ra, rb = find(s.a), find(s.b)
        if ra != rb:
            parent[ra] = rb
            chosen.append(s)
        else:
            rest.append(s)
    if len({find(i) for i in range(len(plans))}) != 1:
        return None
    for s in rest:
        assert s.a is not None and s.b is not None
        ta = {types[s.a], types[s.b]}
        if "hallway" in ta and ta & {"bathroom", "closet"}:
            p = cfg.p_hallway_door * 0.5
        elif "hallway" in ta:
            p = cfg.p_hallway_door
        elif ta & {"closet", "bathroom", "garage"}:
            p = cfg.p_extra_door * 0.2
        elif "bedroom" in ta:
            p = cfg.p_extra_door * 0.5
        else:
            p = cfg.p_extra_door
        if rng.random() < p:
            chosen.append(s)
    return chosen


def _build(
    rng: np.random.Generator,
    cfg: GeneratorConfig,
    table: FurnitureTable,
    plans: list[_RoomPlan],
    seed: int,
    strict: bool,
) -> House | None:
    """Walls, doors, colours and objects for a floor plan.

    ``None`` if no door tree exists or (when ``strict``) a room misses a required item.
    """
    rects = [p.rect for p in plans]
    segs = _boundaries(rects)
    door_segs = _door_edges(rng, plans, segs, cfg)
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
            x0=_m(s.s0) if s.axis == "x" else _m(s.c),
            y0=_m(s.c) if s.axis == "x" else _m(s.s0),
            x1=_m(s.s1) if s.axis == "x" else _m(s.c),
            y1=_m(s.c) if s.axis == "x" else _m(s.s1),
            thickness=cfg.wall_thickness,
        )
        for i, s in enumerate(segs)
    ]
    door_colour = _DOOR_COLOURS[int(rng.integers(0, len(_DOOR_COLOURS)))]
    doors: list[Door] = []
    margin = cfg.door_wall_margin + cfg.wall_thickness / 2.0
    for i, s in enumerate(door_segs):
        assert s.a is not None and s.b is not None
        length = (s.s1 - s.s0) * _DM
        w_hi = min(cfg.door_width[1], length - 2.0 * margin - 0.02)
        width = round(float(rng.uniform(cfg.door_width[0], max(w_hi, cfg.door_width[0]))), 2)
        lo = _m(s.s0) + margin + width / 2.0 + 0.01
        hi = _m(s.s1) - margin - width / 2.0 - 0.01
        centre = round(float(rng.uniform(lo, max(lo, hi))), 2)
        x, y = (centre, _m(s.c)) if s.axis == "x" else (_m(s.c), centre)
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
    for p in plans:
        rspec = table.rooms.get(p.type)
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
                areas=[Area(type=t, rects=[_frect(r)]) for t, r in p.areas],
                floor_colour=fc,
                wall_colour=wc,
            )
        )
    used_attrs: dict[str, set[tuple[str, str, str, str]]] = {}
    furnisher = _Furnisher(rng, table, cfg, used_attrs)
    objects: list[HouseObject] = []
    cat_counts: dict[str, int] = {}
    for p in plans:
        room_doors = [d for d in doors if p.id in d.rooms]
        best: _RoomCtx | None = None
        best_failed = 10**9
        for attempt in range(cfg.furnish_attempts):
            furnisher.compact = attempt >= cfg.furnish_attempts // 2
            ctx = _RoomCtx(_frect(p.rect), [(t, _frect(r)) for t, r in p.areas], room_doors, cfg)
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
            furnisher._attributes(o)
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
        plans = _layout(rng, cfg)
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
