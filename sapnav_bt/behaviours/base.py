"""The base class of every sapnav-bt leaf.

A leaf is a thin adapter from the blackboard to a service call. It declares the keys it reads
and writes (``READS`` / ``WRITES``); at ``setup(namespace=...)`` it gets a
:class:`~sapnav_bt.blackboard.TypedClient` for exactly those keys. Acting leaves emit their
one action with :meth:`SapNavBehaviour.emit`, which refuses a second action in the same tick.
"""

from __future__ import annotations

import logging
from typing import Any, ClassVar

import py_trees
from py_trees.common import Status

from ..blackboard import TypedClient
from ..core.errors import TreeError
from ..core.types import Action

log = logging.getLogger(__name__)


class SapNavBehaviour(py_trees.behaviour.Behaviour):
    """A py_trees behaviour with a typed, declared blackboard client."""

    READS: ClassVar[tuple[str, ...]] = ()
    WRITES: ClassVar[tuple[str, ...]] = ()
    ACTS: ClassVar[bool] = False

    def __init__(self, name: str | None = None) -> None:
        super().__init__(name=name or type(self).__name__)
        self._bb: TypedClient | None = None

    # -- set-up ------------------------------------------------------------------------
    def setup(self, **kwargs: Any) -> None:
        """Attach to the agent's namespace: ``setup(namespace="/agent_0")``."""
        namespace = kwargs.get("namespace")
        if not namespace:
            raise TreeError(f"{self.name}: setup() needs namespace=... (the agent's blackboard)")
        writes = set(self.WRITES)
        if self.ACTS:
            writes.add("action")
        bases = [c.__name__ for c in type(self).__mro__[1:] if issubclass(c, SapNavBehaviour)]
        self._bb = TypedClient(
            owner=type(self).__name__,
            namespace=str(namespace),
            reads=self.READS,
            writes=writes,
            aliases=bases,
        )

    @property
    def bb(self) -> TypedClient:
        """The leaf's blackboard client (after ``setup``)."""
        if self._bb is None:
            raise TreeError(f"{self.name} was ticked before setup(namespace=...)")
        return self._bb

    # -- acting ------------------------------------------------------------------------
    def emit(self, action: Action, why: str = "") -> None:
        """Write this tick's action; a second action in one tick is an error."""
        if not self.ACTS:
            raise TreeError(f"{self.name} is not an acting leaf and may not emit actions")
        if self.bb.get("action") is not None:
            raise TreeError(
                f"{self.name} tried to emit {action.name} but this tick already has "
                f"{self.bb.get('action').name}: exactly one action per tick"
            )
        self.bb.set("action", action)
        self.feedback_message = f"{action.name}{': ' + why if why else ''}"

    def event(self, text: str) -> None:
        """Record a notable event (shown in logs and recordings)."""
        log.debug("%s: %s", self.name, text)
        if "events" in self.WRITES:
            events = self.bb.get("events") or []
            events.append(f"{self.name}: {text}")
            self.bb.set("events", events)

    def update(self) -> Status:  # pragma: no cover - subclasses implement
        """Subclasses return SUCCESS / FAILURE / RUNNING."""
        raise NotImplementedError
