"""The README's quick start stays true: its main-job command runs (minus the install)."""

from __future__ import annotations

import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]


def _quickstart() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    block = re.search(r"## Quick start\s+```bash\n(.*?)```", text, re.S)
    assert block, "README must open with a quick start code block"
    return [line for line in block.group(1).splitlines() if line.strip()]


def test_quick_start_has_exactly_two_commands() -> None:
    lines = _quickstart()
    assert len(lines) == 2
    assert "pip install" in lines[0] and "sapnav " in lines[0]
    assert "pip install" in lines[1] and "pytest" in lines[1]
    ci = (ROOT / ".ci" / "run").read_text(encoding="utf-8")
    assert lines[1] in ci, ".ci/run must run the README's test command verbatim"


def test_main_job_runs(tmp_path: Path) -> None:
    main = _quickstart()[0]
    job = main.split("&&", 1)[1].strip()  # drop the install
    args = shlex.split(job)
    assert args[0] == "sapnav"
    exe = shutil.which("sapnav") or str(Path(sys.executable).with_name("sapnav"))
    if not Path(exe).exists():
        pytest.skip("sapnav console script not installed")
    proc = subprocess.run(
        [exe, *args[1:]], cwd=tmp_path, capture_output=True, text=True, timeout=600
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "success:" in proc.stdout and "SPL:" in proc.stdout and "model calls:" in proc.stdout
    assert (tmp_path / "out" / "run.png").exists()
