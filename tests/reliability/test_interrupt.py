"""SIGTERM (and Ctrl-C) stop a bench cleanly: its workers end, it says how to resume, and
the resume finishes the run with the same records as an uninterrupted one."""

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


def _children(pid: int) -> set[int]:
    out = subprocess.run(["ps", "-o", "pid=", "--ppid", str(pid)], capture_output=True, text=True)
    return {int(x) for x in out.stdout.split()}


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as fh:  # a zombie counts as ended
        return fh.read().split()[2] != "Z"


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="needs /proc")
def test_sigterm_ends_the_workers_and_says_how_to_resume(
    tmp_path: Path,
    smoke_vlfm_reference: dict[tuple[str, str], str],
    comparable: Callable[[list[dict[str, Any]]], dict[tuple[str, str], str]],
) -> None:
    out = tmp_path / "bench"
    cmd = [
        sys.executable, "-m", "sapnav_bt.cli", "bench", "--suite", "smoke",
        "--variants", "vlfm", "--workers", "2", "--out", str(out), "--quiet",
    ]  # fmt: skip
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 120
    workers: set[int] = set()
    while time.monotonic() < deadline and len(workers) < 2:
        time.sleep(0.5)
        # the spawn pool's workers (and its resource tracker) are the bench's children
        workers = {
            c for c in _children(proc.pid) if "spawn_main" in Path(f"/proc/{c}/cmdline").read_text()
        }
    assert workers, "the bench never started its workers"
    proc.send_signal(signal.SIGTERM)
    _tally.add("process signal", "SIGTERM mid-run")
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130
    assert "interrupted" in err and "--resume" in err and "Traceback" not in err
    time.sleep(1.5)
    assert not any(_alive(w) for w in workers), "workers left running after SIGTERM"
    # the resume completes the run
    done = subprocess.run([*cmd, "--resume"], capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    records = [json.loads(x) for x in (out / "results.jsonl").read_text().splitlines()]
    assert len({(r["variant"], r["episode_id"]) for r in records}) == len(records) == 8
    assert comparable(records) == smoke_vlfm_reference  # identical to an uninterrupted run
