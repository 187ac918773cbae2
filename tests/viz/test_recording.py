"""EpisodeRecorder writes a readable .rrd with every entity; tree_to_graph reads a py_trees tree.

The recording test runs one short real episode (embedded simulator, simulated realistic
perception, the vlfm tree, 40 steps at 160×120) and reads the file back with rerun's own
reader (``rerun.chunk.RrdReader``) and, when the ``rerun`` binary is installed, with
``rerun rrd verify`` and ``rerun rrd stats``. The read-back checks what rerun's viewer needs:
map images that may change size are raw palette images, every ``EncodedImage`` entity keeps
one size, the tree graph's nodes carry the recorder's tidy-tree positions, and the file has
about as few chunks as its lower bound (no "may be unoptimized" warning).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from collections import defaultdict
from itertools import combinations, pairwise
from pathlib import Path
from typing import Any

import cv2
import numpy as np
import py_trees
import pytest
from rerun.chunk import RrdReader

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.errors import InputError
from sapnav_bt.core.grid import GridSpec
from sapnav_bt.core.types import Action, EpisodeResult, Granularity, Observation, Pose
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.trees.agent import NavAgent
from sapnav_bt.trees.builders import build_tree
from sapnav_bt.viz import EpisodeRecorder, status_markdown, tree_to_graph
from sapnav_bt.viz.recording import COLOUR_BINS, _binned, _MapFrame
from sapnav_bt.viz.tree_display import (
    INDENT,
    LEVEL_HEIGHT,
    ROW_HEIGHT,
    NodeBox,
    box_width,
    indented_layout,
    tree_layout,
)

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
    "map/heading",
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
        "map/heading",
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
    binary = _rerun_binary()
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


def _rerun_binary() -> str:
    binary = shutil.which("rerun") or str(Path(sys.executable).with_name("rerun"))
    if not Path(binary).exists():
        pytest.skip("no rerun binary")
    return binary


def _rows(path: Path, entity: str, column: str) -> list[tuple[int, Any]]:
    """``(step, value)`` of every temporal row of ``entity`` that has ``column``, by step."""
    out: list[tuple[int, Any]] = []
    for chunk in RrdReader(path).stream():
        if chunk.entity_path.lstrip("/") != entity or chunk.is_static:
            continue
        rb = chunk.to_record_batch()
        if column not in rb.schema.names:
            continue
        steps = rb.column("step").to_pylist()
        values = rb.column(column).to_pylist()
        out += [(int(s), v) for s, v in zip(steps, values, strict=True) if v is not None]
    return sorted(out, key=lambda sv: sv[0])


def test_map_images_may_grow_and_encoded_images_never_change_size(
    recorded: tuple[Path, EpisodeResult, list[int]],
) -> None:
    """Rerun's viewer decodes an EncodedImage entity like a video: its size must be fixed.

    The map layers grow with the explored area, so they are raw palette images (their size
    may change): per step, their sizes only ever widen and the three layers agree. Every
    EncodedImage entity (the camera) has one size over the whole recording.
    """
    path = recorded[0]
    sizes: dict[str, list[tuple[int, tuple[int, int]]]] = {}
    for entity in ("map/occupancy", "map/value", "map/height"):
        assert not _rows(path, entity, "EncodedImage:blob"), entity
        fmt = _rows(path, entity, "SegmentationImage:format")
        assert fmt, f"{entity}: no SegmentationImage"
        sizes[entity] = [(s, (f[0]["width"], f[0]["height"])) for s, f in fmt]
        ws = [w for _, (w, _h) in sizes[entity]]
        hs = [h for _, (_w, h) in sizes[entity]]
        assert ws == sorted(ws) and hs == sorted(hs), f"{entity} shrank: {sizes[entity]}"
    assert sizes["map/occupancy"] == sizes["map/value"] == sizes["map/height"]
    # the legends are static, logged once
    static = [
        c.entity_path.lstrip("/")
        for c in RrdReader(path).stream()
        if c.is_static and "AnnotationContext:context" in c.to_record_batch().schema.names
    ]
    assert sorted(static) == ["map/height", "map/occupancy", "map/value"]
    blobs = _rows(path, "camera/rgb", "EncodedImage:blob")
    shapes = {
        np.asarray(cv2.imdecode(np.frombuffer(bytes(b[0]), np.uint8), cv2.IMREAD_COLOR)).shape
        for _, b in blobs
    }
    assert shapes == {(120, 160, 3)}


def test_graph_nodes_carry_the_indented_tree_positions(
    recorded: tuple[Path, EpisodeResult, list[int]],
) -> None:
    """Every tick's GraphNodes has one position per node, the same indented layout each tick."""
    path, _, steps = recorded
    ids = _rows(path, "tree/graph", "GraphNodes:node_ids")
    pos = dict(_rows(path, "tree/graph", "GraphNodes:positions"))
    labels = dict(_rows(path, "tree/graph", "GraphNodes:labels"))
    assert [s for s, _ in ids] == steps
    first = None
    for step, node_ids in ids:
        p = pos[step]
        assert isinstance(node_ids, list) and isinstance(p, list)
        assert len(p) == len(node_ids) and all(len(xy) == 2 for xy in p)
        first = first or (node_ids, p)
        assert (node_ids, p) == first, "the layout must not move between ticks"
    assert first is not None
    node_ids, p = first
    lab = labels[steps[0]]
    assert isinstance(lab, list)
    boxes = [
        NodeBox(str(n), float(x), float(y), box_width(str(t)), 24.0)
        for n, (x, y), t in zip(node_ids, p, lab, strict=True)
    ]
    assert not [(a.id, b.id) for a, b in combinations(boxes, 2) if a.overlaps(b)]
    # edges: logged once (the tree never changes within the episode), parent above child
    edges = _rows(path, "tree/graph", "GraphEdges:edges")
    assert len(edges) == 1 and edges[0][0] == steps[0]
    y = {b.id: b.y for b in boxes}
    for e in edges[0][1]:
        src, dst = (e["first"], e["second"]) if isinstance(e, dict) else e
        assert y[src] < y[dst]


