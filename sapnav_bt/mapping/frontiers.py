"""Frontiers: where explored, navigable space meets the unknown.

A frontier cell is explored and navigable and has an unknown cell (neither explored nor an
obstacle) among its 8 neighbours.  Frontier cells are grouped into 8-connected components;
groups smaller than ``min_cells`` are dropped (noise, slivers).  Each frontier gets one
waypoint — the cell near its arc-length middle, VLFM's choice — so the explorer has one goal
per opening.  Work is confined to the bounding box of the explored area, never the whole grid.

Ids are kept stable across calls where possible: a new frontier takes the id of the previous
call's frontier it overlaps most (within a few cells, since frontiers recede as the agent
explores), which lets the explorer keep its choice between steps (hysteresis).
"""

from __future__ import annotations

import logging
import weakref
from dataclasses import dataclass

import cv2
import numpy as np
import numpy.typing as npt

from .grid_maps import MapStack
from .obstacle_map import EXPLORED, NAVIGABLE, OBSTACLE

log = logging.getLogger(__name__)

IntArray = npt.NDArray[np.int64]


@dataclass(frozen=True, eq=False)
class Frontier:
    """One frontier: ``cells`` (rows, cols) on the grid at the time of the call, ``waypoint``
    (x, y) in metres (a navigable cell centre near the arc-length middle), ``size`` in cells,
    ``length_m`` its approximate length (the chord between its two extreme cells, so
    bent frontiers read shorter than they are)."""

    id: int
    cells: tuple[IntArray, IntArray]
    waypoint: tuple[float, float]
    size: int
    length_m: float


