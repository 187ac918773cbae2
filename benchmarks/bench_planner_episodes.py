"""The planner on the maps of real episodes: record its calls once, then replay them.

Usage::

    python benchmarks/bench_planner_episodes.py record /tmp/calls.npz     # ~10 dev episodes
    git archive <old-commit> | tar -x -C /tmp/old                          # the "before" tree
    python benchmarks/bench_planner_episodes.py replay /tmp/calls.npz --base /tmp/old
    python benchmarks/bench_planner_episodes.py quality /tmp/calls.npz

``record`` runs ``dev`` episodes (``results/dev-2026-12-20``, 320×240, realistic profile) with
today's agent and stores every ``Planner._plan`` call (the layers, start, goals, map version
and the answer) in one ``.npz``.  ``replay`` repeats the calls in order, each planner keeping
its own cache as the agent's did, with the old checkout's planner, today's (exact) and today's
with ``mapping.planner.coarse_corridor`` in rotating order (pinned to one core), checks that
today's exact answers equal the old and the recorded ones, and prints cold (a new cost
field) and warm (cached) medians and means.  ``quality`` compares, for every distinct cold
call, the ``coarse_corridor`` path with the exact planner's: length and cost ratios, paths
found by only one of them, and path samples in untraversable cells.
"""

from __future__ import annotations

import argparse
import json
import logging
import math
import os
import sys
import tempfile
import time
import types
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import numpy.typing as npt

from sapnav_bt.core.config import PlannerConfig
from sapnav_bt.core.errors import PlanningError
from sapnav_bt.core.grid import GridSpec
from sapnav_bt.mapping.planner import Planner

ROOT = Path(__file__).resolve().parents[1]
RADIUS = 0.18
EPISODES = {
    "sapnav": [
        "house-100-room-000",
        "house-101-region-000",
        "house-102-scene-000",
        "house-103-instance-000",
        "house-104-scene-001",
        "house-105-room-001",
    ],
    "vlfm": [
        "house-100-scene-001",
        "house-101-instance-001",
        "house-106-region-001",
        "house-107-instance-001",
    ],
}
log = logging.getLogger("bench_planner_episodes")
Bool = npt.NDArray[np.bool_]


def _jsonable(v: Any) -> Any:
    """A cache key (tuples, floats, a mask's digest bytes) as JSON."""
    if isinstance(v, bytes):
        return {"bytes": v.hex()}
    if isinstance(v, tuple | list):
        return [_jsonable(x) for x in v]
    return v


def _tuples(v: Any) -> Any:
    """JSON lists back to the tuples (and bytes) the planner's cache keys are made of."""
    if isinstance(v, dict):
        return bytes.fromhex(v["bytes"])
    return tuple(_tuples(x) for x in v) if isinstance(v, list) else v


def record(out: Path, trees: dict[str, list[str]]) -> None:
    """Run the episodes with ``Planner._plan`` wrapped; write the calls to ``out``."""
    from sapnav_bt import cli

    arrays: dict[str, Bool] = {}
    ids: dict[bytes, str] = {}
    calls: list[dict[str, Any]] = []

    def key(a: Bool) -> str:
        packed = np.packbits(a)
        tag = packed.tobytes() + repr(a.shape).encode()
        if tag not in ids:
            ids[tag] = f"a{len(ids)}"
            arrays[ids[tag]] = a.copy()
        return ids[tag]

    plan = Planner._plan

    def wrapped(self: Planner, *args: Any) -> Any:
        spec, nav, exp, obs, start, goal_key, goal_pts, goal_mask, tol, version = args
        entry: dict[str, Any] = {
            "planner": id(self),
            "spec": spec.model_dump(),
            "layers": [key(nav), key(exp), key(obs)],
            "start": list(start),
            "goal_key": _jsonable(goal_key),
            "goal_pts": [list(g) for g in goal_pts],
            "goal_mask": None if goal_mask is None else key(goal_mask),
            "tolerance": tol,
            "version": version,
        }
        try:
            p = plan(self, *args)
            entry["out"] = [p.waypoints, p.length_m, p.cost]
            return p
        except PlanningError as exc:
            entry["out"] = str(exc)
            raise
        finally:
            calls.append(entry)

    Planner._plan = wrapped  # type: ignore[method-assign]
    with tempfile.TemporaryDirectory() as tmp:
        cfg = Path(tmp) / "camera.yaml"
        cfg.write_text("camera:\n  width: 320\n  height: 240\n")
        episodes = ROOT / "results" / "dev-2026-12-20" / "episodes.jsonl"
        for tree, eps in trees.items():
            for ep in eps:
                argv = ["run", "--episodes", str(episodes), "--episode-id", ep, "--tree", tree]
                cli.main([*argv, "--profile", "realistic", "--config", str(cfg)])
    Planner._plan = plan  # type: ignore[method-assign]
    meta = json.dumps(calls)
    np.savez_compressed(out, meta=np.frombuffer(meta.encode(), dtype=np.uint8), **arrays)
    log.warning(
        "recorded %d planner calls (%d distinct layers) to %s", len(calls), len(arrays), out
    )


