"""Blacklist of rejected candidates: by id, and by position so re-detections stay rejected.

A candidate rejected by verification (or unreachable) is remembered with its position and
the reason. A later candidate of the same label whose centre lies within ``radius`` of a
blacklisted one is treated as blacklisted too, so no new model queries are spent on it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field


@dataclass(frozen=True)
class BlacklistEntry:
    """One rejected candidate."""

    candidate_id: int
    label: str
    x: float
    y: float
    reason: str
    step: int


@dataclass
class Blacklist:
    """Rejected candidates of one episode."""

    radius: float = 0.5
    entries: dict[int, BlacklistEntry] = field(default_factory=dict)

    def add(
        self, candidate_id: int, label: str, x: float, y: float, reason: str, step: int = 0
    ) -> BlacklistEntry:
        """Reject a candidate."""
        entry = BlacklistEntry(candidate_id, label, x, y, reason, step)
        self.entries[candidate_id] = entry
        return entry

    def contains(
        self, candidate_id: int, label: str | None = None, xy: tuple[float, float] | None = None
    ) -> bool:
        """Whether a candidate (or one of the same label near ``xy``) was rejected."""
        if candidate_id in self.entries:
            return True
        if xy is None:
            return False
        return any(
            (label is None or e.label == label)
            and math.hypot(e.x - xy[0], e.y - xy[1]) <= self.radius
            for e in self.entries.values()
        )

    def reason(self, candidate_id: int) -> str | None:
        """Why a candidate was rejected."""
        e = self.entries.get(candidate_id)
        return e.reason if e else None

    def clear(self) -> None:
        """Forget everything (a new episode)."""
        self.entries.clear()

    def __len__(self) -> int:
        return len(self.entries)
