"""Loaders of external benchmark episode files (LangMap, HM3D-OVON) into :class:`Episode`.

Positions and rotations convert from Habitat's y-up frame to this project's z-up frame in
:mod:`.common` and nowhere else; see ``docs/datasets.md`` for the file layouts.
"""

from __future__ import annotations

from .common import (
    habitat_quat_to_yaw,
    habitat_to_world,
    world_to_habitat,
    yaw_to_habitat_quat,
)
from .langmap import Sequence, load_langmap, load_langmap_sequences
from .ovon import load_ovon

__all__ = [
    "Sequence",
    "habitat_quat_to_yaw",
    "habitat_to_world",
    "load_langmap",
    "load_langmap_sequences",
    "load_ovon",
    "world_to_habitat",
    "yaw_to_habitat_quat",
]
