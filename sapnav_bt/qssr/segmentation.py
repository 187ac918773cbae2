"""Online room segmentation (QSSR S1): explored free space → room instances ``R_k``.

Every :meth:`RoomSegmenter.update` maps each explored free cell to a room id, written to the
``room_id`` layer (int32, −1 = none) of the shared :class:`MapStack`.

Full segmentation (on the explored bounding box plus a margin only, so its cost follows the
explored area, never the map):

1. ``free = explored & ~obstacle``; the *core* is free space farther than ``clearance_m``
   (the agent radius) from every obstacle, which closes the small gaps a sparse obstacle map
   leaves in walls;
2. every confirmed door's cut segment (:meth:`Door.cut_segment`, ``door_cut_extension`` past
   the jambs) is drawn across the core, 2 cells thick;
3. 4-connected components of the cut core are the segments (4-connectivity so a cut holds);
4. each segment label grows back, geodesically inside ``free`` and never across a cut, over
   the clearance margin, so rooms cover their floor up to the walls;
5. segments smaller than ``min_room_area_m2`` merge into the neighbour they share most border
   with (an isolated one is dropped unless the agent stands in it);
6. segments larger than ``fallback_split_area_m2`` (a space where no door was found) are split
   by a distance-transform watershed into parts of at least ``fallback_min_part_m2``;
7. ids are matched to the previous rooms greedily by largest cell overlap: a segment
   overlapping no room gets a new id, ids are never reused, and a room split by a new door
   keeps its id on the part that overlaps it most (the larger part).

**Recompute policy.**  The full segmentation runs when the confirmed doors changed (ids, or
their geometry beyond 5 cm / 3° / 5 cm of width), every ``recompute_every`` steps (5), when
the grid grew, when the agent's cell is not covered by a room, and on the first update.  Any
other step is *incremental*: newly explored free cells that touch a room are given that room
by a bounded geodesic growth (``incremental_growth_cells`` iterations), the rest wait for the
next full pass.  Doors are only ever added, so a cut never needs to be undone between passes.

Events (:class:`SegmentationUpdate`): ``entered`` — the agent's room changed from A to B this
step and a confirmed door joining A and B lies within ``enter_radius_m`` of it (the first
such door of B becomes its ``entry_door``, and its normal pointing into B its
``inward_normal``); ``new_rooms``; ``grown_rooms`` (id → area for rooms whose area grew).

Agent-side code: no simulator imports, no ground truth.
"""

from __future__ import annotations

import logging
import math
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import cv2
import numpy as np
import numpy.typing as npt
from scipy import ndimage

from ..core.config import QSSRConfig
from ..core.grid import GridSpec
from ..mapping.grid_maps import MapStack
from .doors import Door

log = logging.getLogger(__name__)

ROOM_ID = "room_id"
EXPLORED = "explored"
OBSTACLE = "obstacle"

I32 = npt.NDArray[np.int32]
I64 = npt.NDArray[np.int64]
BoolArray = npt.NDArray[np.bool_]
Vec2 = tuple[float, float]

_SHIFT = 4
_SCALE = float(1 << _SHIFT)


@dataclass(frozen=True)
class Room:
    """One room instance.

    ``cells`` / ``area_m2`` its size; ``centroid`` the mean of its cell centres (world);
    ``bbox`` ``(x_min, y_min, x_max, y_max)`` in metres; ``entry_door`` the confirmed door
    through which the agent first entered it (``None`` for the start room or a room never
    entered through a door); ``inward_normal`` that door's normal pointing into the room;
    ``first_seen`` the step it appeared; ``version`` bumps when its cells change by more
    than the segmenter's ``version_change_frac``.
    """

    id: int
    cells: int
    area_m2: float
    centroid: Vec2
    bbox: tuple[float, float, float, float]
    entry_door: Door | None
    inward_normal: Vec2 | None
    first_seen: int
    version: int


@dataclass(frozen=True)
class SegmentationUpdate:
    """What one :meth:`RoomSegmenter.update` produced."""

    step: int
    entered: int | None
    current_room: int | None
    new_rooms: list[int] = field(default_factory=list)
    grown_rooms: dict[int, float] = field(default_factory=dict)
    removed_rooms: list[int] = field(default_factory=list)
    full_recompute: bool = False


