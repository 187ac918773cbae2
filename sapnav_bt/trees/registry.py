"""The leaf registry: behaviour classes by name, with their constructor parameter schema.

Like BehaviorTree.CPP's factory, the registry is what tree files (``sapnav_bt.trees.files``)
and the Python builder API (``sapnav_bt.trees.subtrees``) resolve a node ``type`` against.
Every built-in sapnav-bt leaf is registered by its class name; a user's package adds leaves
without forking through the entry-point group ``sapnav_bt.leaves``::

    [project.entry-points."sapnav_bt.leaves"]
    MyLeaf = "my_pkg.leaves:MyLeaf"

Entry points are loaded lazily, the first time a name is looked up or listed. The py_trees
decorators and composites a tree file may use are described here too (:data:`DECORATORS`,
:data:`PARALLEL_POLICIES`).
"""

from __future__ import annotations

import inspect
import logging
import typing
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from importlib import metadata
from typing import Any

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import OneShotPolicy, ParallelPolicy, Status

from ..behaviours.act import Approach, GiveUp, StepBudget
from ..behaviours.avv_leaves import (
    AcceptCandidate,
    Blacklist,
    GoToAccepted,
    Reposition,
    RepositionAttempts,
    SufficiencyCheck,
    UseBestView,
    UseCurrentView,
    Verify,
)
from ..behaviours.candidate import DetectCandidate
from ..behaviours.explore import Explore, InitialPanorama
from ..behaviours.perceive import Perceive
from ..behaviours.qssr_leaves import (
    GoToCandidateRoom,
    ReconsiderSuspended,
    RoomSnapshot,
    SpatialQuery,
)
from ..core.errors import SapNavError, TreeError

log = logging.getLogger(__name__)

ENTRY_POINT_GROUP = "sapnav_bt.leaves"
_MISSING: Any = inspect.Parameter.empty


@dataclass(frozen=True)
class ParamSpec:
    """One constructor parameter of a node type: its name, type and default.

    ``annotation`` is the resolved type hint (``float``, ``tuple[str, ...]``,
    ``SpatialQuery | None``); ``default`` is :data:`REQUIRED` when the parameter has none.
    """

    name: str
    annotation: Any
    default: Any = _MISSING

    @property
    def required(self) -> bool:
        """Whether a value must be given."""
        return self.default is _MISSING

    @property
    def type_name(self) -> str:
        """The type as text (``float``, ``tuple[str, ...]``)."""
        return _type_name(self.annotation)

    @property
    def node_type(self) -> type[Behaviour] | None:
        """The behaviour class when this parameter takes another node (a reference)."""
        candidates = typing.get_args(self.annotation) or (self.annotation,)
        for c in candidates:
            if inspect.isclass(c) and issubclass(c, Behaviour):
                return c
        return None


REQUIRED: Any = _MISSING


def _type_name(annotation: Any) -> str:
    if annotation is _MISSING:
        return "any"
    if inspect.isclass(annotation) and not typing.get_args(annotation):
        return annotation.__name__
    return str(annotation).replace("typing.", "").replace("sapnav_bt.behaviours.", "")


def parameter_schema(cls: type[Behaviour]) -> dict[str, ParamSpec]:
    """The constructor parameters of ``cls`` (without ``self``, ``name``, ``*args``)."""
    init = cls.__init__
    try:
        hints = typing.get_type_hints(init)
    except Exception:  # unresolvable annotations: fall back to the raw ones
        hints = {}
    out: dict[str, ParamSpec] = {}
    for p in inspect.signature(init).parameters.values():
        if p.name in ("self", "name") or p.kind in (p.VAR_POSITIONAL, p.VAR_KEYWORD):
            continue
        out[p.name] = ParamSpec(p.name, hints.get(p.name, p.annotation), p.default)
    return out


@dataclass(frozen=True)
class LeafSpec:
    """A registered leaf: its name, class and constructor parameters."""

    name: str
    cls: type[Behaviour]
    params: Mapping[str, ParamSpec]
    origin: str = "builtin"

    @property
    def summary(self) -> str:
        """The first docstring line of the class."""
        doc = inspect.getdoc(self.cls) or ""
        return doc.splitlines()[0] if doc else ""


