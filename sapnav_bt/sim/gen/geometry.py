"""Units and rectangle helpers shared by the layout, furnishing and assembly steps.

The floor plan is computed in integer decimetres (:data:`IRect`), so boundaries are exact
multiples of the raster resolution; furniture is placed in metres (:data:`FRect`).
"""

from __future__ import annotations

DM = 0.1  # layout unit: one decimetre
IRect = tuple[int, int, int, int]
"""A rectangle in decimetres ``(x0, y0, x1, y1)``."""
FRect = tuple[float, float, float, float]
"""A rectangle in metres ``(x0, y0, x1, y1)``."""


def split_rect(r: IRect, cut: int, along_x: bool) -> tuple[IRect, IRect]:
    """Cut ``r`` in two at ``x = cut`` (``along_x``) or at ``y = cut``."""
    x0, y0, x1, y1 = r
    if along_x:  # cut at x = cut
        return (x0, y0, cut, y1), (cut, y0, x1, y1)
    return (x0, y0, x1, cut), (x0, cut, x1, y1)


def rect_area(r: IRect) -> int:
    """Area in square decimetres."""
    return (r[2] - r[0]) * (r[3] - r[1])


def short(r: IRect) -> int:
    """Length of the shorter side."""
    return min(r[2] - r[0], r[3] - r[1])


def dm_to_m(v: int) -> float:
    """Decimetres to metres, rounded to the millimetre."""
    return round(v * DM, 3)


def frect(r: IRect) -> FRect:
    """A decimetre rectangle in metres."""
    return (dm_to_m(r[0]), dm_to_m(r[1]), dm_to_m(r[2]), dm_to_m(r[3]))


def overlap(a: FRect, b: FRect, gap: float = 0.0) -> bool:
    """Whether ``a`` and ``b`` overlap, or come closer than ``gap``."""
    return a[0] < b[2] + gap and b[0] < a[2] + gap and a[1] < b[3] + gap and b[1] < a[3] + gap


def inside(a: FRect, box: FRect) -> bool:
    """Whether ``a`` lies within ``box`` (to 1e-9)."""
    return (
        box[0] - 1e-9 <= a[0]
        and a[2] <= box[2] + 1e-9
        and box[1] - 1e-9 <= a[1]
        and a[3] <= box[3] + 1e-9
    )
