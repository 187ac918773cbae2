"""The paper's result tables beside ours (``sapnav bench --paper-tables``).

Hard-coded from the SAP-Nav paper (its Tables 1–4):

* Table 1 — LangMap, concise descriptions: VLFM† (BLIP-2) and SAP-Nav with
  Qwen3-VL-235B-A22B-thinking, SR / SPL on single-goal (all levels) and per level;
* Table 3 — QSSR ablation (S1, S2, S3) on the room and region levels;
* Table 4 — AVV ablation (SE, VS, TV) on every LangMap level and HM3D-OVON.

Each paper row maps to one of our tree variants (``sapnav_bt.trees``).  Our numbers come from
the embedded simulator with simulated perception; they are not comparable in absolute value.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

NOTE = (
    "paper numbers are HM3D/LangMap results with real models; ours are the embedded simulator "
    "with simulated perception — not comparable in absolute value; compare the ordering and "
    "the gaps"
)

PaperCells = dict[str, tuple[float, float]]  # column -> (SR, SPL), percent


@dataclass(frozen=True)
class PaperRow:
    """One row of a paper table: its label, our variant that reproduces it, the paper's cells."""

    label: str
    variant: str
    cells: PaperCells


@dataclass(frozen=True)
class PaperTable:
    """A paper table: title, column keys (``all`` = single-goal, a level, or ``hm3d-ovon``)."""

    key: str
    title: str
    columns: tuple[str, ...]
    rows: tuple[PaperRow, ...]
    caption: str = ""


_LANGMAP = ("all", "scene", "room", "region", "instance")

TABLE1 = PaperTable(
    key="table1",
    title="Table 1 — LangMap (concise descriptions), SR / SPL",
    columns=_LANGMAP,
    rows=(
        PaperRow(
            "VLFM† (BLIP-2)",
            "vlfm",
            {
                "all": (12.8, 7.5),
                "scene": (16.9, 9.7),
                "room": (15.3, 8.9),
                "region": (11.6, 6.7),
                "instance": (9.9, 6.1),
            },
        ),
        PaperRow(
            "SAP-Nav (Qwen3-VL-235B-A22B-thinking)",
            "sapnav",
            {
                "all": (39.6, 19.9),
                "scene": (43.7, 22.5),
                "room": (47.7, 23.7),
                "region": (43.8, 21.4),
                "instance": (26.8, 14.0),
            },
        ),
    ),
    caption="SAP-Nav row: the paper's Qwen3-VL-235B-A22B-thinking VLM (its best); the paper also "
    "reports Qwen2.5-VL-7B (29.4 / 11.2) and Qwen3.5-9B (36.6 / 18.8) single-goal.",
)

TABLE3 = PaperTable(
    key="table3",
    title="Table 3 — QSSR ablation (room and region levels), SR / SPL",
    columns=("room", "region"),
    rows=(
        PaperRow(
            "none (no QSSR)", "sapnav-no-qssr", {"room": (26.9, 14.3), "region": (32.3, 17.0)}
        ),
        PaperRow("S3", "sapnav-s3", {"room": (39.4, 20.2), "region": (37.2, 16.6)}),
        PaperRow("S1 + S2", "sapnav-s1s2", {"room": (45.8, 23.2), "region": (42.3, 19.8)}),
        PaperRow(
            "S1 + S2 + S3 (SAP-Nav)", "sapnav", {"room": (47.7, 23.7), "region": (43.8, 21.4)}
        ),
    ),
)

