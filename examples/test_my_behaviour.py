"""Unit tests of the example leaf AvoidRoomType with mocked observations and services.

Run: ``pytest examples/test_my_behaviour.py`` (the sapnav-bt pytest plugin gives the
``leaf_harness`` fixture; without the installed entry point add ``-p sapnav_bt.testing.plugin``).
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np
from py_trees.common import Status

from sapnav_bt.testing import LeafHarness, pose, wall_observation

sys.path.insert(0, str(Path(__file__).parent))
from custom_tree import AvoidRoomType


@dataclass
class FakeWorld:
    """Just what AvoidRoomType calls: objects.get and blacklist."""

    cands: dict[int, Any]
    rejected: dict[int, str] = field(default_factory=dict)

    @property
    def objects(self) -> Any:
        return SimpleNamespace(get=self.cands.get)

    def blacklist(self, cid: int, reason: str) -> None:
        self.rejected[cid] = reason


def fake_qssr(room_type: str | None) -> Any:
    answer = SimpleNamespace(room_type=room_type, candidates=frozenset({room_type} - {None}))
    return SimpleNamespace(query=SimpleNamespace(room_type_of=lambda rows, cols: answer))


CAND = SimpleNamespace(rows=np.array([1, 2]), cols=np.array([3, 4]))


def test_refuses_a_candidate_in_the_bathroom(leaf_harness: Any) -> None:
    world = FakeWorld({7: CAND})
    h: LeafHarness = leaf_harness(
        AvoidRoomType(room="bathroom"),
        candidate=7,
        world=world,
        qssr=fake_qssr("bathroom"),
        observation=wall_observation(2.0, at=pose(1.0, 1.0)),
    )
    assert h.tick() == Status.FAILURE
    assert h.get("candidate") is None and "bathroom" in world.rejected[7]
    assert h.action is None  # a thinking leaf never acts


def test_accepts_a_candidate_elsewhere_or_without_qssr() -> None:
    world = FakeWorld({7: CAND})
    with LeafHarness(AvoidRoomType(), candidate=7, world=world, qssr=fake_qssr("kitchen")) as h:
        assert h.tick() == Status.SUCCESS and h.get("candidate") == 7
    with LeafHarness(AvoidRoomType(), candidate=7, world=world, qssr=None) as h:
        assert h.tick() == Status.SUCCESS
    assert not world.rejected


def test_fails_without_a_candidate() -> None:
    with LeafHarness(AvoidRoomType(), world=FakeWorld({}), qssr=fake_qssr(None)) as h:
        assert h.tick() == Status.FAILURE