def _load(path: Path) -> tuple[list[dict[str, Any]], dict[str, Bool]]:
    data = np.load(path)
    calls = json.loads(data["meta"].tobytes().decode())
    arrays = {k: data[k] for k in data.files if k != "meta"}
    for c in calls:
        c["spec"] = GridSpec(**c["spec"])
        c["goal_key"] = _tuples(c["goal_key"])
        c["start"] = tuple(c["start"])
        c["goal_pts"] = [tuple(g) for g in c["goal_pts"]]
    return calls, arrays


def _args(c: dict[str, Any], arrays: dict[str, Bool], version: object) -> tuple[Any, ...]:
    nav, exp, obs = (arrays[k] for k in c["layers"])
    mask = None if c["goal_mask"] is None else arrays[c["goal_mask"]]
    return (
        c["spec"],
        nav,
        exp,
        obs,
        c["start"],
        c["goal_key"],
        c["goal_pts"],
        mask,
        c["tolerance"],
        version,
    )


def _answer(planner: Any, args: tuple[Any, ...]) -> object:
    try:
        p = planner._plan(*args)
    except PlanningError as exc:
        return str(exc)
    return [[list(w) for w in p.waypoints], p.length_m, p.cost]


def _old_planner(base: Path) -> types.ModuleType:
    path = base / "sapnav_bt" / "mapping" / "planner.py"
    mod = types.ModuleType("sapnav_bt.mapping._old_planner")
    mod.__package__ = "sapnav_bt.mapping"
    sys.modules[mod.__name__] = mod
    exec(compile(path.read_text(), str(path), "exec"), mod.__dict__)
    return mod