TABLE4 = PaperTable(
    key="table4",
    title="Table 4 — AVV ablation (LangMap levels and HM3D-OVON), SR / SPL",
    columns=(*_LANGMAP, "hm3d-ovon"),
    rows=(
        PaperRow(
            "none (no AVV)",
            "sapnav-no-avv",
            {
                "all": (24.1, 12.2),
                "scene": (12.8, 7.2),
                "room": (38.3, 20.7),
                "region": (40.0, 18.9),
                "instance": (3.5, 1.7),
                "hm3d-ovon": (24.5, 16.2),
            },
        ),
        PaperRow(
            "SE + VS",
            "sapnav-se-vs",
            {
                "all": (29.8, 15.7),
                "scene": (17.6, 10.9),
                "room": (39.8, 20.7),
                "region": (40.5, 20.4),
                "instance": (17.7, 9.6),
                "hm3d-ovon": (31.1, 17.5),
            },
        ),
        PaperRow(
            "TV",
            "sapnav-tv",
            {
                "all": (36.0, 19.2),
                "scene": (33.1, 19.9),
                "room": (44.0, 22.7),
                "region": (42.5, 22.0),
                "instance": (25.0, 13.4),
                "hm3d-ovon": (46.8, 26.2),
            },
        ),
        PaperRow(
            "VS + TV",
            "sapnav-vs-tv",
            {
                "all": (39.2, 17.6),
                "scene": (43.5, 20.3),
                "room": (46.8, 21.4),
                "region": (44.0, 17.6),
                "instance": (26.3, 13.1),
                "hm3d-ovon": (49.4, 22.0),
            },
        ),
        PaperRow(
            "SE + VS + TV (SAP-Nav)",
            "sapnav",
            {
                "all": (39.6, 19.9),
                "scene": (43.7, 22.5),
                "room": (47.7, 23.7),
                "region": (43.8, 21.4),
                "instance": (26.8, 14.0),
                "hm3d-ovon": (49.7, 23.1),
            },
        ),
    ),
    caption="HM3D-OVON has no counterpart in the embedded simulator (ours: –).",
)

PAPER_TABLES: tuple[PaperTable, ...] = (TABLE1, TABLE3, TABLE4)

_COLUMN_LABEL = {
    "all": "single-goal (all)",
    "scene": "scene",
    "room": "room",
    "region": "region",
    "instance": "instance",
    "hm3d-ovon": "HM3D-OVON",
}


def paper_variants() -> list[str]:
    """Every variant the paper tables need, in first-use order."""
    return list(dict.fromkeys(r.variant for t in PAPER_TABLES for r in t.rows))


def _ours(summary: Mapping[str, Any] | None, variant: str, column: str) -> str:
    if summary is None:
        return "–"
    row = (summary.get("by_variant") or {}).get(variant, {}).get(column)
    if not row or row.get("SR") is None:
        return "–"
    return f"{100.0 * row['SR']:.1f} / {100.0 * row['SPL']:.1f}"


def render_table(table: PaperTable, summary: Mapping[str, Any] | None) -> str:
    """One paper table in markdown: per row, the paper's SR / SPL and ours for each column."""
    header = ["row", "variant"]
    for c in table.columns:
        header += [f"{_COLUMN_LABEL[c]} paper", f"{_COLUMN_LABEL[c]} ours"]
    lines = [f"### {table.title}", ""]
    lines.append("| " + " | ".join(header) + " |")
    lines.append("|" + "|".join("---" for _ in header) + "|")
    for row in table.rows:
        cells = [row.label, f"`{row.variant}`"]
        for c in table.columns:
            p = row.cells.get(c)
            cells.append("–" if p is None else f"{p[0]:.1f} / {p[1]:.1f}")
            cells.append(_ours(summary, row.variant, c))
        lines.append("| " + " | ".join(cells) + " |")
    if table.caption:
        lines += ["", table.caption]
    return "\n".join(lines)


def render_paper_tables(
    summary: Mapping[str, Any] | None, tables: Sequence[PaperTable] = PAPER_TABLES
) -> str:
    """``paper_tables.md``: the note, then each table (SR / SPL in percent)."""
    meta = (summary or {}).get("meta") or {}
    head = ["# The paper's tables beside ours", "", f"**Note:** {NOTE}.", ""]
    if meta:
        head += [
            f"Ours: suite `{meta.get('suite', '?')}`, perception profile "
            f"`{meta.get('profile', '?')}`, {meta.get('episodes', '?')} episodes. "
            "Cells are SR / SPL in percent.",
            "",
        ]
    body = "\n\n".join(render_table(t, summary) for t in tables)
    return "\n".join(head) + "\n" + body + "\n"


def write_paper_tables(summary: Mapping[str, Any] | None, out_dir: str | Path) -> Path:
    """Write ``<out_dir>/paper_tables.md`` and return its path."""
    path = Path(out_dir) / "paper_tables.md"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(render_paper_tables(summary), encoding="utf-8")
    return path
