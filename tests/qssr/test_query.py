"""The spatial query ĉ(o) (equation 3), its ablations, and the region check on V_k."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pytest

from sapnav_bt.core.config import QSSRConfig
from sapnav_bt.core.errors import InputError
from sapnav_bt.core.types import Intrinsics, Observation, Pose
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.perception.answers import (
    RegionMatch,
    RoomClassification,
    RoomTypeScore,
    SceneLogits,
)
from sapnav_bt.qssr.field import PHI_COUNT_LAYER, PHI_LAYER, SubRoomField
from sapnav_bt.qssr.query import ROOM_ID_LAYER, SpatialQuery
from sapnav_bt.qssr.rooms import RoomMemory, Snapshot

T = ("bedroom", "kitchen", "living room", "dining room")
INTR = Intrinsics(width=64, height=48, hfov_deg=79.0)
LIV, DIN, KIT = 2, 3, 1


@dataclass(frozen=True)
class FakeRoom:
    id: int
    area_m2: float
    centroid: tuple[float, float]
    entry_door: object | None
    inward_normal: tuple[float, float] | None
    version: int = 0


class FakeSegmenter:
    def __init__(self, *rooms: FakeRoom) -> None:
        self._rooms = list(rooms)

    def rooms(self) -> list[FakeRoom]:
        return self._rooms


class ScriptedPerception:
    """Scripted room classifications and region matches; counts calls."""

    def __init__(self, rooms: list[RoomClassification], region: RegionMatch | None = None) -> None:
        self.rooms = rooms
        self.region = region or RegionMatch(match=True, confidence=0.9)
        self.classify_calls = 0
        self.region_calls: list[tuple[tuple[Observation, ...], str]] = []

    def classify_room(self, views: Sequence[Observation]) -> RoomClassification:
        out = self.rooms[min(self.classify_calls, len(self.rooms) - 1)]
        self.classify_calls += 1
        return out

    def match_region(self, views: Sequence[Observation], description: str) -> RegionMatch:
        self.region_calls.append((tuple(views), description))
        return self.region


def answer(*pairs: tuple[str, float]) -> RoomClassification:
    return RoomClassification(
        room_types=tuple(RoomTypeScore(room_type=t, confidence=c) for t, c in pairs)
    )


def obs(k: int) -> Observation:
    return Observation(
        rgb=np.full((4, 4, 3), k, np.uint8), depth=np.ones((4, 4), np.float32), pose=Pose(x=0, y=0)
    )


def snapshot(k: int = 0) -> Snapshot:
    return Snapshot(frames=(obs(k), obs(k + 1)), step=k, reason="entry", heading=0.0)


class World:
    """A 6 m × 6 m grid; room 0 covers x < 3, room 1 covers x ≥ 3; nothing else."""

    def __init__(self, cfg: QSSRConfig | None = None) -> None:
        self.cfg = cfg or QSSRConfig(field_depth_stride=2)
        self.maps = MapStack(resolution=0.1, centre=(3.0, 3.0), initial_size_m=6.0)
        ids = self.maps.add_layer(ROOM_ID_LAYER, np.int32, -1)
        spec = self.maps.spec
        _, c0 = spec.cell_of(3.0, 0.0)
        ids[:, :c0] = 0
        ids[:, c0:] = 1
        self.field = SubRoomField(self.maps, INTR, 0.88, 5.0, T, self.cfg)
        self.memory = RoomMemory(self.cfg)
        self.segmenter = FakeSegmenter(
            FakeRoom(0, 18.0, (1.5, 3.0), None, None), FakeRoom(1, 18.0, (4.5, 3.0), None, None)
        )

    def query(self, use_rooms: bool = True, use_field: bool = True) -> SpatialQuery:
        return SpatialQuery(
            self.memory, self.field, self.segmenter, use_rooms=use_rooms, use_field=use_field
        )

    def footprint(self, x: float, y: float, half: float = 0.2) -> tuple[np.ndarray, np.ndarray]:
        spec = self.maps.spec
        r0, c0 = spec.cell_of(x - half, y - half)
        r1, c1 = spec.cell_of(x + half, y + half)
        rr, cc = np.meshgrid(np.arange(r0, r1 + 1), np.arange(c0, c1 + 1), indexing="ij")
        return rr.ravel(), cc.ravel()

    def paint(self, x0: float, x1: float, channel: int, strength: float = 3.0) -> None:
        """Hand-built Φ: one observation per cell over x ∈ [x0, x1), favouring ``channel``."""
        spec = self.maps.spec
        _, c0 = spec.cell_of(x0, 0.0)
        _, c1 = spec.cell_of(x1, 0.0)
        d = np.ones(len(T), np.float32)
        d[channel] = strength
        d /= d.sum()
        self.maps[PHI_LAYER][:, c0:c1] += d
        self.maps[PHI_COUNT_LAYER][:, c0:c1] += 1.0
        self.field.version += 1

    def classify(self, room_id: int, *pairs: tuple[str, float]) -> None:
        self.memory.classify(room_id, snapshot(room_id * 10), ScriptedPerception([answer(*pairs)]))


def test_unknown_before_classification() -> None:
    w = World()
    q = w.query()
    a = q.room_type_of(*w.footprint(1.0, 3.0))
    assert a.room_id == 0 and a.room_type is None and a.method == "unknown"
    assert q.check_room(w.footprint(1.0, 3.0), "bedroom").ok is None
    # outside every room
    w.maps[ROOM_ID_LAYER][...] = -1
    v = q.check_room(w.footprint(1.0, 3.0), "bedroom")
    assert v.ok is None and v.room_id == -1


def test_single_type_is_the_answer() -> None:
    w = World()
    w.classify(0, ("bedroom", 0.9))
    w.paint(0.0, 3.0, KIT)  # Φ disagrees, but C_k = {bedroom} decides
    q = w.query()
    a = q.room_type_of(*w.footprint(1.0, 3.0))
    assert (a.room_type, a.method, a.candidates) == ("bedroom", "single", frozenset({"bedroom"}))
    assert q.check_room(w.footprint(1.0, 3.0), "Bedroom").ok is True
    assert q.check_room(w.footprint(1.0, 3.0), "kitchen").ok is False


def test_footprint_room_is_the_majority_of_its_cells() -> None:
    w = World()
    w.classify(0, ("bedroom", 0.9))
    w.classify(1, ("office", 0.9))
    a = w.query().room_type_of(*w.footprint(3.1, 3.0, half=0.3))  # mostly x ≥ 3
    assert a.room_id == 1 and a.room_type == "office"


def test_two_types_resolved_by_phi_over_the_footprint() -> None:
    w = World()
    w.classify(0, ("living room", 0.6), ("dining room", 0.5))
    assert w.memory.types_of(0) == {"living room", "dining room"}
    w.paint(0.0, 1.5, LIV)
    w.paint(1.5, 3.0, DIN)
    q = w.query()
    left = q.room_type_of(*w.footprint(0.7, 3.0))
    right = q.room_type_of(*w.footprint(2.3, 3.0))
    assert (left.room_type, left.method) == ("living room", "field")
    assert (right.room_type, right.method) == ("dining room", "field")
    assert set(left.scores) == {"living room", "dining room"}
    assert left.scores["living room"] > left.scores["dining room"]
    # Φ favours kitchen somewhere: not in C_k, so not an answer of equation 3
    w.paint(0.0, 3.0, KIT, strength=50.0)
    assert q.room_type_of(*w.footprint(0.7, 3.0)).room_type == "living room"


def test_open_plan_end_to_end_through_field_updates() -> None:
    """Open plan, C_k = {living, dining}: Φ from views favours living left, dining right."""
    w = World()
    w.classify(0, ("living room", 0.55), ("dining room", 0.45))
    depth = np.full((INTR.height, INTR.width), 1.5, np.float32)
    z = np.zeros((1, 1, len(T)), np.float32)
    liv, din = z.copy(), z.copy()
    liv[..., LIV] = 3.0
    din[..., DIN] = 3.0
    # facing -y from (x, 4.5): the wall of hits at y = 3.0; two views per half
    for x in (0.5, 1.0):
        w.field.update(SceneLogits(room_types=T, logits=liv), depth, Pose(x=x, y=4.5, yaw=-1.5708))
    for x in (2.0, 2.5):
        w.field.update(SceneLogits(room_types=T, logits=din), depth, Pose(x=x, y=4.5, yaw=-1.5708))
    q = w.query()
    assert q.room_type_of(*w.footprint(0.5, 3.0, half=0.1)).room_type == "living room"
    assert q.room_type_of(*w.footprint(2.5, 3.0, half=0.1)).room_type == "dining room"


def test_field_without_evidence_falls_back_to_snapshot_confidence() -> None:
    w = World()
    w.classify(0, ("living room", 0.4), ("dining room", 0.6))
    a = w.query().room_type_of(*w.footprint(1.0, 3.0))
    assert (a.room_type, a.method) == ("dining room", "snapshot")


def test_ablation_s1_s2_picks_most_confident_snapshot_answer() -> None:
    w = World()
    w.classify(0, ("living room", 0.7), ("dining room", 0.5))
    w.paint(0.0, 3.0, DIN)
    full = w.query().room_type_of(*w.footprint(1.0, 3.0))
    s12 = w.query(use_field=False).room_type_of(*w.footprint(1.0, 3.0))
    assert (full.room_type, full.method) == ("dining room", "field")
    assert (s12.room_type, s12.method) == ("living room", "snapshot")
    assert s12.scores == {"living room": 0.7, "dining room": 0.5}


def test_ablation_s3_only_uses_all_of_t() -> None:
    w = World()
    w.classify(0, ("bedroom", 0.9))
    w.paint(0.0, 3.0, KIT)
    q = w.query(use_rooms=False)
    a = q.room_type_of(*w.footprint(1.0, 3.0))
    assert (a.room_type, a.method) == ("kitchen", "field_only")
    assert len(a.scores) == len(T)
    assert q.room_type_of(*w.footprint(4.0, 3.0)).room_type is None  # no Φ there
    assert q.check_room(w.footprint(1.0, 3.0), "kitchen").ok is True


def test_ablation_flags_are_validated() -> None:
    w = World()
    with pytest.raises(InputError):
        SpatialQuery(w.memory, None, w.segmenter, use_field=True)
    with pytest.raises(InputError):
        SpatialQuery(w.memory, None, w.segmenter, use_rooms=False)
    with pytest.raises(InputError):
        SpatialQuery(w.memory, None, w.segmenter)  # no maps to read room ids from
    q = SpatialQuery(w.memory, None, w.segmenter, maps=w.maps)
    assert q.use_field is False


def test_region_check_uses_room_snapshots_and_caches() -> None:
    w = World()
    s = snapshot(0)
    w.memory.add_snapshot(0, s)
    w.memory.classify(0, s, ScriptedPerception([answer(("bedroom", 0.9))]), area_m2=18.0)
    vlm = ScriptedPerception([], RegionMatch(match=True, confidence=0.8))
    q = w.query()
    fp = w.footprint(1.0, 3.0)
    v = q.check_region(fp, "bedroom", "with a crib by the window", vlm, candidate_id="cup-1")
    assert v.ok is True and v.room_id == 0
    assert len(vlm.region_calls) == 1
    views, desc = vlm.region_calls[0]
    assert list(views) == w.memory.views_of(0) and desc == "with a crib by the window"
    again = q.check_region(fp, "bedroom", "with a crib by the window", vlm, candidate_id="cup-1")
    assert again == v and len(vlm.region_calls) == 1
    # another candidate in the same room: the room's answer is reused, no model call
    q.check_region(w.footprint(2.0, 3.0), "bedroom", "with a crib by the window", vlm)
    assert len(vlm.region_calls) == 1
    # a new snapshot changes V_k: ask again
    w.memory.add_snapshot(0, snapshot(5))
    q.check_region(fp, "bedroom", "with a crib by the window", vlm, candidate_id="cup-1")
    assert len(vlm.region_calls) == 2
    assert len(vlm.region_calls[1][0]) == 4


def test_region_check_fails_on_room_type_or_low_confidence() -> None:
    w = World(QSSRConfig(region_min_confidence=0.5))
    w.classify(0, ("bedroom", 0.9))
    fp = w.footprint(1.0, 3.0)
    vlm = ScriptedPerception([], RegionMatch(match=True, confidence=0.4))
    q = w.query()
    wrong = q.check_region(fp, "kitchen", "desc", vlm)
    assert wrong.ok is False and vlm.region_calls == []
    weak = q.check_region(fp, "bedroom", "desc", vlm)
    assert weak.ok is False and len(vlm.region_calls) == 1
    no = ScriptedPerception([], RegionMatch(match=False, confidence=0.95))
    assert q.check_region(fp, "bedroom", "other", no).ok is False
    # unclassified room: unknown, no call
    un = q.check_region(w.footprint(4.0, 3.0), "bedroom", "desc", no)
    assert un.ok is None and len(no.region_calls) == 1
