"""MapStack: the agent's map layers on one shared, growing grid.

Every agent-side map (obstacles, explored area, heights, values, confidences, ...) is a layer
of one ``MapStack`` so they always share the same ``GridSpec``. The grid starts small around
the first pose and grows, on the same lattice, when a view reaches past its edge; it grows
by a margin so growth (the only step whose cost follows the map's size) is rare.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any

import numpy as np
import numpy.typing as npt

from ..core.grid import GridSpec

log = logging.getLogger(__name__)


class MapStack:
    """Named 2-D layers (and 3-D layers with a trailing channel axis) on one growing grid."""

    def __init__(
        self,
        resolution: float = 0.05,
        centre: tuple[float, float] = (0.0, 0.0),
        initial_size_m: float = 12.0,
        grow_margin_m: float = 6.0,
    ) -> None:
        half = initial_size_m / 2.0
        self.spec = GridSpec.covering(
            centre[0] - half, centre[1] - half, centre[0] + half, centre[1] + half, resolution
        )
        self.grow_margin_m = grow_margin_m
        self._layers: dict[str, npt.NDArray[Any]] = {}
        self._fills: dict[str, Any] = {}
        self._listeners: list[Callable[[GridSpec, GridSpec], None]] = []
        self.version = 0

    # -- layers ------------------------------------------------------------------------
    def add_layer(
        self, name: str, dtype: npt.DTypeLike, fill: Any = 0, channels: int | None = None
    ) -> npt.NDArray[Any]:
        """Create a layer filled with ``fill`` (optionally with a channel axis)."""
        if name in self._layers:
            raise KeyError(f"layer {name!r} exists")
        shape = self.spec.shape if channels is None else (*self.spec.shape, channels)
        self._layers[name] = np.full(shape, fill, dtype=dtype)
        self._fills[name] = fill
        return self._layers[name]

    def fill_value(self, name: str) -> Any:
        """The value a layer's new cells get when the map grows."""
        return self._fills[name]

    @property
    def fills(self) -> dict[str, Any]:
        """Every layer's fill value (a copy)."""
        return dict(self._fills)

    def __getitem__(self, name: str) -> npt.NDArray[Any]:
        return self._layers[name]

    def __contains__(self, name: str) -> bool:
        return name in self._layers

    @property
    def layer_names(self) -> list[str]:
        """Names of all layers."""
        return list(self._layers)

    def on_grow(self, callback: Callable[[GridSpec, GridSpec], None]) -> None:
        """Call ``callback(old_spec, new_spec)`` after every growth (to shift cached cells)."""
        self._listeners.append(callback)

    # -- growth ------------------------------------------------------------------------
    def ensure_covers(self, x_min: float, y_min: float, x_max: float, y_max: float) -> bool:
        """Grow (with margin) so the box is on the grid; True when the grid grew."""
        new = self.spec.grown_to_include(x_min, y_min, x_max, y_max, margin=self.grow_margin_m)
        if new is self.spec:
            return False
        old = self.spec
        dr, dc = old.offset_in(new)
        for name, arr in self._layers.items():
            shape = (*new.shape, *arr.shape[2:])
            grown = np.full(shape, self._fills[name], dtype=arr.dtype)
            grown[dr : dr + old.rows, dc : dc + old.cols] = arr
            self._layers[name] = grown
        self.spec = new
        self.version += 1
        log.debug("map grew from %s to %s", old.shape, new.shape)
        for cb in self._listeners:
            cb(old, new)
        return True

    def window(self, x_min: float, y_min: float, x_max: float, y_max: float) -> tuple[slice, slice]:
        """Row/column slices of the cells covering a box (clipped to the grid)."""
        r0, c0 = self.spec.cell_of(x_min, y_min)
        r1, c1 = self.spec.cell_of(x_max, y_max)
        r0, c0 = max(r0, 0), max(c0, 0)
        r1, c1 = min(r1 + 1, self.spec.rows), min(c1 + 1, self.spec.cols)
        return slice(r0, max(r0, r1)), slice(c0, max(c0, c1))
