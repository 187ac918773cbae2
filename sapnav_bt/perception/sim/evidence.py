"""Ground-truth evidence of one view: what is visible, how well, and which floor is in sight.

Every simulated answer depends only on these statistics (plus the seeded noise), so they are
computed once per observation and cached.  Per visible instance (objects and doors): pixel
count, mean depth, floor-plane distance from the camera, whether it touches the image border,
an estimate of its *full* projected size from its dimensions, distance and the intrinsics,
hence its visible fraction (occlusion and cut by the border), and the viewing angle between
the camera ray and the object's front.  Floor pixels are back-projected with depth onto the
world raster to say which rooms / functional areas are seen and what fraction of each.

Everything is a handful of ``np.bincount`` passes; see ``benchmarks/bench_perception_sim.py``.
"""

from __future__ import annotations

import hashlib
import math
from collections import OrderedDict
from dataclasses import dataclass, field
from functools import cache
from importlib import resources
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt
import yaml

from ...core.errors import ConfigError, PerceptionError
from ...core.types import Observation
from ...core.vocabulary import Vocabulary, load_vocabulary
from ...sim.env import SimPrivileged
from ...sim.raster import FLOOR_ID, WorldRaster
from .config import EvidenceParams

if TYPE_CHECKING:
    from ...sim.render import FrameStats

F64 = npt.NDArray[np.float64]
I64 = npt.NDArray[np.int64]
B = npt.NDArray[np.bool_]

SYMMETRIC_SHAPES = frozenset({"round"})
"""Objects of these shapes look the same from every side (perspective ignores the angle)."""

NO_SIM_MESSAGE = "simulated perception needs the embedded simulator's observations"


def require_privileged(observation: Observation) -> SimPrivileged:
    """The simulator ground truth of an observation, or ``PerceptionError``."""
    priv = observation.privileged
    if not isinstance(priv, SimPrivileged):
        raise PerceptionError(
            f"{NO_SIM_MESSAGE} (Observation.privileged is {type(priv).__name__}, not "
            "SimPrivileged); use a real backend (openai/, hf/) with other environments"
        )
    return priv


def stable_hash(text: str) -> int:
    """A 64-bit hash of ``text`` that is the same in every process (unlike ``hash``)."""
    return int.from_bytes(hashlib.blake2b(text.encode("utf-8"), digest_size=8).digest(), "big")


def answer_rng(observation: Observation, query: str) -> np.random.Generator:
    """The generator of one answer: ``default_rng([episode seed, step, stable_hash(query)])``.

    ``query`` should name the question and its arguments; the true pose is mixed in so that
    two different views at the same step (a multi-view call) draw differently.
    """
    priv = require_privileged(observation)
    p = priv.true_pose
    key = f"{query}|{p.x:.3f},{p.y:.3f},{p.yaw:.3f}"
    return np.random.default_rng(
        [priv.episode.seed % (1 << 63), observation.step, stable_hash(key)]
    )


# -- room evidence table --------------------------------------------------------------------


@dataclass(frozen=True)
class RoomEvidence:
    """Room-indicativeness of categories: ``weights[category index, room type index]``.

    ``occurrence`` is each category's row normalised to sum 1 (uniform where the row is empty):
    where that category is typically found, used for image–text co-occurrence.
    """

    categories: tuple[str, ...]
    room_types: tuple[str, ...]
    weights: F64
    occurrence: F64

    def index(self, category: str) -> int:
        """Row of a canonical category."""
        return self.categories.index(category)


