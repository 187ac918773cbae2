"""QSSR / AVV layers of the recording: helpers unit-tested, the QSSR entities on a real episode.

The episode test runs the ``sapnav`` tree at room level (embedded simulator, simulated realistic
perception, 160×120, 80 steps), records it and reads it back with ``rerun.chunk.RrdReader``.
That short episode does not reach AVV, so the AVV layers are checked at unit level with a
hand-made ``ViewpointChoice``-like object and footprint, logged to a file and read back.
"""

from __future__ import annotations

from collections import defaultdict
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import numpy.typing as npt
import pytest
import rerun as rr
from rerun.chunk import RrdReader

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.grid import GridSpec
from sapnav_bt.core.types import Action, EpisodeResult, Granularity, Observation
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.trees.agent import NavAgent
from sapnav_bt.viz import EpisodeRecorder
from sapnav_bt.viz import qssr_avv_layers as qa
from sapnav_bt.viz.recording import _MapFrame

MAX_STEPS = 80
QSSR_PATHS = ("map/rooms", "map/doors", "map/room_labels", "map/phi")


def _chunks(path: Path) -> dict[str, list[object]]:
    """Entity path (without '/') → its record batches."""
    out: dict[str, list[object]] = defaultdict(list)
    for chunk in RrdReader(path).stream():
        out[chunk.entity_path.lstrip("/")].append(chunk.to_record_batch())
    return dict(out)


def _columns(batches: list[object]) -> set[str]:
    return {name for b in batches for name in b.schema.names}  # type: ignore[attr-defined]


def _text_lines(batches: list[object]) -> list[str]:
    out: list[str] = []
    for b in batches:
        for name in b.schema.names:  # type: ignore[attr-defined]
            if name.endswith("TextLog:text"):
                for v in b.column(name).to_pylist():  # type: ignore[attr-defined]
                    out += list(v or [])
    return out


# -- a real sapnav episode ---------------------------------------------------------------------
def _episode(
    path: Path | None, house_id: int = 0, max_steps: int = MAX_STEPS
) -> tuple[NavAgent, EpisodeResult, list[int]]:
    """A room-level ``sapnav`` episode at 160×120, recorded to ``path`` (or not)."""
    cfg = SapNavConfig.from_dict({"camera": {"width": 160, "height": 120}})
    house = generate_house(house_id)
    ep = generate_episodes(house, 1, config=cfg, levels=(Granularity.ROOM,))[0]
    ep = ep.model_copy(update={"max_steps": max_steps})
    env = SimEnv(cfg, house_loader=lambda _ref: house)
    agent = NavAgent(
        "sapnav",
        make_sim_suite("realistic"),
        env.intrinsics,
        cfg,
        env.camera_height,
        env.depth_range,
    )
    steps: list[int] = []
    if path is None:
        result = run_episode(env, agent, ep, on_step=lambda step, *_: steps.append(step))
    else:
        with EpisodeRecorder(path, tree_name="sapnav", map_every=5) as recorder:

            def on_step(step: int, obs: Observation, action: Action, ag: object) -> None:
                steps.append(step)
                recorder.log_step(step, obs, action, ag)

            result = run_episode(env, agent, ep, on_step=on_step)
    assert result.error is None, result.error
    return agent, result, steps


@pytest.fixture(scope="module")
def sapnav_recording(
    tmp_path_factory: pytest.TempPathFactory,
) -> tuple[Path, NavAgent, EpisodeResult, list[int]]:
    path = tmp_path_factory.mktemp("rec") / "sapnav.rrd"
    agent, result, steps = _episode(path)
    return path, agent, result, steps


def test_recording_does_not_change_the_sapnav_episode(
    sapnav_recording: tuple[Path, NavAgent, EpisodeResult, list[int]],
) -> None:
    """Reading QSSR/AVV state has no side effects: the unrecorded run ends the same way."""
    _, _, result, steps = sapnav_recording
    _, plain, plain_steps = _episode(None)
    assert plain_steps == steps
    assert (plain.steps, plain.path_length, plain.failure_cause) == (
        result.steps,
        result.path_length,
        result.failure_cause,
    )


def test_avv_entities_on_an_episode_that_reaches_avv(tmp_path: Path) -> None:
    """House 1 (room level) reaches AVV within 300 steps today; checked only if it does."""
    path = tmp_path / "avv_episode.rrd"
    agent, _, _ = _episode(path, house_id=1, max_steps=300)
    assert agent.avv is not None
    if not any(log.repositions for log in agent.avv.logs.values()):
        pytest.skip("this episode never chose a viewpoint (the simulator or tree changed)")
    chunks = _chunks(path)
    for entity in ("map/viewpoints", "map/v_star", "map/rays", "avv/sufficiency", "avv/tau"):
        assert entity in chunks, f"{entity} missing"
    events = _text_lines(chunks["events"])
    n_scores = sum(len(c.scores) for c in agent.avv.logs.values())
    assert sum(": s = " in line and "τ" in line for line in events) == n_scores


