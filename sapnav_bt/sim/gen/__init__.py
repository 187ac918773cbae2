"""Internals of the seeded house generator, split by concern.

The public entry point is :mod:`sapnav_bt.sim.generator` (``generate_house``,
``GeneratorConfig``, ``load_furniture_table`` and the furniture-table models), which
re-exports from here; import from there, not from these modules.

* :mod:`.config` -- ``GeneratorConfig``, every knob of the generator.
* :mod:`.catalogue` -- the furniture table: categories, attributes, per-room-type items.
* :mod:`.geometry` -- layout units and the integer / float rectangle helpers.
* :mod:`.layout` -- the floor plan: BSP split, room types, boundaries, door topology.
* :mod:`.occupancy` -- objects being placed and a room's navigation-connectivity check.
* :mod:`.furnish` -- drawing and placing furniture and small objects in one room.
* :mod:`.assemble` -- walls, doors, colours and objects into a ``House``; ``generate_house``.
"""
