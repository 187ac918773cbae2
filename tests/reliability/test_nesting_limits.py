"""Deeply nested files and subtree cycles are refused with a one-line error, never a
``RecursionError`` (issue: tree files with mutual subtree cycles or 3000-deep nesting)."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest

from sapnav_bt.core.errors import FileFormatError
from sapnav_bt.core.loading import MAX_DEPTH, parse_yaml
from sapnav_bt.trees.files import MAX_TREE_DEPTH, MAX_TREE_NODES, load_tree_file, loads_tree_file
from sapnav_bt.trees.spec import TreeFileError


def _nested_tree(levels: int) -> str:
    node = '{"leaf": {"type": "StepBudget"}}'
    for i in range(levels):
        node = '{"sequence": {"name": "s' + str(i) + '", "memory": false, "children": [' + node
        node += "]}}"
    return '{"name": "deep", "root": ' + node + "}"


def test_json_tree_nested_3000_deep_is_refused_quickly(tmp_path: Path) -> None:
    path = tmp_path / "deep.json"
    path.write_text(_nested_tree(3000), encoding="utf-8")
    t0 = time.perf_counter()
    with pytest.raises(TreeFileError, match=f"nested more than {MAX_DEPTH} levels"):
        load_tree_file(path)
    assert time.perf_counter() - t0 < 5.0


def test_yaml_nesting_over_the_limit_names_the_line() -> None:
    text = "a:\n" + "".join("  " * (i + 1) + f"k{i}:\n" for i in range(MAX_DEPTH + 5)) + "  x\n"
    with pytest.raises(FileFormatError, match=r"nested more than .* \(line \d+\)"):
        parse_yaml(text, "deep.yaml")


def test_yaml_nesting_at_the_limit_is_read() -> None:
    data = json.loads(json.dumps(parse_yaml("[" * (MAX_DEPTH - 1) + "]" * (MAX_DEPTH - 1), "ok")))
    depth = 0
    while isinstance(data, list):
        depth += 1
        data = data[0] if data else None
    assert depth == MAX_DEPTH - 1


def test_mutual_subtree_cycle_is_named() -> None:
    text = "name: cyc\nsubtrees:\n  a: {subtree: b}\n  b: {subtree: c}\n  c: {subtree: a}\n"
    text += "root: {subtree: a}\n"
    with pytest.raises(TreeFileError, match="subtree cycle: a → b → c → a"):
        loads_tree_file(text, source="cyc.yaml")


def test_self_cycle_is_named() -> None:
    with pytest.raises(TreeFileError, match="subtree cycle: a → a"):
        loads_tree_file("name: c\nsubtrees:\n  a: {subtree: a}\nroot: {subtree: a}\n", "c.yaml")


def _chain(n_subtrees: int, per: int) -> str:
    lines = ["name: chain", "subtrees:"]
    for i in range(n_subtrees):
        s = "{leaf: {type: StepBudget}}" if i == 0 else "{subtree: t" + str(i - 1) + "}"
        for j in range(per):
            s = "{sequence: {name: s" + f"{i}_{j}" + ", memory: false, children: [" + s + "]}}"
        lines.append(f"  t{i}: {s}")
    lines.append(f"root: {{subtree: t{n_subtrees - 1}}}")
    return "\n".join(lines) + "\n"


def test_subtree_chain_expanding_past_the_depth_limit_is_refused() -> None:
    # every file level is shallow, but the expansion is 5 × 20 = 100 tree levels
    with pytest.raises(TreeFileError, match=f"more than {MAX_TREE_DEPTH} levels deep"):
        loads_tree_file(_chain(5, 20), source="chain.yaml")


def test_shared_subtrees_are_checked_once_not_exponentially() -> None:
    # each subtree uses the previous one twice: 2**30 expanded leaves if checked naively
    lines = ["name: diamond", "granularities: [scene]", "subtrees:"]
    lines.append("  t0: {leaf: {type: StepBudget}}")
    for i in range(1, 31):
        lines.append(
            f"  t{i}: {{selector: {{name: x{i}, memory: false, children: "
            f"[{{subtree: t{i - 1}}}, {{subtree: t{i - 1}}}]}}}}"
        )
    lines.append("root: {subtree: t30}")
    t0 = time.perf_counter()
    with pytest.raises(TreeFileError, match=f"more than {MAX_TREE_NODES} behaviours"):
        loads_tree_file("\n".join(lines) + "\n", source="diamond.yaml")
    assert time.perf_counter() - t0 < 5.0
