"""The configuration of the seeded house generator: :class:`GeneratorConfig`."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

__all__ = ["GeneratorConfig"]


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
    furnishing: Literal["classic", "dense"] = "dense"
    """Which per-room item lists furnish the rooms: ``dense`` (the default) furnishes them as
    densely as real homes (a median of about 20 objects per room, most of them small things
    standing on furniture: books, mugs, pillows, photo frames, towels, ...), from the furniture
    table's ``dense_rooms``; ``classic`` uses its ``rooms`` and reproduces the houses of the
    generator before the dense world (median 8 objects per room) byte for byte, for comparing
    results with older records."""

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