@dataclass
class LeafRegistry:
    """Behaviour classes by name, plus the ``sapnav_bt.leaves`` entry points (lazily)."""

    group: str = ENTRY_POINT_GROUP
    _leaves: dict[str, LeafSpec] = field(default_factory=dict)
    _entry_points_loaded: bool = False

    def register(
        self, cls: type[Behaviour], name: str | None = None, *, origin: str = "builtin"
    ) -> type[Behaviour]:
        """Register ``cls`` under ``name`` (default: its class name); returns ``cls``."""
        if not (inspect.isclass(cls) and issubclass(cls, Behaviour)):
            raise TreeError(f"register_leaf: {cls!r} is not a py_trees Behaviour subclass")
        key = name or cls.__name__
        if key in DECORATORS or key in ("Sequence", "Selector", "Parallel"):
            raise TreeError(f"register_leaf: {key!r} is a py_trees composite/decorator name")
        old = self._leaves.get(key)
        if old is not None and old.cls is not cls:
            log.warning("leaf %r re-registered: %s replaces %s", key, cls, old.cls)
        self._leaves[key] = LeafSpec(key, cls, parameter_schema(cls), origin)
        return cls

    def load_entry_points(self, *, force: bool = False) -> None:
        """Import the leaves advertised in the entry-point group (once, unless ``force``)."""
        if self._entry_points_loaded and not force:
            return
        self._entry_points_loaded = True
        for ep in metadata.entry_points(group=self.group):
            try:
                obj = ep.load()
            except Exception as exc:
                raise SapNavError(
                    f"entry point {ep.name!r} = {ep.value!r} in group {self.group!r} "
                    f"could not be loaded: {type(exc).__name__}: {exc}"
                ) from exc
            if not (inspect.isclass(obj) and issubclass(obj, Behaviour)):
                raise SapNavError(
                    f"entry point {ep.name!r} = {ep.value!r} in group {self.group!r} is "
                    f"{obj!r}, not a py_trees Behaviour subclass"
                )
            self.register(obj, ep.name, origin=f"entry point {ep.value}")
            log.debug("registered leaf %r from entry point %s", ep.name, ep.value)

    def get(self, name: str) -> LeafSpec:
        """The leaf registered as ``name``; the error lists every registered name."""
        self.load_entry_points()
        spec = self._leaves.get(name)
        if spec is None:
            raise TreeError(f"unknown leaf type {name!r}; registered: {', '.join(self.names())}")
        return spec

    def __contains__(self, name: object) -> bool:
        self.load_entry_points()
        return name in self._leaves

    def names(self) -> list[str]:
        """Every registered leaf name, sorted."""
        self.load_entry_points()
        return sorted(self._leaves)

    def unregister(self, name: str) -> None:
        """Remove a leaf (tests)."""
        self._leaves.pop(name, None)


LEAVES = LeafRegistry()
"""The process-wide leaf registry."""


def register_leaf(cls: type[Behaviour], name: str | None = None) -> type[Behaviour]:
    """Register a leaf class in :data:`LEAVES` (usable as a decorator: ``@register_leaf``)."""
    return LEAVES.register(cls, name, origin=f"{cls.__module__}.{cls.__qualname__}")


def get(name: str) -> LeafSpec:
    """The registered leaf ``name``."""
    return LEAVES.get(name)


def names() -> list[str]:
    """Every registered leaf name."""
    return LEAVES.names()


BUILTIN_LEAVES: tuple[type[Behaviour], ...] = (
    Perceive,
    InitialPanorama,
    Explore,
    DetectCandidate,
    Approach,
    StepBudget,
    GiveUp,
    RoomSnapshot,
    SpatialQuery,
    GoToCandidateRoom,
    ReconsiderSuspended,
    SufficiencyCheck,
    Reposition,
    UseBestView,
    UseCurrentView,
    Verify,
    AcceptCandidate,
    Blacklist,
    GoToAccepted,
)


# -- decorators and composites ------------------------------------------------------------
def _enum_choice(enum: Mapping[str, Any]) -> Callable[[Any], Any]:
    def convert(value: Any) -> Any:
        try:
            return enum[str(value)]
        except KeyError:
            raise TreeError(f"{value!r}: choose from {', '.join(enum)}") from None

    return convert


