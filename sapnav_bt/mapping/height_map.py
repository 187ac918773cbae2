"""HeightMap: the 2.5-D map of the highest point observed in each cell.

AVV's viewpoint selection ray-casts on it to predict which footprint cells of a candidate a
viewpoint would see.  It reuses the step's :class:`ProjectedPoints` (the obstacle map's
projection), so each depth image is back-projected once.  Floor returns count (height ≈ 0),
so seen floor has a *known* height of 0; cells never observed keep height 0 with
``height_known`` False, which keeps the layer free of NaN and −inf.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from ..core.errors import InputError
from .grid_maps import MapStack
from .projection import ProjectedPoints

HEIGHT = "height"
HEIGHT_KNOWN = "height_known"


class HeightMap:
    """Layers ``height`` (float32, metres) and ``height_known`` (bool) on a :class:`MapStack`.

    ``max_height``: points above it are ignored — ceilings (and the tops of walls that meet
    them) would otherwise cap every cell at ceiling height and make the map useless for
    visibility; objects taller than it are recorded as ``max_height``-tall, which still
    blocks any ray from a camera below it.  ``min_depth``: returns at or below it are clipped
    (their true position is nearer along the ray), so their height is not trusted.
    """

    def __init__(self, maps: MapStack, max_height: float = 2.3, min_depth: float = 0.0) -> None:
        if max_height <= 0.0:
            raise InputError(f"must be > 0, got {max_height}", field="max_height")
        self.maps = maps
        self.max_height = float(max_height)
        self.min_depth = float(min_depth)
        maps.add_layer(HEIGHT, np.float32, 0.0)
        maps.add_layer(HEIGHT_KNOWN, np.bool_, False)

    @property
    def height(self) -> npt.NDArray[np.float32]:
        """Highest observed point per cell (0 where unknown)."""
        return self.maps[HEIGHT]

    @property
    def known(self) -> npt.NDArray[np.bool_]:
        """Cells with at least one observed point."""
        return self.maps[HEIGHT_KNOWN]

    def update(self, points: ProjectedPoints, window: tuple[slice, slice]) -> int:
        """Fold one step's points into the map; return how many points were used.

        ``window`` (rows, cols) must hold every used point — pass the obstacle map's
        :attr:`UpdateInfo.window`, which the grid was grown to cover; points outside it
        are dropped.
        """
        sel = points.hit & (points.z <= self.max_height)
        if self.min_depth > 0.0:
            sel &= points.depth > self.min_depth + 1e-3
        if not sel.any():
            return 0
        rows, cols = window
        spec = self.maps.spec
        rr, cc = spec.world_to_cell(points.x[sel], points.y[sel])
        rr -= rows.start
        cc -= cols.start
        h = rows.stop - rows.start
        w = cols.stop - cols.start
        inside = (rr >= 0) & (rr < h) & (cc >= 0) & (cc < w)
        z = np.maximum(points.z[sel], np.float32(0.0))
        if not inside.all():
            rr, cc, z = rr[inside], cc[inside], z[inside]
        flat = rr * w + cc
        win_h = self.maps[HEIGHT][rows, cols]
        win_k = self.maps[HEIGHT_KNOWN][rows, cols]
        acc = np.full(h * w, -1.0, dtype=np.float32)
        np.maximum.at(acc, flat, z)
        acc2 = acc.reshape(h, w)
        hit = acc2 >= 0.0
        np.maximum(win_h, acc2, out=win_h, where=hit)
        win_k |= hit
        return len(flat)
