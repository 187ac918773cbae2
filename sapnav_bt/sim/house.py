"""The house model of the embedded simulator, and house files (YAML / JSON).

A house is a set of rooms made of axis-aligned rectangles, walls (segments with a thickness),
doorways (``door`` objects that cut a gap in a wall and join two rooms) and objects (extruded
footprints standing on the floor, on another object, or flush with a wall).  A room holds one
or more functional *areas*: an open-plan room has two or three areas of different types with
no wall between them.  Everything is in metres, z up, yaw CCW from +x.

House files are validated on load; a bad file raises ``HouseFileError`` naming the path and
the field.  ``save_house`` / ``load_house`` round-trip exactly.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any, Literal

import yaml
from pydantic import (
    AliasChoices,
    BaseModel,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from ..core.errors import HouseFileError, first_error_field, format_pydantic_error
from ..core.loading import load_structured
from ..core.vocabulary import load_vocabulary

Rect = tuple[float, float, float, float]
"""An axis-aligned rectangle ``(x0, y0, x1, y1)`` with ``x0 < x1`` and ``y0 < y1``."""
RGB = tuple[int, int, int]

HOUSE_FORMAT_VERSION = 1
OUTSIDE = "outside"
"""The reserved room name a door to the outside names as its second room (``rooms: [r0,
outside]``): the door is rendered and detectable, the outside is not navigable."""
WINDOW_CATEGORY = "window"
"""Windows are wall-mounted objects of this category (landmarks the relations can use)."""


class _Model(BaseModel):
    model_config = ConfigDict(extra="forbid", allow_inf_nan=False)


def _check_rect(r: Rect) -> Rect:
    x0, y0, x1, y1 = r
    if not (x1 > x0 and y1 > y0):
        raise ValueError(f"rectangle {r} must have x0 < x1 and y0 < y1")
    return r


def _check_rgb(c: RGB) -> RGB:
    if any(not 0 <= v <= 255 for v in c):
        raise ValueError(f"colour {c} must have components in 0..255")
    return c


def rect_contains(r: Rect, x: float, y: float, margin: float = 0.0) -> bool:
    """Whether ``(x, y)`` lies inside ``r`` shrunk by ``margin``."""
    return r[0] + margin <= x <= r[2] - margin and r[1] + margin <= y <= r[3] - margin


class Area(_Model):
    """A functional area of a room: its type and the rectangles it covers."""

    type: str
    rects: list[Rect] = Field(min_length=1)

    @field_validator("type")
    @classmethod
    def _known_type(cls, v: str) -> str:
        return load_vocabulary().canonical_room_type(v)

    @field_validator("rects")
    @classmethod
    def _rects(cls, v: list[Rect]) -> list[Rect]:
        return [_check_rect(r) for r in v]

    def contains(self, x: float, y: float) -> bool:
        """Whether a point lies in this area."""
        return any(rect_contains(r, x, y) for r in self.rects)

    @property
    def area_m2(self) -> float:
        """Floor area (rectangles are assumed not to overlap)."""
        return sum((r[2] - r[0]) * (r[3] - r[1]) for r in self.rects)


class Room(_Model):
    """A room instance: bounded by walls (and doors); one or more functional areas."""

    id: str = Field(min_length=1)
    areas: list[Area] = Field(min_length=1)
    floor_colour: RGB = (180, 170, 150)
    wall_colour: RGB = (220, 215, 205)

    _c1 = field_validator("floor_colour", "wall_colour")(classmethod(lambda cls, v: _check_rgb(v)))

    @property
    def type(self) -> str:
        """The primary type (of the first, largest-by-convention area)."""
        return self.areas[0].type

    @property
    def types(self) -> list[str]:
        """All area types of the room, in order, without repeats."""
        out: list[str] = []
        for a in self.areas:
            if a.type not in out:
                out.append(a.type)
        return out

    @property
    def is_open_plan(self) -> bool:
        """Whether the room holds more than one functional area."""
        return len(self.areas) > 1

    @property
    def rects(self) -> list[Rect]:
        """Every rectangle of every area."""
        return [r for a in self.areas for r in a.rects]

    @property
    def area_m2(self) -> float:
        """Floor area of the room."""
        return sum(a.area_m2 for a in self.areas)

    def contains(self, x: float, y: float) -> bool:
        """Whether a point lies in this room."""
        return any(rect_contains(r, x, y) for r in self.rects)

    def area_at(self, x: float, y: float) -> Area | None:
        """The functional area holding a point, if any."""
        for a in self.areas:
            if a.contains(x, y):
                return a
        return None

    @property
    def bounds(self) -> Rect:
        """Bounding box of the room."""
        rs = self.rects
        return (
            min(r[0] for r in rs),
            min(r[1] for r in rs),
            max(r[2] for r in rs),
            max(r[3] for r in rs),
        )


class Wall(_Model):
    """A straight wall segment centred on ``(x0, y0)``–``(x1, y1)``."""

    id: str = Field(min_length=1)
    x0: float
    y0: float
    x1: float
    y1: float
    thickness: float = Field(0.1, gt=0.0, le=1.0)

    @model_validator(mode="after")
    def _nonzero(self) -> Wall:
        if math.hypot(self.x1 - self.x0, self.y1 - self.y0) <= 0.0:
            raise ValueError("wall has zero length")
        return self


class Door(_Model):
    """A doorway in a wall joining two rooms; detectable as a ``door`` object (its frame).

    ``axis`` is the direction the wall runs along at the door (``x`` or ``y``).  The gap spans
    ``width`` metres centred on ``(x, y)``.  ``rooms`` are the two rooms it joins; one of them
    may be :data:`OUTSIDE` (a door on an exterior wall).  ``state`` is ``open`` (the default:
    a doorway) or ``closed`` (a door leaf fills the gap up to ``height``: it blocks navigation
    and sight).
    """

    id: str = Field(min_length=1)
    x: float
    y: float
    axis: Literal["x", "y"]
    width: float = Field(0.9, gt=0.3, le=3.0)
    height: float = Field(2.05, gt=0.5, le=3.0)
    rooms: tuple[str, str]
    colour: RGB = (110, 72, 40)
    state: Literal["open", "closed"] = "open"

    _c = field_validator("colour")(classmethod(lambda cls, v: _check_rgb(v)))

    @property
    def is_exterior(self) -> bool:
        """Whether the door leads outside (one of its rooms is :data:`OUTSIDE`)."""
        return OUTSIDE in self.rooms

    @property
    def is_open(self) -> bool:
        """Whether the door can be walked and seen through."""
        return self.state == "open"

    @property
    def normal(self) -> tuple[float, float]:
        """Unit normal of the wall at the door (pointing +y for an x-axis wall, +x otherwise)."""
        return (0.0, 1.0) if self.axis == "x" else (1.0, 0.0)

    def inward_normal(self, room: Room) -> tuple[float, float]:
        """The unit normal pointing from the door into ``room``."""
        nx, ny = self.normal
        probe = 0.3
        if room.contains(self.x + nx * probe, self.y + ny * probe):
            return (nx, ny)
        if room.contains(self.x - nx * probe, self.y - ny * probe):
            return (-nx, -ny)
        raise ValueError(f"door {self.id} does not touch room {room.id}")


class HouseObject(_Model):
    """An object: an extruded footprint from ``bottom`` to ``top`` (metres above the floor).

    The footprint is a ``width`` × ``depth`` rectangle (or ellipse when ``footprint_shape`` is
    ``round``) centred on ``(x, y)``; ``front_yaw`` is the direction its front faces; ``depth``
    runs along the front direction.  ``supported_by`` names the object it stands on
    (on its top, or inside it: books in a bookcase, a toy in a crib); ``wall_mounted`` objects
    are flush with a wall (windows are wall-mounted objects of category ``window``).

    Optional, for what real homes have (house-format.md): ``parts`` makes the footprint a
    union of rectangles in the object frame (an L sofa); ``colours`` / ``materials`` list every
    colour / material of a many-coloured object (``colour`` / ``material`` is the first, the
    one rendered); ``open_top`` hollows a container (a crib, a basket) down to that height
    inside a one-cell rim; ``slab`` makes a table a top that thick on legs, so things under
    it show; ``hidden`` marks a decoy the loader need not find visible.
    """

    id: str = Field(min_length=1)
    category: str
    room: str
    x: float
    y: float
    width: float = Field(gt=0.0, le=10.0)
    depth: float = Field(gt=0.0, le=10.0)
    front_yaw: float = 0.0
    bottom: float = Field(0.0, ge=0.0, le=3.0)
    top: float = Field(gt=0.0, le=3.0)
    footprint_shape: Literal["box", "round"] = "box"
    colour: str
    material: str
    size: str
    shape: str
    supported_by: str | None = Field(
        None,
        validation_alias=AliasChoices("supported_by", "on"),
        description="id of the object this one stands on",
    )
    wall_mounted: bool = False
    parts: list[tuple[float, float, float, float]] | None = Field(
        None,
        min_length=1,
        description="footprint as rectangles (a0, b0, a1, b1) in the object frame: a along "
        "the front direction, b to its left, both from the centre",
    )
    colours: list[str] | None = Field(None, min_length=1)
    materials: list[str] | None = Field(None, min_length=1)
    open_top: float | None = Field(None, gt=0.0, le=3.0)
    slab: float | None = Field(
        None, gt=0.0, le=1.0, description="a top this thick on legs (a table): things under it show"
    )
    hidden: bool = False

    @model_validator(mode="before")
    @classmethod
    def _firsts(cls, data: Any) -> Any:
        """``colours: [white, blue]`` without ``colour`` means ``colour: white`` (and so for
        materials)."""
        if isinstance(data, dict):
            for one, many in (("colour", "colours"), ("material", "materials")):
                vals = data.get(many)
                if one not in data and isinstance(vals, list) and vals:
                    data = {**data, one: vals[0]}
        return data

    @property
    def on(self) -> str | None:
        """The object this one stands on (alias of ``supported_by``)."""
        return self.supported_by

    @field_validator("category")
    @classmethod
    def _cat(cls, v: str) -> str:
        return load_vocabulary().canonical_category(v)

    @field_validator("colour")
    @classmethod
    def _colour(cls, v: str) -> str:
        voc = load_vocabulary()
        if v not in voc.colours:
            raise ValueError(f"unknown colour {v!r}; choose from {sorted(voc.colours)}")
        return v

    @field_validator("material")
    @classmethod
    def _material(cls, v: str) -> str:
        if v not in load_vocabulary().materials:
            raise ValueError(f"unknown material {v!r}; choose from {load_vocabulary().materials}")
        return v

    @field_validator("size")
    @classmethod
    def _size(cls, v: str) -> str:
        if v not in load_vocabulary().sizes:
            raise ValueError(f"unknown size {v!r}; choose from {load_vocabulary().sizes}")
        return v

    @field_validator("shape")
    @classmethod
    def _shape(cls, v: str) -> str:
        if v not in load_vocabulary().shapes:
            raise ValueError(f"unknown shape {v!r}; choose from {load_vocabulary().shapes}")
        return v

    @model_validator(mode="after")
    def _heights(self) -> HouseObject:
        if self.top <= self.bottom:
            raise ValueError(f"top ({self.top}) must exceed bottom ({self.bottom})")
        voc = load_vocabulary()
        for one, many, allowed in (
            ("colour", self.colours, list(voc.colours)),
            ("material", self.materials, list(voc.materials)),
        ):
            if many is None:
                continue
            for v in many:
                if v not in allowed:
                    raise ValueError(
                        f"unknown {one} {v!r} in {one}s; choose from {sorted(allowed)}"
                    )
            if many[0] != getattr(self, one):
                raise ValueError(
                    f"{one} ({getattr(self, one)!r}) must be the first of {one}s ({many[0]!r})"
                )
        if self.parts is not None:
            hd, hw = self.depth / 2.0 + 1e-6, self.width / 2.0 + 1e-6
            for i, (a0, b0, a1, b1) in enumerate(self.parts):
                if not (a1 > a0 and b1 > b0):
                    raise ValueError(f"parts.{i} {(a0, b0, a1, b1)} must have a0 < a1, b0 < b1")
                if a0 < -hd or a1 > hd or b0 < -hw or b1 > hw:
                    raise ValueError(
                        f"parts.{i} {(a0, b0, a1, b1)} leaves the depth × width box "
                        f"({self.depth} × {self.width}) centred on the object"
                    )
            if self.footprint_shape != "box":
                raise ValueError("parts make the footprint; footprint_shape must be box")
        if self.open_top is not None and not self.bottom < self.open_top < self.top:
            raise ValueError(
                f"open_top ({self.open_top}) must lie between bottom ({self.bottom}) and top "
                f"({self.top})"
            )
        if self.slab is not None:
            if self.slab >= self.top - self.bottom:
                raise ValueError(
                    f"slab ({self.slab}) must be thinner than the object ({self.top - self.bottom})"
                )
            if self.parts is not None or self.open_top is not None or self.wall_mounted:
                raise ValueError("a slab top on legs takes no parts, open_top or wall_mounted")
        if self.category == WINDOW_CATEGORY and not self.wall_mounted:
            raise ValueError("a window is wall-mounted: set wall_mounted: true")
        return self

    def has_attribute(self, kind: str, value: str) -> bool:
        """Whether the object has ``value`` for attribute ``kind``: each of several colours or
        materials counts (a white-and-blue vase is white and blue); a kind the world does not
        model (pattern, state, ...) never holds."""
        return value in self.attribute_values(kind)

    def attribute_values(self, kind: str) -> list[str]:
        """Every value of attribute ``kind`` (``colours`` / ``materials`` when given); none
        for a kind the world does not model."""
        if kind == "colour" and self.colours is not None:
            return list(self.colours)
        if kind == "material" and self.materials is not None:
            return list(self.materials)
        held = self.attributes.get(kind)
        return [] if held is None else [held]

    def corners(self) -> list[tuple[float, float]]:
        """Footprint rectangle corners (counter-clockwise), world frame."""
        c, s = math.cos(self.front_yaw), math.sin(self.front_yaw)
        hd, hw = self.depth / 2.0, self.width / 2.0
        pts = [(hd, hw), (-hd, hw), (-hd, -hw), (hd, -hw)]
        return [(self.x + c * a - s * b, self.y + s * a + c * b) for a, b in pts]

    def _to_world(self, a: float, b: float) -> tuple[float, float]:
        c, s = math.cos(self.front_yaw), math.sin(self.front_yaw)
        return (self.x + c * a - s * b, self.y + s * a + c * b)

    def footprint_parts(self, segments: int = 16) -> list[list[tuple[float, float]]]:
        """The footprint as convex polygons whose union it is: one (the rectangle or
        ellipse) or, with ``parts``, one rectangle per part (an L sofa: two)."""
        if self.parts is None:
            return [self.footprint_polygon(segments)]
        return [
            [self._to_world(a, b) for a, b in ((a1, b1), (a0, b1), (a0, b0), (a1, b0))]
            for a0, b0, a1, b1 in self.parts
        ]

    def footprint_polygon(self, segments: int = 16) -> list[tuple[float, float]]:
        """Footprint outline: the rectangle, or an ellipse inscribed in it when round; with
        ``parts``, their convex hull (relations measure gaps to it: the notch of an L sofa
        counts as next to it)."""
        if self.parts is not None:
            pts = [p for poly in self.footprint_parts() for p in poly]
            return _convex_hull(pts)
        if self.footprint_shape == "box":
            return self.corners()
        c, s = math.cos(self.front_yaw), math.sin(self.front_yaw)
        out = []
        for i in range(segments):
            t = 2.0 * math.pi * i / segments
            a, b = self.depth / 2.0 * math.cos(t), self.width / 2.0 * math.sin(t)
            out.append((self.x + c * a - s * b, self.y + s * a + c * b))
        return out

    @property
    def attributes(self) -> dict[str, str]:
        """The discriminative attributes as a dict."""
        return {
            "colour": self.colour,
            "material": self.material,
            "size": self.size,
            "shape": self.shape,
        }


def _convex_hull(pts: list[tuple[float, float]]) -> list[tuple[float, float]]:
    """Counter-clockwise convex hull (monotone chain)."""
    ps = sorted(set(pts))
    if len(ps) <= 2:
        return ps

    def cross(o: tuple[float, float], a: tuple[float, float], b: tuple[float, float]) -> float:
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])

    lower: list[tuple[float, float]] = []
    for p in ps:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    upper: list[tuple[float, float]] = []
    for p in reversed(ps):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return lower[:-1] + upper[:-1]


MAX_HOUSE_SPAN_M = 200.0
#: How far (m) a wall end or a door centre may lie outside the rooms' bounding box.
WALL_MARGIN_M = 1.0
"""The largest house extent accepted (m): far beyond any home, far below a raster that cannot
be allocated."""
DOOR_WALL_TOLERANCE_M = 0.35
"""How far a door's centre may lie from the boundary of each of its two rooms (m)."""