ONESHOT_POLICIES: dict[str, OneShotPolicy] = {
    "on_completion": OneShotPolicy.ON_COMPLETION,
    "on_successful_completion": OneShotPolicy.ON_SUCCESSFUL_COMPLETION,
}
STATUSES: dict[str, Status] = {"success": Status.SUCCESS, "failure": Status.FAILURE}
STATUSES["running"] = Status.RUNNING
PARALLEL_POLICIES: dict[str, type[ParallelPolicy.Base]] = {
    "success_on_all": ParallelPolicy.SuccessOnAll,
    "success_on_one": ParallelPolicy.SuccessOnOne,
}


@dataclass(frozen=True)
class DecoratorSpec:
    """A py_trees decorator usable in tree files: its parameters and their converters.

    ``params`` maps a parameter to ``(python type, default, converter)``; the converter turns
    the file's value (``"on_successful_completion"``) into the constructor's (an enum).
    ``choices`` lists the valid words of enum-like parameters.
    """

    name: str
    cls: type[py_trees.decorators.Decorator]
    params: Mapping[str, tuple[type, Any]] = field(default_factory=dict)
    choices: Mapping[str, Mapping[str, Any]] = field(default_factory=dict)
    names_itself: bool = False
    """The class picks its own default name from its parameters (``Retry ×3``)."""

    def convert(self, param: str, value: Any) -> Any:
        """The constructor value of ``param`` given the file's ``value``."""
        choices = self.choices.get(param)
        return _enum_choice(choices)(value) if choices is not None else value


def _plain(cls: type[py_trees.decorators.Decorator]) -> DecoratorSpec:
    return DecoratorSpec(cls.__name__, cls)


_d = py_trees.decorators
DECORATORS: dict[str, DecoratorSpec] = {
    "Retry": DecoratorSpec("Retry", _d.Retry, {"num_failures": (int, REQUIRED)}),
    "Repeat": DecoratorSpec("Repeat", _d.Repeat, {"num_success": (int, REQUIRED)}),
    "Timeout": DecoratorSpec("Timeout", _d.Timeout, {"duration": (float, 5.0)}),
    "OneShot": DecoratorSpec(
        "OneShot",
        _d.OneShot,
        {"policy": (str, "on_successful_completion")},
        {"policy": ONESHOT_POLICIES},
    ),
    "Condition": DecoratorSpec(
        "Condition", _d.Condition, {"status": (str, "success")}, {"status": STATUSES}
    ),
    "RepositionAttempts": DecoratorSpec(
        "RepositionAttempts", RepositionAttempts, {"attempts": (int, 3)}, names_itself=True
    ),
    **{
        c.__name__: _plain(c)
        for c in (
            _d.Inverter,
            _d.PassThrough,
            _d.SuccessIsFailure,
            _d.FailureIsSuccess,
            _d.SuccessIsRunning,
            _d.RunningIsFailure,
            _d.FailureIsRunning,
            _d.RunningIsSuccess,
        )
    },
}
"""Decorators by name: those of py_trees 2.6 that need no callables or blackboard keys, and
sapnav-bt's ``RepositionAttempts`` (AVV's visible ×N retry)."""


def decorator_params(node: py_trees.decorators.Decorator) -> dict[str, Any]:
    """Read a decorator's parameters back from the instance (file words for enums)."""
    spec = DECORATORS.get(type(node).__name__)
    if spec is None:
        return {}
    out: dict[str, Any] = {}
    for p in spec.params:
        value = getattr(node, "succeed_status" if p == "status" else p, None)
        choices = spec.choices.get(p)
        if choices is not None:
            value = next((k for k, v in choices.items() if v == value), value)
        out[p] = value
    return out


def leaf_params(node: Behaviour) -> dict[str, Any]:
    """Read a leaf's constructor parameters back from the instance (attributes of the same
    name); a node-valued parameter reads back as the referenced node's name."""
    out: dict[str, Any] = {}
    for pname in parameter_schema(type(node)):
        if not hasattr(node, pname):
            continue
        value = getattr(node, pname)
        out[pname] = value.name if isinstance(value, Behaviour) else value
    return out


for _cls in BUILTIN_LEAVES:
    LEAVES.register(_cls)
