"""Visualisation: rerun logging and behaviour-tree display."""
