"""Metrics against the benchmarks' definitions (analytic values)."""

from __future__ import annotations

import math

import pytest

from sapnav_bt.core.types import Episode, EpisodeResult, Goal, Granularity, HouseRef, Pose
from sapnav_bt.eval.metrics import (
    aggregate,
    episode_result,
    episode_result_from_env,
    soft_spl,
    spl,
    success,
)


def test_success_boundary_is_inclusive() -> None:
    assert success(True, 0.25)
    assert success(True, 0.0)
    assert not success(True, 0.2501)
    assert not success(False, 0.0)
    assert not success(True, math.inf)
    assert not success(True, math.nan)
    assert success(True, 0.9, success_distance=1.0)


def test_spl_analytic_values() -> None:
    assert spl(True, 5.0, 5.0) == pytest.approx(1.0)
    assert spl(True, 5.0, 10.0) == pytest.approx(0.5)
    assert spl(True, 5.0, 4.0) == pytest.approx(1.0)  # p < ℓ (discretisation) caps at 1
    assert spl(False, 5.0, 5.0) == 0.0
    assert spl(True, 0.0, 0.0) == 1.0
    assert spl(True, 0.0, 3.0) == 1.0
    assert spl(True, math.nan, 5.0) == 0.0
    assert spl(True, math.inf, 5.0) == 0.0
    assert spl(True, 5.0, math.inf) == 0.0


def test_soft_spl() -> None:
    assert soft_spl(0.0, 4.0, 4.0) == pytest.approx(1.0)
    assert soft_spl(2.0, 4.0, 4.0) == pytest.approx(0.5)
    assert soft_spl(2.0, 4.0, 8.0) == pytest.approx(0.25)
    assert soft_spl(5.0, 4.0, 8.0) == 0.0  # ended farther than it started
    assert soft_spl(math.inf, 4.0, 1.0) == 0.0
    assert soft_spl(0.0, 0.0, 0.0) == 1.0
    assert soft_spl(1.0, 0.0, 2.0) == 0.0


def _episode() -> Episode:
    return Episode(
        episode_id="e1",
        house=HouseRef(seed=1),
        start=Pose(x=0.0, y=0.0),
        instruction="Find the bed",
        granularity=Granularity.SCENE,
        goal=Goal(granularity=Granularity.SCENE, category="bed"),
        target_ids=("bed_0",),
        view_points=((4.0, 0.0),),
        geodesic_distance=4.0,
    )


def test_episode_result_from_raw_numbers() -> None:
    r = episode_result(
        _episode(), stop_called=True, distance_to_goal=0.1, path_length=8.0, steps=40, tree="sapnav"
    )
    assert r.success and r.spl == pytest.approx(0.5) and r.failure_cause == "success"
    assert r.soft_spl == pytest.approx((1 - 0.1 / 4.0) * 0.5)
    assert r.tree == "sapnav" and r.steps == 40 and r.geodesic_distance == 4.0
    miss = episode_result(
        _episode(), stop_called=False, distance_to_goal=0.1, path_length=4.0, steps=500
    )
    assert not miss.success and miss.spl == 0.0 and miss.failure_cause is None
    lost = episode_result(
        _episode(), stop_called=True, distance_to_goal=math.inf, path_length=4.0, steps=10
    )
    assert not lost.success and lost.soft_spl == 0.0 and math.isinf(lost.distance_to_goal)


class _Env:
    stop_called = True
    path_length = 4.0
    steps = 16

    def distance_to_goal(self) -> float:
        return 0.2


def test_episode_result_from_env_and_aggregate() -> None:
    ep = _episode()
    r1 = episode_result_from_env(_Env(), ep)  # type: ignore[arg-type]
    assert r1.success and r1.spl == pytest.approx(1.0)
    r0 = episode_result(ep, stop_called=True, distance_to_goal=3.0, path_length=2.0, steps=8)
    agg = aggregate([r1, r0])
    assert agg["count"] == 2
    assert agg["SR"] == pytest.approx(0.5)
    assert agg["SPL"] == pytest.approx(0.5)
    assert agg["SoftSPL"] == pytest.approx((0.95 * 1.0 + 0.25 * 1.0) / 2)
    empty = aggregate([])
    assert empty["count"] == 0 and math.isnan(empty["SR"])
    assert isinstance(r0, EpisodeResult)