def _point_in_parts(o: HouseObject, x: float, y: float) -> bool:
    """Whether a point lies in an object's footprint (any of its convex parts)."""
    for poly in o.footprint_parts():
        n = len(poly)
        sides = [
            (poly[(k + 1) % n][0] - poly[k][0]) * (y - poly[k][1])
            - (poly[(k + 1) % n][1] - poly[k][1]) * (x - poly[k][0])
            for k in range(n)
        ]
        if all(v >= -1e-9 for v in sides) or all(v <= 1e-9 for v in sides):
            return True
    return False


def _distance_to_boundary(room: Room, x: float, y: float) -> float:
    """Distance from a point to the boundary of a room's floor (0 on it)."""
    best = math.inf
    for r in room.rects:
        dx = max(r[0] - x, 0.0, x - r[2])
        dy = max(r[1] - y, 0.0, y - r[3])
        if dx == 0.0 and dy == 0.0:  # inside this rect: distance to its nearest edge
            inner = min(x - r[0], r[2] - x, y - r[1], r[3] - y)
            best = min(best, inner)
        else:
            best = min(best, math.hypot(dx, dy))
    return best


class House(_Model):
    """A whole house.  ``seed`` records the generator seed when generated."""

    format_version: int = HOUSE_FORMAT_VERSION
    name: str = "house"
    seed: int | None = None
    wall_height: float = Field(2.5, gt=1.0, le=5.0)
    rooms: list[Room] = Field(min_length=1)
    walls: list[Wall] = Field(default_factory=list)
    doors: list[Door] = Field(default_factory=list)
    objects: list[HouseObject] = Field(default_factory=list)

    @model_validator(mode="after")
    def _refs(self) -> House:
        if self.format_version != HOUSE_FORMAT_VERSION:
            raise ValueError(f"unsupported format_version {self.format_version}")
        ids: set[str] = set()
        for group in (self.rooms, self.walls, self.doors, self.objects):
            for item in group:
                if item.id in ids:
                    raise ValueError(f"duplicate id {item.id!r}")
                ids.add(item.id)
        room_ids = {r.id for r in self.rooms}
        if OUTSIDE in room_ids:
            raise ValueError(f"{OUTSIDE!r} is reserved (a door's way out); name the room otherwise")
        for i, d in enumerate(self.doors):
            for r in d.rooms:
                if r not in room_ids and r != OUTSIDE:
                    raise ValueError(f"doors.{i} ({d.id}): unknown room {r!r}")
            if d.rooms[0] == d.rooms[1]:
                raise ValueError(f"doors.{i} ({d.id}): joins room {d.rooms[0]!r} to itself")
        obj_ids = {o.id for o in self.objects}
        for i, o in enumerate(self.objects):
            if o.room not in room_ids:
                raise ValueError(f"objects.{i} ({o.id}): unknown room {o.room!r}")
            if o.on is not None and (o.on not in obj_ids or o.on == o.id):
                raise ValueError(
                    f"objects.{i} ({o.id}): supported_by names unknown object {o.on!r}"
                )
            if o.on is not None:
                parent = next(p for p in self.objects if p.id == o.on)
                if o.bottom < parent.top - 1e-6 and not _point_in_parts(parent, o.x, o.y):
                    raise ValueError(
                        f"objects.{i} ({o.id}) stands inside {parent.id} (bottom {o.bottom} < "
                        f"its top {parent.top}) but its centre ({o.x}, {o.y}) is outside "
                        f"{parent.id}'s footprint"
                    )
            if not self.room(o.room).contains(o.x, o.y):
                raise ValueError(
                    f"objects.{i} ({o.id}): centre ({o.x}, {o.y}) lies outside its room {o.room!r}"
                )
        self._check_geometry()
        return self

    def _check_geometry(self) -> None:
        """Semantic checks a schema cannot express: extent, overlaps, doors, supports,
        connectivity. Each error names the items and says what is wrong."""
        x0, y0, x1, y1 = self.bounds
        span = max(x1 - x0, y1 - y0)
        if span > MAX_HOUSE_SPAN_M:
            cells = (x1 - x0) * (y1 - y0) / 0.05**2
            raise ValueError(
                f"the house spans {span:.0f} m; at most {MAX_HOUSE_SPAN_M:.0f} m (its 0.05 m "
                f"raster would have {cells:.3g} cells, about {cells * 48 / 2**30:.3g} GiB)"
            )
        m = WALL_MARGIN_M
        for i, wall in enumerate(self.walls):
            for px, py in ((wall.x0, wall.y0), (wall.x1, wall.y1)):
                if not (x0 - m <= px <= x1 + m and y0 - m <= py <= y1 + m):
                    raise ValueError(
                        f"walls.{i} ({wall.id}): end ({px:.6g}, {py:.6g}) lies more than {m:g} m "
                        f"outside the rooms' extent ({x0:g}, {y0:g})–({x1:g}, {y1:g})"
                    )
        for i, d in enumerate(self.doors):
            if not (x0 - m <= d.x <= x1 + m and y0 - m <= d.y <= y1 + m):
                raise ValueError(
                    f"doors.{i} ({d.id}): centre ({d.x:.6g}, {d.y:.6g}) lies more than {m:g} m "
                    f"outside the rooms' extent ({x0:g}, {y0:g})–({x1:g}, {y1:g})"
                )
        rects = [(r.id, rc) for r in self.rooms for rc in r.rects]
        for i, (ra, a) in enumerate(rects):
            for rb, b in rects[i + 1 :]:
                if ra == rb:
                    continue
                w = min(a[2], b[2]) - max(a[0], b[0])
                h = min(a[3], b[3]) - max(a[1], b[1])
                if w > 1e-6 and h > 1e-6:
                    raise ValueError(
                        f"rooms {ra!r} and {rb!r} overlap ({w:.2f} m × {h:.2f} m); rooms may "
                        "share walls but not floor"
                    )
        for i, d in enumerate(self.doors):
            for rid in d.rooms:
                if rid == OUTSIDE:
                    continue
                gap = _distance_to_boundary(self.room(rid), d.x, d.y)
                if gap > DOOR_WALL_TOLERANCE_M:
                    raise ValueError(
                        f"doors.{i} ({d.id}) at ({d.x}, {d.y}) is {gap:.2f} m from the wall of "
                        f"room {rid!r}; a door must sit on the wall between its two rooms"
                    )
        by_id = {o.id: o for o in self.objects}
        for o in self.objects:
            seen = [o.id]
            cur = o.on
            while cur is not None:
                if cur in seen:
                    cycle = " → ".join([*seen[seen.index(cur) :], cur])
                    raise ValueError(f"objects: supported_by cycle {cycle}")
                seen.append(cur)
                cur = by_id[cur].on if cur in by_id else None

    # -- lookup -------------------------------------------------------------------------
    def sealed_rooms(self) -> list[str]:
        """Rooms with no door path from the first room (the agent could never reach them).

        Checked when a house *file* is read; a house built in code (a test's single corridor,
        rooms for a perception test) may leave its rooms unconnected.
        """
        if len(self.rooms) <= 1:
            return []
        links: dict[str, set[str]] = {r.id: set() for r in self.rooms}
        for d in self.doors:
            if d.is_exterior or not d.is_open:  # closed doors block the way
                continue
            links[d.rooms[0]].add(d.rooms[1])
            links[d.rooms[1]].add(d.rooms[0])
        start = self.rooms[0].id
        reached, todo = {start}, [start]
        while todo:
            for nxt in links[todo.pop()] - reached:
                reached.add(nxt)
                todo.append(nxt)
        return [r.id for r in self.rooms if r.id not in reached]

    def room(self, room_id: str) -> Room:
        """The room with this id."""
        for r in self.rooms:
            if r.id == room_id:
                return r
        raise KeyError(room_id)

    def object(self, object_id: str) -> HouseObject:
        """The object with this id."""
        for o in self.objects:
            if o.id == object_id:
                return o
        raise KeyError(object_id)

    def room_at(self, x: float, y: float) -> Room | None:
        """The room containing a point, if any."""
        for r in self.rooms:
            if r.contains(x, y):
                return r
        return None

    def area_type_at(self, x: float, y: float) -> str | None:
        """The functional room type at a point (an open-plan room's area type)."""
        r = self.room_at(x, y)
        if r is None:
            return None
        a = r.area_at(x, y)
        return a.type if a is not None else r.type

    def object_room_type(self, obj: HouseObject) -> str:
        """The functional room type an object stands in (its area's type)."""
        t = self.area_type_at(obj.x, obj.y)
        return t if t is not None else self.room(obj.room).type

    @property
    def bounds(self) -> Rect:
        """Bounding box of all rooms."""
        bs = [r.bounds for r in self.rooms]
        return (
            min(b[0] for b in bs),
            min(b[1] for b in bs),
            max(b[2] for b in bs),
            max(b[3] for b in bs),
        )

    @property
    def floor_area_m2(self) -> float:
        """Total floor area of all rooms."""
        return sum(r.area_m2 for r in self.rooms)

    def objects_of(self, category: str) -> list[HouseObject]:
        """All objects of a category (canonicalised)."""
        c = load_vocabulary().canonical_category(category)
        return [o for o in self.objects if o.category == c]


