"""The sapnav-bt pytest plugin: its fixtures, used directly and through ``-p``/entry point."""

from __future__ import annotations

import subprocess
import sys
from importlib import metadata
from pathlib import Path

from py_trees.common import Status

from sapnav_bt.behaviours.explore import InitialPanorama
from sapnav_bt.blackboard import SCHEMA, TypedClient
from sapnav_bt.core.types import Action, Granularity
from sapnav_bt.testing.fixtures import (  # the plugin's fixtures, imported into this module
    leaf_harness,
    sapnav_namespace,
    sim_episode,
    small_config,
)

__all__ = ["leaf_harness", "sapnav_namespace", "sim_episode", "small_config"]
ROOT = Path(__file__).resolve().parents[2]


def test_namespace_is_fresh(sapnav_namespace: str) -> None:
    bb = TypedClient("runner", sapnav_namespace, reads=("step",), writes=("step",))
    assert bb.get("step") is None
    bb.set("step", 3)
    assert bb.get("step") == 3
    assert "step" in SCHEMA.keys


def test_leaf_harness_factory(leaf_harness) -> None:  # type: ignore[no-untyped-def]
    h = leaf_harness(InitialPanorama(turns=2))
    assert h.tick() == Status.RUNNING and h.action == Action.TURN_LEFT


def test_small_config_and_sim_episode(small_config, sim_episode) -> None:  # type: ignore[no-untyped-def]
    assert (small_config.camera.width, small_config.camera.height) == (160, 120)
    ep = sim_episode(7, "room", max_steps=30)
    assert ep.granularity == Granularity.ROOM and ep.max_steps == 30
    assert ep.house.seed == 7


PLUGIN_TEST = """
from py_trees.common import Status
from sapnav_bt.behaviours.explore import InitialPanorama

def test_fixtures(sapnav_namespace, leaf_harness, small_config, sim_episode):
    assert sapnav_namespace.startswith("/")
    h = leaf_harness(InitialPanorama(turns=1))
    assert h.tick() == Status.RUNNING
    assert small_config.camera.width == 160
    assert sim_episode(7, "scene", max_steps=5).max_steps == 5
"""


def test_plugin_registers_the_fixtures(tmp_path: Path) -> None:
    (tmp_path / "test_uses_plugin.py").write_text(PLUGIN_TEST)
    installed = any(ep.name == "sapnav_bt" for ep in metadata.entry_points(group="pytest11"))
    args = [] if installed else ["-p", "sapnav_bt.testing.plugin"]
    proc = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", *args, str(tmp_path)],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "1 passed" in proc.stdout


def test_pyproject_declares_the_entry_point() -> None:
    import tomllib

    cfg = tomllib.loads((ROOT / "pyproject.toml").read_text())
    assert cfg["project"]["entry-points"]["pytest11"]["sapnav_bt"] == "sapnav_bt.testing.plugin"
