"""Typed blackboard schema: every key the trees share, its type, and which leaves read and
write it. Each agent uses its own namespace, so two agents in one process share nothing."""

from . import keys as _keys  # noqa: F401  (registers the standard keys)
from .schema import SCHEMA, KeySpec, Schema, TypedClient, clear_namespace, new_namespace

__all__ = ["SCHEMA", "KeySpec", "Schema", "TypedClient", "clear_namespace", "new_namespace"]
