"""A process that closes its rosbridge link and exits at once must not lose its last commands.

roslibpy sends from a daemon network thread: ``publish`` and ``Ros.close`` only queue work
there. Before ``RoslibpyLink.close`` waited for the closing handshake, a process exiting right
after it (``sapnav robot`` after Ctrl-C) lost the queued zero twists in 10 of 10 tries here,
and the robot kept its last (turning) command.
"""

from __future__ import annotations

import subprocess
import sys
import time

import pytest


def test_the_zero_twists_before_close_reach_the_robot_when_the_process_exits() -> None:
    pytest.importorskip("roslibpy")
    pytest.importorskip("websockets")
    from sapnav_bt.core.config import SapNavConfig
    from sapnav_bt.eval.rosbridge_server import LoopbackRosbridge
    from sapnav_bt.robot.profile import RobotProfile
    from sapnav_bt.sim.env import SimEnv
    from sapnav_bt.sim.episodes import generate_episodes
    from sapnav_bt.sim.generator import generate_house

    cfg = SapNavConfig()
    episode = generate_episodes(generate_house(1), 1, seed=0, config=cfg)[0]
    server = LoopbackRosbridge(SimEnv(cfg), episode, RobotProfile()).start()
    client = f"""
from sapnav_bt.robot import codecs
from sapnav_bt.robot.link import RoslibpyLink
link = RoslibpyLink({server.url!r})
for _ in range(20):
    link.publish("/cmd_vel", "geometry_msgs/msg/Twist", codecs.encode_twist(0.0, 0.5))
for _ in range(3):
    link.publish("/cmd_vel", "geometry_msgs/msg/Twist", codecs.encode_twist(0.0, 0.0))
link.close()
"""  # and the interpreter exits at once, as after Ctrl-C
    try:
        for attempt in range(3):
            server.twists.clear()
            done = subprocess.run(
                [sys.executable, "-c", client], capture_output=True, text=True, timeout=60
            )
            assert done.returncode == 0, done.stderr
            deadline = time.monotonic() + 2.0  # anything still in flight has arrived by then
            while time.monotonic() < deadline and len(server.twists) < 23:
                time.sleep(0.02)
            got = [(v, w) for _, v, w in server.twists]
            assert len(got) == 23 and got[-1] == (0.0, 0.0), f"try {attempt}: received {got}"
    finally:
        server.stop()
