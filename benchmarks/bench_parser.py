"""Time the rule-based instruction parser and score it on the corpus, per level.

Run: ``PYTHONPATH=. .venv/bin/python benchmarks/bench_parser.py``. It parses every instruction
of ``tests/perception/data/instructions.yaml`` (issue 14's corpus: LangMap's templates and
free forms) and prints a markdown table of per-level accuracy (the tuning part and the
held-out part apart) and the time per instruction: "cold" is the first parse of each text by
a fresh parser (inflect's singular forms not yet cached; tables built before timing), "warm"
the median over repeated passes. Pinned to one core where the OS allows.
"""

from __future__ import annotations

import contextlib
import importlib.util
import logging
import os
import statistics
import sys
import time
from pathlib import Path
from types import ModuleType

from sapnav_bt.core.errors import SapNavError
from sapnav_bt.perception import parser as parser_module
from sapnav_bt.perception.parser import RuleBasedParser

ROOT = Path(__file__).resolve().parents[1]
PASSES = 20
log = logging.getLogger("bench_parser")


def _corpus() -> ModuleType:
    path = ROOT / "tests" / "perception" / "parse_corpus.py"
    spec = importlib.util.spec_from_file_location("parse_corpus", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["parse_corpus"] = mod
    spec.loader.exec_module(mod)
    return mod


def _pin() -> None:
    if hasattr(os, "sched_setaffinity"):
        with contextlib.suppress(OSError):
            os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})


def main() -> None:
    """Print the accuracy and speed tables (stdout is the report)."""
    _pin()
    corpus = _corpus()
    items = corpus.load_corpus()
    texts = [i.text for i in items]

    # cold: fresh parser and empty inflect caches; the vocabulary tables are built first
    parser_module.singular.cache_clear()
    parser_module.plural.cache_clear()
    t0 = time.perf_counter()
    p = RuleBasedParser()
    p.parse("Find the sofa")
    build_ms = (time.perf_counter() - t0) * 1e3
    cold: list[float] = []
    for t in texts:
        s = time.perf_counter()
        try:
            p.parse(t)
        except SapNavError:  # a failing parse is timed too
            log.debug("parse failed: %s", t)
        cold.append((time.perf_counter() - s) * 1e3)
    warm: list[float] = []
    for _ in range(PASSES):
        for t in texts:
            s = time.perf_counter()
            with contextlib.suppress(SapNavError):
                p.parse(t)
            warm.append((time.perf_counter() - s) * 1e3)

    out = sys.stdout
    out.write("| part | scene | room | region | instance | all |\n|---|---|---|---|---|---|\n")
    for name, held in (("tuning", False), ("held out", True)):
        part = [i for i in items if (i.section == "held_out") == held]
        per, _ = corpus.score(p.parse, part)
        cells = [f"{ok}/{n} ({100 * ok / n:.1f} %)" for ok, n in per.values()]
        ok_all = sum(ok for ok, _ in per.values())
        n_all = sum(n for _, n in per.values())
        out.write(f"| {name} | {' | '.join(cells)} | {ok_all}/{n_all} "
                  f"({100 * ok_all / n_all:.1f} %) |\n")  # fmt: skip
    q = statistics.quantiles
    out.write(
        f"\n{len(texts)} instructions; tables built in {build_ms:.1f} ms\n\n"
        "| per instruction (ms) | median | p90 | p99 | max |\n|---|---|---|---|---|\n"
        + "".join(
            f"| {name} | {statistics.median(ts):.3f} | {q(ts, n=10)[-1]:.3f} | "
            f"{q(ts, n=100)[-1]:.3f} | {max(ts):.3f} |\n"
            for name, ts in (("cold", cold), ("warm", warm))
        )
    )


if __name__ == "__main__":
    main()
