"""Benchmark whole steps: the simulator step (with render) and the agent step (tree tick).

Usage: ``python benchmarks/bench_agent_step.py [--tree vlfm] [--episodes 6] [--size 640x480]
[--furnishing classic|dense] [--walk N]``.  ``--furnishing`` picks the generated world
(``SimConfig.furnishing``, default dense); ``--walk N`` times only ``env.step`` over N scripted
steps per episode (three moves forward, one turn; no agent), for comparing the worlds quickly.

Runs seeded episodes of a tree in the embedded simulator, pinned to one core, and reports
per step (median / p90 / mean, milliseconds):

* ``env.step``: the simulator's dynamics + render;
* ``agent (all)``: the tree tick including the simulated perception;
* ``agent − perception``: the tick minus the time spent inside perception calls (every map,
  QSSR, AVV and the tree itself) — the number the speed targets in docs/benchmarks.md refer to.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Action, Granularity
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import GeneratorConfig, generate_house
from sapnav_bt.trees.agent import NavAgent


def _stats(xs: list[float]) -> str:
    a = np.asarray(xs) * 1e3
    return f"{np.median(a):6.2f} | {np.percentile(a, 90):6.2f} | {a.mean():6.2f}"


def _walk(cfg: SapNavConfig, episodes: list, n: int, furnishing: str, w: int, h: int) -> None:
    """Time ``env.step`` alone over ``n`` scripted steps per episode."""
    cycle = (Action.MOVE_FORWARD, Action.MOVE_FORWARD, Action.MOVE_FORWARD, Action.TURN_LEFT)
    times: list[float] = []
    env = SimEnv(cfg)
    for ep in episodes:
        env.reset(ep.model_copy(update={"max_steps": n + 1}))
        for i in range(n):
            t0 = time.perf_counter()
            env.step(cycle[i % len(cycle)])
            times.append(time.perf_counter() - t0)
    print(f"{furnishing} world, {len(episodes)} episodes, {len(times)} steps, {w}×{h}, one core")
    print("| per step | median ms | p90 ms | mean ms |")
    print("|---|---|---|---|")
    print(f"| env.step (dynamics + render) | {_stats(times)} |")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--tree", default="vlfm")
    p.add_argument("--episodes", type=int, default=6)
    p.add_argument("--size", default="640x480")
    p.add_argument("--levels", default="scene,room,region,instance")
    p.add_argument("--house-seeds", default="0,1,2")
    p.add_argument("--furnishing", choices=["classic", "dense"], default="dense")
    p.add_argument("--walk", type=int, default=0, help="env.step only, N scripted steps")
    args = p.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {0})
    w, h = (int(v) for v in args.size.split("x"))
    cfg = SapNavConfig.from_dict(
        {"camera": {"width": w, "height": h}, "sim": {"furnishing": args.furnishing}}
    )
    gen_cfg = GeneratorConfig(furnishing=args.furnishing)
    levels = tuple(Granularity(x) for x in args.levels.split(","))
    episodes = []
    for s in (int(x) for x in args.house_seeds.split(",")):
        episodes += generate_episodes(
            generate_house(s, gen_cfg), 1, seed=s, config=cfg, levels=levels
        )
    episodes = episodes[: args.episodes]
    if args.walk:
        _walk(cfg, episodes, args.walk, args.furnishing, w, h)
        return
    env_t: list[float] = []
    agent_t: list[float] = []
    net_t: list[float] = []
    steps = 0
    for ep in episodes:
        env = SimEnv(cfg)
        suite = make_sim_suite("realistic")
        agent = NavAgent(args.tree, suite, env.intrinsics, cfg)
        obs = env.reset(ep)
        agent.reset(ep.instruction, obs)
        while not env.done:
            lat0 = sum(q.latency_s for q in suite.stats.queries.values())
            t0 = time.perf_counter()
            action = agent.act(obs)
            t1 = time.perf_counter()
            lat1 = sum(q.latency_s for q in suite.stats.queries.values())
            obs = env.step(action)
            t2 = time.perf_counter()
            agent_t.append(t1 - t0)
            net_t.append((t1 - t0) - (lat1 - lat0))
            env_t.append(t2 - t1)
            steps += 1
        agent.close()
    print(f"tree {args.tree}, {len(episodes)} episodes, {steps} steps, {w}×{h}, one core")
    print("| per step | median ms | p90 ms | mean ms |")
    print("|---|---|---|---|")
    print(f"| env.step (dynamics + render) | {_stats(env_t)} |")
    print(f"| agent (all, incl. simulated perception) | {_stats(agent_t)} |")
    print(f"| agent − perception (maps, tree, QSSR, AVV) | {_stats(net_t)} |")


if __name__ == "__main__":
    main()
