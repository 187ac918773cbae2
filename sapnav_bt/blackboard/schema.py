"""The typed blackboard schema: every key the trees share, its type, who writes and reads it.

py_trees' blackboard is one process-wide store; each agent gets its own namespace
(``/agent_<n>``) so two agents, or two tests, in one process share nothing. Leaves never
touch the store directly: they get a :class:`TypedClient` for exactly the keys they declare,
and the declaration is checked against this schema when the tree is set up:

* a leaf may write any key it declares in ``WRITES`` except the runner's own keys
  (``runner_only``: the observation, the goal, the config and the service ports);
* every write is type-checked against the key's type (ports against their protocols);
* reading or writing an undeclared key raises (py_trees enforces access per client).

``writers`` / ``readers`` of a :class:`KeySpec` document the standard leaves; they are not a
permission list. A user leaf that needs a new key declares it on the class
(``KEYS = (KeySpec("my_key", ...),)``); the agent builds one :class:`Schema` per tree from
:data:`SCHEMA` plus the keys its nodes declare (:meth:`Schema.extended`), so no user code
mutates the process-wide default.
"""

from __future__ import annotations

import itertools
import threading
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

import py_trees
from py_trees.common import Access

from ..core.errors import TreeError

_counter = itertools.count()
_counter_lock = threading.Lock()


def new_namespace(prefix: str = "agent") -> str:
    """A fresh, process-unique blackboard namespace such as ``/agent_3``."""
    with _counter_lock:
        n = next(_counter)
    return f"/{prefix}_{n}"


@dataclass(frozen=True)
class KeySpec:
    """One blackboard key.

    ``types`` are checked with ``isinstance`` on every write (``None`` is allowed when
    ``optional``); ``type_name`` is how documentation shows the type.
    """

    name: str
    type_name: str
    description: str
    writers: tuple[str, ...]
    readers: tuple[str, ...] = ("*",)
    types: tuple[type, ...] = ()
    optional: bool = True
    runner_only: bool = False

    def check(self, value: Any) -> None:
        """Raise ``TreeError`` when ``value`` does not fit this key."""
        if value is None:
            if not self.optional:
                raise TreeError(f"blackboard key {self.name!r} may not be None")
            return
        if self.types and not isinstance(value, self.types):
            raise TreeError(
                f"blackboard key {self.name!r} expects {self.type_name}, got {type(value).__name__}"
            )


@dataclass
class Schema:
    """The set of known keys."""

    keys: dict[str, KeySpec] = field(default_factory=dict)

    def register(self, spec: KeySpec) -> None:
        """Add a key (user leaves add their own); re-registering the same spec is a no-op."""
        old = self.keys.get(spec.name)
        if old is not None and old != spec:
            raise TreeError(f"blackboard key {spec.name!r} is already registered differently")
        self.keys[spec.name] = spec

    def extended(self, specs: Iterable[KeySpec]) -> Schema:
        """A new schema: these keys plus ``specs`` (a conflicting re-definition raises)."""
        out = Schema(dict(self.keys))
        for spec in specs:
            out.register(spec)
        return out

    def spec(self, key: str) -> KeySpec:
        """The spec of a key; unknown keys raise ``TreeError`` listing the known ones."""
        try:
            return self.keys[key]
        except KeyError:
            raise TreeError(
                f"unknown blackboard key {key!r}; known keys: {', '.join(sorted(self.keys))}"
            ) from None

    def check_access(
        self,
        owner: str,
        reads: Iterable[str],
        writes: Iterable[str],
        aliases: Iterable[str] = (),
    ) -> None:
        """Fail when ``owner`` declares keys the schema does not know or does not allow.

        ``aliases`` are other names the owner writes as (a leaf subclass inherits the
        permissions of the leaf classes it derives from).
        """
        names = {owner, *aliases}
        for k in reads:
            self.spec(k)
        for k in writes:
            spec = self.spec(k)
            if spec.runner_only and "runner" not in names:
                raise TreeError(
                    f"{owner} may not write blackboard key {k!r}: only the runner writes it "
                    "(leaves read it)"
                )

    def markdown(self) -> str:
        """The schema as a markdown table (for the docs)."""
        lines = ["| key | type | written by | read by | meaning |", "|---|---|---|---|---|"]
        for k in sorted(self.keys):
            s = self.keys[k]
            lines.append(
                f"| `{k}` | `{s.type_name}` | {', '.join(s.writers)} | "
                f"{', '.join(s.readers)} | {s.description} |"
            )
        return "\n".join(lines)


SCHEMA = Schema()


class TypedClient:
    """A leaf's view of its agent's blackboard namespace: declared keys only, typed writes."""

    def __init__(
        self,
        owner: str,
        namespace: str,
        reads: Iterable[str] = (),
        writes: Iterable[str] = (),
        schema: Schema | None = None,
        aliases: Iterable[str] = (),
    ) -> None:
        self.schema = schema or SCHEMA
        self.owner = owner
        self.namespace = namespace
        self.reads = frozenset(reads)
        self.writes = frozenset(writes)
        self.schema.check_access(owner, self.reads, self.writes, aliases)
        self._client = py_trees.blackboard.Client(name=owner, namespace=namespace)
        for k in self.reads - self.writes:
            self._client.register_key(key=k, access=Access.READ)
        for k in self.writes:
            self._client.register_key(key=k, access=Access.WRITE)

    def get(self, key: str, default: Any = None) -> Any:
        """Read a declared key; ``default`` when it has not been written yet."""
        if key not in self.reads and key not in self.writes:
            raise TreeError(f"{self.owner} did not declare a read of blackboard key {key!r}")
        try:
            return self._client.get(key)
        except KeyError:
            return default

    def require(self, key: str) -> Any:
        """Read a declared key that must have been written (else ``TreeError``)."""
        value = self.get(key, _MISSING)
        if value is _MISSING or value is None:
            raise TreeError(f"{self.owner} needs blackboard key {key!r}, which is not set")
        return value

    def set(self, key: str, value: Any) -> None:
        """Write a declared key, type-checked against the schema."""
        if key not in self.writes:
            raise TreeError(f"{self.owner} did not declare a write of blackboard key {key!r}")
        self.schema.spec(key).check(value)
        self._client.set(key, value, overwrite=True)

    def exists(self, key: str) -> bool:
        """Whether a declared key has been written."""
        return self.get(key, _MISSING) is not _MISSING


_MISSING = object()


def clear_namespace(namespace: str) -> None:
    """Remove every key of one namespace from the process-wide store."""
    prefix = namespace.rstrip("/") + "/"
    storage = py_trees.blackboard.Blackboard.storage
    for key in [k for k in storage if k.startswith(prefix)]:
        py_trees.blackboard.Blackboard.unset(key)
    for meta in list(py_trees.blackboard.Blackboard.metadata):
        if meta.startswith(prefix):
            py_trees.blackboard.Blackboard.metadata.pop(meta, None)
