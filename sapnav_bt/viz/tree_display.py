"""The behaviour tree as data for viewers: a graph (nodes, edges) and a markdown snapshot.

A recorder draws the tree at every tick as a directed graph whose node colours are the
py_trees statuses, so one can scrub through an episode and watch which branch ran. This
module only reads a py_trees tree (``root.iterate()``, ``node.children``, ``node.status``,
``node.feedback_message``); it has no rerun dependency, so it is reusable for other viewers.

Node ids are the behaviours' ``id`` (a ``uuid.UUID``) as strings: names may repeat inside a
tree, ids never do, and they stay the same for the whole episode (one tree per episode).

:func:`tree_layout` places the nodes as a tidy top-down tree (root on top, children left to
right in tree order, each parent centred over its children), because a graph viewer's
force-directed layout turns a 40-node behaviour tree into an unreadable tangle.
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


#: Estimated size of a node's label box in a graph viewer, in viewer units (≈ pixels at
#: zoom 1): ``CHAR_WIDTH`` per character plus ``BOX_PADDING``, ``BOX_HEIGHT`` tall. Rerun's
#: graph view draws a labelled node as its text in a box; the estimate is generous so the
#: real boxes (whose font metrics the recorder cannot know) fit inside the laid-out ones.
CHAR_WIDTH = 7.5
BOX_PADDING = 16.0
BOX_HEIGHT = 24.0
#: Horizontal gap between neighbouring subtrees and vertical distance between levels.
H_GAP = 16.0
LEVEL_HEIGHT = 110.0
#: The indented layout's row pitch and per-level indent (see :func:`indented_layout`).
ROW_HEIGHT = 28.0
INDENT = 28.0


@dataclass(frozen=True)
class NodeBox:
    """Where a node is drawn: centre ``(x, y)`` (y grows downwards, root at 0), width, height."""

    id: str
    x: float
    y: float
    width: float
    height: float

    def overlaps(self, other: NodeBox) -> bool:
        """Whether the two boxes share any interior point."""
        return (
            abs(self.x - other.x) * 2 < self.width + other.width
            and abs(self.y - other.y) * 2 < self.height + other.height
        )


def box_width(label: str) -> float:
    """The estimated width of a node box showing ``label`` (see ``CHAR_WIDTH``)."""
    return CHAR_WIDTH * len(label) + BOX_PADDING


def tree_layout(root: Behaviour) -> dict[str, NodeBox]:
    """Tidy top-down positions for every node under ``root``, keyed by :func:`node_id`.

        Each subtree gets a horizontal interval as wide as the larger of its own box and its
        children's intervals side by side (``H_GAP`` apart); the children's block is centred in
        it and the node is centred over its children (over its own interval when it is a leaf;
    moved just enough to stay inside its interval when its name is wider than its children).
        Intervals of different subtrees never overlap and every level sits ``LEVEL_HEIGHT``
        below its parent's (more than ``BOX_HEIGHT``), so no two boxes overlap, every parent is
        above its children, and the children are ordered left to right as in the tree. The
        positions depend only on the tree's shape and names (not on statuses), so a recorder
        logs the same layout at every tick.
    """
    widths: dict[int, float] = {}

    def measure(node: Behaviour) -> float:
        children = list(node.children)
        inner = sum(measure(c) for c in children) + H_GAP * max(len(children) - 1, 0)
        w = max(box_width(str(node.name)), inner)
        widths[id(node)] = w
        return w

    out: dict[str, NodeBox] = {}

    def place(node: Behaviour, left: float, depth: int) -> None:
        w = widths[id(node)]
        children = list(node.children)
        y = depth * LEVEL_HEIGHT
        if not children:
            x = left + w / 2
        else:
            inner = sum(widths[id(c)] for c in children) + H_GAP * (len(children) - 1)
            cursor = left + (w - inner) / 2
            centres = []
            for c in children:
                place(c, cursor, depth + 1)
                centres.append(out[node_id(c)].x)
                cursor += widths[id(c)] + H_GAP
            # over its children, but never outside its own interval (a wide name)
            bw = box_width(str(node.name))
            x = min(max((centres[0] + centres[-1]) / 2, left + bw / 2), left + w - bw / 2)
        out[node_id(node)] = NodeBox(node_id(node), x, y, box_width(str(node.name)), BOX_HEIGHT)

    measure(root)
    place(root, -widths[id(root)] / 2, 0)
    return out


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


def indented_layout(root: Behaviour) -> dict[str, NodeBox]:
    """Positions as in a file explorer or py_trees' ASCII tree: one node per row, in the
    order the tree ticks them (depth first), each indented ``INDENT`` per level.

    The tidy top-down layout of :func:`tree_layout` is as wide as all leaves side by side
    (SAP-Nav's region tree: about 2 300 × 660 units), so in a viewer panel a third of a
    screen wide its labels shrink to a few pixels. This one is about 370 × 810 units for
    the same tree: tall and narrow, like the panel, so the viewer's zoom-to-fit keeps the
    labels about three times larger. Boxes never overlap (one per row); every child sits
    below its parent and one indent to its right; siblings share a left edge, in order.
    """
    out: dict[str, NodeBox] = {}
    row = 0
    stack: list[tuple[Behaviour, int]] = [(root, 0)]
    while stack:
        node, depth = stack.pop()
        w = box_width(str(node.name))
        left = depth * INDENT
        out[node_id(node)] = NodeBox(node_id(node), left + w / 2, row * ROW_HEIGHT, w, BOX_HEIGHT)
        row += 1
        stack.extend((c, depth + 1) for c in reversed(list(node.children)))
    return out
