"""GridSpec: the one place where world coordinates and grid cells are converted.

A grid has square cells of ``resolution`` metres.  Cell ``(row, col)`` covers world
``x ∈ [origin_x + col·res, origin_x + (col+1)·res)`` and
``y ∈ [origin_y + row·res, origin_y + (row+1)·res)``: rows follow +y, columns follow +x.
Maps grow by producing a larger ``GridSpec`` with :meth:`GridSpec.grown_to_include` and
copying the old array in at :meth:`GridSpec.offset_in`.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, ConfigDict, Field

from .errors import InputError

IntArray = npt.NDArray[np.int64]
F64Array = npt.NDArray[np.float64]


class GridSpec(BaseModel):
    """Geometry of a 2D grid over the floor plane."""

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

    resolution: float = Field(0.05, gt=0.0, le=10.0)
    origin_x: float = 0.0
    origin_y: float = 0.0
    rows: int = Field(ge=1)
    cols: int = Field(ge=1)

    @classmethod
    def covering(
        cls, x_min: float, y_min: float, x_max: float, y_max: float, resolution: float = 0.05
    ) -> GridSpec:
        """The smallest grid of ``resolution`` aligned to multiples of it covering the box."""
        if not (x_max > x_min and y_max > y_min):
            raise InputError(f"empty box ({x_min}, {y_min}, {x_max}, {y_max})", field="box")
        ox = math.floor(x_min / resolution) * resolution
        oy = math.floor(y_min / resolution) * resolution
        cols = max(1, math.ceil((x_max - ox) / resolution - 1e-9))
        rows = max(1, math.ceil((y_max - oy) / resolution - 1e-9))
        return cls(resolution=resolution, origin_x=ox, origin_y=oy, rows=rows, cols=cols)

    @property
    def shape(self) -> tuple[int, int]:
        """``(rows, cols)``, the numpy shape of a map on this grid."""
        return (self.rows, self.cols)

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """``(x_min, y_min, x_max, y_max)`` in metres."""
        return (
            self.origin_x,
            self.origin_y,
            self.origin_x + self.cols * self.resolution,
            self.origin_y + self.rows * self.resolution,
        )

    def world_to_cell(self, x: npt.ArrayLike, y: npt.ArrayLike) -> tuple[IntArray, IntArray]:
        """Cells ``(rows, cols)`` containing world points (not clipped to the grid)."""
        xa = np.asarray(x, dtype=np.float64)
        ya = np.asarray(y, dtype=np.float64)
        cols = np.floor((xa - self.origin_x) / self.resolution).astype(np.int64)
        rows = np.floor((ya - self.origin_y) / self.resolution).astype(np.int64)
        return rows, cols

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """The cell ``(row, col)`` holding one world point."""
        return (
            math.floor((y - self.origin_y) / self.resolution),
            math.floor((x - self.origin_x) / self.resolution),
        )

    def cell_to_world(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> tuple[F64Array, F64Array]:
        """World coordinates ``(x, y)`` of cell centres."""
        r = np.asarray(rows, dtype=np.float64)
        c = np.asarray(cols, dtype=np.float64)
        return (
            self.origin_x + (c + 0.5) * self.resolution,
            self.origin_y + (r + 0.5) * self.resolution,
        )

    def contains(self, rows: npt.ArrayLike, cols: npt.ArrayLike) -> npt.NDArray[np.bool_]:
        """Which cells lie inside the grid."""
        r = np.asarray(rows)
        c = np.asarray(cols)
        return (r >= 0) & (r < self.rows) & (c >= 0) & (c < self.cols)

    def contains_world(self, x: float, y: float) -> bool:
        """Whether a world point lies on the grid."""
        r, c = self.cell_of(x, y)
        return 0 <= r < self.rows and 0 <= c < self.cols

    def grown_to_include(
        self, x_min: float, y_min: float, x_max: float, y_max: float, margin: float = 0.0
    ) -> GridSpec:
        """A grid on the same lattice that also covers the given box (plus ``margin``).

        Returns ``self`` when nothing needs to grow, so callers can test identity.
        """
        res = self.resolution
        ex0, ey0, ex1, ey1 = self.extent
        if x_min >= ex0 and y_min >= ey0 and x_max <= ex1 and y_max <= ey1:
            return self
        nx0 = min(ex0, x_min - margin)
        ny0 = min(ey0, y_min - margin)
        nx1 = max(ex1, x_max + margin)
        ny1 = max(ey1, y_max + margin)
        add_left = math.ceil((ex0 - nx0) / res - 1e-9)
        add_down = math.ceil((ey0 - ny0) / res - 1e-9)
        add_right = math.ceil((nx1 - ex1) / res - 1e-9)
        add_up = math.ceil((ny1 - ey1) / res - 1e-9)
        return GridSpec(
            resolution=res,
            origin_x=self.origin_x - add_left * res,
            origin_y=self.origin_y - add_down * res,
            rows=self.rows + add_down + add_up,
            cols=self.cols + add_left + add_right,
        )

    def offset_in(self, bigger: GridSpec) -> tuple[int, int]:
        """Where cell (0, 0) of this grid sits in ``bigger`` (same lattice), as ``(row, col)``."""
        if not math.isclose(bigger.resolution, self.resolution):
            raise InputError("grids have different resolutions", field="resolution")
        dr = round((self.origin_y - bigger.origin_y) / self.resolution)
        dc = round((self.origin_x - bigger.origin_x) / self.resolution)
        return dr, dc
