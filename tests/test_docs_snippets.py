"""The code in docs/testing.md, docs/trees.md and docs/extending.md runs as written."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

from sapnav_bt.trees.files import build_from_file, loads_tree_file

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def _blocks(page: str, lang: str) -> list[str]:
    text = (DOCS / page).read_text(encoding="utf-8")
    return re.findall(rf"```{lang}\n(.*?)```", text, flags=re.S)


def test_the_testing_page_example_passes() -> None:
    (code,) = [b for b in _blocks("testing.md", "python") if "def test_" in b]
    scope: dict[str, object] = {}
    exec(compile(code, "docs/testing.md", "exec"), scope)
    tests = [v for k, v in scope.items() if k.startswith("test_") and callable(v)]
    assert tests
    for t in tests:
        t()


@pytest.fixture
def example_leaf_registered() -> None:
    """AvoidRoomType (examples/custom_tree.py) registers itself on import."""
    spec = importlib.util.spec_from_file_location(
        "custom_tree_doc", ROOT / "examples/custom_tree.py"
    )
    assert spec is not None and spec.loader is not None
    spec.loader.exec_module(importlib.util.module_from_spec(spec))


@pytest.mark.parametrize("page", ["trees.md", "extending.md"])
def test_every_tree_file_in_the_docs_loads_and_builds(
    page: str, example_leaf_registered: None
) -> None:
    files = [b for b in _blocks(page, "yaml") if re.search(r"^name:", b, flags=re.M)]
    assert files, page
    for text in files:
        tf = loads_tree_file(text, f"docs/{page}")
        for g in tf.granularities:
            assert build_from_file(tf, g) is not None


def test_the_missions_page_example_runs() -> None:
    (code,) = [b for b in _blocks("missions.md", "python") if "generate_missions(house" in b]
    exec(compile(code, "docs/missions.md", "exec"), {})


def test_missions_gen_from_the_command_line(tmp_path: Path) -> None:
    from sapnav_bt.cli import main
    from sapnav_bt.eval.missions import load_missions

    out = tmp_path / "m.jsonl"
    assert main(["missions", "gen", "--houses", "0", "--per-house", "2", "--out", str(out)]) == 0
    missions = load_missions(out)
    assert len(missions) == 2 and all(len(m.subtasks) == 5 for m in missions)
