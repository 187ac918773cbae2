"""The tree registry: every buildable tree, by name, for a granularity.

``build_tree(name, granularity, config, slots=...)`` returns the root of a fresh py_trees
tree. The shipped trees (``vlfm``, ``sapnav`` and the paper's ablations) are the tree files
in ``sapnav_bt/trees/data`` — the one source of each shipped tree — registered when
:mod:`sapnav_bt.trees` is imported. A registry is an object: :data:`TREES` is the default one
every function here uses unless given another, and a user (or a test) can build a private
:class:`TreeRegistry`, or :meth:`TreeRegistry.unregister` what it added.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from py_trees.behaviour import Behaviour

from ..avv.service import AVVVariant
from ..core.config import SapNavConfig
from ..core.errors import TreeError
from ..core.types import Granularity
from ..qssr.service import QSSRVariant

Slots = Mapping[
    str, Behaviour | Sequence[Behaviour] | Callable[[], Behaviour | Sequence[Behaviour]]
]
"""Slot fillings: per slot name a node, a list of nodes, or a factory of either."""
TreeBuilder = Callable[..., Behaviour]
"""``builder(granularity, config)`` or ``builder(granularity, config, slots=...)``."""


@dataclass(frozen=True)
class ServiceSpec:
    """Which per-episode services a tree needs besides the maps and perception."""

    qssr: QSSRVariant | None = None
    avv: AVVVariant | None = None


def _no_services(_: Granularity) -> ServiceSpec:
    return ServiceSpec()


@dataclass(frozen=True)
class TreeEntry:
    """A registered tree: how to build it, one line about it, which services it needs."""

    name: str
    builder: TreeBuilder
    description: str
    services: Callable[[Granularity], ServiceSpec]
    takes_slots: bool


@dataclass
class TreeRegistry:
    """Trees by name. :data:`TREES` is the default; make your own to keep trees private."""

    _trees: dict[str, TreeEntry] = field(default_factory=dict)

    def register(
        self,
        name: str,
        builder: TreeBuilder,
        description: str = "",
        services: Callable[[Granularity], ServiceSpec] | None = None,
        *,
        replace: bool = False,
    ) -> None:
        """Make a tree buildable by name.

        ``services(granularity)`` says which services (QSSR, AVV variants) the agent must
        provide for it (by default none). A builder that accepts a ``slots`` keyword gets the
        user's slot fillings. Registering over an existing name needs ``replace=True``.
        """
        if name in self._trees and not replace:
            raise TreeError(
                f"a tree named {name!r} is already registered; pick another name or pass "
                "replace=True"
            )
        try:
            takes_slots = "slots" in inspect.signature(builder).parameters
        except (TypeError, ValueError):
            takes_slots = False
        self._trees[name] = TreeEntry(
            name, builder, description, services or _no_services, takes_slots
        )

    def unregister(self, name: str) -> None:
        """Remove a tree (no error when it is not registered)."""
        self._trees.pop(name, None)

    def entry(self, name: str) -> TreeEntry:
        """The registered tree ``name``; the error lists every registered name."""
        try:
            return self._trees[name]
        except KeyError:
            raise TreeError(
                f"unknown tree {name!r}; choose from {', '.join(self.names())}"
            ) from None

    def names(self) -> list[str]:
        """Every registered tree name, sorted."""
        return sorted(self._trees)

    def __contains__(self, name: object) -> bool:
        return name in self._trees

    def build(
        self,
        name: str,
        granularity: Granularity | str,
        config: SapNavConfig | None = None,
        slots: Slots | None = None,
    ) -> Behaviour:
        """A fresh tree ``name`` for ``granularity`` (with ``slots`` filled, if given)."""
        entry = self.entry(name)
        try:
            g = Granularity(granularity)
        except ValueError:
            raise TreeError(
                f"unknown granularity {granularity!r}; choose from "
                f"{', '.join(x.value for x in Granularity)}"
            ) from None
        cfg = config or SapNavConfig()
        if slots:
            if not entry.takes_slots:
                raise TreeError(f"tree {name!r} has no slots (its builder takes none)")
            return entry.builder(g, cfg, slots=slots)
        return entry.builder(g, cfg)


TREES = TreeRegistry()
"""The default tree registry (the shipped trees and whatever a user registers)."""


def register_tree(
    name: str,
    builder: TreeBuilder,
    description: str = "",
    services: Callable[[Granularity], ServiceSpec] | None = None,
    *,
    replace: bool = False,
    registry: TreeRegistry | None = None,
) -> None:
    """Register a tree in ``registry`` (default :data:`TREES`); see
    :meth:`TreeRegistry.register`."""
    (registry or TREES).register(name, builder, description, services, replace=replace)


def tree_services(
    name: str, granularity: Granularity | str, registry: TreeRegistry | None = None
) -> ServiceSpec:
    """The services tree ``name`` needs at ``granularity``."""
    return (registry or TREES).entry(name).services(Granularity(granularity))


def tree_names(registry: TreeRegistry | None = None) -> list[str]:
    """Names of every registered tree."""
    return (registry or TREES).names()


def tree_description(name: str, registry: TreeRegistry | None = None) -> str:
    """One line about a tree."""
    return (registry or TREES).entry(name).description


def build_tree(
    name: str,
    granularity: Granularity | str,
    config: SapNavConfig | None = None,
    slots: Slots | None = None,
    registry: TreeRegistry | None = None,
) -> Behaviour:
    """A fresh tree ``name`` for ``granularity``; see :meth:`TreeRegistry.build`."""
    return (registry or TREES).build(name, granularity, config, slots)
