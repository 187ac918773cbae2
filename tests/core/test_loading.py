"""One bounded loader for every YAML / JSON file: alias bombs, deep nesting, wrong encodings
and oversized files are one-line errors naming the file, in bounded time."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.errors import ConfigError, EpisodeFileError, HouseFileError
from sapnav_bt.core.loading import MAX_DEPTH, json_depth, load_structured, parse_yaml
from sapnav_bt.core.records import read_records
from sapnav_bt.sim.house import load_house
from sapnav_bt.trees.files import load_tree_file
from sapnav_bt.trees.spec import TreeFileError

BOMB = "a: &a [x, x, x, x, x, x, x, x, x]\n" + "".join(
    f"{c}: &{c} [*{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}, *{p}]\n"
    for p, c in zip("abcdefgh", "bcdefghi", strict=True)
)  # 9^9 ≈ 387 million leaves in a few hundred bytes


@pytest.mark.parametrize(
    ("loader", "error", "name"),
    [
        (load_house, HouseFileError, "house.yaml"),
        (load_tree_file, TreeFileError, "tree.yaml"),
        (SapNavConfig.from_yaml, ConfigError, "config.yaml"),
    ],
)
def test_an_alias_bomb_is_refused_at_once_by_every_loader(
    tmp_path: Path, loader: object, error: type[Exception], name: str
) -> None:
    path = tmp_path / name
    path.write_text(BOMB, encoding="utf-8")
    assert len(BOMB) < 400
    t0 = time.perf_counter()
    with pytest.raises(error, match="alias"):
        loader(path)  # type: ignore[operator]
    assert time.perf_counter() - t0 < 1.5


def test_non_utf8_files_are_a_clear_error(tmp_path: Path) -> None:
    path = tmp_path / "house.yaml"
    path.write_bytes("name: house\n".encode("utf-16"))
    with pytest.raises(HouseFileError, match=r"house.yaml.*not UTF-8.*UTF-16"):
        load_house(path)
    path.write_bytes(b"name: caf\xe9\n")
    with pytest.raises(HouseFileError, match="not UTF-8 text: invalid byte at offset 9"):
        load_house(path)


def test_deep_nesting_is_refused_without_recursion_errors(tmp_path: Path) -> None:
    deep = "[" * 200_000 + "]" * 200_000
    assert json_depth(deep) == 200_000 and json_depth('["[[[["]') == 1
    path = tmp_path / "episodes.json"
    path.write_text(deep, encoding="utf-8")
    with pytest.raises(EpisodeFileError, match="nested 200000 levels deep"):
        read_records(path, "episodes", EpisodeFileError)
    yml = tmp_path / "deep.yaml"
    yml.write_text("a: " + "[" * (MAX_DEPTH + 5) + "]" * (MAX_DEPTH + 5), encoding="utf-8")
    with pytest.raises(HouseFileError, match="nested more than"):
        load_structured(yml, HouseFileError)


def test_recursive_aliases_and_good_files() -> None:
    assert parse_yaml("a: &x [1, 2]\nb: *x\n", "<t>") == {"a": [1, 2], "b": [1, 2]}
    with pytest.raises(Exception, match="recursive YAML alias"):
        parse_yaml("a: &x [*x]\n", "<t>")
