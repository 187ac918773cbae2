"""Tree files: every shipped file builds node for node the tree of its Python builder, bad
files fail with the file, the path inside it and the valid choices, and the CLI draws trees."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import py_trees
import pytest
from py_trees.behaviour import Behaviour

from sapnav_bt.cli import main
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Granularity
from sapnav_bt.trees import build_tree, tree_names, tree_services
from sapnav_bt.trees.builders import _TREES
from sapnav_bt.trees.files import (
    build_from_file,
    file_services,
    load_tree_file,
    loads_tree_file,
    register_tree_file,
    shipped_tree_file,
    shipped_tree_files,
)
from sapnav_bt.trees.registry import decorator_params, leaf_params
from sapnav_bt.trees.sapnav import VARIANTS
from sapnav_bt.trees.spec import SCHEMA_PATH, TreeFileError, tree_file_schema_text
from sapnav_bt.trees.subtrees import sapnav_tree

SHIPPED = {p.stem: p for p in shipped_tree_files()}
CFG = SapNavConfig.from_dict({"avv": {"min_candidate_score": 0.45}})


def describe(node: Behaviour) -> dict[str, Any]:
    """Everything the comparison checks about one node (children recursively)."""
    d: dict[str, Any] = {"class": type(node), "name": node.name}
    if isinstance(node, py_trees.composites.Sequence | py_trees.composites.Selector):
        d["memory"] = node.memory
    if isinstance(node, py_trees.composites.Parallel):
        d["policy"] = (type(node.policy), vars(node.policy))
    if isinstance(node, py_trees.decorators.Decorator):
        d["params"] = decorator_params(node)
    elif not isinstance(node, py_trees.composites.Composite):
        d["params"] = leaf_params(node)
    d["children"] = [describe(c) for c in node.children]
    return d


def _same_nodes(a: Behaviour, b: Behaviour, path: str = "") -> None:
    da, db = describe(a), describe(b)
    here = f"{path}/{a.name}"
    for key in ("class", "name", "memory", "policy", "params"):
        assert da.get(key) == db.get(key), f"{here}: {key} {da.get(key)!r} != {db.get(key)!r}"
    assert len(a.children) == len(b.children), (
        f"{here}: children {[c.name for c in a.children]} != {[c.name for c in b.children]}"
    )
    for ca, cb in zip(a.children, b.children, strict=True):
        _same_nodes(ca, cb, here)


def assert_same_tree(a: Behaviour, b: Behaviour) -> None:
    """Node-by-node equality with a message naming the first differing node."""
    _same_nodes(a, b)
    # a node-valued parameter points into its own tree, at the node of the same position
    for na, nb in zip(a.iterate(), b.iterate(), strict=True):
        qa, qb = getattr(na, "query", None), getattr(nb, "query", None)
        if isinstance(qb, Behaviour):
            assert isinstance(qa, Behaviour) and qa in list(a.iterate()), na.name
            assert qa.name == qb.name


def test_every_builtin_tree_has_a_shipped_file() -> None:
    assert set(SHIPPED) == {"vlfm", *VARIANTS}
    for name, path in SHIPPED.items():
        assert load_tree_file(path).name == name


@pytest.mark.parametrize("name", sorted(SHIPPED))
@pytest.mark.parametrize("granularity", list(Granularity))
def test_shipped_file_equals_the_python_builder(name: str, granularity: Granularity) -> None:
    tf = load_tree_file(SHIPPED[name])
    assert granularity in tf.granularities
    assert_same_tree(build_from_file(tf, granularity, CFG), build_tree(name, granularity, CFG))
    assert file_services(tf)(granularity) == tree_services(name, granularity)


@pytest.mark.parametrize("granularity", list(Granularity))
def test_subtrees_api_equals_the_python_builder(granularity: Granularity) -> None:
    for name, (qssr, avv, _) in VARIANTS.items():
        ours = sapnav_tree(granularity, CFG, qssr, avv, name=name)
        assert_same_tree(ours, build_tree(name, granularity, CFG))


def test_the_config_reference_is_read_at_build_time() -> None:
    root = build_from_file(load_tree_file(SHIPPED["sapnav"]), "room", CFG)
    detect = next(n for n in root.iterate() if n.name == "DetectCandidate")
    assert detect.min_score == pytest.approx(0.45)  # type: ignore[attr-defined]


def test_a_registered_file_is_usable_by_name() -> None:
    name = register_tree_file(shipped_tree_file("sapnav-tv"), name="sapnav-tv-from-file")
    try:
        assert name in tree_names()
        assert_same_tree(build_tree(name, "region"), build_tree("sapnav-tv", "region"))
        assert tree_services(name, "scene") == tree_services("sapnav-tv", "scene")
        with pytest.raises(Exception, match="already registered"):
            register_tree_file(shipped_tree_file("sapnav-tv"))
    finally:
        _TREES.pop(name, None)


# -- bad files ----------------------------------------------------------------------------
GOOD = """\
name: t
granularities: [scene, room]
subtrees:
  finish: {leaf: {type: GiveUp}}
root:
  selector:
    name: Act
    memory: false
    children:
      - leaf: {type: StepBudget}
      - leaf: {type: DetectCandidate, params: {min_score: 0.2}}
      - decorator: {type: Retry, params: {num_failures: 2}, child: {leaf: {type: Explore}}}
      - subtree: finish
