"""The furniture catalogue: object categories, their attributes and per-room-type items.

The packaged table lives in ``sapnav_bt/sim/data/furniture.yaml``; :func:`load_furniture_table`
reads it (or another file), validates every name against the vocabulary and raises
``SapNavError`` naming the file and the bad entry.
"""

from __future__ import annotations

import re
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Literal

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ...core.errors import SapNavError, UnknownCategoryError, format_pydantic_error
from ...core.vocabulary import load_vocabulary
from ..house import RGB

__all__ = ["CategorySpec", "FurnitureTable", "ItemSpec", "RoomSpec", "load_furniture_table"]

_PLACE_RE = re.compile(r"^(against_wall|along_wall|corner|centre|wall_mounted|(on|beside):[^:]+)$")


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
    """Colour palettes and items of one room type.

    In ``dense_rooms`` the palettes may be left out: the room type's ``rooms`` palettes apply.
    """

    floor: tuple[RGB, ...] = ()
    walls: tuple[RGB, ...] = ()
    items: tuple[ItemSpec, ...] = ()


class FurnitureTable(_Frozen):
    """The whole furniture table: categories and per-room-type items.

    ``rooms`` furnishes the ``classic`` world, ``dense_rooms`` the ``dense`` one
    (:attr:`GeneratorConfig.furnishing`); a table without ``dense_rooms`` furnishes both
    alike.
    """

    categories: dict[str, CategorySpec]
    rooms: dict[str, RoomSpec]
    dense_rooms: dict[str, RoomSpec] = Field(default_factory=dict)

    def room_table(self, furnishing: str) -> dict[str, RoomSpec]:
        """The per-room-type specs of ``furnishing`` (``classic`` or ``dense``), palettes
        filled in from ``rooms`` where a dense room leaves them out."""
        if furnishing == "classic" or not self.dense_rooms:
            return self.rooms
        out: dict[str, RoomSpec] = {}
        for rtype, spec in self.dense_rooms.items():
            base = self.rooms.get(rtype)
            out[rtype] = RoomSpec(
                floor=spec.floor or (base.floor if base else ((180, 170, 150),)),
                walls=spec.walls or (base.walls if base else ((220, 215, 205),)),
                items=spec.items,
            )
        return out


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
    sections = [("rooms", r, s) for r, s in table.rooms.items()]
    sections += [("dense_rooms", r, s) for r, s in table.dense_rooms.items()]
    for section, rtype, rspec in sections:
        try:
            canon = voc.canonical_room_type(rtype)
        except UnknownCategoryError as exc:
            raise SapNavError(f"{source}: {section}.{rtype}: {exc}") from exc
        if canon != rtype:
            raise SapNavError(f"{source}: {section}.{rtype}: use the canonical name {canon!r}")
        if section == "rooms" and (not rspec.floor or not rspec.walls):
            raise SapNavError(f"{source}: rooms.{rtype}: needs 'floor' and 'walls' palettes")
        for i, item in enumerate(rspec.items):
            where = f"{section}.{rtype}.items[{i}] ({item.category})"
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
