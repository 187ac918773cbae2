"""A new leaf, registered, in a custom mission tree, run in the embedded simulator.

``AvoidRoomType`` refuses object candidates that QSSR places in a named room type (say, you
never want the robot to pick the bathroom's towel). It sits in the candidate check, right
after ``DetectCandidate``, like the built-in ``SpatialQuery``.

Run: ``python examples/custom_tree.py [--avoid bathroom] [--steps 80] [--yaml]``
(``--yaml`` builds the same tree from ``examples/yaml_tree/avoid_room.yaml``).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from sapnav_bt.avv.service import AVVVariant
from sapnav_bt.behaviours.act import GiveUp, StepBudget
from sapnav_bt.behaviours.avv_leaves import GoToAccepted, SufficiencyCheck, Verify
from sapnav_bt.behaviours.base import SapNavBehaviour
from sapnav_bt.behaviours.candidate import DetectCandidate
from sapnav_bt.behaviours.explore import Explore
from sapnav_bt.behaviours.perceive import Perceive
from sapnav_bt.behaviours.qssr_leaves import RoomSnapshot
from sapnav_bt.blackboard import SCHEMA
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Granularity
from sapnav_bt.qssr.service import QSSRVariant
from sapnav_bt.trees.builders import ServiceSpec, initial_panorama, register_tree, tree_names
from sapnav_bt.trees.registry import register_leaf

YAML_TREE = Path(__file__).parent / "yaml_tree" / "avoid_room.yaml"


class AvoidRoomType(SapNavBehaviour):
    """FAILURE (candidate blacklisted) when QSSR says the candidate is in ``room``.

    SUCCESS otherwise — also when there is no candidate room type yet or no QSSR.
    """

    READS = ("candidate", "world", "qssr")
    WRITES = ("candidate", "events")

    def __init__(self, room: str = "bathroom", name: str | None = None) -> None:
        super().__init__(name)
        self.room = room

    def update(self) -> Status:
        """One check of the current candidate."""
        cid = self.bb.get("candidate")
        world = self.bb.require("world")
        cand = world.objects.get(cid) if cid is not None else None
        if cand is None:
            return Status.FAILURE
        qssr = self.bb.get("qssr")
        if qssr is None:
            return Status.SUCCESS
        answer = qssr.query.room_type_of(cand.rows, cand.cols)
        if answer.room_type == self.room or self.room in answer.candidates:
            world.blacklist(cid, f"in a {self.room}")
            self.event(f"candidate {cid} refused: it is in a {self.room}")
            self.bb.set("candidate", None)
            self.feedback_message = f"refused: {self.room}"
            return Status.FAILURE
        self.feedback_message = f"ok ({answer.room_type or 'room unknown'})"
        return Status.SUCCESS


# a new writer of the "candidate" key, and a leaf tree files can name
SCHEMA.allow_writer("candidate", "AvoidRoomType")
register_leaf(AvoidRoomType)


def build_avoid_tree(granularity: Granularity, config: SapNavConfig, room: str) -> Behaviour:
    """SAP-Nav's loop with AvoidRoomType in the candidate check."""
    check = py_trees.composites.Sequence(
        name="CheckCandidate",
        memory=True,
        children=[
            DetectCandidate(min_score=config.avv.min_candidate_score),
            AvoidRoomType(room=room),
            SufficiencyCheck(),
            Verify(),
            GoToAccepted(name="GoToAccepted (first step)"),
        ],
    )
    act = py_trees.composites.Selector(
        name="Act",
        memory=False,
        children=[StepBudget(), RoomSnapshot(), GoToAccepted(), check, Explore(), GiveUp()],
    )
    return py_trees.composites.Sequence(
        name=f"AvoidRoom[{granularity.value}]",
        memory=False,
        children=[Perceive(), initial_panorama(), act],
    )


def register(room: str = "bathroom") -> str:
    """Register the tree as ``avoid-room`` (QSSR for the room types, AVV for Verify)."""
    if "avoid-room" not in tree_names():
        register_tree(
            "avoid-room",
            lambda g, c: build_avoid_tree(g, c, room),
            f"SAP-Nav that refuses candidates in a {room}",
            services=lambda g: ServiceSpec(qssr=QSSRVariant(), avv=AVVVariant()),
        )
    return "avoid-room"


def main() -> None:
    """Run one scene-level episode with the custom tree and print its result."""
    from sapnav_bt.eval.runner import run_episode
    from sapnav_bt.perception.sim.factory import make_sim_suite
    from sapnav_bt.sim.env import SimEnv
    from sapnav_bt.sim.episodes import generate_episodes
    from sapnav_bt.sim.generator import generate_house
    from sapnav_bt.trees.agent import NavAgent

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--avoid", default="bathroom")
    ap.add_argument("--house", type=int, default=7)
    ap.add_argument("--steps", type=int, default=80)
    ap.add_argument("--yaml", action="store_true", help="build the tree from the YAML file")
    args = ap.parse_args()

    cfg = SapNavConfig.from_dict({"camera": {"width": 160, "height": 120}})
    if args.yaml:
        from sapnav_bt.trees.files import register_tree_file

        name = register_tree_file(YAML_TREE, replace=True)
    else:
        name = register(args.avoid)
    house = generate_house(args.house)
    (episode,) = generate_episodes(
        house, 1, seed=args.house, config=cfg, levels=(Granularity.SCENE,)
    )
    episode = episode.model_copy(update={"max_steps": args.steps})
    env = SimEnv(cfg, house_loader=lambda _ref: house)
    agent = NavAgent(
        name, make_sim_suite("perfect"), env.intrinsics, cfg, env.camera_height, env.depth_range
    )
    with agent:
        result = run_episode(env, agent, episode)
        print(agent.unicode_tree())
    print(f"tree {name}: {episode.instruction!r}")
    print(f"success: {result.success}  steps: {result.steps}  outcome: {result.failure_cause}")


if __name__ == "__main__":
    main()