def room_evidence_from_dict(
    data: Any, vocabulary: Vocabulary, source: str = "<dict>"
) -> RoomEvidence:
    """Validate ``category → {room type: weight}``; names are canonicalised, weights ≥ 0."""
    if not isinstance(data, dict) or not isinstance(data.get("indicativeness"), dict):
        raise ConfigError(f"{source}: expected a mapping with an 'indicativeness' mapping")
    cats = vocabulary.categories
    types = vocabulary.room_types
    w = np.zeros((len(cats), len(types)), dtype=np.float64)
    for raw_cat, row in data["indicativeness"].items():
        try:
            cat = vocabulary.canonical_category(str(raw_cat))
        except Exception as exc:
            raise ConfigError(f"{source}: indicativeness.{raw_cat}: {exc}") from exc
        if not isinstance(row, dict):
            raise ConfigError(f"{source}: indicativeness.{raw_cat}: expected a mapping")
        for raw_type, value in row.items():
            try:
                t = vocabulary.canonical_room_type(str(raw_type))
            except Exception as exc:
                raise ConfigError(f"{source}: indicativeness.{raw_cat}.{raw_type}: {exc}") from exc
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ConfigError(
                    f"{source}: indicativeness.{raw_cat}.{raw_type}: weight must be a number"
                )
            if not (math.isfinite(value) and 0.0 <= value <= 10.0):
                raise ConfigError(
                    f"{source}: indicativeness.{raw_cat}.{raw_type}: weight {value} not in 0..10"
                )
            w[cats.index(cat), types.index(t)] = float(value)
    sums = w.sum(axis=1, keepdims=True)
    occ = np.where(sums > 0, w / np.where(sums > 0, sums, 1.0), 1.0 / len(types))
    return RoomEvidence(categories=cats, room_types=types, weights=w, occurrence=occ)


@cache
def load_room_evidence() -> RoomEvidence:
    """The package table ``perception/sim/data/room_evidence.yaml`` (validated, cached)."""
    src = "sapnav_bt/perception/sim/data/room_evidence.yaml"
    text = resources.files("sapnav_bt.perception.sim").joinpath("data/room_evidence.yaml")
    data = yaml.safe_load(text.read_text("utf-8"))
    return room_evidence_from_dict(data, load_vocabulary(), source=src)


# -- per-world tables -----------------------------------------------------------------------


