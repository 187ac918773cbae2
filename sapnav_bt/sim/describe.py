"""What a house holds, in words: for writing instructions that fit it, and for errors that
say what an unsatisfiable instruction missed (``sapnav sim show HOUSE --list``)."""

from __future__ import annotations

from collections import Counter, defaultdict

from .house import House, HouseObject


def describe_house(house: House) -> str:
    """Rooms (types, areas) and, per room, its objects with their attributes."""
    lines = [f"{house.name}: {len(house.rooms)} rooms, {len(house.objects)} objects"]
    by_room: dict[str, list[HouseObject]] = defaultdict(list)
    for o in house.objects:
        by_room[o.room].append(o)
    for room in house.rooms:
        types = " + ".join(dict.fromkeys(room.types))
        lines.append(f"  {room.id} ({types}, {room.area_m2:.1f} m²)")
        for o in sorted(by_room.get(room.id, []), key=lambda o: (o.category, o.id)):
            on = f", on {o.supported_by}" if o.supported_by else ""
            wall = ", on the wall" if o.wall_mounted else ""
            lines.append(
                f"    {o.category:<16} {o.colour} {o.material}, {o.size}, {o.shape}"
                f"{on}{wall}  [{o.id}]"
            )
    return "\n".join(lines)


def category_summary(house: House, limit: int = 40) -> str:
    """The categories a house holds, most frequent first (``bed ×3, chair ×6, ...``)."""
    counts = Counter(o.category for o in house.objects if o.category != "door")
    names = [f"{c} ×{n}" if n > 1 else c for c, n in sorted(counts.items())]
    text = ", ".join(names[:limit])
    return text + (f", … ({len(names) - limit} more)" if len(names) > limit else "")


def where_category_is(house: House, category: str) -> str:
    """Where a category's instances stand (``red bottle in the dining room; ...``)."""
    found = [o for o in house.objects if o.category == category]
    return "; ".join(
        f"{o.colour} {o.category} in the {house.object_room_type(o).replace('_', ' ')} ({o.room})"
        for o in found
    )