# -- files --------------------------------------------------------------------------------


BOOLEAN_FIELDS = frozenset({"wall_mounted", "hidden"})
"""The only house-file fields whose values are booleans; anywhere else a boolean is a mistake
(pydantic would read ``x: true`` as 1.0)."""


def _reject_boolean_keys(data: Any, source: str, where: str) -> None:
    """YAML 1.1 reads unquoted ``on``/``yes``/``no`` keys and values as booleans: keys never
    are, and values only in :data:`BOOLEAN_FIELDS`; say so clearly."""
    if isinstance(data, dict):
        for k, v in data.items():
            if isinstance(k, bool):
                raise HouseFileError(
                    f"a key was read as the boolean {k} (YAML treats on/off/yes/no as booleans);"
                    " quote it, or write supported_by instead of on",
                    path=source,
                    field=where or "<root>",
                )
            here = f"{where}.{k}" if where else str(k)
            if isinstance(v, bool) and k not in BOOLEAN_FIELDS:
                raise HouseFileError(
                    f"expected a number or a name, got the boolean {str(v).lower()} (YAML reads "
                    "unquoted true/false/yes/no/on/off as booleans)",
                    path=source,
                    field=here,
                )
            _reject_boolean_keys(v, source, here)
    elif isinstance(data, list):
        for i, v in enumerate(data):
            here = f"{where}.{i}" if where else str(i)
            if isinstance(v, bool):
                raise HouseFileError(
                    f"expected a number, got the boolean {str(v).lower()}", path=source, field=here
                )
            _reject_boolean_keys(v, source, here)


