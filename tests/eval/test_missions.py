"""Multi-goal missions: continuation, persistence across subtasks, SeqSR, mission files."""

from __future__ import annotations

import itertools
import json
import math
from functools import cache
from pathlib import Path

import pytest

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import EpisodeResult, Granularity, HouseRef, Pose
from sapnav_bt.eval.missions import (
    Mission,
    MissionFileError,
    MissionResult,
    Subtask,
    generate_missions,
    load_missions,
    mission_metrics,
    run_mission,
    save_missions,
    seq_sr,
)
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.trees.agent import NavAgent

CFG = SapNavConfig.from_dict({"camera": {"width": 160, "height": 120}})
STEPS = 25


@cache
def _house():  # type: ignore[no-untyped-def]
    return generate_house(7)


@cache
def _mission() -> Mission:
    return generate_missions(_house(), 1, seed=3, config=CFG)[0]


def _run(keep_world: bool) -> tuple[MissionResult, dict[str, list[object]]]:
    house = _house()
    env = SimEnv(CFG, house_loader=lambda _r: house)
    agent = NavAgent(
        "sapnav", make_sim_suite("perfect"), env.intrinsics, CFG, env.camera_height, env.depth_range
    )
    seen: dict[str, list[object]] = {"start": [], "end": [], "world": [], "blacklist": []}

    def start(i: int, ag: NavAgent) -> None:
        assert ag.world is not None
        seen["start"].append(int(ag.world.maps["explored"].sum()))
        seen["world"].append(id(ag.world))
        seen["blacklist"].append(len(ag.world.blacklist_entries()))

    def end(i: int, ag: NavAgent, r: EpisodeResult) -> None:
        assert ag.world is not None
        seen["end"].append(int(ag.world.maps["explored"].sum()))
        # a rejected object for this goal must not stay rejected for the next one
        ag.world.blacklist_store.add(10_000 + i, "chair", 0.0, 0.0, "test", 0)

    with agent:
        result = run_mission(
            env,
            agent,
            _mission(),
            keep_world=keep_world,
            max_steps=STEPS,
            on_subtask_start=start,
            on_subtask_end=end,
        )
    return result, seen


@cache
def _kept() -> tuple[MissionResult, dict[str, list[object]]]:
    return _run(True)


def test_generated_mission_has_five_mixed_subtasks() -> None:
    m = _mission()
    assert len(m.subtasks) == 5
    assert len({s.goal.granularity for s in m.subtasks if s.goal}) >= 2
    assert all(s.target_ids and s.view_points for s in m.subtasks)
    assert m.max_steps == 500


def test_each_subtask_starts_where_the_last_ended() -> None:
    result, _ = _kept()
    assert len(result.subtasks) == 5
    assert result.starts[0] == _mission().start
    for i in range(4):
        a, b = result.ends[i], result.starts[i + 1]
        assert math.isclose(a.x, b.x) and math.isclose(a.y, b.y) and math.isclose(a.yaw, b.yaw)
    assert all(r.steps <= STEPS for r in result.subtasks)
    assert [r.episode_id for r in result.subtasks] == [f"{result.mission_id}-{i}" for i in range(5)]


def test_maps_persist_with_keep_world_and_blacklist_resets() -> None:
    _, seen = _kept()
    assert len(set(seen["world"])) == 1  # one WorldModel for the whole mission
    for i in range(4):
        assert seen["start"][i + 1] == seen["end"][i] > 0
    assert seen["blacklist"] == [0, 0, 0, 0, 0]


def test_fresh_maps_without_keep_world() -> None:
    result, seen = _run(False)
    assert len(set(seen["world"])) == 5
    assert seen["start"] == [0, 0, 0, 0, 0]
    assert all(e > 0 for e in seen["end"])  # type: ignore[operator]
    assert not result.keep_world


def _res(ok: bool, i: int = 0) -> EpisodeResult:
    return EpisodeResult(
        episode_id=f"e{i}",
        granularity=Granularity.SCENE,
        instruction="Find the chair",
        tree="t",
        success=ok,
        spl=0.5 if ok else 0.0,
        soft_spl=0.0,
        distance_to_goal=0.1,
        geodesic_distance=2.0,
        path_length=3.0,
        steps=10,
        stop_called=True,
    )


