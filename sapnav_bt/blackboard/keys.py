"""The standard keys of a navigation agent's blackboard (registered in ``SCHEMA``).

Types are checked on every write. Leaves are listed by class name; ``runner`` is the episode
loop (``sapnav_bt.trees.agent.NavAgent``).
"""

from __future__ import annotations

from ..core.config import SapNavConfig
from ..core.types import Action, Goal, Observation
from .ports import AVVPort, PerceptionPort, QSSRPort, WorldPort
from .schema import SCHEMA, KeySpec

ACTING_LEAVES = (
    "InitialPanorama",
    "Explore",
    "Approach",
    "GoToAccepted",
    "RoomSnapshot",
    "GoToCandidateRoom",
    "ReconsiderSuspended",
    "Reposition",
    "StepBudget",
    "GiveUp",
)
PORT_KEYS = ("world", "perception", "qssr", "avv")
"""Keys that hold services (ports); the rest hold data."""


def _register() -> None:
    specs = [
        KeySpec(
            "observation",
            "Observation",
            "the observation of this step",
            writers=("runner",),
            types=(Observation,),
            runner_only=True,
        ),
        KeySpec(
            "step",
            "int",
            "index of this step (0 at reset)",
            writers=("runner",),
            types=(int,),
            runner_only=True,
        ),
        KeySpec(
            "instruction",
            "str",
            "the instruction text",
            writers=("runner",),
            types=(str,),
            runner_only=True,
        ),
        KeySpec(
            "goal",
            "Goal",
            "the parsed goal (category, room, region, attributes)",
            writers=("runner",),
            types=(Goal,),
            runner_only=True,
        ),
        KeySpec(
            "config",
            "SapNavConfig",
            "all settings",
            writers=("runner",),
            types=(SapNavConfig,),
            runner_only=True,
        ),
        KeySpec(
            "action",
            "Action | None",
            "the one action of this tick; the runner clears it before each tick",
            writers=("runner", *ACTING_LEAVES, "*"),
            types=(Action,),
        ),
        KeySpec(
            "perception",
            "PerceptionPort",
            "the perception models (counted, cached)",
            writers=("runner",),
            types=(PerceptionPort,),
            runner_only=True,
        ),
        KeySpec(
            "world",
            "WorldPort",
            "agent-side maps, planner and controller (sapnav_bt.mapping.world)",
            writers=("runner",),
            types=(WorldPort,),
            runner_only=True,
        ),
        KeySpec(
            "candidate",
            "int | None",
            "id of the object-map candidate under consideration",
            writers=("DetectCandidate", "Blacklist", "runner"),
            types=(int,),
        ),
        KeySpec(
            "accepted",
            "int | None",
            "id of the accepted target candidate",
            writers=("Verify", "AcceptCandidate", "GoToAccepted", "runner"),
            types=(int,),
        ),
        KeySpec(
            "frontier",
            "int | None",
            "id of the frontier being explored",
            writers=("Explore", "runner"),
            types=(int,),
        ),
        KeySpec(
            "stop_reason",
            "str | None",
            "why the agent called STOP",
            writers=("Approach", "GoToAccepted", "StepBudget", "GiveUp", "runner"),
            types=(str,),
        ),
        KeySpec(
            "panorama",
            "list[Observation]",
            "frames of the initial panorama (the start room's snapshot v0)",
            writers=("InitialPanorama", "runner"),
            types=(list,),
        ),
        KeySpec(
            "qssr",
            "QSSRPort",
            "the QSSR service (None in trees without QSSR)",
            writers=("runner",),
            types=(QSSRPort,),
            runner_only=True,
        ),
        KeySpec(
            "avv",
            "AVVPort",
            "the AVV service (None in trees without AVV)",
            writers=("runner",),
            types=(AVVPort,),
            runner_only=True,
        ),
        KeySpec(
            "verify_with",
            "VerificationView | None",
            "the view the current candidate is to be verified with",
            writers=("SufficiencyCheck", "UseBestView", "UseCurrentView", "runner"),
        ),
        KeySpec(
            "rejection",
            "str | None",
            "why the current candidate was just rejected (SpatialQuery, Verify); the Blacklist "
            "leaf records it and clears it",
            writers=("SpatialQuery", "Verify", "Blacklist", "runner"),
            types=(str,),
        ),
        KeySpec(
            "pending_query",
            "int | None",
            "candidate whose room is not known yet (go closer to find out)",
            writers=("SpatialQuery", "GoToCandidateRoom", "runner"),
            types=(int,),
        ),
        KeySpec(
            "events",
            "list[str]",
            "notable events of this episode (for logs and viz)",
            writers=("*",),
            types=(list,),
        ),
    ]
    for s in specs:
        SCHEMA.register(s)


_register()
