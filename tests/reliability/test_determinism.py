"""Same seed and config → identical results across runs, worker counts and executors.

Compares the JSON record of every ``(variant, episode)`` (minus ``wall_time_s``) between two
in-process runs with the worker cache cleared in between, a 2-worker process pool, and the
Ray executor when ``ray`` is importable (skipped otherwise).  Both the ``vlfm`` and the full
``sapnav`` tree (QSSR + AVV) run, on one short episode per granularity of the smoke suite.
"""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from typing import Any

import pytest

from sapnav_bt.core.types import Episode
from sapnav_bt.eval.bench import read_results, run_bench
from sapnav_bt.eval.executors import Executor, clear_worker_cache
from sapnav_bt.eval.suites import get_suite, suite_episodes

SMOKE = get_suite("smoke")
CFG = SMOKE.config()
VARIANTS = ["vlfm", "sapnav"]


@pytest.fixture(scope="module")
def episodes(tmp_path_factory: pytest.TempPathFactory) -> list[Episode]:
    """One episode per level with a 50-step budget."""
    by_level: dict[str, Episode] = {}
    for e in suite_episodes(SMOKE, tmp_path_factory.mktemp("det-suite")):
        by_level.setdefault(e.granularity.value, e.model_copy(update={"max_steps": 50}))
    return list(by_level.values())


def _run(
    episodes: list[Episode], out: Path, workers: int = 1, executor: str | Executor = "local"
) -> dict[tuple[str, str], str]:
    res = run_bench(
        episodes,
        VARIANTS,
        "realistic",
        out,
        workers=workers,
        executor=executor,
        config=CFG,
        quiet=True,
        plots=False,
    )
    records, bad = read_results(res.results_path)
    assert bad == 0 and len(records) == len(episodes) * len(VARIANTS)
    return {
        (r["variant"], r["episode_id"]): json.dumps(
            {k: v for k, v in r.items() if k != "wall_time_s"}, sort_keys=True
        )
        for r in records
    }


@pytest.fixture(scope="module")
def reference(episodes: list[Episode], tmp_path_factory: pytest.TempPathFactory) -> Any:
    clear_worker_cache()
    return _run(episodes, tmp_path_factory.mktemp("det-a"))


def test_two_runs_identical(episodes: list[Episode], reference: Any, tmp_path: Path) -> None:
    clear_worker_cache()  # rebuild every environment from scratch
    again = _run(episodes, tmp_path / "b")
    assert again == reference
    assert any('"model_calls": {}' not in v for v in reference.values())


def test_two_workers_identical(episodes: list[Episode], reference: Any, tmp_path: Path) -> None:
    assert _run(episodes, tmp_path / "w2", workers=2) == reference


@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray (extra 'dist') missing")
def test_ray_identical(episodes: list[Episode], reference: Any, tmp_path: Path) -> None:
    import ray

    from sapnav_bt.eval.executors import RayExecutor

    if ray.is_initialized():
        ray.shutdown()
    exe = RayExecutor(None, num_cpus=1, include_dashboard=False)
    try:
        assert _run(episodes, tmp_path / "ray", executor=exe) == reference
    finally:
        exe.close()
