"""Shared fixtures of the reliability tests."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from sapnav_bt.eval.bench import read_results, run_bench
from sapnav_bt.eval.suites import get_suite, suite_episodes

Comparable = Callable[[list[dict[str, Any]]], dict[tuple[str, str], str]]


def _comparable(records: list[dict[str, Any]]) -> dict[tuple[str, str], str]:
    """Records keyed by (variant, episode), every field but ``wall_time_s``, as JSON text."""
    return {
        (r["variant"], r["episode_id"]): json.dumps(
            {k: v for k, v in r.items() if k != "wall_time_s"}, sort_keys=True
        )
        for r in records
    }


@pytest.fixture(scope="session")
def comparable() -> Comparable:
    """``comparable(records)``: what must be identical between two runs of a bench."""
    return _comparable


@pytest.fixture(scope="session")
def smoke_vlfm_reference(tmp_path_factory: pytest.TempPathFactory) -> dict[tuple[str, str], str]:
    """The uninterrupted ``sapnav bench --suite smoke --variants vlfm`` records, run exactly as
    the CLI runs them (once per session: the kill and the SIGTERM tests compare against it)."""
    suite = get_suite("smoke")
    ref_dir = tmp_path_factory.mktemp("smoke-ref")
    episodes = suite_episodes(suite, ref_dir)
    ref = run_bench(
        episodes,
        ["vlfm"],
        "realistic",
        Path(ref_dir),
        config=suite.config(),
        suite=f"{suite.name}@v{suite.version}",
        quiet=True,
        plots=False,
    )
    records, bad = read_results(ref.results_path)
    assert bad == 0
    return _comparable(records)
