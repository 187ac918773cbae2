"""Hypothesis fuzzing of every file parser and of the observation validator.

Each property mutates a valid input (structurally: drop a key, replace a value by a wrong
type, NaN, inf, a huge number, an unknown string, a path escape; or textually: truncate,
splice, delete) and asserts the parser either succeeds or raises its own documented error
type naming the file — never another exception.  Bounded: ``max_examples`` 50–100 each,
``deadline=None``; the whole file runs in well under a minute.  The example counts are summed
in ``docs/reliability.md`` as "bad inputs tried".
"""

from __future__ import annotations

import contextlib
import copy
import gzip
import json
import math
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import _tally  # tests/_tally.py, loaded by the root conftest
import numpy as np
import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.errors import (
    ConfigError,
    EpisodeFileError,
    FileFormatError,
    HouseFileError,
    ObservationError,
)
from sapnav_bt.core.types import HouseRef, Observation, Pose
from sapnav_bt.eval.datasets import load_langmap, load_ovon
from sapnav_bt.sim.episodes import generate_episodes, load_episodes
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.sim.house import house_from_dict, house_to_dict, load_house
from sapnav_bt.trees.files import load_tree_file, loads_tree_file, shipped_tree_file
from sapnav_bt.trees.spec import TreeFileError

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"
LANGMAP_FILE = FIXTURES / "langmap" / "annotations" / "00800-TEEsavR23oF.json.gz"
OVON_CONTENT = FIXTURES / "ovon" / "val_unseen" / "content" / "TEEsavR23oF.json.gz"

FUZZ = settings(max_examples=60, deadline=None, suppress_health_check=list(HealthCheck))
FUZZ_HEAVY = settings(max_examples=50, deadline=None, suppress_health_check=list(HealthCheck))

JUNK: list[Any] = [
    None,
    True,
    False,
    0,
    -1,
    2**70,
    1e308,
    -1e308,
    math.nan,
    math.inf,
    -math.inf,
    "",
    "zzz-unknown",
    "../../etc/passwd",
    "/abs/path.glb",
    [],
    {},
    [1, 2, 3],
    {"unknown_key": 1},
    "é\u0000\U0001f600",
]


@st.composite
def mutated(draw: st.DrawFn, base: Any, max_mutations: int = 3) -> Any:
    """``base`` with 1..max_mutations random structural mutations (a deep copy)."""
    data = copy.deepcopy(base)
    for _ in range(draw(st.integers(1, max_mutations))):
        # walk down to a random container
        node: Any = data
        parent: Any = None
        key: Any = None
        for _depth in range(draw(st.integers(0, 6))):
            if isinstance(node, dict) and node:
                k = draw(st.sampled_from(sorted(node, key=str)))
            elif isinstance(node, list) and node:
                k = draw(st.integers(0, len(node) - 1))
            else:
                break
            parent, key, node = node, k, node[k]
        op = draw(st.sampled_from(["replace", "drop", "add", "replace"]))
        junk = copy.deepcopy(draw(st.sampled_from(JUNK)))
        if op == "add" and isinstance(node, dict):
            node[draw(st.sampled_from(["zz_extra", "", "1"]))] = junk
        elif op == "add" and isinstance(node, list):
            node.append(junk)
        elif op == "drop" and parent is not None:
            del parent[key]
        elif parent is not None:
            parent[key] = junk
        else:
            data = junk
    return data


@st.composite
def mutated_text(draw: st.DrawFn, text: str) -> str:
    """``text`` truncated, spliced with junk, or with a slice deleted."""
    op = draw(st.sampled_from(["truncate", "insert", "delete"]))
    i = draw(st.integers(0, len(text)))
    if op == "truncate":
        return text[:i]
    if op == "insert":
        junk = draw(
            st.sampled_from(
                [
                    "{",
                    "}",
                    "[",
                    ":",
                    "\x00",
                    "!!python/object:os.system",
                    "\n- ",
                    "'",
                    '"',
                    "NaN",
                    "- - -",
                ]
            )
        )
        return text[:i] + junk + text[i:]
    j = draw(st.integers(i, min(len(text), i + 200)))
    return text[:i] + text[j:]


