"""Build-time validation of a tree's ports and blackboard keys.

As BehaviorTree.CPP validates ports when a tree is created, :func:`validate_tree` checks a
built tree against what its runner will provide, before the first tick:

* every port a node needs (``PORTS``: ``world``, ``perception``, ``qssr``, ``avv``) is
  provided — the world and perception always are, QSSR and AVV when the tree's services
  (:class:`~sapnav_bt.trees.builders.ServiceSpec`) say so;
* every key a node needs (``READS``; ``OPTIONAL_READS`` are read only when present) has a
  writer: the runner (the observation, step, instruction, goal,
  config, events and the panorama list) or some node of the tree. A key written by a later
  node is read on the next tick (``GoToAccepted`` sees ``Verify``'s acceptance that way), so
  "a writer anywhere in the tree" is the rule;
* every key a node declares is known to the tree's schema.

All problems are reported at once, each naming the node (by its path in the tree), the port
or key and, when given, the tree file.
"""

from __future__ import annotations

from collections.abc import Iterable

from py_trees.behaviour import Behaviour

from ..behaviours.base import Ported
from ..blackboard import SCHEMA, Schema
from ..core.errors import TreeError
from .builders import ServiceSpec

RUNNER_KEYS: frozenset[str] = frozenset(
    {"observation", "step", "instruction", "goal", "config", "events", "panorama", "action"}
)
"""Keys the runner (``NavAgent``) writes before the first tick."""
ALWAYS_PORTS: frozenset[str] = frozenset({"world", "perception"})


def provided_ports(services: ServiceSpec) -> frozenset[str]:
    """The ports a runner provides for a tree with these services."""
    extra = {k for k, v in (("qssr", services.qssr), ("avv", services.avv)) if v is not None}
    return ALWAYS_PORTS | extra


def tree_schema(root: Behaviour, base: Schema | None = None) -> Schema:
    """The blackboard schema of one tree: the default keys plus every node's ``KEYS``."""
    specs = [k for n in root.iterate() if isinstance(n, Ported) for k in n.KEYS]
    return (base or SCHEMA).extended(specs)


def _paths(root: Behaviour) -> dict[int, str]:
    out: dict[int, str] = {}

    def walk(node: Behaviour, prefix: str) -> None:
        here = f"{prefix}/{node.name}" if prefix else node.name
        out[id(node)] = here
        for child in node.children:
            walk(child, here)

    walk(root, "")
    return out


def tree_problems(
    root: Behaviour,
    ports: Iterable[str],
    schema: Schema | None = None,
    runner_keys: Iterable[str] = RUNNER_KEYS,
) -> list[str]:
    """Every port and key problem of a built tree, one line each (empty when valid)."""
    have = set(ports)
    sch = schema or tree_schema(root)
    nodes = [n for n in root.iterate() if isinstance(n, Ported)]
    written = set(runner_keys)
    for n in nodes:
        written |= set(n.WRITES)
    paths = _paths(root)
    problems: list[str] = []
    for n in nodes:
        where = f"{type(n).__name__} {paths[id(n)]!r}"
        for port in n.PORTS:
            if port not in have:
                problems.append(
                    f"{where} needs port {port!r}, which this tree's services do not provide "
                    f"(provided: {', '.join(sorted(have))})"
                )
        for key in (*n.PORTS, *n.OPTIONAL_PORTS, *n.READS, *n.OPTIONAL_READS, *n.WRITES):
            if key not in sch.keys:
                problems.append(f"{where} declares unknown blackboard key {key!r}")
        for key in n.required_reads():
            if key not in written and key in sch.keys:
                problems.append(
                    f"{where} reads blackboard key {key!r}, which no node of this tree writes "
                    "and the runner does not provide"
                )
    return problems


def validate_tree(
    root: Behaviour,
    services: ServiceSpec,
    *,
    source: str | None = None,
    schema: Schema | None = None,
) -> None:
    """Raise :class:`TreeError` listing every unprovided port and unwritten key of a tree."""
    problems = tree_problems(root, provided_ports(services), schema)
    if problems:
        head = f"tree {root.name!r}" + (f" ({source})" if source else "")
        raise TreeError(f"{head} is not valid: " + "; ".join(problems))
