"""Ground truth of spatial relations between house objects ("the lamp on the desk").

One geometric definition of every relation kind in :data:`sapnav_bt.core.types.RELATION_KINDS`
that relates two objects, shared by the episode generator (is a description true of exactly
one object?) and the simulated verifier (what would a careful annotator answer?).  It lives in
the simulator because it reads ground truth; agent code never imports it.

Conventions (metres, radians, the house frame: x right, y up, yaw counter-clockwise from +x):

- an object's *front* points along ``front_yaw``; ``depth`` runs along the front, ``width``
  across it; a bed's front is its foot end;
- *left* and *right* are as seen by a person standing in front of the anchor and looking at
  it (how people describe furniture: "the lamp to the left of the sofa");
- *gap* is the horizontal clearance between two footprints (0 when they touch or overlap).

Relations whose anchor is not an object (``in_corner_of`` a room, ``against`` a wall) are not
object relations: :func:`relation_holds` answers ``False`` for them, and :func:`is_object_relation`
says which kinds it can judge.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..core.types import RELATION_KINDS
from .house import HouseObject

__all__ = [
    "NEAR_GAP_M",
    "OBJECT_RELATIONS",
    "footprint_gap",
    "is_object_relation",
    "relation_holds",
    "relations_between",
]

NEAR_GAP_M = 1.0
"""Largest footprint gap for "near" (m)."""
BESIDE_GAP_M = 0.5
"""Largest footprint gap for "beside" / "next to" / "by" (m)."""
AROUND_GAP_M = 0.6
"""Largest footprint gap for "around" (chairs around a table) (m)."""
AGAINST_GAP_M = 0.12
"""Largest footprint gap for "against" (m)."""
SUPPORT_TOL_M = 0.05
"""How far a bottom may sit from a top and still rest on it (m)."""
FRONT_REACH_M = 2.0
"""How far in front of (or behind) an anchor an object may be and still be "in front of" it (m)."""
SIDE_REACH_M = 1.5
"""How far to the side an object may be and still be "left/right of" the anchor (m)."""
FOOT_REACH_M = 1.2
"""How far from a bed's foot end an object may be and still be "at the foot of" it (m)."""
ACROSS_RANGE_M = (1.0, 5.0)
"""Centre distance range of "across from" (m)."""
FACING_HALF_ANGLE = math.radians(30.0)
"""Half angle of the cone an object's front must point the anchor through for "facing"."""
ACROSS_HALF_ANGLE = math.radians(35.0)
"""Half angle of the anchor's front cone a target must lie in for "across from"."""

OBJECT_RELATIONS: frozenset[str] = frozenset(RELATION_KINDS) - {"in_corner_of"}
"""Relation kinds :func:`relation_holds` judges between objects."""


def is_object_relation(relation: str) -> bool:
    """Whether :func:`relation_holds` can judge ``relation`` between objects."""
    return relation in OBJECT_RELATIONS


def _axes(o: HouseObject) -> tuple[np.ndarray, np.ndarray]:
    f = np.array([math.cos(o.front_yaw), math.sin(o.front_yaw)])
    # the anchor's left as seen by someone in front of it, looking at it (facing -f)
    viewer_left = np.array([f[1], -f[0]])
    return f, viewer_left


def _local(target: HouseObject, anchor: HouseObject) -> tuple[float, float]:
    """The target centre in the anchor's frame: (along its front, towards the viewer's left)."""
    f, left = _axes(anchor)
    d = np.array([target.x - anchor.x, target.y - anchor.y])
    return float(d @ f), float(d @ left)


def _poly(o: HouseObject) -> np.ndarray:
    return np.asarray(o.footprint_polygon(segments=12), dtype=float)


def _seg_point_dist(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip((p - a) @ ab / max(float(ab @ ab), 1e-12), 0.0, 1.0))
    return float(np.linalg.norm(p - (a + t * ab)))


