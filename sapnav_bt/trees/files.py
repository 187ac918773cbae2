"""Tree files: load a YAML tree, check it against the leaf registry, build it, register it.

::

    from sapnav_bt.trees.files import load_tree_file, build_from_file, register_tree_file

    tf = load_tree_file("my-tree.yaml")          # TreeFileError names file + path + choices
    root = build_from_file(tf, "room", config)   # a fresh py_trees tree
    register_tree_file("my-tree.yaml")           # now NavAgent("my-tree", ...) / bench use it

The shipped trees (``vlfm``, ``sapnav`` and its seven ablations) are the files
``sapnav_bt/trees/data/*.yaml``: the one source of each shipped tree (the ablations
``extends: sapnav`` and replace the subtrees they change).
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import py_trees
from py_trees.behaviour import Behaviour
from pydantic import TypeAdapter, ValidationError

from ..avv.service import AVVVariant
from ..core.config import SapNavConfig
from ..core.errors import TreeError
from ..core.loading import parse_yaml, read_text
from ..core.types import Granularity
from ..qssr.service import QSSRVariant
from .builders import ServiceSpec, Slots, TreeRegistry, register_tree
from .registry import DECORATORS, LEAVES, PARALLEL_POLICIES, REQUIRED, LeafSpec
from .spec import (
    AVVSpec,
    CompositeBody,
    Node,
    QSSRSpec,
    TreeFile,
    TreeFileError,
    format_loc,
    parse_tree_file,
)

log = logging.getLogger(__name__)

DATA_DIR = Path(__file__).with_name("data")
GRANULARITY_PLACEHOLDER = "{granularity}"
TREE_PLACEHOLDER = "{tree}"


class TreeFilePortError(TreeFileError, TreeError):
    """A tree file whose leaves need ports or keys its services do not provide.

    Both a :class:`TreeFileError` (the file is wrong, so file loaders' callers catch it) and a
    :class:`TreeError` (what :func:`~sapnav_bt.trees.validate.validate_tree` raises for a tree
    built in code)."""


# -- loading ------------------------------------------------------------------------------
def load_tree_file(path: str | Path) -> TreeFile:
    """Read, validate and check a YAML tree file (``yaml.safe_load`` only).

    Raises :class:`TreeFileError` naming the file, the path inside it
    (``root.selector.children[3].leaf.params.min_scor``) and the valid choices.
    """
    p = Path(path)
    text = read_text(p, TreeFileError)
    return loads_tree_file(text, source=str(p))


def loads_tree_file(text: str, source: str = "<tree file>") -> TreeFile:
    """Like :func:`load_tree_file` for YAML text (``source`` names it in errors)."""
    data = parse_yaml(text, source, TreeFileError)
    tree_file = resolve_extends(parse_tree_file(data, source), source)
    check_tree_file(tree_file, source)
    return tree_file


def resolve_extends(tree_file: TreeFile, source: str, _seen: tuple[str, ...] = ()) -> TreeFile:
    """The file with its ``extends`` applied (the base is loaded and merged; chains allowed).

    ``extends`` names a shipped tree (``sapnav``) or a path relative to ``source``'s folder.
    The extending file replaces the base's services, description and granularities when it
    sets them, the subtrees it names, and the root when it has one.
    """
    if tree_file.extends is None:
        return tree_file
    ref = tree_file.extends
    local = Path(source).parent / ref if source and not source.startswith("<") else Path(ref)
    if ref.endswith((".yaml", ".yml")) and local.is_file():
        base_path = local
    elif (DATA_DIR / f"{ref}.yaml").is_file():
        base_path = DATA_DIR / f"{ref}.yaml"
    else:
        choices = ", ".join(p.stem for p in shipped_tree_files())
        raise TreeFileError(
            f"extends: {ref!r} is neither a tree file next to this one nor a shipped tree "
            f"({choices})",
            path=source,
            field="extends",
        )
    key = str(base_path.resolve())
    if key in _seen:
        raise TreeFileError(f"extends cycle through {base_path}", path=source, field="extends")
    base_data = parse_yaml(read_text(base_path, TreeFileError), str(base_path), TreeFileError)
    base = resolve_extends(
        parse_tree_file(base_data, str(base_path)), str(base_path), (*_seen, key)
    )
    given = tree_file.model_fields_set
    services = tree_file.services if "services" in given else base.services
    if "granularities" in given and "services" not in given:  # narrowed: drop other levels
        keep = {g: o for g, o in services.at.items() if g in tree_file.granularities}
        services = services.model_copy(update={"at": keep})
    merged = base.model_copy(
        update={
            "name": tree_file.name,
            "extends": None,
            "description": tree_file.description if "description" in given else base.description,
            "granularities": (
                tree_file.granularities if "granularities" in given else base.granularities
            ),
            "services": services,
            "subtrees": {**base.subtrees, **tree_file.subtrees},
            "slots": {**base.slots, **tree_file.slots},
            "root": tree_file.root if tree_file.root is not None else base.root,
        }
    )
    return merged


def shipped_tree_files() -> list[Path]:
    """The tree files shipped with sapnav-bt (``sapnav_bt/trees/data/*.yaml``)."""
    return sorted(DATA_DIR.glob("*.yaml"))


def shipped_tree_file(name: str) -> Path:
    """The shipped file of tree ``name``."""
    path = DATA_DIR / f"{name}.yaml"
    if not path.is_file():
        choices = ", ".join(p.stem for p in shipped_tree_files())
        raise TreeError(f"no shipped tree file {name!r}; choose from {choices}")
    return path


# -- checking -----------------------------------------------------------------------------
def _is_config_ref(value: Any) -> bool:
    return isinstance(value, dict) and set(value) == {"config"}


def _is_node_ref(value: Any) -> bool:
    return isinstance(value, dict) and set(value) == {"ref"}


def _config_value(dotted: Any, config: SapNavConfig) -> Any:
    if not isinstance(dotted, str) or not dotted:
        raise ValueError(f"{{config: ...}} needs a dotted path, got {dotted!r}")
    obj: Any = config
    for part in dotted.split("."):
        fields = getattr(type(obj), "model_fields", None)
        if fields is None or part not in fields:
            choices = ", ".join(fields) if fields else "none (not a section)"
            raise ValueError(f"config has no {dotted!r} ({part!r}: choose from {choices})")
        obj = getattr(obj, part)
    return obj


def _type_check(annotation: Any, value: Any, type_name: str) -> Any:
    try:
        return TypeAdapter(annotation).validate_python(value)
    except ValidationError as exc:
        msg = exc.errors()[0].get("msg", "") if exc.errors() else str(exc)
        raise ValueError(f"expected {type_name}, got {value!r} ({msg})") from None
    except Exception:  # an annotation pydantic cannot check: accept the value
        return value


MAX_TREE_DEPTH = 64
"""How deep a tree may nest once its subtrees and slots are expanded (py_trees' own trees and
Nav2's behaviour trees stay under about 15 levels; SAP-Nav's is 9). Deeper files are refused
before they are built, so no file can exhaust the interpreter's recursion limit."""

MAX_TREE_NODES = 5000
"""How many behaviours a tree may have once its subtrees are expanded (SAP-Nav has 40). A
subtree used twice by a subtree used twice … doubles per level; the checker counts the
expansion from memoised subtree sizes and refuses it before anything is built."""


@dataclass
class _Checker:
    tree_file: TreeFile
    source: str
    stack: list[str] = field(default_factory=list)
    subtree_span: dict[str, tuple[int, int]] = field(default_factory=dict)

    def fail(self, path: str, message: str) -> TreeFileError:
        return TreeFileError(f"{path}: {message}", path=self.source, field=path)

    def check(self) -> None:
        for g in self.tree_file.services.at:
            if g not in self.tree_file.granularities:
                raise self.fail(
                    f"services.at.{g.value}",
                    f"granularity {g.value!r} is not in the file's granularities "
                    f"({', '.join(x.value for x in self.tree_file.granularities)})",
                )
        for name in self.tree_file.subtrees:
            self.stack = []
            self.subtree(name, f"subtrees.{name}")
        self.stack = []
        self.node(self.tree_file.root_node, "root", 1)
        if self.tree_file.slots:
            have = tree_slots(self.tree_file)
            for name, node in self.tree_file.slots.items():
                if name not in have:
                    raise self.fail(
                        f"slots.{name}",
                        f"the tree has no slot {name!r}; its slots: "
                        f"{', '.join(sorted(have)) or 'none'}",
                    )
                self.node(node, f"slots.{name}", 1)

    def _bounded(self, path: str, level: int, depth: int, size: int) -> tuple[int, int]:
        if level - 1 + depth > MAX_TREE_DEPTH:
            raise self.fail(path, f"the tree nests more than {MAX_TREE_DEPTH} levels deep; refused")
        if size > MAX_TREE_NODES:
            raise self.fail(
                path,
                f"the tree expands to more than {MAX_TREE_NODES} behaviours once its subtrees "
                "are expanded; refused",
            )
        return depth, size

    def node(self, node: Node, path: str, level: int) -> tuple[int, int]:
        """Check ``node`` (at nesting ``level``); return (levels it spans, behaviours in it)."""
        if level > MAX_TREE_DEPTH:
            raise self.fail(path, f"the tree nests more than {MAX_TREE_DEPTH} levels deep; refused")
        kind = node.kind
        here = f"{path}.{kind}"
        spans: list[tuple[int, int]] = []
        if node.sequence is not None or node.selector is not None:
            body = node.sequence if node.sequence is not None else node.selector
            assert isinstance(body, CompositeBody)
            for i, child in enumerate(body.children):
                spans.append(self.node(child, f"{here}.children[{i}]", level + 1))
        elif node.parallel is not None:
            for i, child in enumerate(node.parallel.children):
                spans.append(self.node(child, f"{here}.children[{i}]", level + 1))
        elif node.decorator is not None:
            self.decorator(node, here)
            spans.append(self.node(node.decorator.child, f"{here}.child", level + 1))
        elif node.leaf is not None:
            self.leaf(node, here)
        elif node.subtree is not None:
            depth, size = self.subtree(node.subtree, here)
            return self._bounded(here, level, depth, size)
        elif node.when is not None:
            for g in node.when.granularity:
                if g not in self.tree_file.granularities:
                    raise self.fail(
                        f"{here}.granularity",
                        f"granularity {g.value!r} is not one of the file's granularities "
                        f"({', '.join(x.value for x in self.tree_file.granularities)})",
                    )
            return self.node(node.when.node, f"{here}.node", level)
        depth = 1 + max((d for d, _ in spans), default=0)
        size = 1 + sum(n for _, n in spans)
        return self._bounded(here, level, depth, size)

    def subtree(self, name: str, path: str) -> tuple[int, int]:
        """Check the subtree ``name`` once (following its own references, so a cycle through
        any number of subtrees is found); return (levels it spans, behaviours in it)."""
        if name not in self.tree_file.subtrees:
            choices = ", ".join(self.tree_file.subtrees) or "none defined (add subtrees:)"
            raise self.fail(path, f"unknown subtree {name!r}; choose from {choices}")
        if name in self.stack:
            cycle = " → ".join([*self.stack[self.stack.index(name) :], name])
            raise self.fail(path, f"subtree cycle: {cycle}")
        if name in self.subtree_span:
            return self.subtree_span[name]
        body = self.tree_file.subtrees[name]
        span = (0, 0)
        if body is not None:
            self.stack.append(name)
            span = self.node(body, f"subtrees.{name}", 1)
            self.stack.pop()
        self.subtree_span[name] = span
        return span

    def decorator(self, node: Node, path: str) -> None:
        body = node.decorator
        assert body is not None
        spec = DECORATORS.get(body.type)
        if spec is None:
            raise self.fail(
                f"{path}.type",
                f"unknown decorator {body.type!r}; choose from {', '.join(DECORATORS)}",
            )
        for pname, value in body.params.items():
            if pname not in spec.params:
                valid = ", ".join(spec.params) or "none (this decorator takes no parameters)"
                raise self.fail(
                    f"{path}.params.{pname}",
                    f"unknown parameter {pname!r} of {body.type}; valid: {valid}",
                )
            ptype, _ = spec.params[pname]
            if _is_config_ref(value):
                try:
                    value = _config_value(value["config"], SapNavConfig())
                except ValueError as exc:
                    raise self.fail(f"{path}.params.{pname}", str(exc)) from None
            choices = spec.choices.get(pname)
            if choices is not None:
                # a list or mapping (unhashable) is never one of the choices
                if not isinstance(value, str) or value not in choices:
                    raise self.fail(
                        f"{path}.params.{pname}",
                        f"{value!r}: choose from {', '.join(choices)}",
                    )
                continue
            try:
                _type_check(ptype, value, ptype.__name__)
            except ValueError as exc:
                raise self.fail(f"{path}.params.{pname}", str(exc)) from None
        for pname, (_, default) in spec.params.items():
            if default is REQUIRED and pname not in body.params:
                raise self.fail(
                    f"{path}.params", f"{body.type} needs parameter {pname!r} (missing)"
                )

    def leaf(self, node: Node, path: str) -> None:
        body = node.leaf
        assert body is not None
        if body.type not in LEAVES:
            raise self.fail(
                f"{path}.type",
                f"unknown leaf type {body.type!r}; registered: {', '.join(LEAVES.names())}",
            )
        spec = LEAVES.get(body.type)
        for pname, value in body.params.items():
            where = f"{path}.params.{pname}"
            if pname not in spec.params:
                valid = ", ".join(spec.params) or "none (this leaf takes no parameters)"
                raise self.fail(
                    where, f"unknown parameter {pname!r} of {spec.name}; valid: {valid}"
                )
            p = spec.params[pname]
            try:
                if p.node_type is not None:
                    if not _is_node_ref(value) or not isinstance(value["ref"], str):
                        raise ValueError(
                            f"{spec.name}.{pname} takes a node: write {{ref: NodeName}} "
                            f"(a {p.node_type.__name__} of this tree), got {value!r}"
                        )
                elif _is_config_ref(value):
                    resolved = _config_value(value["config"], SapNavConfig())
                    _type_check(p.annotation, resolved, p.type_name)
                else:
                    _type_check(p.annotation, value, p.type_name)
            except ValueError as exc:
                raise self.fail(where, str(exc)) from None
        for pname, p in spec.params.items():
            if p.required and pname not in body.params:
                raise self.fail(
                    f"{path}.params", f"{spec.name} needs parameter {pname!r} ({p.type_name})"
                )


def check_tree_file(tree_file: TreeFile, source: str = "<tree file>") -> None:
    """Check leaf/decorator types, parameters, subtree names and granularities, then build
    the tree at each of its granularities and validate its ports and keys against its
    services (:func:`sapnav_bt.trees.validate.validate_tree`)."""
    _Checker(tree_file, source).check()
    from .validate import validate_tree

    services = file_services(tree_file)
    for g in tree_file.granularities:
        root = build_from_file(tree_file, g, source=source)
        try:
            validate_tree(root, services(g), source=source)
        except TreeError as exc:  # a file whose leaves need services it does not ask for
            raise TreeFilePortError(str(exc), path=source, field="services") from None


# -- building -----------------------------------------------------------------------------
@dataclass
class _Builder:
    tree_file: TreeFile
    granularity: Granularity
    config: SapNavConfig
    source: str
    slots: Mapping[str, Sequence[Behaviour]] = field(default_factory=dict)
    named: dict[str, list[Behaviour]] = field(default_factory=dict)
    used_slots: set[str] = field(default_factory=set)

    def fail(self, path: str, message: str) -> TreeFileError:
        return TreeFileError(f"{path}: {message}", path=self.source, field=path)

    def name(self, text: str) -> str:
        return text.replace(GRANULARITY_PLACEHOLDER, self.granularity.value).replace(
            TREE_PLACEHOLDER, self.tree_file.name
        )

    def build(self, node: Node, path: str) -> Behaviour:
        built = list(self.nodes(node, path))
        if len(built) != 1:
            raise self.fail(
                path,
                f"this node must exist at {self.granularity.value!r} but its `when` excludes "
                "it there (a `when` may only sit among a composite's children)",
            )
        return built[0]

    def children(self, nodes: list[Node], path: str) -> list[Behaviour]:
        out: list[Behaviour] = []
        for i, child in enumerate(nodes):
            out.extend(self.nodes(child, f"{path}[{i}]"))
        return out

    def nodes(self, node: Node, path: str) -> Iterator[Behaviour]:
        """The behaviours ``node`` stands for at this granularity (none for an unmet when)."""
        here = f"{path}.{node.kind}"
        result: Behaviour
        if node.when is not None:
            if self.granularity in node.when.granularity:
                yield from self.nodes(node.when.node, f"{here}.node")
            return
        if node.subtree is not None:
            sub = self.tree_file.subtrees[node.subtree]
            if sub is not None:
                yield from self.nodes(sub, f"subtrees.{node.subtree}")
            return
        if node.slot is not None:
            self.used_slots.add(node.slot)
            if node.slot in self.slots:
                for filled in self.slots[node.slot]:
                    self.named.setdefault(filled.name, []).append(filled)
                    yield filled
            elif node.slot in self.tree_file.slots:
                yield from self.nodes(self.tree_file.slots[node.slot], f"slots.{node.slot}")
            return
        if node.sequence is not None:
            body = node.sequence
            result = py_trees.composites.Sequence(
                name=self.name(body.name),
                memory=body.memory,
                children=self.children(body.children, f"{here}.children"),
            )
        elif node.selector is not None:
            body = node.selector
            result = py_trees.composites.Selector(
                name=self.name(body.name),
                memory=body.memory,
                children=self.children(body.children, f"{here}.children"),
            )
        elif node.parallel is not None:
            par = node.parallel
            policy_cls = PARALLEL_POLICIES[par.policy]
            policy = (
                py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=par.synchronise)
                if par.policy == "success_on_all"
                else policy_cls()
            )
            result = py_trees.composites.Parallel(
                name=self.name(par.name),
                policy=policy,
                children=self.children(par.children, f"{here}.children"),
            )
        elif node.decorator is not None:
            dec = node.decorator
            spec = DECORATORS[dec.type]
            kwargs = {
                k: spec.convert(
                    k, _config_value(v["config"], self.config) if _is_config_ref(v) else v
                )
                for k, v in dec.params.items()
            }
            for pname, (_, default) in spec.params.items():
                if pname not in kwargs and default is not REQUIRED:
                    kwargs[pname] = spec.convert(pname, default)
            child = self.build(dec.child, f"{here}.child")
            if dec.name is not None or not spec.names_itself:
                kwargs["name"] = self.name(dec.name or dec.type)
            result = spec.cls(child=child, **kwargs)
        else:
            assert node.leaf is not None
            result = self.leaf(node, here)
        self.named.setdefault(result.name, []).append(result)
        yield result

    def leaf(self, node: Node, path: str) -> Behaviour:
        body = node.leaf
        assert body is not None
        spec: LeafSpec = LEAVES.get(body.type)
        kwargs: dict[str, Any] = {}
        for pname, value in body.params.items():
            p = spec.params[pname]
            where = f"{path}.params.{pname}"
            if p.node_type is not None:
                target = str(value["ref"])
                found = self.named.get(target, [])
                if not found:
                    known = ", ".join(sorted(self.named)) or "none yet"
                    raise self.fail(
                        where,
                        f"no node named {target!r} built before this one at "
                        f"{self.granularity.value!r} (a ref must point to an earlier node); "
                        f"built so far: {known}",
                    )
                if len(found) > 1:
                    raise self.fail(where, f"{len(found)} nodes are named {target!r}")
                if not isinstance(found[0], p.node_type):
                    raise self.fail(
                        where,
                        f"{target!r} is a {type(found[0]).__name__}, not a {p.node_type.__name__}",
                    )
                kwargs[pname] = found[0]
            elif _is_config_ref(value):
                try:
                    kwargs[pname] = _type_check(
                        p.annotation, _config_value(value["config"], self.config), p.type_name
                    )
                except ValueError as exc:
                    raise self.fail(where, str(exc)) from None
            else:
                kwargs[pname] = _type_check(p.annotation, value, p.type_name)
        if body.name is not None:
            kwargs["name"] = self.name(body.name)
        try:
            return spec.cls(**kwargs)
        except (TypeError, ValueError) as exc:
            raise self.fail(path, f"{spec.name}({kwargs}) failed: {exc}") from exc


def build_from_file(
    tree_file: TreeFile,
    granularity: Granularity | str,
    config: SapNavConfig | None = None,
    *,
    source: str | None = None,
    slots: Slots | None = None,
) -> Behaviour:
    """A fresh tree from ``tree_file`` for ``granularity``.

    ``slots`` fills the file's named insertion points (``{slot: before_explore}``) with
    nodes: a node, a list of nodes, or a factory ``() -> node(s)`` (a fresh node for every
    build, as an agent needs once per episode). A slot left unfilled takes the file's own
    ``slots:`` filling, else stands for no node; naming a slot the tree does not have is an
    error.
    """
    try:
        g = Granularity(granularity)
    except ValueError:
        raise TreeError(
            f"unknown granularity {granularity!r}; choose from "
            f"{', '.join(x.value for x in Granularity)}"
        ) from None
    src = source or f"tree file {tree_file.name!r}"
    if g not in tree_file.granularities:
        raise TreeFileError(
            f"tree {tree_file.name!r} does not support granularity {g.value!r}; it supports "
            f"{', '.join(x.value for x in tree_file.granularities)}",
            path=src,
            field="granularities",
        )
    filled: dict[str, list[Behaviour]] = {}
    for k, v in (slots or {}).items():
        made = v() if callable(v) and not isinstance(v, Behaviour) else v
        filled[k] = [made] if isinstance(made, Behaviour) else list(made)
    builder = _Builder(tree_file, g, config or SapNavConfig(), src, filled)
    root = builder.build(tree_file.root_node, "root")
    unknown = sorted(set(filled) - builder.used_slots)
    if unknown:
        raise TreeError(
            f"tree {tree_file.name!r} has no slot {', '.join(map(repr, unknown))} at "
            f"{g.value!r}; its slots: {', '.join(sorted(tree_slots(tree_file))) or 'none'}"
        )
    return root


def tree_slots(tree_file: TreeFile) -> set[str]:
    """The names of every slot in a tree file."""
    found: set[str] = set()

    def walk(node: Node | None) -> None:
        if node is None:
            return
        if node.slot is not None:
            found.add(node.slot)
        for body in (node.sequence, node.selector, node.parallel):
            if body is not None:
                for child in body.children:
                    walk(child)
        if node.decorator is not None:
            walk(node.decorator.child)
        if node.when is not None:
            walk(node.when.node)

    for sub in tree_file.subtrees.values():
        walk(sub)
    walk(tree_file.root)
    return found


def _qssr(spec: QSSRSpec | None) -> QSSRVariant | None:
    return None if spec is None else QSSRVariant(spec.segmentation, spec.snapshots, spec.field)


def _avv(spec: AVVSpec | None) -> AVVVariant | None:
    return None if spec is None else AVVVariant(spec.se, spec.vs, spec.tv)


def file_services(tree_file: TreeFile) -> Callable[[Granularity], ServiceSpec]:
    """``services(granularity)`` of a tree file, as :func:`register_tree` expects."""

    def services(g: Granularity) -> ServiceSpec:
        s = tree_file.services
        qssr, avv = s.qssr, s.avv
        override = s.at.get(Granularity(g))
        if override is not None:
            if "qssr" in override.model_fields_set:
                qssr = override.qssr
            if "avv" in override.model_fields_set:
                avv = override.avv
        return ServiceSpec(qssr=_qssr(qssr), avv=_avv(avv))

    return services


def register_tree_file(
    path: str | Path | TreeFile,
    name: str | None = None,
    *,
    replace: bool = False,
    registry: TreeRegistry | None = None,
) -> str:
    """Register a tree file under its ``name`` (or ``name``) with its services.

    Then ``NavAgent(name, ...)``, ``build_tree(name, ...)``, ``sapnav run --tree`` and the
    bench can use it. Registering over an existing tree (e.g. a shipped one) needs
    ``replace=True``. Returns the registered name.
    """
    if isinstance(path, TreeFile):
        source = f"tree file {path.name!r}"
        tree_file = resolve_extends(path, source)
        check_tree_file(tree_file, source)
    else:
        tree_file, source = load_tree_file(path), str(path)
    key = name or tree_file.name

    def builder(
        g: Granularity, c: SapNavConfig, slots: Mapping[str, Any] | None = None
    ) -> Behaviour:
        return build_from_file(tree_file, g, c, source=source, slots=slots)

    register_tree(
        key,
        builder,
        tree_file.description,
        services=file_services(tree_file),
        replace=replace,
        registry=registry,
    )
    log.debug("registered tree %r from %s", key, source)
    return key


def register_shipped_trees(registry: TreeRegistry | None = None) -> list[str]:
    """Register every shipped tree file (``vlfm``, ``sapnav`` and its ablations)."""
    return [register_tree_file(p, replace=True, registry=registry) for p in shipped_tree_files()]


def node_path_names(root: Behaviour) -> list[str]:
    """Every node's name in depth-first order (a quick structural fingerprint)."""
    return [n.name for n in root.iterate()]


__all__ = [
    "DATA_DIR",
    "build_from_file",
    "check_tree_file",
    "file_services",
    "format_loc",
    "load_tree_file",
    "loads_tree_file",
    "register_tree_file",
    "shipped_tree_file",
    "shipped_tree_files",
]
