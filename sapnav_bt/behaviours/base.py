"""The base classes of every sapnav-bt leaf and decorator.

A leaf is a thin adapter from the blackboard to a service call. It declares the services it
calls (``PORTS``: ``world``, ``perception``, ``qssr``, ``avv``) and the data keys it reads and
writes (``READS`` / ``WRITES``); at ``setup(namespace=...)`` it gets a
:class:`~sapnav_bt.blackboard.TypedClient` for exactly those keys, and the typed accessors
(:attr:`SapNavBehaviour.world`, :attr:`~SapNavBehaviour.avv`, ...) hand each service over as
its port protocol (:mod:`sapnav_bt.blackboard.ports`), so mypy checks the seam. Building a
tree validates the declarations (:func:`sapnav_bt.trees.validate.validate_tree`). Acting
leaves emit their one action with :meth:`SapNavBehaviour.emit`, which refuses a second action
in the same tick.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from typing import Any, ClassVar, TypeVar, cast

import py_trees
from py_trees.common import Status

from ..blackboard import SCHEMA, KeySpec, Schema, TypedClient
from ..blackboard.ports import PORT_TYPES, AVVPort, PerceptionPort, QSSRPort, WorldPort
from ..core.config import SapNavConfig
from ..core.errors import TreeError
from ..core.types import Action, Goal, Observation

log = logging.getLogger(__name__)


_P = TypeVar("_P", bound="type[Ported]")


def uses(
    *ports: str,
    reads: tuple[str, ...] = (),
    writes: tuple[str, ...] = (),
    optional_reads: tuple[str, ...] = (),
    acts: bool | None = None,
) -> Callable[[_P], _P]:
    """Declare a node's ports and keys in one line (class decorator)::

        @uses("world", "qssr", reads=("candidate",), writes=("candidate", "events"))
        class AvoidRoomType(Leaf): ...

    The same as setting ``PORTS``, ``READS``, ``WRITES``, ``OPTIONAL_READS`` (and ``ACTS``).
    """
    bad = [p for p in ports if p not in PORT_TYPES]
    if bad:
        raise TreeError(f"unknown port(s) {', '.join(bad)}; choose from {', '.join(PORT_TYPES)}")

    def apply(cls: _P) -> _P:
        cls.PORTS = tuple(ports)
        cls.READS = tuple(reads)
        cls.WRITES = tuple(writes)
        cls.OPTIONAL_READS = tuple(optional_reads)
        if acts is not None:
            cls.ACTS = acts
        return cls

    return apply


class Ported:
    """Declared blackboard access and typed ports, shared by leaves and decorators.

    ``PORTS`` names the services the node calls; ``READS`` / ``WRITES`` the data keys;
    ``OPTIONAL_PORTS`` the services it uses only when present (``Perceive`` feeds QSSR when
    the tree has one); ``OPTIONAL_READS`` keys read when present (nothing has to write
    them); ``KEYS`` the new blackboard keys the node introduces (a user leaf's
    own keys: no change to the process-wide schema is needed).
    """

    PORTS: ClassVar[tuple[str, ...]] = ()
    OPTIONAL_PORTS: ClassVar[tuple[str, ...]] = ()
    KEYS: ClassVar[tuple[KeySpec, ...]] = ()
    OPTIONAL_READS: ClassVar[tuple[str, ...]] = ()
    READS: ClassVar[tuple[str, ...]] = ()
    WRITES: ClassVar[tuple[str, ...]] = ()
    ACTS: ClassVar[bool] = False
    name: str
    _bb: TypedClient | None

    def _attach(self, namespace: object, schema: object = None) -> None:
        if not namespace:
            raise TreeError(f"{self.name}: setup() needs namespace=... (the agent's blackboard)")
        writes = set(self.WRITES)
        if self.ACTS:
            writes.add("action")
        bases = [c.__name__ for c in type(self).__mro__[1:] if issubclass(c, Ported)]
        self._bb = TypedClient(
            owner=type(self).__name__,
            namespace=str(namespace),
            reads=(*self.PORTS, *self.OPTIONAL_PORTS, *self.READS, *self.OPTIONAL_READS),
            writes=writes,
            schema=schema if isinstance(schema, Schema) else SCHEMA.extended(self.KEYS),
            aliases=bases,
        )

    def required_reads(self) -> tuple[str, ...]:
        """The keys this node needs a writer for (``READS``; a node whose reads depend on its
        parameters overrides this)."""
        return self.READS

    @property
    def bb(self) -> TypedClient:
        """The node's blackboard client (after ``setup``)."""
        if self._bb is None:
            raise TreeError(f"{self.name} was ticked before setup(namespace=...)")
        return self._bb

    def _port(self, key: str) -> Any:
        if key not in self.PORTS:
            raise TreeError(f"{self.name} uses port {key!r} without declaring it in PORTS")
        return self.bb.require(key)

    # -- typed ports and standard keys -------------------------------------------------
    @property
    def world(self) -> WorldPort:
        """The maps, planner and controller."""
        return cast(WorldPort, self._port("world"))

    @property
    def perception(self) -> PerceptionPort:
        """The perception models."""
        return cast(PerceptionPort, self._port("perception"))

    @property
    def qssr(self) -> QSSRPort:
        """The QSSR service."""
        return cast(QSSRPort, self._port("qssr"))

    @property
    def avv(self) -> AVVPort:
        """The AVV service."""
        return cast(AVVPort, self._port("avv"))

    @property
    def observation(self) -> Observation:
        """This step's observation."""
        return cast(Observation, self.bb.require("observation"))

    @property
    def goal(self) -> Goal:
        """The parsed goal."""
        return cast(Goal, self.bb.require("goal"))

    @property
    def config(self) -> SapNavConfig:
        """All settings."""
        return cast(SapNavConfig, self.bb.require("config"))


class SapNavBehaviour(Ported, py_trees.behaviour.Behaviour):
    """A py_trees behaviour with typed ports and a declared blackboard client."""

    def __init__(self, name: str | None = None) -> None:
        super().__init__(name=name or type(self).__name__)
        self._bb = None

    # -- set-up ------------------------------------------------------------------------
    def setup(self, **kwargs: Any) -> None:
        """Attach to the agent's namespace: ``setup(namespace="/agent_0")`` (and, from the
        agent, ``schema=`` the tree's schema)."""
        self._attach(kwargs.get("namespace"), kwargs.get("schema"))

    # -- acting ------------------------------------------------------------------------
    def emit(self, action: Action, why: str = "") -> None:
        """Write this tick's action; a second action in one tick is an error."""
        if not self.ACTS:
            raise TreeError(f"{self.name} is not an acting leaf and may not emit actions")
        if self.bb.get("action") is not None:
            raise TreeError(
                f"{self.name} tried to emit {action.name} but this tick already has "
                f"{Action(self.bb.get('action')).name}: exactly one action per tick"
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


class SapNavDecorator(Ported, py_trees.decorators.Decorator):
    """A py_trees decorator with typed ports and a declared blackboard client."""

    def __init__(self, child: py_trees.behaviour.Behaviour, name: str | None = None) -> None:
        super().__init__(name=name or type(self).__name__, child=child)
        self._bb = None

    def setup(self, **kwargs: Any) -> None:
        """Attach to the agent's namespace: ``setup(namespace="/agent_0")`` (and, from the
        agent, ``schema=`` the tree's schema)."""
        self._attach(kwargs.get("namespace"), kwargs.get("schema"))
