"""Tree builders per granularity, the VLFM-style baseline, the paper's ablations, and
declarative tree files."""

from .builders import build_tree, register_tree, tree_description, tree_names

__all__ = ["build_tree", "register_tree", "tree_description", "tree_names"]
