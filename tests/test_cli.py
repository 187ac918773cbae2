"""The sapnav command end to end: sim gen / show, episodes gen, run (with recording and PNG)."""

from __future__ import annotations

import contextlib
from pathlib import Path

import pytest
from rerun.chunk import RrdReader

from sapnav_bt.cli import main
from sapnav_bt.sim.episodes import load_episodes
from sapnav_bt.sim.house import load_house

SMALL = "camera:\n  width: 160\n  height: 120\n"


def test_sim_gen_and_show(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["sim", "gen", "--seed", "2", "--out", str(tmp_path)]) == 0
    house = load_house(tmp_path / "house-2.yaml")
    assert house.seed == 2 and (tmp_path / "house-2.png").stat().st_size > 1000
    out = tmp_path / "views"
    assert main(["sim", "show", str(tmp_path / "house-2.yaml"), "--out", str(out)]) == 0
    for name in ("plan", "rgb", "depth", "instance"):
        assert (out / f"{name}.png").stat().st_size > 100
    assert main(["sim", "show", "2", "--pose", "1.0,1.0,0.5", "--out", str(out)]) == 0
    assert "rooms" in capsys.readouterr().out


def test_bad_input_is_a_clear_error(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("rooms: 3\n")
    assert main(["sim", "show", str(bad), "--out", str(tmp_path)]) == 2
    assert "bad.yaml" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["sim", "show", "2", "--pose", "one,two", "--out", str(tmp_path)])
    assert main(["run", "--tree", "nope"]) == 2
    assert "choose from" in capsys.readouterr().err


def test_episodes_gen(tmp_path: Path) -> None:
    out = tmp_path / "eps.jsonl"
    assert (
        main(
            ["episodes", "gen", "--houses", "0-1", "--per-level", "1", "--out", str(out), "--quiet"]
        )
        == 0
    )
    eps = load_episodes(out)
    assert len(eps) == 8 and {e.house.seed for e in eps} == {0, 1}


