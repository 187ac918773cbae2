"""NavEnv adapters for external simulators and robots (Habitat, ...); optional imports.

:class:`~sapnav_bt.envs.habitat.HabitatEnv` wraps habitat-lab's ObjectNav task; habitat-lab
and habitat-sim are imported only when it builds its own ``habitat.Env`` (see
``docs/datasets.md``).  Names are exported lazily so ``import sapnav_bt.envs`` stays cheap.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .habitat import (
        HABITAT_ACTIONS,
        HabitatConfig,
        HabitatEnv,
        ObservationConverter,
        pose_from_agent_state,
        pose_from_gps_compass,
    )

_LAZY = {
    "HABITAT_ACTIONS": ".habitat",
    "HabitatConfig": ".habitat",
    "HabitatEnv": ".habitat",
    "ObservationConverter": ".habitat",
    "pose_from_agent_state": ".habitat",
    "pose_from_gps_compass": ".habitat",
}

__all__ = [
    "HABITAT_ACTIONS",
    "HabitatConfig",
    "HabitatEnv",
    "ObservationConverter",
    "pose_from_agent_state",
    "pose_from_gps_compass",
]


def __getattr__(name: str) -> Any:
    """Import an exported name on first use."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(module, __name__), name)


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])
