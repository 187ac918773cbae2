"""The package version (one place; ``sapnav_bt.__version__`` re-exports it)."""

__version__ = "0.1.0"
