"""The leaf registry: built-in leaves and decorators by name, parameter schemas, and user
leaves from the ``sapnav_bt.leaves`` entry-point group used in a YAML tree."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import pytest
from py_trees.common import Status

from sapnav_bt.behaviours.base import SapNavBehaviour
from sapnav_bt.behaviours.qssr_leaves import GoToCandidateRoom
from sapnav_bt.core.errors import SapNavError, TreeError
from sapnav_bt.core.types import Action
from sapnav_bt.testing import LeafHarness
from sapnav_bt.trees import registry
from sapnav_bt.trees.files import build_from_file, loads_tree_file
from sapnav_bt.trees.registry import BUILTIN_LEAVES, DECORATORS, LEAVES, parameter_schema
from sapnav_bt.trees.subtrees import decorator, leaf, parallel, selector, sequence


class CountTurns(SapNavBehaviour):
    """A user leaf: turn left ``turns`` times (RUNNING), then SUCCESS."""

    ACTS = True

    def __init__(self, name: str | None = None, turns: int = 1) -> None:
        super().__init__(name)
        self.turns = turns
        self.done = 0

    def update(self) -> Status:
        """One turn or done."""
        if self.done >= self.turns:
            return Status.SUCCESS
        self.done += 1
        self.emit(Action.TURN_LEFT, f"turn {self.done}")
        return Status.RUNNING


class _FakeEntryPoint:
    group = registry.ENTRY_POINT_GROUP

    def __init__(self, name: str, value: str, obj: Any) -> None:
        self.name, self.value, self._obj = name, value, obj

    def load(self) -> Any:
        if isinstance(self._obj, Exception):
            raise self._obj
        return self._obj


@pytest.fixture
def entry_points(monkeypatch: pytest.MonkeyPatch) -> Iterator[list[_FakeEntryPoint]]:
    eps: list[_FakeEntryPoint] = []

    def fake(*, group: str) -> list[_FakeEntryPoint]:
        return eps if group == registry.ENTRY_POINT_GROUP else []

    monkeypatch.setattr("importlib.metadata.entry_points", fake)
    monkeypatch.setattr(LEAVES, "_entry_points_loaded", False)
    yield eps
    for ep in eps:
        LEAVES.unregister(ep.name)


def test_every_builtin_leaf_is_registered_with_its_parameters() -> None:
    names = LEAVES.names()
    for cls in BUILTIN_LEAVES:
        assert cls.__name__ in names and LEAVES.get(cls.__name__).cls is cls
    detect = LEAVES.get("DetectCandidate").params
    assert list(detect) == ["min_score", "min_detections"]
    assert detect["min_score"].annotation is float and detect["min_score"].default == 0.0
    assert LEAVES.get("Perceive").params["detect_queries"].type_name == "tuple[str, ...]"
    assert LEAVES.get("InitialPanorama").params["turns"].default == 12
    assert LEAVES.get("Approach").params["key"].default == "candidate"
    assert LEAVES.get("GiveUp").params["reason"].annotation is str
    assert parameter_schema(GoToCandidateRoom) == {}  # no leaf references another leaf
    assert all(p.node_type is None for c in BUILTIN_LEAVES for p in parameter_schema(c).values())
    assert LEAVES.get("Explore").params == {}


def test_unknown_leaf_lists_the_registered_names() -> None:
    with pytest.raises(TreeError, match=r"registered: .*DetectCandidate"):
        LEAVES.get("Detect")


def test_decorators_and_composites_by_name() -> None:
    for name in ("Retry", "Repeat", "Timeout", "OneShot", "Inverter", "Condition"):
        assert name in DECORATORS
    for name in ("SuccessIsFailure", "FailureIsSuccess", "SuccessIsRunning", "RunningIsFailure"):
        assert name in DECORATORS
    for name in ("FailureIsRunning", "RunningIsSuccess"):
        assert name in DECORATORS
    r = decorator("Retry", leaf("Explore"), num_failures=3)
    assert r.num_failures == 3  # type: ignore[attr-defined]
    once = decorator("OneShot", leaf("Explore"), policy="on_completion")
    assert once.name == "OneShot"
    with pytest.raises(TreeError, match="choose from on_completion"):
        decorator("OneShot", leaf("Explore"), policy="sometimes")
    with pytest.raises(TreeError, match="needs parameter 'num_failures'"):
        decorator("Retry", leaf("Explore"))
    with pytest.raises(TreeError, match="valid: min_score, min_detections"):
        leaf("DetectCandidate", min_scor=1.0)
    act = selector("A", leaf("StepBudget"), memory=True)
    root = sequence("S", act, parallel("P", leaf("Explore"), policy="success_on_one"))
    assert [c.name for c in root.children] == ["A", "P"]
    assert act.memory  # type: ignore[attr-defined]


def test_a_user_leaf_from_an_entry_point_runs_in_a_yaml_tree(
    entry_points: list[_FakeEntryPoint],
) -> None:
    entry_points.append(_FakeEntryPoint("CountTurns", "my_pkg.leaves:CountTurns", CountTurns))
    assert "CountTurns" in LEAVES.names()
    assert LEAVES.get("CountTurns").params["turns"].default == 1
    tf = loads_tree_file(
        "name: user\n"
        "root:\n"
        "  sequence:\n"
        "    name: 'user[{granularity}]'\n"
        "    memory: true\n"
        "    children:\n"
        "      - leaf: {type: CountTurns, params: {turns: 2}}\n"
        "      - leaf: {type: GiveUp, params: {reason: done turning}}\n"
    )
    root = build_from_file(tf, "scene")
    assert root.name == "user[scene]"
    with LeafHarness(root) as h:
        seen = [(h.tick(), h.action) for _ in range(3)]
        assert seen == [
            (Status.RUNNING, Action.TURN_LEFT),
            (Status.RUNNING, Action.TURN_LEFT),
            (Status.SUCCESS, Action.STOP),
        ]
        assert h.get("stop_reason") == "done turning"


def test_a_user_leaf_param_is_type_checked(entry_points: list[_FakeEntryPoint]) -> None:
    entry_points.append(_FakeEntryPoint("CountTurns", "my_pkg.leaves:CountTurns", CountTurns))
    with pytest.raises(SapNavError, match=r"children\[0\].leaf.params.turns.*int"):
        loads_tree_file(
            "name: u\nroot:\n  sequence:\n    name: u\n    memory: true\n    children:\n"
            "      - leaf: {type: CountTurns, params: {turns: two}}\n",
            "u.yaml",
        )


def test_a_bad_entry_point_is_a_clear_error(entry_points: list[_FakeEntryPoint]) -> None:
    boom = ImportError("no my_pkg")
    entry_points.append(_FakeEntryPoint("Broken", "my_pkg.broken:Leaf", boom))
    with pytest.raises(
        SapNavError, match=r"entry point 'Broken' = 'my_pkg.broken:Leaf'.*no my_pkg"
    ):
        LEAVES.names()


def test_an_entry_point_that_is_not_a_behaviour(entry_points: list[_FakeEntryPoint]) -> None:
    entry_points.append(_FakeEntryPoint("NotALeaf", "my_pkg:thing", object()))
    with pytest.raises(SapNavError, match=r"'NotALeaf'.*not a py_trees Behaviour"):
        LEAVES.get("NotALeaf")
