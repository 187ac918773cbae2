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

This module is the public façade: it re-exports the names below from the
:mod:`sapnav_bt.sim.gen` subpackage, where the code lives, split by concern:

* ``gen/config.py`` -- :class:`GeneratorConfig`;
* ``gen/catalogue.py`` -- the furniture table (:func:`load_furniture_table` and its models);
* ``gen/geometry.py`` -- layout units and rectangle helpers;
* ``gen/layout.py`` -- the floor plan: rooms, room types, boundaries, door topology;
* ``gen/occupancy.py`` -- objects being placed and a room's connectivity check;
* ``gen/furnish.py`` -- placing furniture and small objects in a room;
* ``gen/assemble.py`` -- putting a ``House`` together (:func:`generate_house`).
"""

from __future__ import annotations

from .gen.assemble import generate_house
from .gen.catalogue import CategorySpec, FurnitureTable, ItemSpec, RoomSpec, load_furniture_table
from .gen.config import GeneratorConfig

__all__ = [
    "CategorySpec",
    "FurnitureTable",
    "GeneratorConfig",
    "ItemSpec",
    "RoomSpec",
    "generate_house",
    "load_furniture_table",
]