def _inside_poly(p: np.ndarray, poly: np.ndarray) -> bool:
    # convex polygon, vertices in order: same side of every edge (plain floats: fast)
    pts = poly.tolist() if isinstance(poly, np.ndarray) else poly
    px, py = float(p[0]), float(p[1])
    n = len(pts)
    sign = 0.0
    for i in range(n):
        (ax, ay), (bx, by) = pts[i], pts[(i + 1) % n]
        cross = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
        if abs(cross) < 1e-12:
            continue
        if sign == 0.0:
            sign = math.copysign(1.0, cross)
        elif math.copysign(1.0, cross) != sign:
            return False
    return True


def _seg_point_dist_xy(px: float, py: float, ax: float, ay: float, bx: float, by: float) -> float:
    """:func:`_seg_point_dist` on plain floats (footprint_gap calls it hundreds of times)."""
    ex, ey = bx - ax, by - ay
    t = ((px - ax) * ex + (py - ay) * ey) / max(ex * ex + ey * ey, 1e-12)
    t = 0.0 if t < 0.0 else 1.0 if t > 1.0 else t
    return math.hypot(px - (ax + t * ex), py - (ay + t * ey))


def footprint_gap(a: HouseObject, b: HouseObject) -> float:
    """Horizontal clearance between two footprints (m); 0 when they touch or overlap."""
    pa, pb = _poly(a), _poly(b)
    if any(_inside_poly(p, pb) for p in pa) or any(_inside_poly(p, pa) for p in pb):
        return 0.0
    best = math.inf
    for P, Q in ((pa.tolist(), pb.tolist()), (pb.tolist(), pa.tolist())):
        n = len(Q)
        for px, py in P:
            for i in range(n):
                (ax, ay), (bx, by) = Q[i], Q[(i + 1) % n]
                best = min(best, _seg_point_dist_xy(px, py, ax, ay, bx, by))
    return best


def _centre_inside(target: HouseObject, anchor: HouseObject) -> bool:
    return _inside_poly(np.array([target.x, target.y]), _poly(anchor))


def _same_level(a: HouseObject, b: HouseObject) -> bool:
    """Whether the two objects' vertical spans overlap (both on the floor, say)."""
    return min(a.top, b.top) - max(a.bottom, b.bottom) > 0.0


def _rests_on(target: HouseObject, anchor: HouseObject) -> bool:
    if target.supported_by is not None:
        return target.supported_by == anchor.id
    return abs(target.bottom - anchor.top) <= SUPPORT_TOL_M and _centre_inside(target, anchor)


def _inside(target: HouseObject, anchor: HouseObject) -> bool:
    """Within the anchor's footprint and below its top (a book in a bookcase, a toy in a crib)."""
    return (
        _centre_inside(target, anchor)
        and target.bottom >= anchor.bottom - SUPPORT_TOL_M
        and target.top <= anchor.top + SUPPORT_TOL_M
        and target.bottom < anchor.top - SUPPORT_TOL_M
    )


def _under(target: HouseObject, anchor: HouseObject) -> bool:
    return (
        target.top <= anchor.bottom + SUPPORT_TOL_M
        and (_centre_inside(target, anchor) or footprint_gap(target, anchor) == 0.0)
        and anchor.bottom > target.bottom
    )


def _in_front(target: HouseObject, anchor: HouseObject, reach: float) -> bool:
    along, side = _local(target, anchor)
    return (
        anchor.depth / 2.0 < along <= anchor.depth / 2.0 + reach
        and abs(side) <= anchor.width / 2.0 + 0.3
    )


def _behind(target: HouseObject, anchor: HouseObject) -> bool:
    along, side = _local(target, anchor)
    return (
        -(anchor.depth / 2.0 + FRONT_REACH_M) <= along < -anchor.depth / 2.0
        and abs(side) <= anchor.width / 2.0 + 0.3
    )


def _lateral(target: HouseObject, anchor: HouseObject, left: bool) -> bool:
    along, side = _local(target, anchor)
    s = side if left else -side
    return (
        anchor.width / 2.0 < s <= anchor.width / 2.0 + SIDE_REACH_M
        and abs(along) <= anchor.depth / 2.0 + 0.5
        and (_same_level(target, anchor) or target.bottom >= anchor.bottom)
    )


