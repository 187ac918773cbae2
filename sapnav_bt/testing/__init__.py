"""Testing kit: synthetic observations, scripted services, and a harness to tick one leaf.

Use it to unit-test a behaviour without the simulator::

    from sapnav_bt.testing import FakeWorld, LeafHarness
    h = LeafHarness(InitialPanorama(turns=2), world=FakeWorld())
    assert h.tick() == Status.RUNNING and h.action == Action.TURN_LEFT

The fakes (:mod:`.fakes`) satisfy the service ports a leaf is typed against
(:mod:`sapnav_bt.blackboard.ports`): :class:`FakeWorld`, :class:`FakePerception`,
:class:`FakeQSSR` and :class:`FakeAVV` answer from scripts and record every call;
:func:`make_candidate` builds a real object candidate::

    world = FakeWorld(make_candidate(1, "lamp"), moves=[Action.MOVE_FORWARD])
    with LeafHarness(GoToAccepted(), world=world, accepted=1, ...) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
"""

from .fakes import (
    FakeAVV,
    FakeObjects,
    FakePerception,
    FakeQSSR,
    FakeWorld,
    PerceptionRequest,
    ScriptError,
    StepRequest,
    VerifyAnswer,
    make_candidate,
    make_frontier,
    make_view,
    make_viewpoint_choice,
    sufficiency_of,
)
from .harness import LeafHarness, tick_until
from .observations import box_detection, make_observation, pose, wall_depth, wall_observation

__all__ = [
    "FakeAVV",
    "FakeObjects",
    "FakePerception",
    "FakeQSSR",
    "FakeWorld",
    "LeafHarness",
    "PerceptionRequest",
    "ScriptError",
    "StepRequest",
    "VerifyAnswer",
    "box_detection",
    "make_candidate",
    "make_frontier",
    "make_observation",
    "make_view",
    "make_viewpoint_choice",
    "pose",
    "sufficiency_of",
    "tick_until",
    "wall_depth",
    "wall_observation",
]
