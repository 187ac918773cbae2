"""S2 bookkeeping: C_k as the union of snapshot answers (equation 1), triggers, headings."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pytest

from sapnav_bt.core.config import QSSRConfig
from sapnav_bt.core.errors import InputError
from sapnav_bt.core.types import Observation, Pose
from sapnav_bt.mapping.grid_maps import MapStack
from sapnav_bt.perception.answers import RoomClassification, RoomTypeScore
from sapnav_bt.qssr.rooms import RoomMemory, Snapshot, SnapshotReason


def obs(step: int = 0) -> Observation:
    return Observation(
        rgb=np.full((4, 4, 3), step % 255, np.uint8),
        depth=np.ones((4, 4), np.float32),
        pose=Pose(x=0.0, y=0.0),
        step=step,
    )


def snap(reason: SnapshotReason = "entry", step: int = 0, n: int = 2) -> Snapshot:
    return Snapshot(
        frames=tuple(obs(step + i) for i in range(n)), step=step, reason=reason, heading=0.0
    )


def answer(*pairs: tuple[str, float]) -> RoomClassification:
    return RoomClassification(
        room_types=tuple(RoomTypeScore(room_type=t, confidence=c) for t, c in pairs)
    )


class ScriptedClassifier:
    """Answers from a script, one per call; counts calls and keeps the views it saw."""

    def __init__(self, *answers: RoomClassification) -> None:
        self.answers = list(answers)
        self.calls = 0
        self.seen: list[tuple[Observation, ...]] = []

    def classify_room(self, views: Sequence[Observation]) -> RoomClassification:
        self.seen.append(tuple(views))
        out = self.answers[min(self.calls, len(self.answers) - 1)]
        self.calls += 1
        return out


@dataclass(frozen=True)
class FakeRoom:
    id: int
    area_m2: float
    centroid: tuple[float, float]
    entry_door: object | None
    inward_normal: tuple[float, float] | float | None
    version: int = 0


def test_record_created_on_demand_and_reset() -> None:
    mem = RoomMemory(QSSRConfig())
    rec = mem.record(3)
    assert rec.room_id == 3 and rec.types == set() and rec.snapshots == []
    assert mem.record(3) is rec
    assert mem.types_of(7) == set() and mem.views_of(7) == []
    mem.reset()
    assert 3 not in mem


def test_classify_accumulates_union_of_answers() -> None:
    mem = RoomMemory(QSSRConfig())
    clf = ScriptedClassifier(
        answer(("living room", 0.9), ("kitchen", 0.1)), answer(("dining room", 0.8))
    )
    s0 = snap("initial")
    mem.add_snapshot(0, s0)
    a = mem.classify(0, s0, clf, area_m2=10.0)
    assert a.best == "living room"
    assert clf.seen[0] == s0.frames
    assert mem.types_of(0) == {"living room"}  # 0.1 < second_type_min_confidence
    assert len(mem.record(0).snapshots) == 1  # the classified copy replaced the snapshot
    assert mem.record(0).snapshots[0].classification == a
    s1 = snap("expansion", step=10)
    mem.classify(0, s1, clf, area_m2=20.0)  # not added before: classify adds it
    assert mem.types_of(0) == {"living room", "dining room"}
    assert mem.record(0).area_at_classification == 20.0
    assert mem.views_of(0) == [*s0.frames, *s1.frames]


def test_second_type_joins_when_confident() -> None:
    mem = RoomMemory(QSSRConfig(), second_type_min_confidence=0.35)
    clf = ScriptedClassifier(answer(("living room", 0.5), ("dining room", 0.4), ("kitchen", 0.3)))
    mem.classify(1, snap(), clf, area_m2=30.0)
    assert mem.types_of(1) == {"living room", "dining room"}
    with pytest.raises(InputError):
        RoomMemory(QSSRConfig(), second_type_min_confidence=1.5)


def test_entry_fires_once_per_room() -> None:
    mem = RoomMemory(QSSRConfig())
    assert mem.pending_trigger(2, 8.0, entered=False, has_snapshot=False) is None
    assert mem.pending_trigger(2, 8.0, entered=True, has_snapshot=False) == "entry"
    mem.add_snapshot(2, snap())
    assert mem.pending_trigger(2, 8.0, entered=True, has_snapshot=False) is None
    assert mem.pending_trigger(2, 8.0, entered=True, has_snapshot=True) is None
    assert mem.pending_trigger(5, 8.0, entered=True, has_snapshot=True) is None
    assert mem.pending_trigger(4, 8.0, entered=True, has_snapshot=False) == "entry"


def test_expansion_needs_factor_and_min_area() -> None:
    cfg = QSSRConfig(expansion_factor=1.5, expansion_min_m2=4.0)
    mem = RoomMemory(cfg)
    clf = ScriptedClassifier(answer(("bedroom", 0.9)))
    mem.classify(0, snap(), clf, area_m2=10.0)
    assert mem.pending_trigger(0, 14.9, True, True) is None  # below 1.5 × 10
    assert mem.pending_trigger(0, 15.0, True, True) == "expansion"
    assert mem.pending_trigger(0, 15.0, False, True) is None  # agent not inside
    mem.classify(0, snap("expansion", 5), clf, area_m2=15.0)
    assert mem.pending_trigger(0, 15.0, True, True) is None  # re-based at 15 m²
    mem.classify(1, snap(), clf, area_m2=2.0)
    assert mem.pending_trigger(1, 3.5, True, True) is None  # factor yes, +1.5 m² no
    assert mem.pending_trigger(1, 6.0, True, True) == "expansion"
    # a snapshot taken but not classified yet: no expansion
    mem.add_snapshot(9, snap())
    assert mem.pending_trigger(9, 100.0, True, True) is None


def test_entry_heading_follows_inward_normal() -> None:
    mem = RoomMemory(QSSRConfig())
    pose = Pose(x=1.0, y=1.0, yaw=0.3)
    door_room = FakeRoom(1, 10.0, (5.0, 1.0), object(), (0.0, 2.0))
    assert mem.snapshot_heading(door_room, "entry", pose) == pytest.approx(math.pi / 2)
    yaw_room = FakeRoom(1, 10.0, (5.0, 1.0), object(), -2.0)
    assert mem.snapshot_heading(yaw_room, "entry", pose) == pytest.approx(-2.0)
    no_door = FakeRoom(1, 10.0, (1.0, -3.0), None, None)
    assert mem.snapshot_heading(no_door, "entry", pose) == pytest.approx(-math.pi / 2)
    here = FakeRoom(1, 10.0, (1.0, 1.0), None, None)
    assert mem.snapshot_heading(here, "entry", pose) == pytest.approx(0.3)
    assert mem.snapshot_heading(door_room, "initial", pose) == pytest.approx(0.3)


def test_expansion_heading_toward_new_cells_centroid_across_growth() -> None:
    mem = RoomMemory(QSSRConfig())
    maps = MapStack(resolution=0.1, centre=(0.0, 0.0), initial_size_m=4.0, grow_margin_m=1.0)
    spec0 = maps.spec
    # room at classification: x in [0, 1), y in [0, 1)
    g0, h0 = np.meshgrid(np.arange(10), np.arange(10), indexing="ij")
    r0, c0 = g0.ravel() + spec0.cell_of(0.0, 0.0)[0], h0.ravel() + spec0.cell_of(0.0, 0.0)[1]
    clf = ScriptedClassifier(answer(("office", 0.9)))
    mem.classify(0, snap(), clf, area_m2=1.0, cells=(r0, c0), spec=spec0)
    maps.ensure_covers(-5.0, -5.0, 5.0, 5.0)  # the grid grows: cell indices shift
    spec1 = maps.spec
    assert spec1 != spec0
    # room now: x in [0, 3), y in [0, 1) — the new part is x in [1, 3)
    rr, cc = np.meshgrid(np.arange(10), np.arange(30), indexing="ij")
    base = spec1.cell_of(0.0, 0.0)
    centroid = mem.new_cells_centroid(0, rr.ravel() + base[0], cc.ravel() + base[1], spec1)
    assert centroid is not None
    assert centroid[0] == pytest.approx(2.0, abs=1e-6)
    assert centroid[1] == pytest.approx(0.5, abs=1e-6)
    room = FakeRoom(0, 3.0, (1.5, 0.5), None, None)
    pose = Pose(x=0.5, y=0.5, yaw=1.0)
    assert mem.snapshot_heading(room, "expansion", pose, centroid) == pytest.approx(0.0, abs=1e-9)
    # nothing new → None; heading then falls back to the room centroid
    dr, dc = spec0.offset_in(spec1)
    assert mem.new_cells_centroid(0, r0 + dr, c0 + dc, spec1) is None
    assert mem.snapshot_heading(room, "expansion", pose, None) == pytest.approx(0.0, abs=1e-9)


def test_snapshot_yaws_centred_on_heading() -> None:
    mem = RoomMemory(QSSRConfig(snapshot_frames=5))
    yaws = mem.snapshot_yaws(0.0)
    assert len(yaws) == 5
    assert yaws[2] == pytest.approx(0.0)
    assert np.diff(yaws) == pytest.approx([math.radians(30)] * 4)


def test_snapshot_validates() -> None:
    with pytest.raises(InputError):
        Snapshot(frames=(), step=0, reason="entry", heading=0.0)
    with pytest.raises(InputError):
        Snapshot(frames=(obs(),), step=0, reason="bogus", heading=0.0)  # type: ignore[arg-type]
