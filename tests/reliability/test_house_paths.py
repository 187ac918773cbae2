"""House files named by episode and mission files stay under the file's own folder (the dataset
root): absolute paths, ``..`` and links out of the root are refused when the file is read; a
relative path is read relative to the file, wherever the command runs from."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest

from sapnav_bt.cli import main
from sapnav_bt.core.errors import EpisodeFileError
from sapnav_bt.eval.missions import (
    MissionFileError,
    generate_missions,
    load_missions,
    save_missions,
)
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes, load_episodes, save_episodes
from sapnav_bt.sim.house import load_house

EXAMPLE_HOUSE = Path(__file__).resolve().parents[2] / "docs" / "examples" / "two_rooms.yaml"


@pytest.fixture
def dataset(tmp_path: Path) -> Path:
    """``tmp/data/houses/two_rooms.yaml`` and ``tmp/data/eps.jsonl`` naming it relatively."""
    root = tmp_path / "data"
    (root / "houses").mkdir(parents=True)
    shutil.copy(EXAMPLE_HOUSE, root / "houses" / "two_rooms.yaml")
    return root


def _episode_line(dataset: Path, house_path: str, episode_id: str = "e0") -> str:
    house = load_house(dataset / "houses" / "two_rooms.yaml")
    from sapnav_bt.core.types import HouseRef

    ep = generate_episodes(house, 1, seed=0, house_ref=HouseRef(path="houses/two_rooms.yaml"))[0]
    rec = json.loads(ep.model_dump_json())
    rec["house"] = {"seed": None, "path": house_path}
    rec["episode_id"] = episode_id
    return json.dumps(rec) + "\n"


@pytest.mark.parametrize(
    ("house_path", "message"),
    [
        ("../outside.yaml", r"escapes the dataset root \('\.\.' not allowed\)"),
        ("houses/../../outside.yaml", r"escapes the dataset root"),
        ("/etc/passwd", r"absolute path '/etc/passwd' not allowed"),
        ("C:\\houses\\h.yaml", r"absolute path"),
        ("", r"empty path"),
    ],
)
def test_escaping_house_paths_are_refused_naming_the_record(
    dataset: Path, house_path: str, message: str
) -> None:
    f = dataset / "eps.jsonl"
    f.write_text(
        _episode_line(dataset, "houses/two_rooms.yaml") + _episode_line(dataset, house_path, "e1")
    )
    with pytest.raises(EpisodeFileError, match=message) as info:
        load_episodes(f)
    assert info.value.field == "line 2.house.path" and str(f) in str(info.value)


@pytest.mark.skipif(not hasattr(os, "symlink"), reason="needs symbolic links")
def test_a_link_out_of_the_root_is_refused(dataset: Path, tmp_path: Path) -> None:
    outside = tmp_path / "elsewhere"
    outside.mkdir()
    shutil.copy(EXAMPLE_HOUSE, outside / "h.yaml")
    (dataset / "link").symlink_to(outside, target_is_directory=True)
    f = dataset / "eps.jsonl"
    f.write_text(_episode_line(dataset, "link/h.yaml"))
    with pytest.raises(EpisodeFileError, match="resolves outside the dataset root"):
        load_episodes(f)


def test_relative_paths_are_read_relative_to_the_file_not_the_working_directory(
    dataset: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    f = dataset / "eps.jsonl"
    f.write_text(_episode_line(dataset, "houses/two_rooms.yaml"))
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    (ep,) = load_episodes(f)
    assert ep.house.path == "houses/two_rooms.yaml"  # kept as written
    assert ep.house.root == str(dataset.resolve())
    obs = SimEnv().reset(ep)
    assert obs.rgb.shape[2] == 3


def test_the_root_is_never_read_from_a_file(dataset: Path) -> None:
    f = dataset / "eps.jsonl"
    rec = json.loads(_episode_line(dataset, "houses/two_rooms.yaml"))
    rec["house"]["_root"] = "/"
    f.write_text(json.dumps(rec) + "\n")
    with pytest.raises(EpisodeFileError):
        load_episodes(f)


def test_save_writes_paths_relative_to_the_output_and_reads_back(
    dataset: Path, tmp_path: Path
) -> None:
    f = dataset / "eps.jsonl"
    f.write_text(_episode_line(dataset, "houses/two_rooms.yaml"))
    eps = load_episodes(f)
    again = save_episodes(eps, dataset / "copies" / "../copy.json")  # same folder, other name
    assert json.loads(again.read_text())["episodes"][0]["house"]["path"] == "houses/two_rooms.yaml"
    assert load_episodes(again)[0].house.root == str(dataset.resolve())
    with pytest.raises(EpisodeFileError, match=r"outside .*relative to their own folder"):
        save_episodes(eps, dataset / "houses" / "sub" / "eps.jsonl")
    assert not (dataset / "houses" / "sub").exists()  # nothing written on refusal


def test_missions_are_confined_the_same_way(dataset: Path) -> None:
    from sapnav_bt.core.types import HouseRef

    house = load_house(dataset / "houses" / "two_rooms.yaml")
    ms = generate_missions(house, 1, seed=0, length=2, house_ref=HouseRef(path="x.yaml"))
    rec = json.loads(ms[0].model_dump_json())
    rec["house"] = {"seed": None, "path": "../../x.yaml"}
    f = dataset / "missions.jsonl"
    f.write_text(json.dumps(rec) + "\n")
    with pytest.raises(MissionFileError, match="escapes the dataset root"):
        load_missions(f)
    good = ms[0].model_copy(update={"house": HouseRef(path=str(dataset / "houses/two_rooms.yaml"))})
    out = save_missions([good], dataset / "missions.json")
    assert load_missions(out)[0].house.path == "houses/two_rooms.yaml"


def test_cli_gen_writes_relative_paths_and_refuses_a_house_outside_the_output(
    dataset: Path,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    monkeypatch.chdir(dataset)
    out = dataset / "eps" / "../eps.jsonl"
    args = ["episodes", "gen", "--houses", "houses/two_rooms.yaml", "--per-level", "1"]
    assert main([*args, "--out", str(out), "--quiet"]) == 0
    paths = {json.loads(line)["house"]["path"] for line in out.read_text().splitlines()}
    assert paths == {"houses/two_rooms.yaml"}
    capsys.readouterr()
    assert main([*args, "--out", str(tmp_path / "other" / "eps.jsonl"), "--quiet"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "outside" in err[0] and "Traceback" not in err[0]
