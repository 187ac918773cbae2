"""Tests of the benchmark summary, its bootstrap CIs, markdown, plots and the paper tables."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from sapnav_bt.eval.paper import NOTE, PAPER_TABLES, paper_variants, render_paper_tables
from sapnav_bt.eval.report import (
    bootstrap_ci,
    render_markdown,
    summarize,
    write_plots,
    write_summary,
)
from sapnav_bt.trees import tree_names


def _rec(variant: str, level: str, ok: bool, spl: float = 0.5, **kw: Any) -> dict[str, Any]:
    base: dict[str, Any] = {
        "variant": variant,
        "episode_id": f"{variant}-{level}-{kw.pop('i', 0)}",
        "granularity": level,
        "success": ok,
        "spl": spl if ok else 0.0,
        "soft_spl": 0.3,
        "steps": 100,
        "failure_cause": "success" if ok else "never_saw_target",
        "model_calls": {"detect": 100, "verify": 2},
        "diagnostics": {},
    }
    base.update(kw)
    return base


def test_bootstrap_ci_brackets_mean_and_is_deterministic() -> None:
    rng = np.random.default_rng(3)
    values = list(rng.random(40) > 0.6)
    lo, hi = bootstrap_ci([float(v) for v in values])
    mean = float(np.mean(values))
    assert lo <= mean <= hi and lo < hi
    assert bootstrap_ci([float(v) for v in values]) == (lo, hi)
    assert bootstrap_ci([float(v) for v in values], seed=1) != (lo, hi)
    assert bootstrap_ci([1.0]) == (1.0, 1.0)
    assert all(np.isnan(bootstrap_ci([])))
    # wider data spread → wider interval; constant data → zero width
    assert bootstrap_ci([0.5] * 10) == (0.5, 0.5)


def test_summary_rows_counts_and_diagnostics(tmp_path: Path) -> None:
    recs = [
        _rec("a", "scene", True, i=0),
        _rec("a", "scene", False, i=1),
        _rec(
            "a",
            "room",
            True,
            spl=1.0,
            diagnostics={
                "qssr": {
                    "segmentation_iou": 0.6,
                    "room_type_accuracy": 1.0,
                    "query_accuracy": None,
                },
                "avv": {
                    "candidates": 2,
                    "verified": 2,
                    "verification_correct": 1,
                    "accepted": 1,
                    "false_accepts": 1,
                    "repositions_per_candidate": 1.5,
                },
            },
        ),
        _rec("b", "scene", False, failure_cause="error", model_calls={}),
    ]
    s = summarize(recs, meta={"suite": "t"})
    assert s["variants"] == ["a", "b"]
    assert s["levels"] == ["scene", "room", "all"]
    a = s["by_variant"]["a"]
    assert a["all"]["episodes"] == 3 and a["scene"]["episodes"] == 2
    assert a["all"]["SR"] == 2 / 3 and a["scene"]["SR"] == 0.5
    assert a["all"]["SPL"] == (0.5 + 1.0) / 3
    assert a["all"]["model_calls_per_episode"] == 102.0
    assert a["all"]["failure_causes"]["success"] == 2
    assert a["scene"]["qssr"] is None
    q = a["room"]["qssr"]
    assert q["segmentation_iou"] == 0.6 and q["query_accuracy"] is None
    v = a["all"]["avv"]
    assert v["verification_accuracy"] == 0.5 and v["false_accept_rate"] == 1.0
    assert v["repositions_per_candidate"] == 1.5
    b = s["by_variant"]["b"]
    assert b["all"]["errors"] == 1 and b["room"]["episodes"] == 0 and b["room"]["SR"] is None
    js, md = write_summary(s, tmp_path)
    assert json.loads(js.read_text())["by_variant"]["a"]["all"]["episodes"] == 3
    text = md.read_text()
    assert "| a | 50.0 ± " in text and "## AVV diagnostics" in text and "## QSSR" in text
    assert "66.7" in render_markdown(s)
    pngs = write_plots(s, tmp_path)
    assert [p.name for p in pngs] == ["sr_by_level.png", "spl_by_level.png"]
    assert all(p.stat().st_size > 1000 for p in pngs)


def test_paper_tables_show_paper_and_our_numbers() -> None:
    assert set(paper_variants()) <= set(tree_names())
    assert set(paper_variants()) == {
        "vlfm",
        "sapnav",
        "sapnav-no-qssr",
        "sapnav-s3",
        "sapnav-s1s2",
        "sapnav-no-avv",
        "sapnav-se-vs",
        "sapnav-tv",
        "sapnav-vs-tv",
    }
    recs = [
        _rec(v, lv, ok, spl=0.25, i=i)
        for v in paper_variants()
        for lv in ("scene", "room", "region", "instance")
        for i, ok in enumerate((True, False))
    ]
    s = summarize(recs, meta={"suite": "smoke@v1", "profile": "realistic", "episodes": 8})
    md = render_paper_tables(s)
    assert NOTE in md
    assert "12.8 / 7.5" in md and "16.9 / 9.7" in md  # VLFM† Table 1
    assert "39.6 / 19.9" in md and "Qwen3-VL-235B" in md  # SAP-Nav Table 1
    assert "26.9 / 14.3" in md and "43.8 / 21.4" in md  # Table 3
    assert "24.5 / 16.2" in md and "49.7 / 23.1" in md  # Table 4 (HM3D-OVON)
    assert "50.0 / 12.5" in md  # ours: SR 1/2, SPL 0.25/2
    assert [t.key for t in PAPER_TABLES] == ["table1", "table3", "table4"]
    assert "–" in render_paper_tables(None)
