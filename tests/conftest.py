"""Shared pytest configuration."""

from __future__ import annotations

import os

os.environ.setdefault("MPLBACKEND", "Agg")

# Property-based tests explore new inputs on every local run (that is how they find bugs); CI
# runs them derandomized so a submission's result does not depend on the draw.
from hypothesis import settings

settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")
