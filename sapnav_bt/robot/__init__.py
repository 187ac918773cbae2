"""The robot bridge: a ROS 2 robot over rosbridge as a ``NavEnv``, and ROS 2 bag replay.

Agent-side (it never imports the simulator): :mod:`.profile` (the robot profile YAML),
:mod:`.codecs` (ROS messages ↔ numpy, pure), :mod:`.sync` (timestamp synchronisation),
:mod:`.link` (the rosbridge connection: ``roslibpy``, or the built-in CBOR client),
:mod:`.env` (``RobotEnv``: actions, watchdog, e-stop), :mod:`.bag` (reading and writing ROS 2
bags with ``rosbags``, and open-loop replay). ``roslibpy``, ``rosbags`` and ``websockets`` are
the ``ros`` extra; every module imports without them and says how to install them when they
are needed. See ``docs/robot.md``.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .env import RobotEnv
    from .link import RoslibpyLink, RosLink, WebsocketLink, make_link
    from .profile import RobotProfile, example_profile_path, load_profile
    from .sync import Frame, FrameSynchronizer

_LAZY = {
    "Frame": ".sync",
    "FrameSynchronizer": ".sync",
    "RobotEnv": ".env",
    "RobotProfile": ".profile",
    "RosLink": ".link",
    "RoslibpyLink": ".link",
    "WebsocketLink": ".link",
    "make_link": ".link",
    "example_profile_path": ".profile",
    "load_profile": ".profile",
}

__all__ = [
    "Frame",
    "FrameSynchronizer",
    "RobotEnv",
    "RobotProfile",
    "RosLink",
    "RoslibpyLink",
    "WebsocketLink",
    "example_profile_path",
    "load_profile",
    "make_link",
]


def __getattr__(name: str) -> Any:
    """Import an exported name on first use."""
    module = _LAZY.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return getattr(importlib.import_module(module, __name__), name)


def __dir__() -> list[str]:
    return sorted([*globals(), *_LAZY])
