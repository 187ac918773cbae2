"""What the reliability tests actually tried in this run, counted as they run.

Fuzz tests count each input they feed a parser, fake model servers count each fault they
serve, process tests count each signal they send. The root ``conftest.py`` prints the totals
at the end of the run (``reliability figures (counted in this run): …``), and
docs/reliability.md quotes those lines, never the tests' ``max_examples`` settings.
"""

from __future__ import annotations

from collections import Counter

COUNTS: Counter[tuple[str, str]] = Counter()
"""``(group, kind) -> n``; groups: ``bad input``, ``server fault``, ``process signal``."""


def add(group: str, kind: str, n: int = 1) -> None:
    """Count ``n`` of ``kind`` in ``group`` (thread-safe enough: ``Counter`` updates under the GIL
    from handler threads are a read-modify-write, so servers count under their own lock)."""
    COUNTS[(group, kind)] += n


def summary_lines() -> list[str]:
    """One line per group, ``group: total (kind n, kind n, …)``, kinds by count."""
    lines = []
    for group in sorted({g for g, _ in COUNTS}):
        kinds = sorted(((k, n) for (g, k), n in COUNTS.items() if g == group), key=lambda x: -x[1])
        total = sum(n for _, n in kinds)
        lines.append(f"{group}: {total} (" + ", ".join(f"{k} {n}" for k, n in kinds) + ")")
    return lines
