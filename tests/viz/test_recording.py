"""EpisodeRecorder writes a readable .rrd with every entity; tree_to_graph reads a py_trees tree.

The recording test runs one short real episode (embedded simulator, simulated realistic
perception, the vlfm tree, 40 steps at 160×120) and reads the file back with rerun's own
reader (``rerun.chunk.RrdReader``) and, when the ``rerun`` binary is installed, with
``rerun rrd verify``.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np
import py_trees
import pytest
from rerun.chunk import RrdReader

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.grid import GridSpec
from sapnav_bt.core.types import Action, EpisodeResult, Granularity, Observation, Pose
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.trees.agent import NavAgent
from sapnav_bt.viz import EpisodeRecorder, status_markdown, tree_to_graph
from sapnav_bt.viz.recording import _MapFrame

MAX_STEPS = 40
EXPECTED = (
    "camera/rgb",
    "camera/depth",
    "camera/detections",
    "map/occupancy",
    "map/value",
    "map/height",
    "map/spec",
    "map/frontiers",
    "map/candidates",
    "map/agent",
    "map/trajectory",
    "map/path",
    "tree/text",
    "tree/graph",
    "events",
    "blackboard",
    "stats/model_calls",
    "stats/frontiers",
    "stats/candidates",
)


def _steps_by_entity(path: Path) -> dict[str, set[int]]:
    """Entity path (without the leading '/') → the ``step`` values it was logged at."""
    out: dict[str, set[int]] = defaultdict(set)
    for chunk in RrdReader(path).stream():
        entity = chunk.entity_path.lstrip("/")
        if chunk.is_static or "step" not in chunk.timeline_names:
            out.setdefault(entity, set())
            continue
        out[entity].update(int(v) for v in chunk.to_record_batch().column("step").to_pylist())
    return dict(out)


def _run(path: Path | None) -> tuple[EpisodeResult, list[int]]:
    """One 40-step vlfm episode at 160×120, recorded to ``path`` (or not, when ``None``)."""
    cfg = SapNavConfig.from_dict({"camera": {"width": 160, "height": 120}})
    house = generate_house(0)
    ep = generate_episodes(house, 1, config=cfg, levels=(Granularity.SCENE,))[0]
    ep = ep.model_copy(update={"max_steps": MAX_STEPS})
    env = SimEnv(cfg, house_loader=lambda _ref: house)
    agent = NavAgent(
        "vlfm", make_sim_suite("realistic"), env.intrinsics, cfg, env.camera_height, env.depth_range
    )
    steps: list[int] = []
    if path is None:
        result = run_episode(env, agent, ep, on_step=lambda step, *_: steps.append(step))
    else:
        with EpisodeRecorder(path, tree_name="vlfm", map_every=5) as recorder:

            def on_step(step: int, obs: Observation, action: Action, ag: object) -> None:
                steps.append(step)
                recorder.log_step(step, obs, action, ag)

            result = run_episode(env, agent, ep, on_step=on_step)
    agent.close()
    assert result.error is None, result.error
    return result, steps


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, EpisodeResult, list[int]]:
    path = tmp_path_factory.mktemp("rec") / "episode.rrd"
    result, steps = _run(path)
    return path, result, steps


def test_recording_does_not_change_the_episode(
    recorded: tuple[Path, EpisodeResult, list[int]],
) -> None:
    """The recorder only reads the agent: the same episode unrecorded ends the same way."""
    _, result, steps = recorded
    plain, plain_steps = _run(None)
    assert plain_steps == steps
    assert (plain.steps, plain.path_length, plain.distance_to_goal, plain.failure_cause) == (
        result.steps,
        result.path_length,
        result.distance_to_goal,
        result.failure_cause,
    )


def test_recording_has_every_entity_over_the_episode(
    recorded: tuple[Path, EpisodeResult, list[int]],
) -> None:
    path, result, steps = recorded
    assert path.stat().st_size > 0
    assert 1 <= len(steps) <= MAX_STEPS
    assert result.steps == len(steps)
    by_entity = _steps_by_entity(path)
    missing = [e for e in EXPECTED if e not in by_entity]
    assert not missing, f"missing entities {missing}; found {sorted(by_entity)}"
    # Per-step entities cover every step of the episode, first to last.
    for entity in (
        "camera/rgb",
        "camera/depth",
        "tree/text",
        "tree/graph",
        "events",
        "map/agent",
        "map/trajectory",
        "stats/model_calls",
    ):
        assert by_entity[entity] == set(steps), entity
    assert min(steps) == 0 and max(steps) == len(steps) - 1
    # Map images: the first step, then at most every five steps (plus a final one at close).
    maps = sorted(by_entity["map/occupancy"])
    assert maps[0] == 0 and maps[-1] == max(steps)
    assert len(maps) < len(steps)
    assert by_entity["blackboard"], "the goal (at least) is logged on the first tick"


def test_rerun_cli_verifies_the_recording(
    recorded: tuple[Path, EpisodeResult, list[int]],
) -> None:
    binary = shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    if not Path(binary).exists():
        pytest.skip("no rerun binary")
    path = recorded[0]
    out = subprocess.run(
        [binary, "rrd", "verify", str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert out.returncode == 0, out.stdout + out.stderr
    printed = subprocess.run(
        [binary, "rrd", "print", str(path)],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert printed.returncode == 0, printed.stderr
    assert "/tree/graph" in printed.stdout and "/camera/rgb" in printed.stdout


def test_two_recorders_coexist(tmp_path: Path) -> None:
    """Each recorder owns its stream: two open at once write two separate, complete files."""
    rgb = np.zeros((12, 16, 3), dtype=np.uint8)
    depth = np.ones((12, 16), dtype=np.float32)
    paths = [tmp_path / "a.rrd", tmp_path / "b.rrd"]
    recs = [EpisodeRecorder(p) for p in paths]
    for k in range(3):
        obs = Observation(rgb=rgb, depth=depth, pose=Pose(x=0.1 * k, y=0.0), step=k)
        recs[0].log_step(k, obs, Action.MOVE_FORWARD, object())
        if k < 2:
            recs[1].log_step(k, obs, Action.TURN_LEFT, object())
    for r in recs:
        r.close()
    assert _steps_by_entity(paths[0])["camera/rgb"] == {0, 1, 2}
    assert _steps_by_entity(paths[1])["camera/rgb"] == {0, 1}


def test_map_frame_puts_cell_centres_on_pixel_centres_with_y_up() -> None:
    spec = GridSpec(resolution=0.5, origin_x=-1.0, origin_y=-2.0, rows=8, cols=6)
    frame = _MapFrame(spec, r0=2, r1=6, c0=1, c1=5)
    xs, ys = spec.cell_to_world(np.array([2, 5]), np.array([1, 4]))
    px = frame.to_px(xs, ys)
    # Cell (row 2, col 1) is the crop's bottom-left: image column 0, last image row (3).
    np.testing.assert_allclose(px[0], [0.5, 3.5])
    # Cell (row 5, col 4) is the crop's top-right: image column 3, first image row.
    np.testing.assert_allclose(px[1], [3.5, 0.5])


def test_tree_to_graph_statuses_and_edges() -> None:
    a = py_trees.behaviours.Success(name="a")
    r = py_trees.behaviours.Running(name="r")
    never = py_trees.behaviours.Success(name="never")
    inner = py_trees.composites.Sequence(name="inner", memory=False, children=[a, r, never])
    fail = py_trees.behaviours.Failure(name="fail")
    root = py_trees.composites.Selector(name="root", memory=False, children=[fail, inner])
    root.tick_once()
    nodes, edges = tree_to_graph(root)
    status = {label: st for _, label, st in nodes}
    assert status == {
        "root": "RUNNING",
        "fail": "FAILURE",
        "inner": "RUNNING",
        "a": "SUCCESS",
        "r": "RUNNING",
        "never": "INVALID",
    }
    ids = {label: nid for nid, label, _ in nodes}
    assert len(set(ids.values())) == len(nodes) == 6
    assert nodes[0][1] == "root"
    assert ids["root"] == str(root.id)
    assert edges == [
        (ids["root"], ids["fail"]),
        (ids["root"], ids["inner"]),
        (ids["inner"], ids["a"]),
        (ids["inner"], ids["r"]),
        (ids["inner"], ids["never"]),
    ]
    md = status_markdown(root, "demo")
    assert md.startswith("### demo") and "```" in md and "never" in md