@dataclass(frozen=True)
class WorldIndex:
    """Per-raster tables indexed by instance id (built once per raster).

    ``detectable`` marks objects and doors; ``cat_index`` is the vocabulary category index
    (-1 for walls, floor, ...); dimensions are ``width`` (across the front), ``depth`` (along
    it) and ``height``; ``group_of_cell`` = ``room * n_types + area type`` (-1 off the floor)
    and ``group_cells`` its cell counts; ``room_of`` the room index of each instance's centre
    (-1 off every room, or not an object or door).
    """

    raster: WorldRaster
    n_ids: int
    detectable: B
    cat_index: I64
    categories: tuple[str, ...]
    x: F64
    y: F64
    width: F64
    depth: F64
    height: F64
    top: F64
    front_yaw: F64
    symmetric: B
    is_door: B
    indicative: F64
    objects: dict[int, Any]
    group_of_cell: I64
    group_cells: F64
    n_types: int
    room_of: I64
    relation_memo: dict[tuple[str, int, tuple[int, ...]], bool] = field(
        default_factory=dict, compare=False, repr=False
    )
    """Ground-truth relations already computed in this house, by (kind, target, anchors):
    the geometry is static, and ``relation_holds`` costs about a millisecond."""

    @classmethod
    def build(cls, raster: WorldRaster) -> WorldIndex:
        """Tables of ``raster``'s house."""
        voc = load_vocabulary()
        table = load_room_evidence()
        n = max(raster.instances) + 1
        detectable = np.zeros(n, dtype=bool)
        cat_index = np.full(n, -1, dtype=np.int64)
        vals = {k: np.zeros(n, dtype=np.float64) for k in ("x", "y", "w", "d", "h", "top", "yaw")}
        symmetric = np.zeros(n, dtype=bool)
        is_door = np.zeros(n, dtype=bool)
        objects: dict[int, Any] = {}
        house = raster.house
        by_obj = {o.id: o for o in house.objects}
        by_door = {d.id: d for d in house.doors}
        cat_pos = {c: i for i, c in enumerate(voc.categories)}
        for iid, info in raster.instances.items():
            if info.kind == "object" and info.name in by_obj:
                o = by_obj[info.name]
                objects[iid] = o
                for k, v in (
                    ("x", o.x),
                    ("y", o.y),
                    ("w", o.width),
                    ("d", o.depth),
                    ("h", o.top - o.bottom),
                    ("top", o.top),
                    ("yaw", o.front_yaw),
                ):
                    vals[k][iid] = v
                symmetric[iid] = o.shape in SYMMETRIC_SHAPES or o.footprint_shape == "round"
            elif info.kind == "door" and info.name in by_door:
                dr = by_door[info.name]
                objects[iid] = dr
                nx, ny = dr.normal
                jamb = max(raster.spec.resolution, 0.05)
                for k, v in (
                    ("x", dr.x),
                    ("y", dr.y),
                    ("w", 2.0 * jamb + 0.0),
                    ("d", 0.1),
                    ("h", dr.height),
                    ("top", dr.height),
                    ("yaw", math.atan2(ny, nx)),
                ):
                    vals[k][iid] = v
                is_door[iid] = True
            else:
                continue
            if info.category in cat_pos:
                detectable[iid] = True
                cat_index[iid] = cat_pos[info.category]
        indicative = np.zeros((n, len(voc.room_types)), dtype=np.float64)
        ok = cat_index >= 0
        indicative[ok] = table.weights[cat_index[ok]]
        n_types = len(voc.room_types)
        room = raster.room_index.astype(np.int64).ravel()
        area = raster.area_type.astype(np.int64).ravel()
        group = np.where((room >= 0) & (area >= 0), room * n_types + area, -1)
        n_groups = max(1, len(house.rooms) * n_types)
        group_cells = np.bincount(group[group >= 0], minlength=n_groups).astype(np.float64)
        room_of = np.full(n, -1, dtype=np.int64)
        placed = np.flatnonzero(detectable)
        if placed.size:
            r, c = raster.spec.world_to_cell(vals["x"][placed], vals["y"][placed])
            r, c = np.asarray(r, dtype=np.int64), np.asarray(c, dtype=np.int64)
            ok_rc = (r >= 0) & (r < raster.spec.rows) & (c >= 0) & (c < raster.spec.cols)
            room_of[placed[ok_rc]] = raster.room_index[r[ok_rc], c[ok_rc]]
        return cls(
            raster=raster,
            n_ids=n,
            detectable=detectable,
            cat_index=cat_index,
            categories=voc.categories,
            x=vals["x"],
            y=vals["y"],
            width=vals["w"],
            depth=vals["d"],
            height=vals["h"],
            top=vals["top"],
            front_yaw=vals["yaw"],
            symmetric=symmetric,
            is_door=is_door,
            indicative=indicative,
            objects=objects,
            group_of_cell=group,
            group_cells=group_cells,
            n_types=n_types,
            room_of=room_of,
        )

    @property
    def n_rooms(self) -> int:
        """Rooms of the house."""
        return max(1, self.group_cells.size // max(self.n_types, 1))

    def type_fractions(self, cells: I64, context: F64 | None = None) -> F64:
        """Per room type: the largest fraction of one (room, area) of that type among ``cells``.

        ``cells`` are unique flat raster cells seen on the floor (possibly from several views).
        With ``context`` (a weight per room, see ``ViewEvidence.room_pixels``), each area's
        fraction is weighted by its room's: a kitchen glimpsed through a doorway is seen in
        part but fills little of the view.
        """
        out = np.zeros(self.n_types, dtype=np.float64)
        if cells.size == 0:
            return out
        g = self.group_of_cell[cells]
        g = g[g >= 0]
        if g.size == 0:
            return out
        seen = np.bincount(g, minlength=self.group_cells.size).astype(np.float64)
        frac = np.divide(
            seen, self.group_cells, out=np.zeros_like(seen), where=self.group_cells > 0
        )
        if context is not None:
            frac = frac * np.repeat(context, self.n_types)
        per = frac.reshape(-1, self.n_types)
        return np.asarray(per.max(axis=0), dtype=np.float64)


class WorldIndexCache:
    """The ``WorldIndex`` of the last few rasters (an LRU owned by an :class:`EvidenceCache`).

    Entries hold their raster, and a hit is checked by identity, so a raster that was freed
    and whose ``id`` was reused never returns another raster's index.
    """

    def __init__(self, size: int = 8) -> None:
        self.size = size
        self._entries: OrderedDict[int, WorldIndex] = OrderedDict()

    def get(self, raster: WorldRaster) -> WorldIndex:
        """The index of ``raster``, built on first use."""
        key = id(raster)
        w = self._entries.get(key)
        if w is not None and w.raster is raster:
            self._entries.move_to_end(key)
            return w
        w = WorldIndex.build(raster)
        self._entries[key] = w
        while len(self._entries) > self.size:
            self._entries.popitem(last=False)
        return w


def world_index(raster: WorldRaster, cache: WorldIndexCache | None = None) -> WorldIndex:
    """The ``WorldIndex`` of a raster (from ``cache`` when given, else built now)."""
    return cache.get(raster) if cache is not None else WorldIndex.build(raster)


# -- per-view evidence ----------------------------------------------------------------------


@dataclass
class ViewEvidence:
    """Ground-truth statistics of one view.

    Per visible detectable instance (arrays aligned with ``iids``): ``pixels``,
    ``mean_depth``, ``distance`` (floor-plane metres from the camera to the object's centre),
    ``border`` (touches the image border), ``full_pixels`` (estimated unoccluded projected
    size), ``visible_fraction`` = clip(pixels / full_pixels, 0, 1), ``angle`` (radians between
    the object's front and the direction to the camera; 0 = seen head-on).
    ``floor_cells`` are the unique raster cells of the floor in view; ``floor_uv`` and
    ``floor_type`` the back-projected floor samples (pixel columns/rows, area type or -1),
    and ``floor_samples`` the raster cell of each sample inside the raster (repeats kept).
    """

    world: WorldIndex
    shape: tuple[int, int]
    instance: npt.NDArray[np.int32]
    iids: I64
    pixels: F64
    distance: F64
    border: B
    full_pixels: F64
    visible_fraction: F64
    angle: F64
    floor_cells: I64
    floor_u: I64
    floor_v: I64
    floor_type: I64
    floor_pixels: float
    floor_samples: I64 = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    depth: npt.NDArray[np.float32] | None = None
    stats: FrameStats | None = None
    _boxes: dict[int, tuple[int, int, int, int]] = field(default_factory=dict)
    _mean_depth: F64 | None = None

    @property
    def mean_depth(self) -> F64:
        """Mean depth of each visible instance, aligned with ``iids`` (0 without depth).

        Computed on first use from a 2-pixel-strided subsample (a quarter of the cost, same
        statistic): no simulated answer reads it today, so a new frame does not pay for it.
        """
        if self._mean_depth is None:
            if self.depth is None:
                self._mean_depth = np.zeros(self.iids.size, dtype=np.float64)
            else:
                n = max(self.world.n_ids, int(self.instance.max()) + 1)
                sub = self.instance[::2, ::2].ravel()
                sub_n = np.bincount(sub, minlength=n).astype(np.float64)
                dsum = np.bincount(sub, weights=self.depth[::2, ::2].ravel(), minlength=n)
                self._mean_depth = dsum[self.iids] / np.maximum(sub_n[self.iids], 1.0)
        return self._mean_depth

    def room_pixels(self) -> F64:
        """Pixels of each room in the view: its objects' and doors' pixels plus its floor's
        (the floor samples scaled to the floor's pixel count)."""
        w = self.world
        out = np.zeros(w.n_rooms, dtype=np.float64)
        rooms = w.room_of[self.iids]
        ok = rooms >= 0
        np.add.at(out, rooms[ok], self.pixels[ok])
        if self.floor_samples.size:
            g = w.group_of_cell[self.floor_samples]
            g = g[g >= 0]
            if g.size:
                per = self.floor_pixels / float(self.floor_samples.size)
                out += per * np.bincount(g // w.n_types, minlength=out.size)[: out.size]
        return out

    @property
    def image_pixels(self) -> int:
        """Pixels in the image."""
        return self.shape[0] * self.shape[1]

    def category(self, i: int) -> str:
        """Category of the ``i``-th visible instance."""
        return self.world.categories[int(self.world.cat_index[self.iids[i]])]

    def categories(self) -> list[str]:
        """Categories of the visible instances, aligned with ``iids``."""
        return [self.category(i) for i in range(self.iids.size)]

    def position(self, iid: int) -> int | None:
        """Index of ``iid`` among the visible instances, or ``None``."""
        hit = np.flatnonzero(self.iids == iid)
        return int(hit[0]) if hit.size else None

    def mask(self, iid: int) -> B:
        """The instance's visible pixels."""
        return np.asarray(self.instance == iid)

    def box(self, iid: int) -> tuple[int, int, int, int]:
        """Bounding box ``(x0, y0, x1, y1)`` (exclusive ends) of the instance's pixels."""
        if iid not in self._boxes and self.stats is not None:
            got = self.stats.box(iid)  # from the renderer's runs: no full-image mask
            if got is None:
                raise PerceptionError(f"instance {iid} is not visible in this view")
            self._boxes[iid] = got
        if iid not in self._boxes:
            m = self.mask(iid)
            rows = np.flatnonzero(m.any(axis=1))
            cols = np.flatnonzero(m.any(axis=0))
            if rows.size == 0:
                raise PerceptionError(f"instance {iid} is not visible in this view")
            self._boxes[iid] = (int(cols[0]), int(rows[0]), int(cols[-1]) + 1, int(rows[-1]) + 1)
        return self._boxes[iid]

    def type_fractions(self) -> F64:
        """Per room type, the fraction of the best-seen area of that type (see WorldIndex)."""
        return self.world.type_fractions(self.floor_cells)


def compute_evidence(
    observation: Observation,
    params: EvidenceParams | None = None,
    worlds: WorldIndexCache | None = None,
) -> ViewEvidence:
    """The statistics of one view (uncached; use :class:`EvidenceCache`). ``worlds`` caches
    the per-raster index across views (built anew for this view without it)."""
    params = params or EvidenceParams()
    priv = require_privileged(observation)
    world = world_index(priv.raster, worlds)
    inst = np.asarray(priv.instance)
    depth = observation.depth
    H, W = inst.shape
    stats = priv.stats
    if stats is not None:
        # the renderer's exact per-instance counts: no full-image pass here
        n_stat = int(stats.pixels.size)
        top_id = int(np.flatnonzero(stats.pixels)[-1])
        n = max(world.n_ids, top_id + 1)
        counts = np.zeros(n, dtype=np.float64)
        m = min(n, n_stat)
        counts[:m] = stats.pixels[:m]
        floor_row = stats.floor_row
    else:
        flat = inst.ravel()
        n = max(world.n_ids, int(flat.max()) + 1)
        counts = np.bincount(flat, minlength=n).astype(np.float64)
        floor_row = 0
    border_ids = np.concatenate([inst[0], inst[-1], inst[:, 0], inst[:, -1]])
    border = np.bincount(border_ids, minlength=n) > 0
    detectable = np.zeros(n, dtype=bool)
    detectable[: world.n_ids] = world.detectable
    iids = np.flatnonzero((counts > 0) & detectable).astype(np.int64)

    pose = priv.true_pose
    fx = (W / 2.0) / math.tan(math.radians(params.hfov_deg) / 2.0)
    dx = world.x[iids] - pose.x
    dy = world.y[iids] - pose.y
    dist = np.maximum(np.hypot(dx, dy), 0.05)
    to_cam = np.arctan2(-dy, -dx)
    rel = np.abs(np.angle(np.exp(1j * (to_cam - world.front_yaw[iids]))))
    door = world.is_door[iids]
    rel = np.where(door, np.minimum(rel, math.pi - rel), rel)
    ca, sa = np.abs(np.cos(rel)), np.abs(np.sin(rel))
    w, d = world.width[iids], world.depth[iids]
    across = w * ca + d * sa
    along = w * sa + d * ca
    side_px = fx * world.height[iids] / dist
    top_px = fx * along * np.maximum(params.camera_height - world.top[iids], 0.0) / dist**2
    full = np.maximum(fx * across / dist * (side_px + top_px), 1.0)
    pix = counts[iids]
    vis = np.clip(pix / full, 0.0, 1.0)

    # floor: back-project a strided subset of floor pixels with depth
    s = params.floor_stride
    # no floor pixel lies above ``floor_row``: skip those sample rows (same samples, in order)
    r0 = -(-floor_row // s)
    sub_inst = inst[r0 * s :: s, ::s]
    sub_depth = depth[r0 * s :: s, ::s]
    fv, fu = np.nonzero(
        (sub_inst == FLOOR_ID) & (sub_depth > 0) & (sub_depth < params.max_floor_depth)
    )
    z = sub_depth[fv, fu].astype(np.float64)
    u = fu.astype(np.int64) * s
    v = (fv.astype(np.int64) + r0) * s
    left = ((W - 1) / 2.0 - u) / fx * z
    c, sn = math.cos(pose.yaw), math.sin(pose.yaw)
    wx = pose.x + z * c - left * sn
    wy = pose.y + z * sn + left * c
    spec = priv.raster.spec
    rows, cols = spec.world_to_cell(wx, wy)
    inside = (rows >= 0) & (rows < spec.rows) & (cols >= 0) & (cols < spec.cols)
    cells = rows[inside] * spec.cols + cols[inside]
    ftype = np.full(u.shape, -1, dtype=np.int64)
    ftype[inside] = priv.raster.area_type.ravel()[cells]
    n_cells = spec.rows * spec.cols
    floor_cells = np.flatnonzero(np.bincount(cells, minlength=n_cells))
    return ViewEvidence(
        world=world,
        shape=(H, W),
        instance=inst,
        iids=iids,
        pixels=pix,
        distance=dist,
        border=border[iids],
        full_pixels=full,
        visible_fraction=vis,
        angle=rel,
        floor_cells=floor_cells.astype(np.int64),
        floor_u=u,
        floor_v=v,
        floor_type=ftype,
        floor_pixels=float(counts[FLOOR_ID]),
        floor_samples=cells.astype(np.int64),
        depth=depth,
        stats=stats,
    )


class EvidenceCache:
    """A small LRU of :class:`ViewEvidence`, keyed by the view's instance image and true pose.

    Several ``Observation`` objects sharing one rendered frame share one entry; the identity
    of the instance array is checked, so a recycled ``id`` never returns stale evidence.
    """

    def __init__(self, params: EvidenceParams | None = None, size: int = 64) -> None:
        self.params = params or EvidenceParams()
        self.size = size
        self._entries: OrderedDict[tuple[int, float, float, float], ViewEvidence] = OrderedDict()
        self.worlds = WorldIndexCache()
        self.hits = 0
        self.misses = 0

    def get(self, observation: Observation) -> ViewEvidence:
        """The evidence of a view, computed on first use."""
        priv = require_privileged(observation)
        p = priv.true_pose
        key = (id(priv.instance), p.x, p.y, p.yaw)
        ev = self._entries.get(key)
        if ev is not None and ev.instance is priv.instance:
            self.hits += 1
            self._entries.move_to_end(key)
            return ev
        self.misses += 1
        ev = compute_evidence(observation, self.params, self.worlds)
        self._entries[key] = ev
        while len(self._entries) > self.size:
            self._entries.popitem(last=False)
        return ev

    def clear(self) -> None:
        """Forget every entry (a new episode)."""
        self._entries.clear()
