"""Trees: the registry of buildable trees, tree files (the one source of every shipped tree),
the leaf registry, tree validation and the agent that runs a tree.

Importing this package registers the shipped tree files (``vlfm``, ``sapnav`` and the paper's
ablations) in the default registry :data:`TREES`.
"""

from . import files, registry, spec, subtrees  # noqa: F401  (tree files, leaf registry)
from .builders import (
    TREES,
    ServiceSpec,
    TreeRegistry,
    build_tree,
    register_tree,
    tree_description,
    tree_names,
    tree_services,
)

files.register_shipped_trees()

__all__ = [
    "TREES",
    "ServiceSpec",
    "TreeRegistry",
    "build_tree",
    "register_tree",
    "tree_description",
    "tree_names",
    "tree_services",
]
