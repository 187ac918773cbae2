"""Unit tests of the example leaf AvoidRoomType with mocked observations and fake services.

Run: ``pytest examples/test_my_behaviour.py`` (the sapnav-bt pytest plugin gives the
``leaf_harness`` fixture; without the installed entry point add ``-p sapnav_bt.testing.plugin``).
The fakes of ``sapnav_bt.testing`` satisfy the leaves' ports, so a leaf sees what it would see
in a running agent.
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

from py_trees.common import Status

from sapnav_bt.testing import FakeQSSR, FakeWorld, LeafHarness, make_candidate

sys.path.insert(0, str(Path(__file__).parent))
from custom_tree import AvoidRoomType

CAND = make_candidate(7, label="towel", centre=(2.0, 1.0))


def test_refuses_a_candidate_in_the_bathroom(leaf_harness: Any) -> None:
    world = FakeWorld(CAND)
    h: LeafHarness = leaf_harness(
        AvoidRoomType(room="bathroom"),
        candidate=7,
        world=world,
        qssr=FakeQSSR(room_type="bathroom"),
    )
    assert h.tick() == Status.FAILURE
    assert h.get("candidate") is None and "bathroom" in world.blacklisted[7]
    assert h.action is None  # a thinking leaf never acts


def test_accepts_a_candidate_elsewhere() -> None:
    world = FakeWorld(CAND)
    with LeafHarness(
        AvoidRoomType(), candidate=7, world=world, qssr=FakeQSSR(room_type="kitchen")
    ) as h:
        assert h.tick() == Status.SUCCESS and h.get("candidate") == 7
    assert not world.blacklisted


def test_fails_without_a_candidate() -> None:
    with LeafHarness(AvoidRoomType(), world=FakeWorld(), qssr=FakeQSSR()) as h:
        assert h.tick() == Status.FAILURE
