"""The episode top-down picture: candidates, start and stop markers, a legend of what is
drawn, and labels that never overlap."""

from __future__ import annotations

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.trees.agent import NavAgent
from sapnav_bt.viz.topdown import draw_episode_layout


def test_episode_picture_labels_markers_and_legend() -> None:
    cfg = SapNavConfig.from_dict(
        {"camera": {"width": 160, "height": 120}, "agent": {"max_steps": 60}}
    )
    episode = generate_episodes(generate_house(0), 1, seed=0, config=cfg)[0]
    env = SimEnv(cfg)
    agent = NavAgent("vlfm", make_sim_suite("realistic"), env.intrinsics, cfg)
    run_episode(env, agent, episode)
    img, layout = draw_episode_layout(env, agent, episode)
    assert img.ndim == 3 and img.shape[0] > layout.body_origin[0]
    assert {"start", "stop", "agent", "path", "explored", "target"} <= layout.used_kinds
    assert layout.used_kinds == layout.legend_kinds
    boxes = layout.label_boxes
    assert all(
        a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1]
        for i, a in enumerate(boxes)
        for b in boxes[i + 1 :]
    )
    if agent.world is not None and list(agent.world.objects.candidates()):
        assert any(":" in t for t in layout.labels)  # candidates are labelled id:label
