"""Killing ``sapnav bench`` at an arbitrary moment and resuming loses and duplicates nothing.

A real subprocess runs ``sapnav bench --suite smoke --variants vlfm --workers 1``; it is
SIGKILLed as soon as ``results.jsonl`` holds at least two lines (so mid-episode, possibly
mid-write), then rerun with ``--resume``.  The final results must equal, record for record
(minus ``wall_time_s``), those of an uninterrupted run: no line lost, none duplicated, every
line valid JSON.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import _tally  # tests/_tally.py, loaded by the root conftest
import pytest

from sapnav_bt.eval.bench import read_results

SAPNAV = Path(sys.executable).with_name("sapnav")


def _cmd(out: Path, *extra: str) -> list[str]:
    exe = [str(SAPNAV)] if SAPNAV.is_file() else [sys.executable, "-m", "sapnav_bt.cli"]
    return [
        *exe,
        "bench",
        "--suite",
        "smoke",
        "--variants",
        "vlfm",
        "--workers",
        "1",
        "--out",
        str(out),
        "--quiet",
        *extra,
    ]


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env.update(MPLBACKEND="Agg", OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    return env


def _lines(path: Path) -> int:
    try:
        return path.read_bytes().count(b"\n")
    except OSError:
        return 0


def test_sigkill_mid_run_then_resume_matches_uninterrupted(
    tmp_path: Path,
    smoke_vlfm_reference: dict[tuple[str, str], str],
    comparable: Callable[[list[dict[str, Any]]], dict[tuple[str, str], str]],
) -> None:
    killed = tmp_path / "killed"
    results = killed / "results.jsonl"
    proc = subprocess.Popen(
        _cmd(killed), env=_env(), stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    try:
        deadline = time.monotonic() + 240
        while _lines(results) < 2:
            if proc.poll() is not None:
                pytest.fail(f"bench ended before the kill: {proc.stderr.read()!r}")  # type: ignore[union-attr]
            if time.monotonic() > deadline:
                pytest.fail("bench wrote fewer than 2 results in 240 s")
            time.sleep(0.05)
        os.kill(proc.pid, signal.SIGKILL)
        _tally.add("process signal", "SIGKILL mid-run")
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        if proc.stderr is not None:
            proc.stderr.close()
    assert proc.returncode == -signal.SIGKILL
    before, _ = read_results(results)
    assert 2 <= len(before) < 8, "the kill must land mid-run"

    done = subprocess.run(
        _cmd(killed, "--resume"), env=_env(), capture_output=True, text=True, timeout=400
    )
    assert done.returncode == 0, done.stderr[-2000:]
    assert f"skipped {len(before)} already done" in done.stdout

    text = results.read_text(encoding="utf-8")
    after = [json.loads(line) for line in text.splitlines()]  # every line valid JSON
    keys = [(r["variant"], r["episode_id"]) for r in after]
    assert len(keys) == len(set(keys)) == 8, "nothing lost, nothing duplicated"

    assert comparable(after) == smoke_vlfm_reference  # the uninterrupted run's records
    summary = json.loads((killed / "summary.json").read_text())
    assert summary["by_variant"]["vlfm"]["all"]["episodes"] == 8
