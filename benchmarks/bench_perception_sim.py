"""Time every simulated perception query at 640×480 and print a markdown table.

Run: ``.venv/bin/python benchmarks/bench_perception_sim.py``.  "cold" rows include computing
the view's evidence (first question about a new frame); "warm" rows reuse the cached evidence
(any further question about the same frame, the common case inside one tick).
"""

from __future__ import annotations

import importlib.util
import math
import statistics
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np

from sapnav_bt.core.types import AttributeSpec, Observation, Pose
from sapnav_bt.perception.sim import (
    EvidenceCache,
    SimDetector,
    SimImageTextScorer,
    SimRegionMatcher,
    SimRoomClassifier,
    SimSceneEncoder,
    SimSufficiencyScorer,
    SimTargetVerifier,
)

ROOT = Path(__file__).resolve().parents[1]
REPEATS = 200


def _scenes() -> object:
    path = ROOT / "tests" / "perception" / "test_sim_perception.py"
    spec = importlib.util.spec_from_file_location("sim_scenes", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["sim_scenes"] = mod
    spec.loader.exec_module(mod)
    return mod


def _time(fn: Callable[[int], object], n: int = REPEATS) -> tuple[float, float]:
    ts = []
    for k in range(n):
        t0 = time.perf_counter()
        fn(k)
        ts.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(ts), float(np.percentile(ts, 90))


def main() -> None:
    """Benchmark each query type, cold and warm."""
    sc = _scenes()
    world = sc.World(sc.rooms_house(), 640, 480)  # type: ignore[attr-defined]
    pose = Pose(x=2.5, y=2.5, yaw=math.pi / 2)  # bedroom, facing the bed
    obs: Observation = world.observe(pose)
    bed = sc._mask_detection(obs, world.iid("bed0"))  # type: ignore[attr-defined]
    pano = [world.observe(Pose(x=2.5, y=2.5, yaw=j * math.pi / 6)) for j in range(12)]
    cache = EvidenceCache()
    det, rc, rm = (
        SimDetector(cache=cache),
        SimRoomClassifier(cache=cache),
        SimRegionMatcher(cache=cache),
    )
    suf, ver = SimSufficiencyScorer(cache=cache), SimTargetVerifier(cache=cache)
    enc, its = SimSceneEncoder(cache=cache), SimImageTextScorer(cache=cache)

    def fresh(k: int) -> Observation:
        o: Observation = world.observe(pose, step=k)
        cache.clear()
        return o

    queries: dict[str, Callable[[Observation], object]] = {
        "evidence only": cache.get,
        "detect (3 queries)": lambda o: det.detect(o, ["bed", "nightstand", "door"]),
        "classify_room (1 view)": lambda o: rc.classify_room([o]),
        "match_region": lambda o: rm.match_region([o], "a white bed"),
        "sufficiency": lambda o: suf.score_view(o, bed),
        "verify (+2 attributes)": lambda o: ver.verify(
            o,
            bed,
            "bed",
            [
                AttributeSpec(kind="colour", value="white"),
                AttributeSpec(kind="relation", value="nightstand"),
            ],
        ),
        "scene_encoder": enc.encode,
        "image_text": lambda o: its.score(o, "the lamp in the bedroom"),
    }
    rows = []
    for name, q in queries.items():
        cold = _time(lambda k, q=q: q(fresh(k)))  # type: ignore[misc]
        warm_obs = world.observe(pose, step=1)
        cache.get(warm_obs)
        warm = _time(lambda k, q=q, w=warm_obs: q(w))  # type: ignore[misc]
        rows.append((name, cold, warm))
    cache.clear()

    def pano_call(k: int) -> object:
        cache.clear()
        return rc.classify_room(pano)

    pano_cold = _time(pano_call, 50)
    print("| query (640×480) | cold median ms | cold p90 ms | warm median ms | warm p90 ms |")
    print("|---|---:|---:|---:|---:|")
    for name, (cm, cp), (wm, wp) in rows:
        print(f"| {name} | {cm:.2f} | {cp:.2f} | {wm:.2f} | {wp:.2f} |")
    print(
        f"| classify_room (12-view panorama, all cold) | {pano_cold[0]:.2f} | "
        f"{pano_cold[1]:.2f} | – | – |"
    )


if __name__ == "__main__":
    main()
