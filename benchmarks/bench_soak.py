"""Soak benchmark: 5000 exploration steps in the largest generated house.

Proves the long-run guarantees of docs/reliability.md: peak RSS stays under 1 GB and the
per-step time does not creep up as the maps and the blackboard fill.

The house: of generator seeds 0..199, the one with the largest floor area (summed area
rectangles; the choice is cached in ``~/.cache/sapnav-bt/soak_house.json``).  The agent: the
``vlfm`` tree with simulated perception, asked for a category the house does not contain, so
it can only explore; whenever the tree gives up (STOP) it is restarted with
``keep_world=True`` (maps, frontiers and blacklists kept) and STOP is replaced by a turn, so
the environment never ends the episode before ``--steps``.

Reports per window of ``--window`` steps the median and p95 step time, the RSS after the
window, the peak RSS, the least-squares slope of the window medians (ms per 1000 steps) and
the creep: the median of the last two windows against that of windows 2–3 (target < +25%).

Run: ``nice .venv/bin/python benchmarks/bench_soak.py [--steps 5000] [--window 500]``.
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import resource
import statistics
import sys
import time
from pathlib import Path

import numpy as np

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Action, Episode, Granularity, HouseRef
from sapnav_bt.core.vocabulary import load_vocabulary
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.sim.house import House
from sapnav_bt.trees.agent import NavAgent

CACHE = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "sapnav-bt"


def floor_area(house: House) -> float:
    """Summed area of every room's area rectangles, m²."""
    total = 0.0
    for room in house.rooms:
        for area in room.areas:
            for r in area.rects:
                x0, y0, x1, y1 = (float(v) for v in r)
                total += abs(x1 - x0) * abs(y1 - y0)
    return total


def largest_house(seeds: range) -> tuple[int, float]:
    """The seed with the largest floor area (cached per seed range)."""
    cache = CACHE / "soak_house.json"
    key = f"{seeds.start}-{seeds.stop}"
    try:
        data = json.loads(cache.read_text())
        if data.get("key") == key:
            return int(data["seed"]), float(data["area"])
    except (OSError, ValueError, KeyError):
        pass
    best = max(seeds, key=lambda s: floor_area(generate_house(s)))
    area = floor_area(generate_house(best))
    CACHE.mkdir(parents=True, exist_ok=True)
    cache.write_text(json.dumps({"key": key, "seed": best, "area": area}))
    return best, area


def rss_mb() -> float:
    """Current resident set size in MB (from /proc; falls back to the peak)."""
    try:
        for line in Path("/proc/self/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return peak_rss_mb()


def peak_rss_mb() -> float:
    """Peak resident set size of this process in MB (``ru_maxrss`` is KiB on Linux)."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main(argv: list[str] | None = None) -> int:
    """Run the soak and print the table; exit 1 if a target is missed."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--steps", type=int, default=5000)
    ap.add_argument("--window", type=int, default=500)
    ap.add_argument("--seeds", type=int, default=200, help="search generator seeds 0..N-1")
    ap.add_argument("--width", type=int, default=160)
    ap.add_argument("--height", type=int, default=120)
    ap.add_argument("--json", default=None, help="also write the figures to this JSON file")
    args = ap.parse_args(argv)
    logging.basicConfig(level=logging.ERROR)

    seed, area = largest_house(range(args.seeds))
    house = generate_house(seed)
    base = SapNavConfig()
    cfg = base.model_copy(
        update={
            "camera": base.camera.model_copy(update={"width": args.width, "height": args.height}),
            "agent": base.agent.model_copy(update={"max_steps": args.steps + 1}),
        }
    )
    present = {o.category for o in house.objects}
    absent = next(c for c in load_vocabulary().categories if c not in present)
    template = generate_episodes(
        house, per_level=1, seed=0, house_ref=HouseRef(seed=seed), config=cfg,
        levels=(Granularity.SCENE,),
    )[0]  # fmt: skip
    goal = template.goal.model_copy(update={"category": absent})
    episode = Episode.model_validate(
        {
            **template.model_dump(),
            "episode_id": "soak",
            "instruction": f"Find the {absent}",
            "goal": goal.model_dump(),
            "max_steps": args.steps + 1,
        }
    )
    env = SimEnv(cfg)
    agent = NavAgent(
        "vlfm", make_sim_suite("realistic"), env.intrinsics, cfg, env.camera_height,
        env.depth_range,
    )  # fmt: skip
    print(
        f"soak: house seed {seed} ({area:.0f} m², {len(house.rooms)} rooms), "
        f"target {absent!r} (absent), {args.steps} steps, camera {args.width}x{args.height}"
    )
    obs = env.reset(episode)
    agent.reset(episode.instruction, obs)
    times: list[float] = []
    restarts = 0
    rows: list[dict[str, float]] = []
    t_start = time.perf_counter()
    for i in range(args.steps):
        t0 = time.perf_counter()
        action = agent.act(obs)
        if action == Action.STOP:
            agent.reset(episode.instruction, obs, keep_world=True)
            restarts += 1
            action = Action.TURN_LEFT
        obs = env.step(action)
        times.append(time.perf_counter() - t0)
        if (i + 1) % args.window == 0:
            w = np.asarray(times[-args.window :]) * 1000.0
            rows.append(
                {
                    "end_step": float(i + 1),
                    "median_ms": float(np.median(w)),
                    "p95_ms": float(np.percentile(w, 95)),
                    "rss_mb": rss_mb(),
                    "peak_rss_mb": peak_rss_mb(),
                }
            )
    agent.close()
    total_s = time.perf_counter() - t_start

    print(f"\n{'steps':>11} | {'median ms':>9} | {'p95 ms':>7} | {'RSS MB':>7} | {'peak MB':>7}")
    print("-" * 55)
    for k, r in enumerate(rows):
        lo = k * args.window + 1
        print(
            f"{lo:>5}-{int(r['end_step']):<5} | {r['median_ms']:9.2f} | {r['p95_ms']:7.2f} | "
            f"{r['rss_mb']:7.0f} | {r['peak_rss_mb']:7.0f}"
        )
    med = [r["median_ms"] for r in rows]
    xs = [r["end_step"] / 1000.0 for r in rows]
    slope = statistics.linear_regression(xs, med).slope if len(rows) >= 2 else 0.0
    peak = peak_rss_mb()
    # creep: the last two windows against the two after warm-up (window 1 fills caches); a
    # slope alone is misled by a transient bump (a planning-heavy stretch of exploration)
    early = statistics.median(med[1:3]) if len(med) >= 3 else (med[0] if med else 1.0)
    late = statistics.median(med[-2:]) if med else early
    creep = late / max(early, 1e-9) - 1.0
    print(
        f"\npeak RSS {peak:.0f} MB; median step {statistics.median(med):.2f} ms; slope "
        f"{slope:+.3f} ms per 1000 steps; last windows vs early: {100 * creep:+.1f}%; "
        f"{restarts} tree restart(s); {total_s:.0f} s total; "
        f"explored {env.path_length:.0f} m"
    )
    ok = peak < 1024.0 and creep < 0.25
    print("PASS" if ok else "FAIL", "(targets: peak < 1024 MB, late/early step time < +25%)")
    if args.json:
        Path(args.json).write_text(
            json.dumps(
                {
                    "seed": seed,
                    "area_m2": area,
                    "steps": args.steps,
                    "windows": rows,
                    "slope_ms_per_1000": slope,
                    "creep": creep,
                    "peak_rss_mb": peak,
                    "restarts": restarts,
                    "total_s": total_s,
                },
                indent=2,
            )
        )
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
