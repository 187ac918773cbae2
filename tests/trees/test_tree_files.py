"""Tree files: the shipped files are the one source of every shipped tree (the ablations
extend ``sapnav``), slots take user nodes, bad files fail with the file, the path inside it
and the valid choices, and the CLI draws trees."""

from __future__ import annotations

from pathlib import Path

import py_trees
import pytest
from py_trees.behaviour import Behaviour
from py_trees.common import Status

from sapnav_bt.behaviours.base import SapNavBehaviour
from sapnav_bt.cli import main
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.errors import TreeError
from sapnav_bt.core.types import Granularity
from sapnav_bt.trees import TREES, TreeRegistry, build_tree, tree_names, tree_services
from sapnav_bt.trees.files import (
    build_from_file,
    file_services,
    load_tree_file,
    loads_tree_file,
    register_tree_file,
    shipped_tree_file,
    shipped_tree_files,
    tree_slots,
)
from sapnav_bt.trees.registry import LEAVES
from sapnav_bt.trees.spec import SCHEMA_PATH, TreeFileError, tree_file_schema_text

SHIPPED = {p.stem: p for p in shipped_tree_files()}
CFG = SapNavConfig.from_dict({"avv": {"min_candidate_score": 0.45}})
PAPER_TREES = {
    "vlfm",
    "sapnav",
    "sapnav-no-qssr",
    "sapnav-s3",
    "sapnav-s1s2",
    "sapnav-no-avv",
    "sapnav-se-vs",
    "sapnav-tv",
    "sapnav-vs-tv",
}


def test_every_shipped_tree_is_a_file_and_registered_by_it() -> None:
    assert set(SHIPPED) == PAPER_TREES
    for name, path in SHIPPED.items():
        assert load_tree_file(path).name == name
        assert name in tree_names()


def test_the_ablations_extend_sapnav_and_change_only_their_part() -> None:
    for name in PAPER_TREES - {"vlfm", "sapnav"}:
        assert "extends: sapnav" in SHIPPED[name].read_text(encoding="utf-8"), name
    room = {n.name for n in build_tree("sapnav", "room").iterate()} - {"sapnav[room]"}
    no_qssr = {n.name for n in build_tree("sapnav-no-qssr", "room").iterate()}
    assert room - no_qssr == {
        "RoomSnapshot",
        "SpatialQuery?",
        "SpatialQuery",
        "Blacklist (spatial)",
        "GoToCandidateRoom",
        "ReconsiderSuspended",
    }


@pytest.mark.parametrize("granularity", list(Granularity))
def test_the_card_shape_is_visible_at_every_level(granularity: Granularity) -> None:
    """The 06-style check: the named parts of SAP-Nav's card are nodes of the tree."""
    root = build_tree("sapnav", granularity, CFG)
    names = [n.name for n in root.iterate()]
    for part in ("Explore", "DetectCandidate", "SufficiencyCheck", "Verify", "Approach"):
        assert part in names, part
    assert "Blacklist" in names
    retry = next(n for n in root.iterate() if n.name.startswith("Retry"))
    assert retry.name == "Retry ×3" and retry.attempts == 3  # type: ignore[attr-defined]
    assert [c.name for c in retry.children[0].children] == ["Reposition", "SufficiencyCheck at v*"]
    decide = next(n for n in root.iterate() if n.name == "Decide")
    assert [c.name for c in decide.children] == ["Accept", "Blacklist"]
    assert [c.name for c in decide.children[0].children] == ["Verify", "Approach"]
    spatial = granularity in (Granularity.ROOM, Granularity.REGION)
    assert ("SpatialQuery" in names) == spatial


def test_the_retry_count_is_a_node_parameter_read_from_the_config() -> None:
    cfg = SapNavConfig.from_dict({"avv": {"max_repositions": 5}})
    root = build_tree("sapnav", "scene", cfg)
    assert any(n.name == "Retry ×5" for n in root.iterate())


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_shipped_file_services_are_the_registered_ones(name: str) -> None:
    tf = load_tree_file(SHIPPED[name])
    for g in tf.granularities:
        assert file_services(tf)(g) == tree_services(name, g)


def test_the_config_reference_is_read_at_build_time() -> None:
    root = build_from_file(load_tree_file(SHIPPED["sapnav"]), "room", CFG)
    detect = next(n for n in root.iterate() if n.name == "DetectCandidate")
    assert detect.min_score == pytest.approx(0.45)  # type: ignore[attr-defined]


class _Mark(SapNavBehaviour):
    """A user leaf for slot tests: always FAILURE (Act falls through to Explore)."""

    def update(self) -> Status:
        return Status.FAILURE


def test_a_slot_takes_user_nodes_without_copying_the_tree() -> None:
    assert tree_slots(load_tree_file(SHIPPED["sapnav"])) == {"before_explore", "candidate_checks"}
    root = build_tree("sapnav", "room", slots={"before_explore": _Mark(name="Mine")})
    act = next(n for n in root.iterate() if n.name == "Act")
    names = [c.name for c in act.children]
    assert names.index("Mine") == names.index("Explore") - 1
    with pytest.raises(TreeError, match=r"no slot 'nowhere'.*before_explore, candidate_checks"):
        build_tree("sapnav", "room", slots={"nowhere": _Mark()})