def test_run_records_and_draws(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cfg = tmp_path / "small.yaml"
    cfg.write_text(SMALL + "agent:\n  max_steps: 40\n")
    rrd, png = tmp_path / "run.rrd", tmp_path / "run.png"
    rc = main(
        [
            "run",
            "--tree",
            "sapnav",
            "--house",
            "0",
            "--granularity",
            "room",
            "--config",
            str(cfg),
            "--record",
            str(rrd),
            "--topdown",
            str(png),
        ]
    )
    assert rc == 0
    text = capsys.readouterr().out
    for word in ("success:", "SPL:", "steps:", "path length:", "model calls:"):
        assert word in text
    assert png.stat().st_size > 1000
    entities = {c.entity_path.lstrip("/") for c in RrdReader(rrd).stream()}
    for e in (
        "camera/rgb",
        "camera/depth",
        "map/occupancy",
        "tree/text",
        "tree/graph",
        "events",
        "map/trajectory",
    ):
        assert e in entities, (e, sorted(entities))


def test_run_with_free_instruction(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    cfg = tmp_path / "small.yaml"
    cfg.write_text(SMALL + "agent:\n  max_steps: 30\n")
    rc = main(
        [
            "run",
            "--tree",
            "vlfm",
            "--house",
            "0",
            "--config",
            str(cfg),
            "--instruction",
            "go to the couch",
        ]
    )
    assert rc == 0
    assert "go to the couch" in capsys.readouterr().out
    assert main(["run", "--house", "0", "--instruction", "find the piano"]) == 2


def test_run_a_tree_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    from sapnav_bt.trees.files import shipped_tree_file

    cfg = tmp_path / "small.yaml"
    cfg.write_text(SMALL + "agent:\n  max_steps: 20\n")
    path = str(shipped_tree_file("sapnav"))
    assert main(["run", "--tree", path, "--house", "0", "--config", str(cfg)]) == 0
    assert "success:" in capsys.readouterr().out


def test_version_and_a_dot_graph_named_after_the_tree(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as info:
        main(["--version"])
    assert info.value.code == 0 and capsys.readouterr().out.startswith("sapnav-bt ")
    assert main(["tree", "show", "sapnav", "--granularity", "room", "--format", "dot"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("digraph sapnav_room {") and "pastafarianism" not in out


def test_output_to_a_closed_pipe_exits_quietly(monkeypatch: pytest.MonkeyPatch) -> None:
    """`sapnav ... | head -1`: the reader is gone before the output is written."""
    import io
    import os

    r, w = os.pipe()
    os.close(r)  # nobody reads: every write raises BrokenPipeError
    out = io.TextIOWrapper(os.fdopen(w, "wb", buffering=0), write_through=True)
    monkeypatch.setattr("sys.stdout", out)
    try:
        assert main(["tree", "show", "sapnav"]) == 0
    finally:
        monkeypatch.undo()
        with contextlib.suppress(OSError):
            out.close()


def test_replay_one_episode_of_a_suite_repeats_its_bench_record(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    out = tmp_path / "bench"
    assert (
        main(["bench", "--suite", "smoke", "--variants", "vlfm", "--out", str(out), "--quiet"]) == 0
    )
    record = json.loads((out / "results.jsonl").read_text().splitlines()[0])
    capsys.readouterr()
    eid = record["episode_id"]
    assert main(["run", "--suite", "smoke", "--episode-id", eid, "--tree", "vlfm"]) == 0
    text = capsys.readouterr().out
    assert f"episode {eid}:" in text
    assert f"success: {record['success']}" in text and f"steps: {record['steps']} " in text
    assert main(["run", "--suite", "smoke", "--episode-id", eid[:-1] + "9x"]) == 2
    assert "did you mean" in capsys.readouterr().err


def test_sim_show_list_and_unsatisfiable_instructions_say_what_the_house_has(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["sim", "show", "4", "--list"]) == 0
    listing = capsys.readouterr().out
    assert listing.startswith("house-4: 12 rooms") and "bottle" in listing and "m²)" in listing
    assert main(["run", "--house", "4", "--instruction", "find the piano"]) == 2
    err = capsys.readouterr().err
    assert "it has no 'piano'; it has" in err and "bottle ×2" in err and "--list" in err
    args = ["run", "--house", "4", "--instruction", "find the red bottle in my bedroom"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert "red bottle in the kitchen" in err  # the README's next command finds it there
    assert main(["sim", "show", "4"]) == 2  # neither --out nor --list


@pytest.mark.parametrize(
    ("args", "needle"),
    [
        (["run", "--instruction", ""], "argument --instruction: the instruction is empty"),
        (["run", "--instruction", "x" * 100_000], "100000 characters, more than 2000"),
        (["run", "--seed", "-3"], "argument --seed: a seed is >= 0"),
        (["run", "--topdown", "out.jpg"], "argument --topdown: out.jpg: the file name must end"),
        (["run", "--start", "1,2,3,4"], "argument --start: expected x,y[,yaw]"),
        (["sim", "gen", "--seed", "x", "--out", "o"], "argument --seed: not an integer"),
    ],
)
def test_hostile_arguments_are_one_line_errors(
    args: list[str], needle: str, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as info:
        main(args)
    err = capsys.readouterr().err
    assert info.value.code == 2 and err.count("\n") == 1 and needle in err
    assert len(err) < 400  # a long instruction is clipped, not echoed whole


def test_out_pointing_at_a_file_and_record_into_a_folder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    f = tmp_path / "a-file"
    f.write_text("x")
    for args in (
        ["bench", "--suite", "smoke", "--variants", "vlfm", "--out", str(f)],
        ["run", "--record", str(tmp_path)],
    ):
        with pytest.raises(SystemExit) as info:
            main(args)
        assert info.value.code == 2
        assert capsys.readouterr().err.count("\n") == 1


def test_the_hf_backend_without_its_extra_is_a_one_line_error(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    import importlib.util

    real = importlib.util.find_spec
    monkeypatch.setattr(
        importlib.util, "find_spec", lambda name, *a: None if name == "torch" else real(name, *a)
    )
    cfg = tmp_path / "hf.yaml"
    cfg.write_text("perception:\n  backend: hf\n  hf:\n    detector: {model_path: /models/gd}\n")
    args = ["run", "--house", "0", "--config", str(cfg), "--instruction", "find the bed"]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "needs the hf extra (torch not installed)" in err[0]


def test_recording_options_are_validated(capsys: pytest.CaptureFixture[str]) -> None:
    """--record-jpeg-quality / --record-map-every: bad values and use without --record fail."""
    for args, needle in (
        (["--record", "x.rrd", "--record-jpeg-quality", "0"], "a JPEG quality is in [1, 100]"),
        (["--record", "x.rrd", "--record-jpeg-quality", "high"], "not an integer"),
        (["--record", "x.rrd", "--record-map-every", "0"], "--record-map-every"),
    ):
        with pytest.raises(SystemExit) as info:
            main(["run", *args])
        assert info.value.code == 2
        err = capsys.readouterr().err
        assert needle in err and err.count("\n") == 1
    assert main(["run", "--record-map-every", "3"]) == 2
    assert "need --record FILE.rrd" in capsys.readouterr().err