def test_sapnav_recording_has_the_qssr_entities(
    sapnav_recording: tuple[Path, NavAgent, EpisodeResult, list[int]],
) -> None:
    path, agent, _, _ = sapnav_recording
    chunks = _chunks(path)
    for entity in QSSR_PATHS:
        assert entity in chunks, f"{entity} missing; have {sorted(chunks)}"
    snaps = [e for e in chunks if e.startswith("snapshots/room_")]
    assert snaps, sorted(chunks)
    assert agent.qssr is not None
    recorded_rooms = {int(e.rsplit("_", 1)[1]) for e in snaps}
    assert recorded_rooms == {r.room_id for r in agent.qssr.memory.records() if r.snapshots}
    # segmentation images carry their annotation contexts; snapshots are JPEGs
    assert any("AnnotationContext" in c for c in _columns(chunks["map/rooms"]))
    assert any("SegmentationImage" in c for c in _columns(chunks["map/rooms"]))
    assert any("AnnotationContext" in c for c in _columns(chunks["map/phi"]))
    assert any("EncodedImage:blob" in c for c in _columns(chunks[snaps[0]]))
    events = _text_lines(chunks["events"])
    assert any(" snapshot → [" in line for line in events)
    assert any("spatial query" in line for line in events) == bool(agent.qssr.decisions)
    # AVV present in the sapnav tree: τ is logged every step
    assert "avv/tau" in chunks


def test_room_segmentation_pixels_agree_with_the_map_frame(
    sapnav_recording: tuple[Path, NavAgent, EpisodeResult, list[int]],
) -> None:
    """A room centroid's pixel (the label's position) is a pixel of that room in map/rooms."""
    _, agent, _, _ = sapnav_recording
    assert agent.qssr is not None and agent.world is not None
    spec = agent.world.maps.spec
    frame = _MapFrame(spec, 0, spec.rows, 0, spec.cols)
    img = qa.class_image(np.asarray(agent.qssr.segmenter.room_layer)[::-1])
    for room in agent.qssr.segmenter.rooms():
        r, c = spec.cell_of(*room.centroid)
        if agent.qssr.segmenter.room_layer[r, c] != room.id:
            continue  # a non-convex room's centroid can fall outside it
        u, v = frame.to_px([room.centroid[0]], [room.centroid[1]])[0]
        assert img[int(v), int(u)] == room.id + 1


# -- helper units ------------------------------------------------------------------------------
def test_room_colours_are_stable_and_distinct() -> None:
    assert qa.room_colour(3) == qa.room_colour(3)
    assert len({qa.room_colour(k) for k in range(len(qa.PALETTE))}) == len(qa.PALETTE)
    assert len({qa.type_colour(i) for i in range(14)}) == 14


def test_room_labels_show_c_k() -> None:
    assert qa.room_label(2, {"hallway", "bedroom"}) == "2: bedroom+hallway"
    assert qa.room_label(0, set()) == "0: ?"
    assert qa.snapshot_line(1, "entry", {"kitchen"}) == "room 1: entry snapshot → [kitchen]"


def test_visibility_colour_runs_red_to_green() -> None:
    assert qa.visibility_colour(0.0) == (255, 0, 0)
    assert qa.visibility_colour(1.0) == (0, 255, 0)
    assert qa.visibility_colour(0.5) == (255, 255, 0)
    assert qa.visibility_colour(float("nan")) == qa.DROPPED_COLOUR
    reds = [qa.visibility_colour(v)[0] for v in np.linspace(0, 1, 11)]
    assert reds == sorted(reds, reverse=True)


def test_class_image_and_stitching() -> None:
    ids = np.array([[-1, 0], [4, 300]], dtype=np.int32)
    out = qa.class_image(ids)
    assert out.dtype == np.uint16 and out.tolist() == [[0, 1], [5, 301]]
    assert qa.class_image(ids[:1]).dtype == np.uint8
    frames = [np.full((120, 160, 3), i * 20, np.uint8) for i in range(12)]
    img = qa.stitch_frames(frames)
    assert img.shape[1] <= qa.SNAPSHOT_MAX_WIDTH and img.shape[2] == 3
    assert qa.stitch_frames(frames[:2]).shape == (120, 320, 3)
    # every snapshot lands on one fixed canvas (an EncodedImage entity may not change size)
    w, h = qa.SNAPSHOT_CANVAS
    for n in (1, 2, 5, 12):
        canvas = qa.fit_canvas(qa.stitch_frames(frames[:n]))
        assert canvas.shape == (h, w, 3)
    big = qa.fit_canvas(np.full((720, 2000, 3), 200, np.uint8))
    assert big.shape == (h, w, 3) and big[0, 0, 0] == 200 and big[-1, -1, 0] == 0