"""


def _bad(tmp_path: Path, old: str, new: str) -> str:
    text = GOOD.replace(old, new)
    assert text != GOOD
    path = tmp_path / "bad-tree.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(TreeFileError) as info:
        load_tree_file(path)
    msg = str(info.value)
    assert "bad-tree.yaml" in msg
    return msg


def test_the_good_example_loads() -> None:
    tf = loads_tree_file(GOOD)
    assert [n.name for n in build_from_file(tf, "room").children] == [
        "StepBudget",
        "DetectCandidate",
        "Retry",
        "GiveUp",
    ]


def test_unknown_leaf_type_lists_the_registered_names(tmp_path: Path) -> None:
    msg = _bad(tmp_path, "type: Explore", "type: Explor")
    assert "root.selector.children[2].decorator.child.leaf.type" in msg
    assert "'Explor'" in msg and "Explore" in msg and "DetectCandidate" in msg


def test_unknown_parameter_lists_the_leaf_parameters(tmp_path: Path) -> None:
    msg = _bad(tmp_path, "min_score: 0.2", "min_scor: 0.2")
    assert "root.selector.children[1].leaf.params.min_scor" in msg
    assert "min_score" in msg and "min_detections" in msg


def test_wrong_parameter_type(tmp_path: Path) -> None:
    msg = _bad(tmp_path, "min_score: 0.2", "min_score: high")
    assert "root.selector.children[1].leaf.params.min_score" in msg and "float" in msg
    msg = _bad(tmp_path, "num_failures: 2", "num_failures: many")
    assert "root.selector.children[2].decorator.params.num_failures" in msg and "int" in msg


def test_unknown_decorator_and_node_kind(tmp_path: Path) -> None:
    msg = _bad(tmp_path, "type: Retry", "type: Retri")
    assert "root.selector.children[2].decorator.type" in msg and "Retry" in msg
    assert "OneShot" in msg and "Inverter" in msg
    msg = _bad(tmp_path, "- subtree: finish", "- subtre: finish")
    assert "root.selector.children[3]" in msg and "subtree" in msg and "sequence" in msg


def test_unknown_subtree(tmp_path: Path) -> None:
    msg = _bad(tmp_path, "- subtree: finish", "- subtree: finnish")
    assert "root.selector.children[3].subtree" in msg
    assert "'finnish'" in msg and "finish" in msg


def test_missing_child(tmp_path: Path) -> None:
    msg = _bad(tmp_path, ", child: {leaf: {type: Explore}}", "")
    assert "root.selector.children[2].decorator.child" in msg and "required" in msg.lower()


def test_bad_granularity(tmp_path: Path) -> None:
    msg = _bad(tmp_path, "[scene, room]", "[scene, kitchen]")
    assert "granularities[1]" in msg
    assert all(g in msg for g in ("scene", "room", "region", "instance"))
    tf = loads_tree_file(GOOD)
    with pytest.raises(TreeFileError, match="region"):
        build_from_file(tf, "region")


def test_unknown_key_names_the_valid_keys(tmp_path: Path) -> None:
    msg = _bad(tmp_path, "memory: false", "memory: false\n    memroy: true")
    assert "root.selector.memroy" in msg and "children" in msg


def test_yaml_syntax_error(tmp_path: Path) -> None:
    msg = _bad(tmp_path, "name: Act", "name: [Act")
    assert "YAML syntax error" in msg and "line" in msg


def test_subtree_cycle_and_forward_ref() -> None:
    with pytest.raises(TreeFileError, match="cycle"):
        loads_tree_file("name: c\nsubtrees:\n  a: {subtree: a}\nroot: {subtree: a}\n")
    text = (
        "name: r\nroot:\n  selector:\n    name: A\n    memory: false\n    children:\n"
        "      - leaf: {type: GoToCandidateRoom, params: {query: {ref: SpatialQuery}}}\n"
        "      - leaf: {type: SpatialQuery}\n"
    )
    with pytest.raises(TreeFileError, match=r"children\[0\].leaf.params.query.*earlier"):
        build_from_file(loads_tree_file(text, "r.yaml"), "room")


# -- schema and CLI -----------------------------------------------------------------------
def test_the_shipped_json_schema_is_up_to_date() -> None:
    assert SCHEMA_PATH.read_text(encoding="utf-8") == tree_file_schema_text(), (
        "regenerate: python -c 'from sapnav_bt.trees.spec import write_tree_file_schema; "
        "write_tree_file_schema()'"
    )


def test_cli_tree_show_unicode(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tree", "show", "sapnav", "--granularity", "region"]) == 0
    out = capsys.readouterr().out
    assert "sapnav[region]" in out and "SpatialQuery" in out and "{-} CheckCandidate" in out
    assert out.strip() == py_trees.display.unicode_tree(build_tree("sapnav", "region")).strip()


def test_cli_tree_show_dot_and_file(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tree", "show", "vlfm", "--format", "dot"]) == 0
    out = capsys.readouterr().out
    assert out.lstrip().startswith("digraph") and "GoToCandidate" in out
    assert main(["tree", "show", str(SHIPPED["sapnav-no-qssr"]), "--granularity", "room"]) == 0
    assert "SpatialQuery" not in capsys.readouterr().out


def test_cli_tree_svg_without_graphviz_is_a_clear_error(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    import shutil

    monkeypatch.setattr(shutil, "which", lambda _name: None)
    assert main(["tree", "show", "sapnav", "--format", "svg", "--out", str(tmp_path / "t.svg")])
    assert "Graphviz" in capsys.readouterr().err


def test_cli_tree_list_and_schema(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["tree", "list"]) == 0
    out = capsys.readouterr().out
    assert "sapnav-vs-tv" in out and "VLFM-style" in out
    assert main(["tree", "schema"]) == 0
    assert capsys.readouterr().out == tree_file_schema_text()
    assert main(["tree", "show", "nope"]) == 2