@pytest.fixture(scope="module")
def workdir() -> Iterator[Path]:
    with tempfile.TemporaryDirectory(prefix="sapnav-fuzz-") as d:
        yield Path(d)


HOUSE = house_to_dict(generate_house(0))
_EPISODES = generate_episodes(generate_house(0), per_level=1, seed=0, house_ref=HouseRef(seed=0))
EPISODES = [e.model_dump(mode="json") for e in _EPISODES]
TREE_TEXT = shipped_tree_file("sapnav").read_text(encoding="utf-8")
TREE = yaml.safe_load(TREE_TEXT)
CONFIG = SapNavConfig().model_dump(mode="json")


def _json_dump(data: Any) -> str:
    return json.dumps(data, allow_nan=True, default=str)


# -- houses ---------------------------------------------------------------------------------
@FUZZ
@given(data=mutated(HOUSE))
def test_fuzz_house_dict(data: Any) -> None:
    _tally.add("bad input", "house files")
    try:
        house_from_dict(data, source="fuzz.yaml")
    except HouseFileError as exc:
        assert "fuzz.yaml" in str(exc)


@FUZZ
@given(
    text=mutated_text(yaml.safe_dump(HOUSE, sort_keys=False)),
    suffix=st.sampled_from([".yaml", ".json"]),
)
def test_fuzz_house_file_text(workdir: Path, text: str, suffix: str) -> None:
    _tally.add("bad input", "house files")
    path = workdir / f"house{suffix}"
    if suffix == ".json":
        with contextlib.suppress(yaml.YAMLError):
            text = _json_dump(yaml.safe_load(text))
    path.write_text(text, encoding="utf-8")
    try:
        load_house(path)
    except HouseFileError as exc:
        assert str(path) in str(exc)


# -- our episode files ------------------------------------------------------------------------
@FUZZ
@given(data=mutated(EPISODES), jsonl=st.booleans())
def test_fuzz_episode_file_structure(workdir: Path, data: Any, jsonl: bool) -> None:
    _tally.add("bad input", "episode files")
    if jsonl and isinstance(data, list):
        path = workdir / "eps.jsonl"
        path.write_text("".join(_json_dump(r) + "\n" for r in data), encoding="utf-8")
    else:
        path = workdir / "eps.json"
        path.write_text(_json_dump({"episodes": data}), encoding="utf-8")
    try:
        load_episodes(path)
    except EpisodeFileError as exc:
        assert str(path) in str(exc)


@FUZZ
@given(
    text=mutated_text("".join(json.dumps(r) + "\n" for r in EPISODES)),
    suffix=st.sampled_from([".json", ".jsonl"]),
)
def test_fuzz_episode_file_text(workdir: Path, text: str, suffix: str) -> None:
    _tally.add("bad input", "episode files")
    path = workdir / f"eps-text{suffix}"
    path.write_text(text, encoding="utf-8")
    try:
        load_episodes(path)
    except EpisodeFileError as exc:
        assert str(path) in str(exc)


# -- LangMap and HM3D-OVON ------------------------------------------------------------------
def _gz(path: Path, data: Any) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    with gzip.open(path, "wt", encoding="utf-8") as fh:
        fh.write(_json_dump(data))


LANGMAP = json.loads(gzip.decompress(LANGMAP_FILE.read_bytes()))
OVON = json.loads(gzip.decompress(OVON_CONTENT.read_bytes()))


@FUZZ_HEAVY
@given(data=mutated(LANGMAP, 4))
def test_fuzz_langmap(workdir: Path, data: Any) -> None:
    _tally.add("bad input", "LangMap files")
    path = workdir / "langmap" / "annotations" / "00800-TEEsavR23oF.json.gz"
    _gz(path, data)
    try:
        load_langmap(path)
    except EpisodeFileError as exc:
        assert str(path) in str(exc)


@FUZZ_HEAVY
@given(data=mutated(OVON, 4))
def test_fuzz_ovon(workdir: Path, data: Any) -> None:
    _tally.add("bad input", "HM3D-OVON files")
    path = workdir / "ovon" / "val_unseen" / "content" / "TEEsavR23oF.json.gz"
    _gz(path, data)
    try:
        load_ovon(path)
    except EpisodeFileError as exc:
        assert str(path) in str(exc)