@dataclass
class _Log:
    scores: list[int] = field(default_factory=list)
    verdict: bool | None = None
    reason: str = ""


def test_service_diff_reports_each_change_once() -> None:
    diff = qa.ServiceDiff()
    logs = {3: _Log([6])}
    lines, scores = diff.avv(logs, 7)
    assert lines == ["candidate 3: s = 6 < τ 7"] and scores == [(3, 6)]
    assert diff.avv(logs, 7) == ([], [])
    logs[3].scores.append(8)
    logs[3].verdict, logs[3].reason = False, "not red"
    lines, _ = diff.avv(logs, 7)
    assert lines == ["candidate 3: s = 8 ≥ τ 7", "candidate 3: rejected: not red"]
    logs[4] = _Log([7], True)
    assert diff.avv(logs, 7)[0] == ["candidate 4: s = 7 ≥ τ 7", "candidate 4: accepted"]
    decisions: dict[int, tuple[bool | None, str]] = {3: (False, "room type 'bathroom'")}
    assert diff.qssr(decisions) == ["candidate 3: spatial query rejected — room type 'bathroom'"]
    assert diff.qssr(decisions) == []


@dataclass
class _Choice:
    points: npt.NDArray[np.float64]
    visibility: npt.NDArray[np.float64]
    kept: npt.NDArray[np.bool_]
    reasons: tuple[str, ...]
    best: tuple[float, float]
    best_visibility: float


@dataclass
class _Door:
    id: int
    confirmed: bool

    def cut_segment(self, extension: float) -> tuple[tuple[float, float], tuple[float, float]]:
        return ((1.0 - extension, 2.0), (2.0 + extension, 2.0))


@dataclass
class _Room:
    id: int
    centroid: tuple[float, float]


def test_avv_and_vector_helpers_log_readable_entities(tmp_path: Path) -> None:
    spec = GridSpec(resolution=0.1, origin_x=-1.0, origin_y=-1.0, rows=60, cols=60)
    frame = _MapFrame(spec, 0, 60, 0, 60)
    pts = np.array([[0.5, 0.5], [1.0, 0.5], [1.5, 0.5], [2.0, 0.5]])
    choice = _Choice(
        points=pts,
        visibility=np.array([0.1, 0.9, np.nan, np.nan]),
        kept=np.array([True, True, False, False]),
        reasons=("", "", "not navigable", "unreachable"),
        best=(1.0, 0.5),
        best_visibility=0.9,
    )
    footprint = spec.cell_to_world(np.repeat(np.arange(30, 40), 10), np.tile(np.arange(30, 40), 10))
    vp = qa.viewpoint_points(choice, frame.to_px)
    assert vp.labels is not None and vp.colors is not None
    labels = [str(x) for x in vp.labels.as_arrow_array().to_pylist()]
    assert labels[2:] == ["not navigable", "unreachable"]
    rays = qa.ray_strips(choice.best, footprint, frame.to_px)
    assert rays.strips is not None and len(rays.strips.as_arrow_array()) == qa.MAX_RAYS
    # v* drawn where the map frame puts it
    u, v = frame.to_px([1.0], [0.5])[0]
    assert (u, v) == pytest.approx((20.0, 45.0))

    path = tmp_path / "avv.rrd"
    rec = rr.RecordingStream("sapnav-bt-test")
    rec.save(str(path))
    rec.set_time("step", sequence=0)
    rec.log("map/viewpoints", vp)
    rec.log("map/v_star", qa.v_star_point(choice, frame.to_px))
    rec.log("map/rays", rays)
    rec.log("map/doors", qa.door_strips([_Door(0, True), _Door(1, False)], frame.to_px, 0.15))
    rooms = [_Room(0, (0.0, 0.0)), _Room(1, (3.0, 3.0))]
    types = {0: {"bedroom", "hallway"}}.get
    rec.log("map/room_labels", qa.room_label_points(rooms, lambda k: types(k, set()), frame.to_px))
    rec.log("map/phi", qa.phi_context(("bedroom", "kitchen")))
    rec.log("avv/sufficiency", rr.Scalars(6.0))
    rec.flush()
    rec.disconnect()
    chunks = _chunks(path)
    for entity in ("map/viewpoints", "map/v_star", "map/rays", "map/doors", "map/room_labels"):
        assert entity in chunks
    assert "avv/sufficiency" in chunks
