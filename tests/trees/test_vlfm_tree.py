"""The VLFM-style tree end to end in the embedded simulator."""

from __future__ import annotations

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Granularity
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import GeneratorConfig, generate_house
from sapnav_bt.trees import build_tree, tree_names
from sapnav_bt.trees.agent import NavAgent

CLASSIC = GeneratorConfig(furnishing="classic")
# the classic world: these are its easy and impossible episodes (the tree is under test)
CFG = SapNavConfig.from_dict(
    {"camera": {"width": 320, "height": 240}, "sim": {"furnishing": "classic"}}
)


def _scene_episode(seed: int, index: int):  # type: ignore[no-untyped-def]
    eps = generate_episodes(
        generate_house(seed, CLASSIC), 5, seed=seed, config=CFG, levels=(Granularity.SCENE,)
    )
    return eps[index]


def test_vlfm_is_registered_for_every_level() -> None:
    assert "vlfm" in tree_names()
    for g in Granularity:
        root = build_tree("vlfm", g, CFG)
        names = [n.name for n in root.iterate()]
        assert root.name == f"VLFM[{g.value}]"
        assert [c.name for c in root.children][:2] == ["Perceive", "InitialPanorama (once)"]
        assert {"DetectCandidate", "Approach", "Explore", "GiveUp"} <= set(names)


def test_vlfm_succeeds_on_an_easy_episode() -> None:
    ep = _scene_episode(1, 4)  # "Find the trash can", 2.6 m away
    env = SimEnv(CFG)
    with NavAgent("vlfm", make_sim_suite("realistic"), env.intrinsics, CFG) as agent:
        r = run_episode(env, agent, ep)
    assert r.success, r
    assert r.failure_cause == "success" and r.stop_called
    assert r.spl > 0.5
    assert r.model_calls["detect"] >= 12  # panorama + approach: one detection call per step


def test_vlfm_fails_cleanly_on_an_impossible_episode() -> None:
    ep = _scene_episode(5, 1)
    house = generate_house(5, CLASSIC)
    absent = "piano"
    assert not house.objects_of(absent)
    ep = ep.model_copy(update={"instruction": f"Find the {absent}", "max_steps": 200})
    env = SimEnv(CFG)
    with NavAgent("vlfm", make_sim_suite("realistic"), env.intrinsics, CFG) as agent:
        r = run_episode(env, agent, ep)
    assert not r.success
    assert r.error is None
    # nothing to find: it explores until the budget is spent (or until nothing is left),
    # never stopping at a candidate
    assert r.failure_cause in {"step_budget", "never_saw_target"}, r.failure_cause
    assert not str(r.diagnostics.get("stop_reason") or "").startswith("reached candidate")
    assert r.steps == 200 or r.diagnostics.get("stop_reason") == "nothing left to explore"