def _facing(a: HouseObject, b: HouseObject, half_angle: float) -> bool:
    """Whether ``a``'s front points at ``b``'s centre within ``half_angle``."""
    d = math.atan2(b.y - a.y, b.x - a.x)
    diff = (d - a.front_yaw + math.pi) % (2.0 * math.pi) - math.pi
    return abs(diff) <= half_angle


def _between(target: HouseObject, a: HouseObject, b: HouseObject) -> bool:
    pa, pb = np.array([a.x, a.y]), np.array([b.x, b.y])
    p = np.array([target.x, target.y])
    ab = pb - pa
    span = float(np.linalg.norm(ab))
    if span < 0.3 or span > 4.0:
        return False
    t = float((p - pa) @ ab) / (span * span)
    q = p - pa
    off = abs(float(ab[0] * q[1] - ab[1] * q[0])) / span
    return 0.1 <= t <= 0.9 and off <= 0.75


def relation_holds(relation: str, target: HouseObject, anchors: Sequence[HouseObject]) -> bool:
    """Whether ``relation`` holds of ``target`` towards ``anchors`` in the ground truth.

    ``anchors`` has two objects for ``between`` and one for every other kind; an object is
    never related to itself.  Unknown relation kinds raise ``ValueError``; kinds whose anchor
    is not an object (see :func:`is_object_relation`) answer ``False``.
    """
    if relation not in RELATION_KINDS:
        raise ValueError(f"unknown relation {relation!r}; use one of {', '.join(RELATION_KINDS)}")
    want = 2 if relation == "between" else 1
    if len(anchors) != want:
        raise ValueError(f"{relation!r} takes {want} anchor(s), got {len(anchors)}")
    if any(a.id == target.id for a in anchors):
        return False
    if relation == "between":
        return _between(target, anchors[0], anchors[1])
    a = anchors[0]
    if relation == "near":
        return footprint_gap(target, a) <= NEAR_GAP_M
    if relation == "beside":
        return (
            footprint_gap(target, a) <= BESIDE_GAP_M
            and _same_level(target, a)
            and not _rests_on(target, a)
            and not _rests_on(a, target)
        )
    if relation == "around":
        return footprint_gap(target, a) <= AROUND_GAP_M and _same_level(target, a)
    if relation == "against":
        return footprint_gap(target, a) <= AGAINST_GAP_M and _same_level(target, a)
    if relation == "on":
        return _rests_on(target, a)
    if relation == "inside":
        return _inside(target, a)
    if relation == "under":
        return _under(target, a)
    if relation == "below":
        return target.top <= a.bottom + SUPPORT_TOL_M and footprint_gap(target, a) <= 0.3
    if relation == "above":
        return (
            target.bottom >= a.top - SUPPORT_TOL_M
            and footprint_gap(target, a) <= 0.3
            and not _rests_on(target, a)
        )
    if relation == "in_front_of":
        return _in_front(target, a, FRONT_REACH_M)
    if relation == "at_foot_of":
        return _in_front(target, a, FOOT_REACH_M)
    if relation == "behind":
        return _behind(target, a)
    if relation == "at_head_of":
        along, _ = _local(target, a)
        return footprint_gap(target, a) <= 0.8 and along <= -a.depth / 4.0
    if relation in ("left_of", "right_of"):
        return _lateral(target, a, left=relation == "left_of")
    if relation == "with":
        return _rests_on(a, target) or _inside(a, target) or footprint_gap(target, a) <= 0.3
    if relation == "facing":
        d = math.hypot(a.x - target.x, a.y - target.y)
        return d <= 4.0 and _facing(target, a, FACING_HALF_ANGLE)
    if relation == "across_from":
        d = math.hypot(a.x - target.x, a.y - target.y)
        lo, hi = ACROSS_RANGE_M
        return (
            lo <= d <= hi
            and footprint_gap(target, a) >= 0.8
            and _facing(a, target, ACROSS_HALF_ANGLE)
        )
    return False  # in_corner_of: the anchor is a room, not an object


def relations_between(target: HouseObject, anchor: HouseObject) -> list[str]:
    """Every one-anchor relation kind that holds of ``target`` towards ``anchor``."""
    return [
        r
        for r in RELATION_KINDS
        if r != "between" and r in OBJECT_RELATIONS and relation_holds(r, target, [anchor])
    ]
