"""Tree builders per granularity, the VLFM-style baseline, the paper's ablations, and
declarative tree files."""

from . import files, registry, spec, subtrees  # noqa: F401  (tree files, leaf registry)
from . import sapnav as _sapnav  # noqa: F401  (registers the SAP-Nav trees)
from .builders import (
    ServiceSpec,
    build_tree,
    register_tree,
    tree_description,
    tree_names,
    tree_services,
)

__all__ = [
    "ServiceSpec",
    "build_tree",
    "register_tree",
    "tree_description",
    "tree_names",
    "tree_services",
]
