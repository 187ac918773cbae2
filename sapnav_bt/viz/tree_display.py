"""The behaviour tree as data for viewers: a graph (nodes, edges) and a markdown snapshot.

A recorder draws the tree at every tick as a directed graph whose node colours are the
py_trees statuses, so one can scrub through an episode and watch which branch ran. This
module only reads a py_trees tree (``root.iterate()``, ``node.children``, ``node.status``,
``node.feedback_message``); it has no rerun dependency, so it is reusable for other viewers.

Node ids are the behaviours' ``id`` (a ``uuid.UUID``) as strings: names may repeat inside a
tree, ids never do, and they stay the same for the whole episode (one tree per episode).
"""

from __future__ import annotations

from dataclasses import dataclass

import py_trees
from py_trees.behaviour import Behaviour

#: RGB colour of each py_trees status name (SUCCESS green, FAILURE red, RUNNING blue,
#: INVALID grey) — the palette the recorder uses for ``tree/graph``.
STATUS_COLOURS: dict[str, tuple[int, int, int]] = {
    "SUCCESS": (46, 160, 67),
    "FAILURE": (215, 58, 73),
    "RUNNING": (33, 118, 255),
    "INVALID": (150, 150, 150),
}


@dataclass(frozen=True)
class NodeInfo:
    """One behaviour of the tree at one instant: its unique id, name, status and feedback."""

    id: str
    label: str
    status: str
    feedback: str
    depth: int
    is_leaf: bool


def node_id(node: Behaviour) -> str:
    """The stable, unique string id of a behaviour (its uuid)."""
    return str(node.id)


def status_colour(status: str) -> tuple[int, int, int]:
    """The RGB colour for a status name (unknown names are drawn grey)."""
    return STATUS_COLOURS.get(status, STATUS_COLOURS["INVALID"])


def walk(root: Behaviour) -> list[NodeInfo]:
    """Every behaviour under ``root`` (root first, depth-first, children in order)."""
    out: list[NodeInfo] = []

    def visit(node: Behaviour, depth: int) -> None:
        children = list(node.children)
        out.append(
            NodeInfo(
                id=node_id(node),
                label=str(node.name),
                status=str(node.status.name),
                feedback=str(node.feedback_message or ""),
                depth=depth,
                is_leaf=not children,
            )
        )
        for child in children:
            visit(child, depth + 1)

    visit(root, 0)
    return out


def tree_to_graph(
    root: Behaviour,
) -> tuple[list[tuple[str, str, str]], list[tuple[str, str]]]:
    """The tree as a graph: ``nodes`` = ``[(id, label, status)]``, ``edges`` = ``[(src, dst)]``.

    Nodes are listed root first, depth-first; edges are directed parent → child, in the
    order of each parent's children.
    """
    infos = walk(root)
    nodes = [(n.id, n.label, n.status) for n in infos]
    edges: list[tuple[str, str]] = []
    stack: list[Behaviour] = [root]
    while stack:
        node = stack.pop()
        children = list(node.children)
        edges.extend((node_id(node), node_id(child)) for child in children)
        stack.extend(reversed(children))
    return nodes, edges


def status_map(root: Behaviour) -> dict[str, tuple[str, str, str]]:
    """``{node id: (name, status, feedback)}`` after the last tick (for change detection)."""
    return {n.id: (n.label, n.status, n.feedback) for n in walk(root)}


def status_markdown(root: Behaviour, title: str = "") -> str:
    """A markdown snapshot of the tree: a fenced block of py_trees' unicode tree with statuses.

    Shown by the recorder as ``tree/text`` every tick; the fenced block keeps the box
    drawing aligned in a markdown viewer.
    """
    body = str(py_trees.display.unicode_tree(root, show_status=True))
    head = f"### {title}\n\n" if title else ""
    return f"{head}```text\n{body.rstrip()}\n```\n"
