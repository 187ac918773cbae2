"""Testing kit: synthetic observations, scripted services, and a harness to tick one leaf.

Use it to unit-test a behaviour without the simulator::

    from sapnav_bt.testing import LeafHarness, wall_observation
    h = LeafHarness(InitialPanorama(turns=2), world=object())
    assert h.tick() == Status.RUNNING and h.action == Action.TURN_LEFT
"""

from .harness import LeafHarness, tick_until
from .observations import box_detection, make_observation, pose, wall_depth, wall_observation

__all__ = [
    "LeafHarness",
    "box_detection",
    "make_observation",
    "pose",
    "tick_until",
    "wall_depth",
    "wall_observation",
]