def replay(path: Path, base: Path) -> None:
    """Interleaved replay: old checkout, exact, coarse_corridor; cold and warm timings."""
    calls, arrays = _load(path)
    old = _old_planner(base)
    makers = [
        lambda: old.Planner(PlannerConfig(), RADIUS),
        lambda: Planner(PlannerConfig(), RADIUS),
        lambda: Planner(PlannerConfig(coarse_corridor=True), RADIUS),
    ]
    names = ("old", "exact", "coarse_corridor")
    planners: list[dict[int, Any]] = [{}, {}, {}]
    cold: list[list[float]] = [[], [], []]
    warm: list[list[float]] = [[], [], []]
    same_old = same_recorded = 0
    print(f"load average before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    for k, c in enumerate(calls):
        args = _args(c, arrays, c["version"])
        out: list[object] = [None, None, None]
        for j in range(3):
            i = (j + k) % 3
            p = planners[i].setdefault(c["planner"], makers[i]())
            misses = p.cache_misses
            t0 = time.perf_counter()
            out[i] = _answer(p, args)
            (cold if p.cache_misses > misses else warm)[i].append(time.perf_counter() - t0)
        same_old += out[0] == out[1]
        same_recorded += json.loads(json.dumps(out[1])) == c["out"]
    print(f"{len(calls)} calls; exact = old: {same_old}; exact = recorded: {same_recorded}")
    print("| planner | cold n | cold median / mean (ms) | warm n | warm median / mean (ms) |")
    print("|---|---|---|---|---|")
    for name, cl, wl in zip(names, cold, warm, strict=True):
        c_ms, w_ms = np.asarray(cl) * 1e3, np.asarray(wl) * 1e3
        print(
            f"| {name} | {len(cl)} | {np.median(c_ms):.2f} / {c_ms.mean():.2f} | "
            f"{len(wl)} | {np.median(w_ms):.2f} / {w_ms.mean():.2f} |"
        )
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


def _traversable(spec: GridSpec, nav: Bool, exp: Bool, obs: Bool) -> Bool:
    n = math.floor(RADIUS / spec.resolution + 1e-9)
    yy, xx = np.mgrid[-n : n + 1, -n : n + 1]
    disc = (np.hypot(yy, xx) * spec.resolution <= RADIUS + 1e-9).astype(np.uint8)
    near = cv2.dilate(obs.view(np.uint8), disc) > 0
    out: Bool = (exp & nav & ~obs) | (~exp & ~obs & ~near)
    return out


def _blocked(waypoints: list[tuple[float, float]], spec: GridSpec, trav: Bool) -> int:
    pts = np.asarray(waypoints)
    r0, c0 = spec.cell_of(*pts[0])
    bad = 0
    for i in range(len(pts) - 1):
        if i == 0 and not trav[r0, c0]:
            continue  # a snapped start
        seg = pts[i + 1] - pts[i]
        t = np.linspace(0.0, 1.0, max(math.ceil(float(np.hypot(*seg)) / 0.01), 1) + 1)
        q = pts[i] + t[:, None] * seg
        rows, cols = spec.world_to_cell(q[:, 0], q[:, 1])
        bad += int((~trav[rows, cols]).sum())
    return bad


def quality(path: Path) -> None:
    """coarse_corridor against the exact planner on every distinct cold call."""
    calls, arrays = _load(path)
    seen: set[tuple[Any, ...]] = set()
    ratios: list[float] = []
    costs: list[float] = []
    one_sided = blocked = fallbacks = 0
    for c in calls:
        key = (*c["layers"], c["start"], c["goal_key"])
        if key in seen:
            continue
        seen.add(key)
        args = _args(c, arrays, None)
        corridor = Planner(PlannerConfig(coarse_corridor=True), RADIUS)
        e, a = _answer(Planner(PlannerConfig(), RADIUS), args), _answer(corridor, args)
        fallbacks += corridor.corridor_fallbacks
        if isinstance(e, str) or isinstance(a, str):
            one_sided += isinstance(e, str) != isinstance(a, str)
            continue
        assert isinstance(e, list) and isinstance(a, list)
        ratios.append(1.0 if e[1] < 1e-9 and a[1] < 1e-9 else a[1] / max(e[1], 1e-9))
        costs.append(1.0 if e[2] < 1e-9 and a[2] < 1e-9 else a[2] / max(e[2], 1e-9))
        nav, exp, obs = (arrays[k] for k in c["layers"])
        trav = _traversable(c["spec"], nav, exp, obs)
        blocked += _blocked([tuple(w) for w in a[0]], c["spec"], trav) > 0
    r, q = np.asarray(ratios), np.asarray(costs)
    print(
        f"{len(seen)} distinct cold calls, {len(r)} with a path from both; "
        f"a path from only one: {one_sided}; corridor fell back to the exact wave: {fallbacks}"
    )
    print(
        f"length ratio (corridor / exact): min {r.min():.4f}, max {r.max():.4f}, "
        f"beyond 2 %: {int((np.abs(r - 1.0) > 0.02).sum())}; cost ratio max {q.max():.4f}; "
        f"paths with a sample in an untraversable cell: {blocked}"
    )


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("command", choices=("record", "replay", "quality"))
    ap.add_argument("calls", type=Path, help="the .npz of recorded calls")
    ap.add_argument("--base", type=Path, default=None, help="replay: the old checkout")
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING)
    if args.command == "record":
        record(args.calls, EPISODES)
        return
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})
    if args.command == "replay":
        if args.base is None:
            ap.error("replay needs --base")
        replay(args.calls, args.base)
    else:
        quality(args.calls)


if __name__ == "__main__":
    main()