def _mres(oks: list[bool], length: int = 5) -> MissionResult:
    p = Pose(x=0.0, y=0.0)
    return MissionResult(
        mission_id="m",
        keep_world=True,
        subtasks=tuple(_res(o, i) for i, o in enumerate(oks)),
        starts=(p,) * len(oks),
        ends=(p,) * len(oks),
        length=length,
    )


def test_seqsr_on_hand_made_results() -> None:
    results = [
        _mres([True, True, True, True, True]),
        _mres([True, True, False, True, True]),
        _mres([False, True, True, True, True]),
        _mres([True, False, True, True, True]),
    ]
    m = mission_metrics(results)
    assert [m[f"SeqSR@{k}"] for k in range(1, 6)] == [0.75, 0.5, 0.25, 0.25, 0.25]
    values = [seq_sr(results, k) for k in range(1, 6)]
    assert all(a >= b for a, b in itertools.pairwise(values))
    per = m["per_subtask"]
    assert [p["SR"] for p in per] == [0.75, 0.75, 0.75, 1.0, 1.0]
    assert per[0]["SPL"] == pytest.approx(0.375)
    assert m["subtasks"] == 20 and m["SR"] == pytest.approx(17 / 20)
    # a mission cut short never counts as succeeding past its end
    assert seq_sr([_mres([True, True], length=5)], 3) == 0.0
    assert math.isnan(seq_sr([], 1))
    json.dumps(m)  # bench-friendly


def test_mission_file_round_trip(tmp_path: Path) -> None:
    missions = generate_missions(_house(), 2, seed=1, config=CFG)
    for name in ("m.json", "m.jsonl"):
        p = save_missions(missions, tmp_path / name)
        assert load_missions(p) == missions


def test_hand_written_mission_without_targets(tmp_path: Path) -> None:
    ep = _mission()
    m = Mission(
        mission_id="hand",
        house=HouseRef(seed=7),
        start=ep.start,
        subtasks=(Subtask(instruction=ep.subtasks[0].instruction, goal=ep.subtasks[0].goal),),
        max_steps=5,
    )
    p = save_missions([m], tmp_path / "hand.json")
    (loaded,) = load_missions(p)
    house = _house()
    env = SimEnv(CFG, house_loader=lambda _r: house)
    agent = NavAgent(
        "vlfm", make_sim_suite("perfect"), env.intrinsics, CFG, env.camera_height, env.depth_range
    )
    with agent:
        r = run_mission(env, agent, loaded)
    assert r.subtasks[0].steps == 5 and r.subtasks[0].failure_cause != "error"


@pytest.mark.parametrize(
    ("content", "field"),
    [
        ("{not json", None),
        ('{"format": "other", "missions": []}', "format"),
        ('{"missions": {}}', "missions"),
        (
            '{"missions": [{"mission_id": "a", "house": {"seed": 1}, "start": {"x": 0, "y": 0}}]}',
            "missions.0.subtasks",
        ),
        (
            '[{"mission_id": "a", "house": {"seed": 1}, "start": {"x": 0, "y": 0},'
            ' "subtasks": [{"instruction": ""}]}]',
            "missions.0.subtasks.0.instruction",
        ),
    ],
)
def test_bad_mission_files_name_file_and_field(
    tmp_path: Path, content: str, field: str | None
) -> None:
    p = tmp_path / "bad.json"
    p.write_text(content)
    with pytest.raises(MissionFileError) as err:
        load_missions(p)
    assert str(p) in str(err.value)
    assert err.value.field == field


def test_bad_extension_and_duplicates(tmp_path: Path) -> None:
    with pytest.raises(MissionFileError, match="extension"):
        load_missions(tmp_path / "m.yaml")
    m = _mission()
    p = save_missions([m], tmp_path / "dup.jsonl")
    p.write_text(p.read_text() * 2)
    with pytest.raises(MissionFileError, match="duplicate"):
        load_missions(p)


def test_cli_run_mission_prints_subtasks_and_seqsr(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from sapnav_bt.cli import main

    m = _mission().model_copy(update={"max_steps": 5})
    p = save_missions([m], tmp_path / "m.jsonl")
    cfg = tmp_path / "cfg.yaml"
    cfg.write_text("camera: {width: 160, height: 120}\n")
    code = main(["run", "--mission", str(p), "--tree", "vlfm", "--config", str(cfg)])
    out = capsys.readouterr().out
    assert code == 0
    assert out.count("steps 5") == 5 and "[5]" in out
    assert all(f"SeqSR@{k}" in out for k in range(1, 6))