def house_from_dict(data: Any, source: str = "<dict>") -> House:
    """Validate a house structure; errors name ``source`` and the field."""
    if not isinstance(data, dict):
        raise HouseFileError(f"expected a mapping, got {type(data).__name__}", path=source)
    _reject_boolean_keys(data, source, "")
    try:
        house = House.model_validate(data)
    except ValidationError as exc:
        raise HouseFileError(
            format_pydantic_error(exc), path=source, field=first_error_field(exc)
        ) from exc
    sealed = house.sealed_rooms()
    if sealed:
        raise HouseFileError(
            f"room(s) {', '.join(map(repr, sealed))} have no door path from "
            f"{house.rooms[0].id!r}: the agent could never reach them (add a door)",
            path=source,
            field="doors",
        )
    from .visibility import unseeable_objects  # the raster imports this module

    unseen = unseeable_objects(house)
    if unseen:
        oid, why = unseen[0]
        idx = next(i for i, o in enumerate(house.objects) if o.id == oid)
        more = f" (and {len(unseen) - 1} more)" if len(unseen) > 1 else ""
        raise HouseFileError(
            f"{why}: no camera could ever see it{more}", path=source, field=f"objects.{idx}"
        )
    return house


def load_house(path: str | Path) -> House:
    """Read a house file (``.yaml``/``.yml`` or ``.json``; bounded: ``core/loading.py``)."""
    p = Path(path)
    data = load_structured(p, HouseFileError)
    return house_from_dict(data, source=str(p))


_OPTIONAL_DEFAULTS: dict[str, dict[str, Any]] = {
    "doors": {"state": "open"},
    "objects": {
        "parts": None,
        "colours": None,
        "materials": None,
        "open_top": None,
        "slab": None,
        "hidden": False,
    },
}
"""Fields added after format 1 was first written, left out of a saved file at their default
so that a house without them saves exactly as before."""


def house_to_dict(house: House) -> dict[str, Any]:
    """The house as plain data (tuples become lists)."""
    data = house.model_dump(mode="json")
    for group, defaults in _OPTIONAL_DEFAULTS.items():
        for item in data.get(group, []):
            for k, v in defaults.items():
                if k in item and item[k] == v:
                    del item[k]
    return data


def save_house(house: House, path: str | Path) -> Path:
    """Write a house file; the format follows the extension (``.yaml``/``.yml``/``.json``)."""
    p = Path(path)
    data = house_to_dict(house)
    if p.suffix.lower() == ".json":
        text = json.dumps(data, indent=1)
    elif p.suffix.lower() in (".yaml", ".yml"):
        text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
    else:
        raise HouseFileError("unknown extension; use .yaml, .yml or .json", path=str(p))
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(text, encoding="utf-8")
    return p