def test_chunks_near_the_lower_bound_and_no_unoptimized_warning(
    recorded: tuple[Path, EpisodeResult, list[int]],
) -> None:
    """``rerun rrd stats``: effective chunks within 1.5× of its lower bound, no warning."""
    out = subprocess.run(
        [_rerun_binary(), "rrd", "stats", str(recorded[0])],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert out.returncode == 0, out.stderr
    text = out.stdout + out.stderr
    assert "unoptimized" not in text, text[-2000:]
    lower = _count(r"theoretical lower bound:\s*([\d ]+?) chunks", text)
    effective = _count(r"effective:\s*([\d ]+?) chunks", text)
    assert effective <= 1.5 * lower, (effective, lower)


def _count(pattern: str, text: str) -> int:
    """The number (thousands separated by spaces, as rerun prints them) ``pattern`` captures."""
    m = re.search(pattern, text)
    assert m is not None, f"{pattern!r} not in rerun rrd stats' output"
    return int(m.group(1).replace(" ", ""))


@pytest.mark.parametrize("name", ["vlfm", "sapnav"])
def test_tree_layout_of_shipped_trees_is_a_tidy_tree(name: str) -> None:
    """No two node boxes overlap, parents sit one level above children, children in order."""
    root = build_tree(name, Granularity.REGION, SapNavConfig())
    _check_layout(root)


def test_tree_layout_with_a_wide_parent_and_uneven_children() -> None:
    """A parent whose name is wider than its children's block stays inside its interval."""
    wide = py_trees.composites.Sequence(
        name="a very long composite name indeed, wider than its children",
        memory=False,
        children=[
            py_trees.behaviours.Success(name="x"),
            py_trees.behaviours.Success(name="a much longer leaf name"),
        ],
    )
    neighbour = py_trees.composites.Selector(
        name="neighbour with a long name too",
        memory=False,
        children=[py_trees.behaviours.Success(name=f"leaf {k}") for k in range(4)],
    )
    root = py_trees.composites.Selector(
        name="r", memory=False, children=[wide, py_trees.behaviours.Failure(name="f"), neighbour]
    )
    _check_layout(root)


def _check_layout(root: py_trees.behaviour.Behaviour) -> None:
    boxes = tree_layout(root)
    nodes = list(root.iterate())
    assert len(boxes) == len(nodes) == len({str(n.id) for n in nodes})
    clashes = [(a.id, b.id) for a, b in combinations(boxes.values(), 2) if a.overlaps(b)]
    assert not clashes
    for node in nodes:
        me = boxes[str(node.id)]
        assert me.width == box_width(node.name)
        kids = [boxes[str(c.id)] for c in node.children]
        for k in kids:
            assert k.y == me.y + LEVEL_HEIGHT  # one level below
        # left to right in tree order, and the boxes do not touch
        for a, b in pairwise(kids):
            assert a.x + a.width / 2 < b.x - b.width / 2
    assert boxes[str(root.id)].y == 0.0


@pytest.mark.parametrize("name", ["vlfm", "sapnav"])
def test_indented_layout_is_one_row_per_node_in_tick_order(name: str) -> None:
    """No overlaps; each child one indent right of its parent, below it, siblings in order;
    and the layout is far narrower than the tidy one (why recordings use it)."""
    root = build_tree(name, Granularity.REGION, SapNavConfig())
    boxes = indented_layout(root)
    nodes = list(root.iterate())
    assert len(boxes) == len(nodes)
    assert not [(a.id, b.id) for a, b in combinations(boxes.values(), 2) if a.overlaps(b)]
    # rows follow py_trees' own depth-first order (the order the tree ticks its children)
    ordered = sorted(boxes.values(), key=lambda b: b.y)
    assert [b.id for b in ordered] == _preorder(root)
    assert [b.y for b in ordered] == [k * ROW_HEIGHT for k in range(len(nodes))]
    for node in nodes:
        me = boxes[str(node.id)]
        assert me.width == box_width(node.name)
        left = me.x - me.width / 2
        for a, b in pairwise([boxes[str(c.id)] for c in node.children]):
            assert a.y < b.y and a.x - a.width / 2 == b.x - b.width / 2
        for c in node.children:
            k = boxes[str(c.id)]
            assert k.y > me.y and k.x - k.width / 2 == pytest.approx(left + INDENT)
    if name == "sapnav":
        assert _span(list(boxes.values())) < 0.3 * _span(list(tree_layout(root).values()))


def _span(boxes: list[NodeBox]) -> float:
    return max(b.x + b.width / 2 for b in boxes) - min(b.x - b.width / 2 for b in boxes)


def _preorder(root: py_trees.behaviour.Behaviour) -> list[str]:
    out = [str(root.id)]
    for c in root.children:
        out += _preorder(c)
    return out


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


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"map_every": 0}, "map_every"),
        ({"jpeg_quality": 0}, "jpeg_quality"),
        ({"jpeg_quality": 101}, "jpeg_quality"),
        ({"depth_downsample": 0}, "depth_downsample"),
        ({"crop_margin_m": -1.0}, "crop_margin_m"),
        ({"crop_margin_m": float("nan")}, "crop_margin_m"),
    ],
)
def test_bad_recorder_options_name_the_option(
    tmp_path: Path, kwargs: dict[str, Any], field: str
) -> None:
    with pytest.raises(InputError) as info:
        EpisodeRecorder(tmp_path / "x.rrd", **kwargs)
    assert field in str(info.value)
    assert not (tmp_path / "x.rrd").exists()


def test_binned_layers_and_legends() -> None:
    """Unknown cells are class 1; known cells span classes 2..COLOUR_BINS+1 over their range."""
    values = np.array([[0.0, 0.5], [1.0, 7.0]])
    known = np.array([[True, True], [True, False]])
    img, (lo, hi) = _binned(values, known)
    assert (lo, hi) == (0.0, 1.0)
    assert abs(int(img[0, 1]) - (2 + (COLOUR_BINS - 1) / 2)) <= 0.5  # mid-range, mid-palette
    assert img[0, 0] == 2 and img[1, 0] == COLOUR_BINS + 1 and img[1, 1] == 1
    flat, _ = _binned(np.full((2, 2), 3.0), np.ones((2, 2), bool))
    assert set(flat.ravel().tolist()) == {2}
    none, rng = _binned(values, np.zeros((2, 2), bool))
    assert rng == (0.0, 0.0) and set(none.ravel().tolist()) == {1}
