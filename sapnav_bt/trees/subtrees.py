"""A Python builder API over the leaf registry, and SAP-Nav's reusable subtrees.

Helpers resolve node types by registered name, so a tree written with them uses exactly the
leaves a tree file would (including leaves from ``sapnav_bt.leaves`` entry points)::

    from sapnav_bt.trees.subtrees import decorator, leaf, selector, sequence

    root = sequence(
        "MyTree",
        leaf("Perceive"),
        decorator("OneShot", leaf("InitialPanorama", turns=12), policy="on_completion"),
        selector("Act", leaf("StepBudget"), leaf("Explore"), leaf("GiveUp")),
    )

The shipped trees themselves are tree files (``sapnav_bt/trees/data``); to extend one, fill
its slots (``build_tree("sapnav", "room", slots={"before_explore": leaf("MyLeaf")})``)
rather than rebuilding it here.
"""

from __future__ import annotations

from typing import Any

import py_trees
from py_trees.behaviour import Behaviour

from ..core.errors import TreeError
from .registry import DECORATORS, LEAVES, PARALLEL_POLICIES, REQUIRED


def leaf(type_name: str, name: str | None = None, **params: Any) -> Behaviour:
    """A registered leaf: ``leaf("DetectCandidate", min_score=0.3)``.

    Unknown types and parameters raise :class:`TreeError` listing the valid ones.
    """
    spec = LEAVES.get(type_name)
    unknown = sorted(set(params) - set(spec.params))
    if unknown:
        valid = ", ".join(spec.params) or "none"
        raise TreeError(f"{type_name}: unknown parameter(s) {', '.join(unknown)}; valid: {valid}")
    kwargs = dict(params)
    if name is not None:
        kwargs["name"] = name
    return spec.cls(**kwargs)


def sequence(name: str, *children: Behaviour, memory: bool = False) -> Behaviour:
    """A py_trees Sequence (``memory`` as in py_trees: resume at the running child)."""
    return py_trees.composites.Sequence(name=name, memory=memory, children=list(children))


def selector(name: str, *children: Behaviour, memory: bool = False) -> Behaviour:
    """A py_trees Selector (priority fallback)."""
    return py_trees.composites.Selector(name=name, memory=memory, children=list(children))


def parallel(
    name: str, *children: Behaviour, policy: str = "success_on_all", synchronise: bool = True
) -> Behaviour:
    """A py_trees Parallel with ``policy`` ``success_on_all`` or ``success_on_one``."""
    if policy not in PARALLEL_POLICIES:
        raise TreeError(
            f"unknown parallel policy {policy!r}; choose from {', '.join(PARALLEL_POLICIES)}"
        )
    pol = (
        py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=synchronise)
        if policy == "success_on_all"
        else PARALLEL_POLICIES[policy]()
    )
    return py_trees.composites.Parallel(name=name, policy=pol, children=list(children))


def decorator(
    type_name: str, child: Behaviour, name: str | None = None, **params: Any
) -> Behaviour:
    """A py_trees decorator by name: ``decorator("Retry", child, num_failures=3)``.

    Enum-like parameters take the tree files' words (``policy="on_completion"``).
    """
    spec = DECORATORS.get(type_name)
    if spec is None:
        raise TreeError(f"unknown decorator {type_name!r}; choose from {', '.join(DECORATORS)}")
    unknown = sorted(set(params) - set(spec.params))
    if unknown:
        valid = ", ".join(spec.params) or "none"
        raise TreeError(f"{type_name}: unknown parameter(s) {', '.join(unknown)}; valid: {valid}")
    kwargs: dict[str, Any] = {}
    for pname, (_, default) in spec.params.items():
        if pname in params:
            kwargs[pname] = spec.convert(pname, params[pname])
        elif default is REQUIRED:
            raise TreeError(f"{type_name} needs parameter {pname!r}")
        else:
            kwargs[pname] = spec.convert(pname, default)
    if name is not None or not spec.names_itself:
        kwargs["name"] = name or type_name
    return spec.cls(child=child, **kwargs)
