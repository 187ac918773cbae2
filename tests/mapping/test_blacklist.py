"""Rejected candidates stay rejected, by id and by position (re-detections cost no queries)."""

from __future__ import annotations

from sapnav_bt.mapping.blacklist import Blacklist


def test_blacklist_by_id_and_position() -> None:
    b = Blacklist(radius=0.5)
    b.add(3, "chair", 1.0, 2.0, "verification: not a chair", step=7)
    assert b.contains(3)
    assert b.reason(3) == "verification: not a chair"
    # a new candidate id for the same object (re-detected nearby) is still rejected
    assert b.contains(9, "chair", (1.3, 2.2))
    # ... but not another label there, nor the same label far away
    assert not b.contains(9, "lamp", (1.3, 2.2))
    assert not b.contains(9, "chair", (3.0, 2.0))
    assert len(b) == 1
    b.clear()
    assert not b.contains(3)
