"""The tree-file format: pydantic models of a YAML behaviour-tree file.

A file names a tree, says which granularities it supports and which services it needs,
defines reusable ``subtrees`` and a ``root`` node. A node is a mapping with exactly one key::

    {sequence: {name, memory, children: [node, ...]}}
    {selector: {name, memory, children: [node, ...]}}
    {parallel: {name, policy: success_on_all | success_on_one, synchronise, children}}
    {decorator: {type: Retry, name?, params: {num_failures: 3}, child: node}}
    {leaf: {type: <registered leaf>, name?, params: {...}}}
    {subtree: <name of an entry of subtrees>}
    {when: {granularity: [room, region], node: node}}
    {slot: <slot name>}

A ``slot`` is a named insertion point: the nodes a user plugs in when building the tree
(``build_tree("sapnav", "room", slots={"before_explore": my_leaf})``), or nothing. A subtree
whose value is ``null`` stands for no node (an ablation removes a part that way). A file may
``extends: <shipped tree name or path>``: it starts from that file and replaces its
``services``, ``description``, ``granularities``, any ``subtrees`` it names and, if given,
``root`` — the paper's ablations are such files — and may fill the base's slots
(``slots: {before_explore: {leaf: ...}}``).

A leaf parameter is a plain value, ``{config: avv.min_candidate_score}`` (read from the
``SapNavConfig`` the tree is built with) or ``{ref: NodeName}`` (another node of the same
tree, built earlier). Decorator parameters take plain values or ``{config: ...}``. Names may
contain ``{granularity}`` and ``{tree}`` (the tree's name). The JSON Schema
(:func:`tree_file_schema`) is shipped as ``sapnav_bt/trees/data/tree-file.schema.json`` for
editors.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator
from pydantic_core import PydanticCustomError

from ..core.errors import FileFormatError
from ..core.types import Granularity

ALL_GRANULARITIES: tuple[Granularity, ...] = tuple(Granularity)
NODE_KINDS: tuple[str, ...] = (
    "sequence",
    "selector",
    "parallel",
    "decorator",
    "leaf",
    "subtree",
    "when",
    "slot",
)
SCHEMA_PATH = Path(__file__).with_name("data") / "tree-file.schema.json"
SCHEMA_ID = "https://sapnav-bt.invalid/schemas/tree-file.schema.json"


class TreeFileError(FileFormatError):
    """A tree file is malformed: names the file, the path inside it and the valid choices."""


class _Strict(BaseModel):
    """A model that rejects unknown keys, naming the key and the valid ones."""

    model_config = ConfigDict(extra="forbid")

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data: Any) -> Any:
        if isinstance(data, dict):
            valid = list(cls.model_fields)
            for key in data:
                if key not in valid:
                    raise PydanticCustomError(
                        "unknown_key",
                        "unknown key '{key}'; valid keys: {choices}",
                        {"key": str(key), "choices": ", ".join(valid)},
                    )
        return data


class QSSRSpec(_Strict):
    """Which QSSR stages the tree needs (S1 segmentation, S2 snapshots, S3 field)."""

    segmentation: bool = True
    snapshots: bool = True
    field: bool = True


class AVVSpec(_Strict):
    """Which AVV parts the tree needs (SE sufficiency, VS viewpoints, TV verification)."""

    se: bool = True
    vs: bool = True
    tv: bool = True


class ServicesOverride(_Strict):
    """Services at one granularity; a key given here replaces the file-wide value."""

    qssr: QSSRSpec | None = None
    avv: AVVSpec | None = None


class Services(_Strict):
    """The per-episode services the tree needs; ``null`` = none. ``at`` overrides per level."""

    qssr: QSSRSpec | None = None
    avv: AVVSpec | None = None
    at: dict[Granularity, ServicesOverride] = Field(
        default_factory=dict,
        description="per-granularity overrides, e.g. {scene: {qssr: null}}",
    )


class CompositeBody(_Strict):
    """A Sequence or Selector: ``memory`` is required, as in py_trees 2.x."""

    name: str
    memory: bool
    children: list[Node] = Field(min_length=1)


class ParallelBody(_Strict):
    """A Parallel composite."""

    name: str
    policy: Literal["success_on_all", "success_on_one"] = "success_on_all"
    synchronise: bool = Field(default=True, description="only for success_on_all")
    children: list[Node] = Field(min_length=1)


class DecoratorBody(_Strict):
    """A py_trees decorator (``type``: Retry, Repeat, Timeout, OneShot, Inverter, ...)."""

    type: str
    name: str | None = Field(default=None, description="default: the decorator type")
    params: dict[str, Any] = Field(default_factory=dict)
    child: Node


class LeafBody(_Strict):
    """A registered leaf (``sapnav tree``'s registry) and its constructor parameters."""

    type: str = Field(
        description="a registered leaf name (built-in sapnav-bt leaves or sapnav_bt.leaves "
        "entry points)"
    )
    name: str | None = Field(default=None, description="default: the leaf class's own name")
    params: dict[str, Any] = Field(
        default_factory=dict,
        description="constructor parameters: a value, {config: dotted.path} or {ref: NodeName}",
    )


class WhenBody(_Strict):
    """Include ``node`` only when the tree is built for one of these granularities."""

    granularity: list[Granularity] = Field(min_length=1)
    node: Node


class Node(_Strict):
    """One node: a mapping with exactly one key, the node kind."""

    model_config = ConfigDict(
        extra="forbid", json_schema_extra={"minProperties": 1, "maxProperties": 1}
    )

    sequence: CompositeBody | None = None
    selector: CompositeBody | None = None
    parallel: ParallelBody | None = None
    decorator: DecoratorBody | None = None
    leaf: LeafBody | None = None
    subtree: str | None = Field(default=None, description="the name of an entry of subtrees")
    when: WhenBody | None = None
    slot: str | None = Field(
        default=None, description="a named insertion point, filled when the tree is built"
    )

    @model_validator(mode="before")
    @classmethod
    def _one_kind(cls, data: Any) -> Any:
        if not isinstance(data, dict):
            raise PydanticCustomError(
                "node_type",
                "a node is a mapping with one key: {choices}",
                {"choices": ", ".join(NODE_KINDS)},
            )
        for key in data:
            if key not in NODE_KINDS:
                raise PydanticCustomError(
                    "unknown_key",
                    "unknown node kind '{key}'; choose from {choices}",
                    {"key": str(key), "choices": ", ".join(NODE_KINDS)},
                )
        if len(data) != 1:
            raise PydanticCustomError(
                "node_kinds",
                "a node has exactly one kind, got {n}: {keys}; choose one of {choices}",
                {
                    "n": len(data),
                    "keys": ", ".join(map(str, data)) or "none",
                    "choices": ", ".join(NODE_KINDS),
                },
            )
        ((key, value),) = data.items()
        if value is None:
            raise PydanticCustomError(
                "node_empty",
                "node kind '{key}' needs a value (got nothing)",
                {"key": str(key)},
            )
        return data

    @property
    def kind(self) -> str:
        """The node kind (``sequence``, ``leaf``, ...)."""
        return next(k for k in NODE_KINDS if getattr(self, k) is not None)


class TreeFile(_Strict):
    """A behaviour-tree file (YAML)."""

    model_config = ConfigDict(
        extra="forbid",
        json_schema_extra={"$id": SCHEMA_ID, "title": "sapnav-bt tree file"},
    )

    name: str = Field(description="the tree's registered name (sapnav tree list)")
    extends: str | None = Field(
        default=None,
        description="a shipped tree's name or a tree file's path (relative to this file) to "
        "start from; this file replaces its services, description, granularities, the "
        "subtrees it names and, if given, its root",
    )
    description: str = ""
    granularities: list[Granularity] = Field(
        default_factory=lambda: list(ALL_GRANULARITIES), min_length=1
    )
    services: Services = Field(default_factory=Services)
    subtrees: dict[str, Node | None] = Field(
        default_factory=dict,
        description="named reusable nodes, used as {subtree: name}; null = no node",
    )
    slots: dict[str, Node] = Field(
        default_factory=dict,
        description="fillings of named slots ({slot: name} nodes, here or in the file this "
        "one extends); nodes given when building take precedence",
    )
    root: Node | None = Field(default=None, description="required unless the file extends one")

    @model_validator(mode="after")
    def _root_or_extends(self) -> TreeFile:
        if self.root is None and self.extends is None:
            raise PydanticCustomError(
                "missing_root", "a tree file needs a root (or extends another file)", {}
            )
        return self

    @property
    def root_node(self) -> Node:
        """The root (after ``extends`` was resolved)."""
        if self.root is None:
            raise TreeFileError(f"tree {self.name!r} has no root (extends was not resolved)")
        return self.root


def format_loc(loc: tuple[int | str, ...]) -> str:
    """``('root', 'selector', 'children', 3)`` → ``root.selector.children[3]``."""
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += f".{part}" if out else str(part)
    return out or "<root>"


def validation_error(exc: ValidationError, source: str) -> TreeFileError:
    """A :class:`TreeFileError` naming ``source`` and each problem's path inside it."""
    problems: list[tuple[str, str]] = []
    for err in exc.errors():
        loc = tuple(err.get("loc", ()))
        ctx = err.get("ctx") or {}
        if err.get("type") == "unknown_key" and "key" in ctx and "node kind" not in err["msg"]:
            loc = (*loc, str(ctx["key"]))
        problems.append((format_loc(loc), str(err.get("msg", ""))))
    first = problems[0][0] if problems else None
    text = "; ".join(f"{p}: {m}" for p, m in problems[:5])
    if len(problems) > 5:
        text += f"; ... and {len(problems) - 5} more"
    return TreeFileError(text, path=source, field=first)


def parse_tree_file(data: Any, source: str = "<tree file>") -> TreeFile:
    """Validate already-parsed YAML/JSON data as a :class:`TreeFile`."""
    if not isinstance(data, dict):
        raise TreeFileError(
            f"a tree file is a mapping with keys {', '.join(TreeFile.model_fields)}; "
            f"got {type(data).__name__}",
            path=source,
        )
    try:
        return TreeFile.model_validate(data)
    except ValidationError as exc:
        raise validation_error(exc, source) from None


def tree_file_schema() -> dict[str, Any]:
    """The JSON Schema of tree files (``TreeFile.model_json_schema()``)."""
    schema = TreeFile.model_json_schema()
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    return schema


def tree_file_schema_text() -> str:
    """The JSON Schema as the text of the shipped ``tree-file.schema.json``."""
    return json.dumps(tree_file_schema(), indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def write_tree_file_schema(path: str | Path = SCHEMA_PATH) -> Path:
    """(Re)generate the shipped JSON Schema file."""
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(tree_file_schema_text(), encoding="utf-8")
    return out


for _model in (CompositeBody, ParallelBody, DecoratorBody, WhenBody, Node, TreeFile):
    _model.model_rebuild()
