"""Every example runs (as a subprocess, small camera and few steps)."""

from __future__ import annotations

import subprocess
import sys
from importlib import metadata
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = ROOT / "examples"


def _plugin_args() -> list[str]:
    """``-p sapnav_bt.testing.plugin`` unless the installed entry point already loads it."""
    eps = metadata.entry_points(group="pytest11")
    return [] if any(ep.name == "sapnav_bt" for ep in eps) else ["-p", "sapnav_bt.testing.plugin"]


def _run(*args: str) -> str:
    proc = subprocess.run(
        [sys.executable, *args], cwd=ROOT, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    return proc.stdout


def test_custom_tree_runs() -> None:
    out = _run("examples/custom_tree.py", "--steps", "40")
    assert "--> AvoidRoomType" in out and "tree sapnav + AvoidRoomType:" in out
    assert "success" in out


def test_record_episode_writes_an_rrd(tmp_path: Path) -> None:
    rrd = tmp_path / "ep.rrd"
    out = _run("examples/record_episode.py", str(rrd), "--steps", "20")
    assert rrd.exists() and rrd.stat().st_size > 0 and "wrote" in out


def test_example_pytest_file_passes() -> None:
    out = _run("-m", "pytest", "-q", *_plugin_args(), "examples/test_my_behaviour.py")
    assert "3 passed" in out


@pytest.mark.parametrize("name", ["custom_tree.py", "record_episode.py", "test_my_behaviour.py"])
def test_examples_are_not_collected_by_the_main_run(name: str) -> None:
    assert (EXAMPLES / name).exists()
    import tomllib

    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert cfg["tool"]["pytest"]["ini_options"]["testpaths"] == ["tests"]