class FrontierTracker:
    """Extracts frontiers and keeps their ids stable from one call to the next.

    ``match_radius_cells``: how far (cells) a frontier may move between two calls and keep its
    id.  State is the previous frontiers in world-anchored cell indices, so it survives the
    grid growing.
    """

    def __init__(self, match_radius_cells: int = 6, first_id: int = 0) -> None:
        self.match_radius_cells = int(match_radius_cells)
        self.first_id = int(first_id)
        """Ids start here (a second tracker over another layer keeps its ids apart)."""
        self._next_id = self.first_id
        self._forget()

    def reset(self) -> None:
        """Forget previous frontiers and restart ids (new episode)."""
        self._forget()
        self._next_id = self.first_id

    def _forget(self) -> None:
        empty = np.zeros(0, dtype=np.int64)
        self._prev_ids, self._prev_r, self._prev_c = empty, empty, empty

    def extract(
        self, maps: MapStack, min_cells: int, navigable: npt.NDArray[np.bool_] | None = None
    ) -> list[Frontier]:
        """The frontiers of ``maps`` now (see the module docstring); ``navigable`` replaces
        the ``navigable`` layer (same shape), e.g. the one without the safety margin."""
        explored = maps[EXPLORED]
        spec = maps.spec
        rows_any = np.flatnonzero(explored.any(axis=1))
        if len(rows_any) == 0:
            self._forget()
            return []
        cols_any = np.flatnonzero(explored[rows_any[0] : rows_any[-1] + 1].any(axis=0))
        r0 = max(int(rows_any[0]) - 1, 0)
        r1 = min(int(rows_any[-1]) + 2, spec.rows)
        c0 = max(int(cols_any[0]) - 1, 0)
        c1 = min(int(cols_any[-1]) + 2, spec.cols)
        box = (slice(r0, r1), slice(c0, c1))
        e = explored[box]
        nav = (maps[NAVIGABLE] if navigable is None else navigable)[box]
        unknown = ~(e | maps[OBSTACLE][box])
        touches = cv2.dilate(unknown.view(np.uint8), np.ones((3, 3), np.uint8)).view(np.bool_)
        front = e & nav & touches
        idx = np.flatnonzero(front)
        if len(idx) == 0:
            self._forget()
            return []
        n_labels, labels = cv2.connectedComponents(
            front.view(np.uint8), connectivity=8, ltype=cv2.CV_32S
        )
        # sizes from the frontier cells only (per-label stats over the box cost more)
        lab = labels.ravel()[idx]
        counts_all = np.bincount(lab, minlength=n_labels)
        keep = counts_all >= max(int(min_cells), 1)
        keep[0] = False
        sel = keep[lab]
        if not sel.any():
            self._forget()
            return []
        idx, lab = idx[sel], lab[sel]
        order = np.argsort(lab, kind="stable")
        idx, lab = idx[order], lab[order]
        kept = np.flatnonzero(keep)
        counts = counts_all[kept]
        starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
        seg = np.repeat(np.arange(len(kept)), counts)
        w = c1 - c0
        all_r = (idx // w).astype(np.int64)
        all_c = (idx % w).astype(np.int64)
        mid, length = _midpoints(all_r, all_c, seg, starts, counts)
        wr, wc = all_r[mid], all_c[mid]
        res = spec.resolution
        g_r = round(spec.origin_y / res) + r0
        g_c = round(spec.origin_x / res) + c0
        ids = self._match(idx, seg, len(kept), (r1 - r0, w), g_r, g_c)
        bad = ~nav[wr, wc]
        for k in np.flatnonzero(bad):  # cannot happen with ObstacleMap's layers; kept safe
            wr[k], wc[k] = _nearest_true(nav, int(wr[k]), int(wc[k]))
        wx, wy = spec.cell_to_world(wr + r0, wc + c0)
        out: list[Frontier] = []
        for j in range(len(kept)):
            a, b = int(starts[j]), int(starts[j] + counts[j])
            rr, cc = all_r[a:b], all_c[a:b]
            out.append(
                Frontier(
                    id=ids[j],
                    cells=(rr + r0, cc + c0),
                    waypoint=(float(wx[j]), float(wy[j])),
                    size=b - a,
                    length_m=float(length[j] * res),
                )
            )
        self._prev_ids = np.asarray(ids, dtype=np.int64)[seg]
        self._prev_r = all_r + g_r
        self._prev_c = all_c + g_c
        return out

    def _match(
        self, idx: IntArray, seg: IntArray, n_new: int, shape: tuple[int, int], g_r: int, g_c: int
    ) -> list[int]:
        """Ids for the new groups: the previous frontier each overlaps most, else new.

        ``idx`` / ``seg``: flat box index and group of every new frontier cell; ``g_r, g_c``:
        the world-anchored cell index of the box's corner.  Overlap is counted after
        dilating the new groups by ``match_radius_cells`` (frontiers recede as the agent
        looks further), and assigned greedily, largest overlap first, one-to-one.
        """
        ids = [-1] * n_new
        pid, pr, pc = self._prev_ids, self._prev_r - g_r, self._prev_c - g_c
        if len(pid):
            h, w = shape
            lab = np.zeros(h * w, dtype=np.uint16)
            lab[idx] = (seg + 1).astype(np.uint16)
            lab2: npt.NDArray[np.uint16] = lab.reshape(h, w)
            if self.match_radius_cells > 0:
                k = 2 * self.match_radius_cells + 1
                lab2 = np.asarray(cv2.dilate(lab2, np.ones((k, k), np.uint8)), dtype=np.uint16)
            ok = (pr >= 0) & (pr < h) & (pc >= 0) & (pc < w)
            new_lab = lab2[pr[ok], pc[ok]].astype(np.int64)
            hit = new_lab > 0
            if hit.any():
                code = pid[ok][hit] * (n_new + 1) + new_lab[hit]
                pairs, cnt = np.unique(code, return_counts=True)
                used_prev: set[int] = set()
                for j in np.argsort(-cnt, kind="stable"):
                    p_id, nl = divmod(int(pairs[j]), n_new + 1)
                    if p_id in used_prev or ids[nl - 1] >= 0:
                        continue
                    ids[nl - 1] = p_id
                    used_prev.add(p_id)
        for i in range(n_new):
            if ids[i] < 0:
                ids[i] = self._next_id
                self._next_id += 1
        return ids


def _seg_first_argmax(v: npt.NDArray[np.float64], seg: IntArray, starts: IntArray) -> IntArray:
    """Index (into ``v``) of the first maximum of each contiguous segment."""
    top = np.maximum.reduceat(v, starts)
    at = np.flatnonzero(v >= top[seg])
    _, first = np.unique(seg[at], return_index=True)
    return at[first]


def _midpoints(
    rr: IntArray, cc: IntArray, seg: IntArray, starts: IntArray, counts: IntArray
) -> tuple[IntArray, npt.NDArray[np.float64]]:
    """Per group of cells: a cell near its arc-length middle, and its length in cells.

    Vectorised over all groups at once (cells sorted by group, ``seg`` the group of each
    cell).  A group's ends are found by a double sweep (the cell farthest from the centroid,
    then the cell farthest from that one); the middle is the cell most nearly equidistant
    from both ends — exact for straight and symmetric curves, close for bent ones.  Length:
    the end-to-end chord plus one cell.
    """
    r = rr.astype(np.float64)
    c = cc.astype(np.float64)
    mr = (np.add.reduceat(r, starts) / counts)[seg]
    mc = (np.add.reduceat(c, starts) / counts)[seg]
    a = _seg_first_argmax((r - mr) ** 2 + (c - mc) ** 2, seg, starts)
    da = (r - r[a][seg]) ** 2 + (c - c[a][seg]) ** 2
    b = _seg_first_argmax(da, seg, starts)
    db = (r - r[b][seg]) ** 2 + (c - c[b][seg]) ** 2
    score = np.abs(np.sqrt(da) - np.sqrt(db)) + 1e-3 * (da + db)
    m = _seg_first_argmax(-score, seg, starts)
    length = np.sqrt(da[b]) + 1.0
    return m, length


def _nearest_true(mask: npt.NDArray[np.bool_], r: int, c: int) -> tuple[int, int]:
    """The True cell of ``mask`` nearest to ``(r, c)`` (itself when nothing is True)."""
    tr, tc = np.nonzero(mask)
    if len(tr) == 0:
        return r, c
    k = int(np.argmin((tr - r) ** 2 + (tc - c) ** 2))
    return int(tr[k]), int(tc[k])


_TRACKERS: weakref.WeakKeyDictionary[MapStack, FrontierTracker] = weakref.WeakKeyDictionary()


def extract_frontiers(
    maps: MapStack, min_cells: int, tracker: FrontierTracker | None = None
) -> list[Frontier]:
    """Frontiers of the maps' explored area (layers of :class:`ObstacleMap`).

    ``tracker`` keeps ids stable between calls; without one, a tracker tied to ``maps`` (and
    dropped with it) is used.
    """
    if tracker is None:
        tracker = _TRACKERS.get(maps)
        if tracker is None:
            tracker = FrontierTracker()
            _TRACKERS[maps] = tracker
    return tracker.extract(maps, min_cells)
