"""The sapnav-bt pytest plugin: registers the fixtures of :mod:`sapnav_bt.testing.fixtures`.

Installed packages get it automatically (entry point ``pytest11: sapnav_bt``); otherwise
enable it with ``pytest -p sapnav_bt.testing.plugin`` or ``pytest_plugins =
["sapnav_bt.testing.plugin"]`` in a root ``conftest.py``.
"""

from __future__ import annotations

from .fixtures import leaf_harness, sapnav_namespace, sim_episode, small_config

__all__ = ["leaf_harness", "sapnav_namespace", "sim_episode", "small_config"]
