"""Throughput of the local executor against a Ray cluster on the same episodes, interleaved.

Usage::

    # a 2-node cluster on this machine, one CPU per node (docs/evaluation.md, "On a cluster")
    ray start --head --port 6390 --num-cpus 1 --node-ip-address 127.0.0.1 \\
        --include-dashboard=false --object-store-memory 100000000
    ray start --address 127.0.0.1:6390 --num-cpus 1 --node-ip-address 127.0.0.1 \\
        --object-store-memory 100000000
    python benchmarks/bench_executors.py --suite full --houses 2 --variants vlfm,sapnav \\
        --workers 2 --address 127.0.0.1:6390 --rounds 2

The episodes are the first episode of each level in the suite's first ``--houses`` houses
(exactly those of the suite: same seeds, camera and step budget).  Each round runs every
``(variant, episode)`` task with ``LocalExecutor(--workers)`` and then, with ``--address``,
with ``RayExecutor(--address)``, and prints per run: wall time, episodes/min, episodes/min per
core (``--workers`` cores, or the cluster's CPUs), the CPU seconds the tasks used (mean per
variant; ``time.process_time`` inside each task) and the load average before and after.  On a
machine other work shares, the wall-clock figures move with that work; the CPU seconds per
task barely do, and 60 / (CPU s per task) is the episodes/min one idle core gives.  Records
are checked to be identical (``wall_time_s`` aside) across every run.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from collections import defaultdict
from typing import Any

from sapnav_bt.eval.executors import (
    BenchTask,
    Executor,
    RayExecutor,
    bench_tasks,
    make_executor,
    run_task,
)
from sapnav_bt.eval.suites import generate_suite_episodes, get_suite


def timed_run_task(task: BenchTask) -> tuple[dict[str, Any], float]:
    """``run_task(task)`` and the CPU seconds this process spent on it."""
    t0 = time.process_time()
    record = run_task(task)
    return record, time.process_time() - t0


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def _run(name: str, exe: Executor, tasks: list[BenchTask], cores: int) -> dict[str, str]:
    load0 = _load()
    t0 = time.perf_counter()
    out = list(exe.map_unordered(timed_run_task, tasks))
    wall = time.perf_counter() - t0
    cpu: dict[str, list[float]] = defaultdict(list)
    for rec, cpu_s in out:
        cpu[rec["variant"]].append(cpu_s)
    rate = 60.0 * len(out) / wall
    per_variant = ", ".join(f"{v} {sum(c) / len(c):.1f}" for v, c in cpu.items())
    total = sum(sum(c) for c in cpu.values())
    print(
        f"{name:>9}: {len(out)} tasks in {wall:6.1f} s = {rate:5.1f} episodes/min, "
        f"{rate / cores:5.1f} /min/core ({cores} cores); task CPU {total:.0f} s "
        f"(per task: {per_variant}); load {load0} -> {_load()}",
        flush=True,
    )
    return {
        f"{r['variant']}/{r['episode_id']}": json.dumps(
            {k: v for k, v in r.items() if k != "wall_time_s"}, sort_keys=True
        )
        for r, _ in out
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--suite", default="full")
    ap.add_argument("--houses", type=int, default=2)
    ap.add_argument("--variants", default="vlfm,sapnav")
    ap.add_argument("--profile", default="realistic")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--address", default=None, help="Ray address; omit for local only")
    ap.add_argument("--rounds", type=int, default=1)
    args = ap.parse_args()

    suite = get_suite(args.suite)
    part = suite.model_copy(update={"house_seeds": suite.house_seeds[: args.houses]})
    first: dict[tuple[int, str], Any] = {}
    for e in generate_suite_episodes(part):
        first.setdefault((e.house.seed, e.granularity.value), e)
    label = f"{suite.name}@v{suite.version}"
    variants = args.variants.split(",")
    tasks = bench_tasks(list(first.values()), variants, args.profile, label, suite.config())
    print(f"{len(tasks)} tasks: {len(first)} episodes of {label} x {variants}", flush=True)

    reference: dict[str, str] | None = None
    for i in range(args.rounds):
        kinds = ["local", "ray"] if args.address else ["local"]
        for kind in kinds:
            # a fresh executor per run: no worker keeps houses cached from an earlier run
            exe = make_executor(kind, args.workers, args.address)
            try:
                cores = exe.cluster_cpus() if isinstance(exe, RayExecutor) else args.workers
                got = _run(f"{kind} #{i + 1}", exe, tasks, cores)
            finally:
                exe.close()
            if reference is None:
                reference = got
            elif got != reference:
                bad = sorted(k for k in reference if got.get(k) != reference[k])
                raise SystemExit(f"{kind} #{i + 1}: records differ from the first run's: {bad}")
    print("records identical across every run (wall_time_s aside)")


if __name__ == "__main__":
    main()