def _disk(radius_cells: float) -> npt.NDArray[np.uint8]:
    r = max(0, math.floor(radius_cells + 1e-9))
    yy, xx = np.mgrid[-r : r + 1, -r : r + 1]
    return np.asarray(xx * xx + yy * yy <= radius_cells * radius_cells + 1e-9, dtype=np.uint8)


_CROSS = np.array([[0, 1, 0], [1, 1, 1], [0, 1, 0]], dtype=np.uint8)


def _grow(labels: I32, allowed: BoolArray, iterations: int) -> I32:
    """Grow positive labels into unlabelled ``allowed`` cells, 4-connected, ``iterations`` times.

    A grey dilation (max label) per iteration: where two labels meet the larger wins, which
    only happens at a cut or a watershed line.
    """
    lab = labels.astype(np.float32)
    empty = np.empty(lab.shape, dtype=bool)
    for _ in range(iterations):
        np.less_equal(lab, 0, out=empty)
        empty &= allowed
        if not empty.any():
            break
        dil = cv2.dilate(lab, _CROSS)
        np.copyto(lab, dil, where=empty)  # == lab[empty] = dil[empty], without the gathers
    return lab.astype(np.int32)


class RoomSegmenter:
    """Partitions the explored free space of a :class:`MapStack` into rooms, online.

    Reads the ``explored`` and ``obstacle`` layers, writes ``room_id`` (int32, −1 = none).
    Extra knobs (keywords): ``clearance_m`` (core erosion, the agent radius),
    ``recompute_every`` (k of the recompute policy), ``margin_m`` (around the explored box),
    ``fallback_min_part_m2`` (smallest part of a fallback split), ``enter_radius_m`` (door
    distance for an ``entered`` event), ``version_change_frac`` (a room's version bumps when
    this fraction of its cells changed), ``incremental_growth_cells``, ``cut_thickness``.
    """

    def __init__(
        self,
        maps: MapStack,
        config: QSSRConfig | None = None,
        *,
        clearance_m: float = 0.18,
        recompute_every: int = 5,
        margin_m: float = 0.5,
        fallback_min_part_m2: float = 8.0,
        enter_radius_m: float = 1.0,
        version_change_frac: float = 0.1,
        incremental_growth_cells: int = 4,
        cut_thickness: int = 2,
    ) -> None:
        self.maps = maps
        self.config = config if config is not None else QSSRConfig()
        res = maps.spec.resolution
        self.res = res
        self.clearance_m = clearance_m
        self._clear_cells = max(1, math.ceil(clearance_m / res - 1e-9))
        self._kernel = _disk(clearance_m / res)
        self.recompute_every = max(1, recompute_every)
        self._margin = max(2, math.ceil(margin_m / res))
        self.fallback_min_part_m2 = fallback_min_part_m2
        self.enter_radius_m = enter_radius_m
        self.version_change_frac = version_change_frac
        self.incremental_growth_cells = incremental_growth_cells
        self.cut_thickness = cut_thickness
        if ROOM_ID not in maps:
            maps.add_layer(ROOM_ID, np.int32, -1)
        self._rooms: dict[int, Room] = {}
        self._next_id = 0
        self._last_full: int | None = None
        self._door_sig: tuple[tuple[int, int, int, int, int], ...] = ()
        self._doors: list[Door] = []
        self._spec: GridSpec | None = None
        self._agent_room: int | None = None
        self._version_cells: dict[int, int] = {}  # cells at the room's last version bump
        self._changed: dict[int, int] = {}  # cells changed since the last version bump
        self._sums: dict[int, tuple[float, float]] = {}  # per room: sum of rows, cols

    # -- queries ---------------------------------------------------------------------------
    def reserve_ids(self, next_id: int) -> None:
        """Never hand out a room id below ``next_id`` (restored maps already use them)."""
        self._next_id = max(self._next_id, int(next_id))

    @property
    def room_layer(self) -> I32:
        """The ``room_id`` layer (−1 = no room)."""
        out: I32 = self.maps[ROOM_ID]
        return out

    def room_at(self, x: float, y: float) -> int | None:
        """Room id of the cell holding a world point, or ``None``."""
        spec = self.maps.spec
        r, c = spec.cell_of(x, y)
        if not (0 <= r < spec.rows and 0 <= c < spec.cols):
            return None
        v = int(self.room_layer[r, c])
        return v if v >= 0 else None

    def current_room(self, agent_xy: Vec2, search_m: float = 0.3) -> int | None:
        """The agent's room: its cell's room, else the most common room within ``search_m``."""
        rid = self.room_at(*agent_xy)
        if rid is not None:
            return rid
        rs, cs = self.maps.window(
            agent_xy[0] - search_m,
            agent_xy[1] - search_m,
            agent_xy[0] + search_m,
            agent_xy[1] + search_m,
        )
        win = self.room_layer[rs, cs]
        vals = win[win >= 0]
        if vals.size == 0:
            return None
        ids, cnt = np.unique(vals, return_counts=True)
        return int(ids[int(np.argmax(cnt))])

    def room(self, room_id: int) -> Room:
        """The room with this id (``KeyError`` if it does not exist, or no longer does)."""
        return self._rooms[room_id]

    def rooms(self) -> list[Room]:
        """All current rooms, by id."""
        return [self._rooms[k] for k in sorted(self._rooms)]

    def cells_of(self, room_id: int) -> tuple[I64, I64]:
        """``(rows, cols)`` of the room's cells on the current grid."""
        room = self._rooms[room_id]
        x0, y0, x1, y1 = room.bbox
        rs, cs = self.maps.window(x0, y0, x1 - 1e-6, y1 - 1e-6)
        rr, cc = np.nonzero(self.room_layer[rs, cs] == room_id)
        return (rr + rs.start).astype(np.int64), (cc + cs.start).astype(np.int64)

    def area_m2(self, room_id: int) -> float:
        """Floor area of a room in square metres."""
        return self._rooms[room_id].area_m2

    # -- update ----------------------------------------------------------------------------
    def update(self, doors: Sequence[Door], agent_xy: Vec2, step: int) -> SegmentationUpdate:
        """Bring the rooms up to date with the maps and the confirmed doors (see module doc)."""
        confirmed = sorted((d for d in doors if d.confirmed), key=lambda d: d.id)
        sig = tuple(
            (
                d.id,
                round(d.centre[0] / 0.05),
                round(d.centre[1] / 0.05),
                round(math.degrees(math.atan2(d.direction[1], d.direction[0]) % math.pi) / 3.0),
                round(d.width / 0.05),
            )
            for d in confirmed
        )
        doors_changed = sig != self._door_sig
        self._doors = confirmed
        grew = self._spec is not self.maps.spec
        window = self._window()
        prev_counts = {k: r.cells for k, r in self._rooms.items()}
        covered = self.room_at(*agent_xy) is not None
        full = (
            self._last_full is None
            or doors_changed
            or grew
            or not covered
            or step - self._last_full >= self.recompute_every
        )
        new_rooms: list[int] = []
        removed: list[int] = []
        if window is None:
            full = False
        elif full:
            new_rooms, removed = self._full(window, agent_xy, step)
            self._last_full = step
            self._door_sig = sig
            self._spec = self.maps.spec
        else:
            self._incremental(window)
        grown = {
            k: r.area_m2
            for k, r in self._rooms.items()
            if k in prev_counts and r.cells > prev_counts[k]
        }
        entered = self._entry(agent_xy)
        return SegmentationUpdate(
            step=step,
            entered=entered,
            current_room=self._agent_room,
            new_rooms=new_rooms,
            grown_rooms=grown,
            removed_rooms=removed,
            full_recompute=full,
        )

    def _window(self) -> tuple[slice, slice] | None:
        """The explored bounding box plus margin, as map slices (``None``: nothing explored)."""
        exp = self.maps[EXPLORED]
        rows = np.flatnonzero(exp.any(axis=1))
        if rows.size == 0:
            return None
        cols = np.flatnonzero(exp[rows[0] : rows[-1] + 1].any(axis=0))
        m = self._margin
        spec = self.maps.spec
        return (
            slice(max(int(rows[0]) - m, 0), min(int(rows[-1]) + 1 + m, spec.rows)),
            slice(max(int(cols[0]) - m, 0), min(int(cols[-1]) + 1 + m, spec.cols)),
        )

    def _free(self, window: tuple[slice, slice]) -> BoolArray:
        free: BoolArray = self.maps[EXPLORED][window] & ~self.maps[OBSTACLE][window]
        return free

    def _full(
        self, window: tuple[slice, slice], agent_xy: Vec2, step: int
    ) -> tuple[list[int], list[int]]:
        rs, cs = window
        spec = self.maps.spec
        free = self._free(window)
        obst = self.maps[OBSTACLE][window].view(np.uint8)
        near = cv2.dilate(obst, self._kernel).view(np.bool_)
        core = (free & ~near).view(np.uint8).copy()
        cut = np.zeros_like(core)
        ox = spec.origin_x + (cs.start + 0.5) * self.res
        oy = spec.origin_y + (rs.start + 0.5) * self.res
        for d in self._doors:
            (x0, y0), (x1, y1) = d.cut_segment(self.config.door_cut_extension)
            p0 = (round((x0 - ox) / self.res * _SCALE), round((y0 - oy) / self.res * _SCALE))
            p1 = (round((x1 - ox) / self.res * _SCALE), round((y1 - oy) / self.res * _SCALE))
            cv2.line(cut, p0, p1, 1, self.cut_thickness, cv2.LINE_8, _SHIFT)
        cutb = cut.view(np.bool_)
        core[cutb] = 0
        n, lab = cv2.connectedComponents(core, connectivity=4, ltype=cv2.CV_32S)
        labels = np.asarray(lab, dtype=np.int32)
        allowed = free & ~cutb
        labels = _grow(labels, allowed, self._clear_cells + 2)
        # the cut cells themselves join a neighbouring side
        labels = _grow(labels, free, 2)
        cell_area = self.res * self.res
        ar, ac = spec.cell_of(*agent_xy)
        agent_local = (ar - rs.start, ac - cs.start)
        labels = self._merge_small(labels, n, self.config.min_room_area_m2 / cell_area, agent_local)
        labels = self._fallback_split(labels, free, cutb)
        return self._assign_ids(labels, window, step)

    def _merge_small(
        self, labels: I32, n: int, min_cells: float, agent_local: tuple[int, int]
    ) -> I32:
        """Merge segments below ``min_cells`` into the neighbour sharing most border with them."""
        if n <= 1:
            return labels
        counts = np.bincount(labels.ravel(), minlength=n)
        small = np.flatnonzero((counts > 0) & (counts < min_cells))
        small = small[small > 0]
        if small.size == 0:
            return labels
        h, w = labels.shape
        a_r, a_c = agent_local
        agent_lab = int(labels[a_r, a_c]) if 0 <= a_r < h and 0 <= a_c < w else 0
        objs = ndimage.find_objects(labels)
        lut = np.arange(n, dtype=np.int32)
        # smallest first, so a chain of fragments collapses into the big neighbour
        for lbl in small[np.argsort(counts[small])]:
            sl = objs[lbl - 1]
            if sl is None:
                continue
            r0 = max(sl[0].start - 2, 0)
            r1 = min(sl[0].stop + 2, h)
            c0 = max(sl[1].start - 2, 0)
            c1 = min(sl[1].stop + 2, w)
            sub = lut[labels[r0:r1, c0:c1]]
            me = sub == lut[lbl]
            ring = cv2.dilate(me.view(np.uint8), np.ones((5, 5), np.uint8)).view(np.bool_) & ~me
            nb = sub[ring]
            nb = nb[(nb > 0) & (nb != lut[lbl])]
            if nb.size:
                vals, cnt = np.unique(nb, return_counts=True)
                target = int(vals[int(np.argmax(cnt))])
            elif lut[lbl] == agent_lab:
                continue
            else:
                target = 0
            lut[lut == lut[lbl]] = target
        out: I32 = lut[labels]
        return out

    def _fallback_split(self, labels: I32, free: BoolArray, cutb: BoolArray) -> I32:
        """Split segments larger than ``fallback_split_area_m2`` by a distance watershed."""
        cell_area = self.res * self.res
        limit = self.config.fallback_split_area_m2 / cell_area
        counts = np.bincount(labels.ravel())
        big = np.flatnonzero(counts > limit)
        big = big[big > 0]
        if big.size == 0:
            return labels
        next_label = int(labels.max()) + 1
        objs = ndimage.find_objects(labels)
        min_part = self.fallback_min_part_m2 / cell_area
        for lbl in big:
            sl = objs[lbl - 1]
            if sl is None:
                continue
            sub = labels[sl]
            mask = sub == lbl
            parts = self._watershed(mask, min_part)
            if parts is None:
                continue
            k = int(parts.max())
            if k <= 1:
                continue
            newlab = np.where(parts == 1, lbl, parts - 2 + next_label)
            next_label += k - 1
            sub[mask] = newlab[mask].astype(np.int32)
        return labels

    def _watershed(self, mask: BoolArray, min_part: float) -> I32 | None:
        """Watershed parts (1..k) of one mask, each at least ``min_part`` cells (or ``None``)."""
        pad = 2
        m = np.pad(mask, pad).view(np.uint8)
        dist = cv2.distanceTransform(m, cv2.DIST_L2, 5)
        # peaks: local maxima over ~1.5 m that stand at least 0.6 m from any boundary
        size = max(3, round(1.5 / self.res) | 1)
        peaks = (dist >= ndimage.maximum_filter(dist, size=size)) & (dist >= 0.6 / self.res)
        nm, markers, stats, _ = cv2.connectedComponentsWithStats(
            peaks.view(np.uint8), connectivity=8
        )
        # a peak counts only if no deeper point lies within its own clearance plus 0.5 m
        # (the middle of a passage is a local maximum, but not a room's centre)
        keep = np.zeros(nm, dtype=bool)
        for k in range(1, nm):
            x0, y0 = int(stats[k, cv2.CC_STAT_LEFT]), int(stats[k, cv2.CC_STAT_TOP])
            pw, ph = int(stats[k, cv2.CC_STAT_WIDTH]), int(stats[k, cv2.CC_STAT_HEIGHT])
            val = float(
                dist[y0 : y0 + ph, x0 : x0 + pw][markers[y0 : y0 + ph, x0 : x0 + pw] == k].max()
            )
            rad = math.ceil(val + 0.5 / self.res)
            win = dist[max(y0 - rad, 0) : y0 + ph + rad, max(x0 - rad, 0) : x0 + pw + rad]
            keep[k] = float(win.max()) <= val + 1e-3
        if int(keep.sum()) <= 1:
            return None
        relabel = np.zeros(nm, dtype=np.int32)
        relabel[keep] = np.arange(1, int(keep.sum()) + 1, dtype=np.int32)
        markers = relabel[markers]
        nm = int(keep.sum()) + 1
        img = np.zeros((*m.shape, 3), dtype=np.uint8)
        top = float(dist.max()) or 1.0
        img[..., 0] = np.clip(255.0 * (1.0 - dist / top), 0, 255).astype(np.uint8)
        img[..., 1] = img[..., 0]
        img[..., 2] = img[..., 0]
        mk = markers.astype(np.int32)
        bg = nm  # background marker keeps the flood inside the mask
        mk[m == 0] = bg
        cv2.watershed(img, mk)
        mk[m == 0] = 0
        # watershed lines (-1) join their largest neighbour
        mk[mk < 0] = 0
        parts = _grow(mk.astype(np.int32), m.view(np.bool_), 3)
        parts[parts == bg] = 0
        # merge parts below min_part into their best neighbour until all are large enough
        while True:
            cnt = np.bincount(parts.ravel(), minlength=nm)
            cnt[0] = 0
            present = np.flatnonzero(cnt > 0)
            if present.size <= 1:
                break
            smallest = int(present[int(np.argmin(cnt[present]))])
            if cnt[smallest] >= min_part:
                break
            me = parts == smallest
            ring = cv2.dilate(me.view(np.uint8), np.ones((3, 3), np.uint8)).view(np.bool_) & ~me
            nb = parts[ring]
            nb = nb[(nb > 0) & (nb != smallest)]
            if nb.size == 0:
                break
            vals, c = np.unique(nb, return_counts=True)
            parts[me] = int(vals[int(np.argmax(c))])
        present = np.flatnonzero(np.bincount(parts.ravel()) > 0)
        present = present[present > 0]
        if present.size <= 1:
            return None
        lut = np.zeros(int(parts.max()) + 1, dtype=np.int32)
        # part 1 = the largest, so it keeps the original label
        cnt = np.bincount(parts.ravel())
        order = present[np.argsort(-cnt[present])]
        lut[order] = np.arange(1, order.size + 1, dtype=np.int32)
        out: I32 = lut[parts][pad:-pad, pad:-pad]
        return out

    def _assign_ids(
        self, labels: I32, window: tuple[slice, slice], step: int
    ) -> tuple[list[int], list[int]]:
        """Match segments to previous rooms by overlap, write ``room_id``, refresh the rooms."""
        layer = self.room_layer
        old = layer[window]
        n = int(labels.max()) + 1
        seg_ids = np.flatnonzero(np.bincount(labels.ravel(), minlength=n) > 0)
        seg_ids = seg_ids[seg_ids > 0]
        both = (labels > 0) & (old >= 0)
        mapping: dict[int, int] = {}
        if both.any():
            key = labels[both].astype(np.int64) * (self._next_id + 1) + old[both]
            keys, cnt = np.unique(key, return_counts=True)
            segs = keys // (self._next_id + 1)
            olds = keys % (self._next_id + 1)
            used_old: set[int] = set()
            for i in np.argsort(-cnt, kind="stable"):
                s, o = int(segs[i]), int(olds[i])
                if s in mapping or o in used_old:
                    continue
                mapping[s] = o
                used_old.add(o)
        new_rooms: list[int] = []
        for s in seg_ids.tolist():
            if s not in mapping:
                mapping[s] = self._next_id
                new_rooms.append(self._next_id)
                self._next_id += 1
        lut = np.full(n, -1, dtype=np.int32)
        for s, rid in mapping.items():
            lut[s] = rid
        new = lut[labels]
        # rooms outside the window keep their cells (there are none: the window covers all
        # explored cells); clear stale labels inside it
        changed = new != old
        if changed.any():
            ch_new = np.bincount(new[changed & (new >= 0)], minlength=self._next_id)
            ch_old = np.bincount(old[changed & (old >= 0)], minlength=self._next_id)
            for rid in range(self._next_id):
                c = int(ch_new[rid]) + int(ch_old[rid])
                if c:
                    self._changed[rid] = self._changed.get(rid, 0) + c
        layer[window] = new
        removed = [rid for rid in self._rooms if rid not in set(mapping.values())]
        for rid in removed:
            del self._rooms[rid]
            self._sums.pop(rid, None)
        self._refresh(new, window, step, set(new_rooms), full=True)
        if new_rooms or removed:
            log.debug("step %d: new rooms %s, removed %s", step, new_rooms, removed)
        return new_rooms, removed

    def _refresh(
        self, lab: I32, window: tuple[slice, slice], step: int, new_ids: set[int], full: bool
    ) -> None:
        """Recompute every room's statistics from the window's labels."""
        rs, cs = window
        spec = self.maps.spec
        size = self._next_id + 1
        flat = lab.ravel()
        valid = flat >= 0
        ids = flat[valid]
        rr, cc = np.divmod(np.flatnonzero(valid), lab.shape[1])
        counts = np.bincount(ids, minlength=size)
        sr = np.bincount(ids, weights=rr, minlength=size)
        sc = np.bincount(ids, weights=cc, minlength=size)
        shifted = np.where(lab >= 0, lab + 1, 0)
        objs = ndimage.find_objects(shifted)
        res = self.res
        for rid in np.flatnonzero(counts > 0).tolist():
            sl = objs[rid]
            if sl is None:
                continue
            cnt = int(counts[rid])
            mr, mc = sr[rid] / cnt + rs.start, sc[rid] / cnt + cs.start
            cx, cy = spec.cell_to_world(mr, mc)
            bx0 = spec.origin_x + (cs.start + sl[1].start) * res
            bx1 = spec.origin_x + (cs.start + sl[1].stop) * res
            by0 = spec.origin_y + (rs.start + sl[0].start) * res
            by1 = spec.origin_y + (rs.start + sl[0].stop) * res
            prev = self._rooms.get(rid)
            if prev is None or rid in new_ids:
                room = Room(
                    id=rid,
                    cells=cnt,
                    area_m2=cnt * res * res,
                    centroid=(float(cx), float(cy)),
                    bbox=(bx0, by0, bx1, by1),
                    entry_door=None,
                    inward_normal=None,
                    first_seen=step,
                    version=0,
                )
                self._version_cells[rid] = cnt
                self._changed[rid] = 0
            else:
                version = prev.version
                base = max(self._version_cells.get(rid, cnt), 1)
                if self._changed.get(rid, 0) > self.version_change_frac * base:
                    version += 1
                    self._version_cells[rid] = cnt
                    self._changed[rid] = 0
                room = replace(
                    prev,
                    cells=cnt,
                    area_m2=cnt * res * res,
                    centroid=(float(cx), float(cy)),
                    bbox=(bx0, by0, bx1, by1),
                    version=version,
                )
            self._rooms[rid] = room

    def _incremental(self, window: tuple[slice, slice]) -> None:
        """Give newly explored free cells touching a room that room (bounded growth)."""
        layer = self.room_layer
        old = layer[window]
        free = self._free(window)
        todo = free & (old < 0)
        if not todo.any():
            return
        lab = np.where(old >= 0, old + 1, 0).astype(np.int32)
        grown = _grow(lab, free, self.incremental_growth_cells) - 1
        added = (grown >= 0) & (old < 0)
        if not added.any():
            return
        ids = grown[added]
        cnt = np.bincount(ids, minlength=self._next_id)
        for rid in np.flatnonzero(cnt).tolist():
            self._changed[rid] = self._changed.get(rid, 0) + int(cnt[rid])
        old[added] = ids
        self._refresh(old, window, self._last_full or 0, set(), full=False)

    # -- doors and entry -------------------------------------------------------------------
    def door_rooms(
        self, door: Door, probe_m: Sequence[float] = (0.3, 0.45, 0.6)
    ) -> tuple[int | None, int | None]:
        """Rooms on the ``+normal`` and ``−normal`` sides of a door (``None`` where none)."""
        out: list[int | None] = []
        for sgn in (1.0, -1.0):
            found: int | None = None
            for p in probe_m:
                found = self.room_at(
                    door.centre[0] + sgn * p * door.normal[0],
                    door.centre[1] + sgn * p * door.normal[1],
                )
                if found is not None:
                    break
            out.append(found)
        return out[0], out[1]

    def _entry(self, agent_xy: Vec2) -> int | None:
        """Detect entering a room through a confirmed door; record the room's entry door."""
        cur = self.current_room(agent_xy)
        prev = self._agent_room
        if prev is not None and prev not in self._rooms:
            prev = None  # merged away
        self._agent_room = cur
        if cur is None or prev is None or cur == prev:
            return None
        best: tuple[float, Door, Vec2] | None = None
        for d in self._doors:
            dist = math.dist(d.centre, agent_xy)
            if dist > self.enter_radius_m:
                continue
            plus, minus = self.door_rooms(d)
            if {plus, minus} != {prev, cur}:
                continue
            inward = d.normal if plus == cur else (-d.normal[0], -d.normal[1])
            if best is None or dist < best[0]:
                best = (dist, d, inward)
        if best is None:
            return None
        room = self._rooms[cur]
        if room.entry_door is None:
            self._rooms[cur] = replace(room, entry_door=best[1], inward_normal=best[2])
        log.debug("entered room %d from %d through door %d", cur, prev, best[1].id)
        return cur
