"""Run one episode and write a rerun recording (.rrd) of it.

Run: ``python examples/record_episode.py [OUT.rrd] [--steps 60]``, then ``rerun OUT.rrd``.
"""

from __future__ import annotations

import argparse

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Granularity
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.trees.agent import NavAgent
from sapnav_bt.viz.recording import EpisodeRecorder


def main() -> None:
    """Record a short room-level SAP-Nav episode."""
    ap = argparse.ArgumentParser(description="record an episode to a .rrd file")
    ap.add_argument("out", nargs="?", default="episode.rrd")
    ap.add_argument("--steps", type=int, default=60)
    ap.add_argument("--tree", default="sapnav")
    args = ap.parse_args()

    cfg = SapNavConfig.from_dict({"camera": {"width": 160, "height": 120}})
    house = generate_house(7)
    (episode,) = generate_episodes(house, 1, seed=7, config=cfg, levels=(Granularity.ROOM,))
    episode = episode.model_copy(update={"max_steps": args.steps})
    env = SimEnv(cfg, house_loader=lambda _ref: house)
    agent = NavAgent(
        args.tree,
        make_sim_suite("perfect"),
        env.intrinsics,
        cfg,
        env.camera_height,
        env.depth_range,
    )
    recorder = EpisodeRecorder(args.out, tree_name=args.tree)
    try:
        with agent:
            result = run_episode(
                env, agent, episode, on_step=lambda s, o, a, ag: recorder.log_step(s, o, a, ag)
            )
    finally:
        recorder.close()
    print(f"{episode.instruction!r}: success={result.success} steps={result.steps}")
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
