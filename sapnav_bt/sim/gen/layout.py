"""The floor plan: rooms, their types and the doors between them, in integer decimetres.

A BSP split of a rectangular footprint gives the rooms; an open-plan room holding two or three
functional areas is reserved first as a strip of the footprint.  :func:`boundaries` finds
every shared wall exactly and :func:`door_edges` chooses which of them get a door (a spanning
tree plus a few loops), so every room is reachable from every other.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from .config import GeneratorConfig
from .geometry import DM, IRect, rect_area, short, split_rect


@dataclass
class RoomPlan:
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
        a, b = split_rect(leaves[i], cut, along_x)
        leaves[i : i + 1] = [a, b]
    return leaves


def boundaries(rects: list[IRect]) -> list[_Seg]:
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


def layout(rng: np.random.Generator, cfg: GeneratorConfig) -> list[RoomPlan] | None:
    """One attempt at a floor plan: rooms (rect + areas) with types; ``None`` to retry."""
    n = int(rng.integers(cfg.room_count[0], cfg.room_count[1] + 1))
    min_side = round(cfg.min_room_side / DM)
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
    plans: list[RoomPlan] = []
    rest = foot
    if k > 1:
        along_x = W >= H
        long_len = W if along_x else H
        frac = (1.0 + 0.8 * (k - 1)) / eff * float(rng.uniform(0.95, 1.25))
        strip = min(max(round(frac * long_len), min_side), long_len - min_side)
        if rng.random() < 0.5:
            op, rest = split_rect(foot, strip, along_x)
        else:
            rest, op = split_rect(foot, long_len - strip, along_x)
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
            plans.append(RoomPlan(op, [(t, r) for t, r in areas]))
        else:
            rest = foot  # the strip was too short for two areas: no open-plan room
    n_rest = n - len(plans)
    leaves = _bsp(rng, rest, n_rest, min_side)
    if leaves is None:
        return None
    taken = tuple(plans[0].areas[j][0] for j in range(len(plans[0].areas))) if plans else ()
    types = _choose_types(rng, n_rest, taken, cfg, n)
    all_rects = [p.rect for p in plans] + leaves
    segs = boundaries(all_rects)
    degree = [0] * len(all_rects)
    for s in segs:
        if s.a is not None and s.b is not None and s.s1 - s.s0 >= 16:
            degree[s.a] += 1
            degree[s.b] += 1
    offset = len(plans)
    free = list(range(len(leaves)))
    assigned: dict[int, str] = {}
    if "hallway" in types:
        best = max(free, key=lambda i: (degree[i + offset], -rect_area(leaves[i])))
        assigned[best] = "hallway"
        free.remove(best)
        types.remove("hallway")
    noisy = [(t, _NOMINAL_M2[t] * float(rng.uniform(0.75, 1.3))) for t in types]
    noisy.sort(key=lambda tv: -tv[1])
    free.sort(key=lambda i: -rect_area(leaves[i]))
    for t, _ in noisy:  # biggest types first, each to the biggest leaf wide enough for it
        need = round(_MIN_SHORT_M.get(t, 0.0) / DM)
        fits = [i for i in free if short(leaves[i]) >= need]
        i = fits[0] if fits else max(free, key=lambda j: (short(leaves[j]), rect_area(leaves[j])))
        assigned[i] = t
        free.remove(i)
    for i, leaf in enumerate(leaves):
        plans.append(RoomPlan(leaf, [(assigned[i], leaf)]))
    return plans


def door_edges(
    rng: np.random.Generator, plans: list[RoomPlan], segs: list[_Seg], cfg: GeneratorConfig
) -> list[_Seg] | None:
    """Choose the segments that get a door: a spanning tree plus extra loops."""
    lo_w = cfg.door_width[0]
    min_len = lo_w + 2.0 * (cfg.door_wall_margin + cfg.wall_thickness / 2.0) + 0.02
    cand = [
        s for s in segs if s.a is not None and s.b is not None and (s.s1 - s.s0) * DM >= min_len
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