def test_a_registered_file_is_usable_by_name_and_registries_are_objects(tmp_path: Path) -> None:
    mine = TreeRegistry()
    name = register_tree_file(shipped_tree_file("sapnav-tv"), name="tv-copy", registry=mine)
    assert name in mine and name not in TREES
    assert tree_services(name, "scene", registry=mine) == tree_services("sapnav-tv", "scene")
    with pytest.raises(TreeError, match="already registered"):
        register_tree_file(shipped_tree_file("sapnav-tv"), registry=mine, name="tv-copy")
    mine.unregister(name)
    assert name not in mine


def test_a_user_file_may_extend_a_shipped_tree(tmp_path: Path) -> None:
    path = tmp_path / "mine.yaml"
    path.write_text(
        "name: mine\nextends: sapnav\nsubtrees:\n  verify: {leaf: {type: AcceptCandidate}}\n",
        encoding="utf-8",
    )
    tf = load_tree_file(path)
    names = {n.name for n in build_from_file(tf, "region").iterate()}
    assert "AcceptCandidate" in names and "Verify" not in names and "mine[region]" in names
    path.write_text("name: m\nextends: nothing-like-it\n", encoding="utf-8")
    with pytest.raises(TreeFileError, match=r"extends.*nothing-like-it.*sapnav"):
        load_tree_file(path)


# -- build-time validation ----------------------------------------------------------------
def test_a_file_whose_services_do_not_provide_a_port_fails_when_built(tmp_path: Path) -> None:
    path = tmp_path / "no-avv.yaml"
    path.write_text("name: no-avv-port\nextends: sapnav\nservices: {avv: null}\n")
    with pytest.raises(TreeError, match=r"no-avv.yaml.*Verify.*needs port 'avv'"):
        load_tree_file(path)


def test_a_key_nobody_writes_fails_when_built(tmp_path: Path) -> None:
    text = (
        "name: lonely\nservices: {avv: {}}\nroot:\n  selector:\n    name: A\n"
        "    memory: false\n    children:\n      - leaf: {type: Verify}\n"
        "      - leaf: {type: GiveUp}\n"
    )
    with pytest.raises(TreeError, match=r"lonely.yaml.*Verify 'A/Verify' reads.*'candidate'"):
        loads_tree_file(text, "lonely.yaml")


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


class _Watcher(SapNavBehaviour):
    """A user leaf with a node-valued parameter (a ``{ref: ...}`` in a file)."""

    def __init__(self, name: str | None = None, other: Behaviour | None = None) -> None:
        super().__init__(name)
        self.other = other

    def update(self) -> Status:
        return Status.FAILURE


def test_subtree_cycle_and_forward_ref() -> None:
    with pytest.raises(TreeFileError, match="cycle"):
        loads_tree_file("name: c\nsubtrees:\n  a: {subtree: a}\nroot: {subtree: a}\n")
    LEAVES.register(_Watcher, "Watcher")
    try:
        text = (
            "name: r\nroot:\n  selector:\n    name: A\n    memory: false\n    children:\n"
            "      - leaf: {type: Watcher, params: {other: {ref: GiveUp}}}\n"
            "      - leaf: {type: GiveUp}\n"
        )
        with pytest.raises(TreeFileError, match=r"children\[0\].leaf.params.other.*earlier"):
            build_from_file(loads_tree_file(text, "r.yaml"), "room")
        ok = text.replace(
            "      - leaf: {type: Watcher, params: {other: {ref: GiveUp}}}\n"
            "      - leaf: {type: GiveUp}\n",
            "      - leaf: {type: GiveUp}\n"
            "      - leaf: {type: Watcher, params: {other: {ref: GiveUp}}}\n",
        )
        root = build_from_file(loads_tree_file(ok, "r.yaml"), "room")
        watcher = root.children[1]
        assert watcher.other is root.children[0]  # type: ignore[attr-defined]
    finally:
        LEAVES.unregister("Watcher")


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


def test_a_list_where_a_decorator_takes_a_word_is_a_clear_error() -> None:
    """Found by the tree-file fuzzer: ``policy: []`` crashed the checker with "unhashable
    type: 'list'" instead of naming the field and its choices."""
    from sapnav_bt.trees.files import loads_tree_file
    from sapnav_bt.trees.spec import TreeFileError

    text = (
        "name: bad\nroot:\n  decorator:\n    type: OneShot\n    params: {policy: []}\n"
        "    child: {leaf: {type: GiveUp}}\n"
    )
    with pytest.raises(TreeFileError) as info:
        loads_tree_file(text, source="bad.yaml")
    msg = str(info.value)
    assert "bad.yaml" in msg and "root.decorator.params.policy" in msg and "choose from" in msg
