"""SAP-Nav and its ablation trees: structure per granularity, and end-to-end runs."""

from __future__ import annotations

from functools import cache

import pytest

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Episode, Granularity
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.trees import build_tree, tree_names, tree_services
from sapnav_bt.trees.agent import NavAgent

CFG = SapNavConfig.from_dict({"camera": {"width": 160, "height": 120}})
ABLATIONS = [n for n in tree_names() if n.startswith("sapnav")]


def _names(tree: str, g: Granularity) -> set[str]:
    return {n.name for n in build_tree(tree, g, CFG).iterate()}


def test_the_tree_per_granularity_matches_the_design() -> None:
    scene = _names("sapnav", Granularity.SCENE)
    room = _names("sapnav", Granularity.ROOM)
    region = _names("sapnav", Granularity.REGION)
    instance = _names("sapnav", Granularity.INSTANCE)
    core = {
        "Perceive",
        "InitialPanorama",
        "DetectCandidate",
        "Sufficient?",
        "SufficiencyCheck",
        "Retry ×3",
        "Reposition",
        "UseBestView",
        "Verify",
        "Approach",
        "Blacklist",
        "GoToAccepted",
        "Explore",
        "StepBudget",
        "GiveUp",
    }
    for names in (scene, room, region, instance):
        assert core <= names
    assert "SpatialQuery" not in scene and "SpatialQuery" not in instance
    assert {"SpatialQuery", "RoomSnapshot", "GoToCandidateRoom"} <= room & region
    assert tree_services("sapnav", Granularity.SCENE).qssr is None
    assert tree_services("sapnav", Granularity.REGION).qssr is not None


def test_ablations_differ_as_the_paper_says() -> None:
    g = Granularity.ROOM
    assert "SpatialQuery" not in _names("sapnav-no-qssr", g)
    assert "RoomSnapshot" not in _names("sapnav-s3", g)
    assert (
        tree_services("sapnav-s3", g).qssr.field
        and not tree_services("sapnav-s3", g).qssr.snapshots
    )  # type: ignore[union-attr]
    assert not tree_services("sapnav-s1s2", g).qssr.field  # type: ignore[union-attr]
    no_avv = _names("sapnav-no-avv", g)
    assert {"SufficiencyCheck", "Reposition", "Verify"}.isdisjoint(no_avv)
    assert "AcceptCandidate" in no_avv
    se_vs = _names("sapnav-se-vs", g)
    assert {"SufficiencyCheck", "Retry ×3", "Reposition", "AcceptCandidate"} <= se_vs
    assert "Verify" not in se_vs
    tv = _names("sapnav-tv", g)
    assert "Verify" in tv and {"SufficiencyCheck", "Reposition"}.isdisjoint(tv)
    vs_tv = _names("sapnav-vs-tv", g)
    assert {"Retry ×1", "Reposition", "UseCurrentView", "Verify"} <= vs_tv
    assert "SufficiencyCheck" not in vs_tv


@cache
def _episodes() -> dict[Granularity, Episode]:
    eps = generate_episodes(generate_house(7), 1, seed=7, config=CFG)
    return {e.granularity: e.model_copy(update={"max_steps": 60}) for e in eps}


@pytest.mark.parametrize("tree", ABLATIONS)
@pytest.mark.parametrize("level", list(Granularity))
def test_every_tree_runs_end_to_end_at_every_level(tree: str, level: Granularity) -> None:
    ep = _episodes()[level]
    env = SimEnv(CFG)
    with NavAgent(tree, make_sim_suite("realistic"), env.intrinsics, CFG) as agent:
        r = run_episode(env, agent, ep)
    assert r.error is None, r.error
    assert r.steps > 12  # at least the panorama
    calls = r.model_calls
    assert calls.get("detect", 0) >= 12
    spatial = level in (Granularity.ROOM, Granularity.REGION) and tree != "sapnav-no-qssr"
    if spatial and tree != "sapnav-s3":
        assert calls.get("classify_room", 0) >= 1, calls  # the start room's snapshot
        assert "qssr" in r.diagnostics
    if not spatial:
        assert "classify_room" not in calls
