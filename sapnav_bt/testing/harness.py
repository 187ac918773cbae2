"""LeafHarness: a private blackboard namespace, one behaviour (or tree), ticked by hand."""

from __future__ import annotations

from typing import Any

from py_trees.behaviour import Behaviour
from py_trees.common import Status

from ..blackboard import TypedClient, clear_namespace, new_namespace
from ..core.errors import TreeError
from ..core.types import Action


class LeafHarness:
    """Set blackboard keys, tick a behaviour once, read the action it emitted.

    Each harness has its own namespace, so tests share nothing; ``close()`` (or use as a
    context manager) removes the namespace's keys.
    """

    def __init__(self, behaviour: Behaviour, **keys: Any) -> None:
        self.behaviour = behaviour
        self.namespace = new_namespace("test")
        from ..trees.validate import tree_schema

        schema = tree_schema(behaviour)
        names = tuple(schema.keys)
        self._bb = TypedClient("runner", self.namespace, reads=names, writes=names, schema=schema)
        for node in behaviour.iterate():
            node.setup(namespace=self.namespace, schema=schema)
        for k, v in keys.items():
            self.set(k, v)

    def set(self, key: str, value: Any) -> None:
        """Write a blackboard key (as the runner would)."""
        self._bb.set(key, value)

    def get(self, key: str) -> Any:
        """Read a blackboard key."""
        return self._bb.get(key)

    def tick(self) -> Status:
        """Clear this tick's action, tick once, return the behaviour's status."""
        self._bb.set("action", None)
        self.behaviour.tick_once()
        return Status(self.behaviour.status)

    @property
    def action(self) -> Action | None:
        """The action emitted in the last tick (``None`` if none)."""
        a = self._bb.get("action")
        return Action(a) if a is not None else None

    def close(self) -> None:
        """Remove this harness's blackboard keys."""
        clear_namespace(self.namespace)

    def __enter__(self) -> LeafHarness:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def tick_until(harness: LeafHarness, status: Status, max_ticks: int = 100) -> int:
    """Tick until the behaviour reports ``status``; returns the ticks taken."""
    for i in range(1, max_ticks + 1):
        if harness.tick() == status:
            return i
    raise TreeError(f"{harness.behaviour.name} did not reach {status.name} in {max_ticks} ticks")
