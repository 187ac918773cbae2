"""Visualisation: rerun recordings of episodes and behaviour-tree display.

* :class:`~sapnav_bt.viz.recording.EpisodeRecorder` — an ``on_step`` callback that writes one
  episode (camera, the agent's own maps, the behaviour tree, events, counters) to a rerun
  ``.rrd`` file or a live viewer (``sapnav run --record FILE.rrd``);
* :func:`~sapnav_bt.viz.tree_display.tree_to_graph`,
  :func:`~sapnav_bt.viz.tree_display.indented_layout` (what recordings use),
  :func:`~sapnav_bt.viz.tree_display.tree_layout` and
  :func:`~sapnav_bt.viz.tree_display.status_markdown` — a py_trees tree as a status-coloured
  graph with indented (file-explorer) or tidy top-down node positions, or a markdown
  snapshot, for any viewer;
* ``sapnav_bt.viz.topdown`` — a top-down PNG of an episode (it reads the simulator, so it is
  not imported here: this package stays usable without ``sapnav_bt.sim``).

Viz is evaluation-side code: it reads the agent's maps and tree, never the simulator's truth.
"""

from .recording import EpisodeRecorder, default_blueprint, label_colour
from .tree_display import (
    STATUS_COLOURS,
    NodeBox,
    indented_layout,
    status_colour,
    status_markdown,
    tree_layout,
    tree_to_graph,
)

__all__ = [
    "STATUS_COLOURS",
    "EpisodeRecorder",
    "NodeBox",
    "default_blueprint",
    "indented_layout",
    "label_colour",
    "status_colour",
    "status_markdown",
    "tree_layout",
    "tree_to_graph",
]