@FUZZ_HEAVY
@given(cut=st.integers(0, 4000))
def test_fuzz_truncated_gzip(workdir: Path, cut: int) -> None:
    _tally.add("bad input", "truncated gzip files")
    raw = OVON_CONTENT.read_bytes()
    path = workdir / "trunc" / "content" / "TEEsavR23oF.json.gz"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(raw[: cut % (len(raw) + 1)])
    try:
        load_ovon(path)
    except EpisodeFileError as exc:
        assert str(path) in str(exc)


# -- tree files -----------------------------------------------------------------------------
@FUZZ
@given(data=mutated(TREE, 3))
def test_fuzz_tree_structure(data: Any) -> None:
    _tally.add("bad input", "tree files")
    try:
        loads_tree_file(yaml.safe_dump(data), source="fuzz-tree.yaml")
    except TreeFileError as exc:
        assert isinstance(exc, FileFormatError) and "fuzz-tree.yaml" in str(exc)


@FUZZ
@given(text=mutated_text(TREE_TEXT))
def test_fuzz_tree_text(workdir: Path, text: str) -> None:
    _tally.add("bad input", "tree files")
    path = workdir / "tree.yaml"
    path.write_text(text, encoding="utf-8")
    try:
        load_tree_file(path)
    except TreeFileError as exc:
        assert str(path) in str(exc)


# -- configs --------------------------------------------------------------------------------
@FUZZ
@given(data=mutated(CONFIG, 3), as_text=st.booleans())
def test_fuzz_config(workdir: Path, data: Any, as_text: bool) -> None:
    _tally.add("bad input", "configs")
    path = workdir / "config.yaml"
    path.write_text(yaml.safe_dump(data), encoding="utf-8")
    try:
        SapNavConfig.from_yaml(path)
    except ConfigError as exc:
        assert str(path) in str(exc)


@FUZZ
@given(text=mutated_text(yaml.safe_dump(CONFIG)))
def test_fuzz_config_text(workdir: Path, text: str) -> None:
    _tally.add("bad input", "configs")
    path = workdir / "config-text.yaml"
    path.write_text(text, encoding="utf-8")
    try:
        SapNavConfig.from_yaml(path)
    except ConfigError as exc:
        assert str(path) in str(exc)


# -- observations ---------------------------------------------------------------------------
_DTYPES = st.sampled_from([np.uint8, np.int32, np.float16, np.float32, np.float64, np.bool_])
_SHAPES = hnp.array_shapes(min_dims=0, max_dims=4, min_side=0, max_side=5)


def _arrays(dtype: Any) -> st.SearchStrategy[np.ndarray]:
    kind = np.dtype(dtype).kind
    elements = st.floats(allow_nan=True, allow_infinity=True, width=16) if kind == "f" else None
    return hnp.arrays(dtype, _SHAPES, elements=elements)


@settings(max_examples=100, deadline=None, suppress_health_check=list(HealthCheck))
@given(
    rgb=st.one_of(_DTYPES.flatmap(_arrays), st.just(np.zeros((3, 4, 3), np.uint8))),
    depth=st.one_of(
        _DTYPES.flatmap(_arrays),
        hnp.arrays(
            np.float32, (3, 4), elements=st.floats(allow_nan=True, allow_infinity=True, width=32)
        ),
        st.sampled_from([None, 1.0, [[1.0]]]),
    ),
    step=st.integers(-3, 3),
    pose=st.sampled_from([Pose(x=0.0, y=0.0), None, (0.0, 0.0)]),
)
def test_fuzz_observation_validator(rgb: Any, depth: Any, step: int, pose: Any) -> None:
    _tally.add("bad input", "observations")
    try:
        obs = Observation(rgb=rgb, depth=depth, pose=pose, step=step)
    except ObservationError as exc:
        assert exc.field in ("rgb", "depth", "pose", "step")
        return
    assert np.isfinite(obs.depth).all() and obs.depth.size > 0 and step >= 0
