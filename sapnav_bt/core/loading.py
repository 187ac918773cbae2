"""One bounded reader for every YAML / JSON file sapnav-bt reads.

House, episode, mission, tree and config files (and dataset files) all come from users, so
each read is bounded before anything walks the data:

* **size**: at most :data:`MAX_BYTES` (64 MiB) per file;
* **encoding**: UTF-8 (a UTF-8 byte-order mark is accepted); anything else — UTF-16, Latin-1,
  binary — is a one-line error naming the file and the byte offset;
* **YAML aliases**: the document is composed first (``yaml.SafeLoader``: no arbitrary
  objects), and the size it would have with every alias expanded is counted on the node graph
  (memoised, so linear in the file) before anything is constructed: a 361-byte "billion
  laughs" file that expands to 10⁹ nodes is refused at once, however the caller walks it;
* **nesting depth**: at most :data:`MAX_DEPTH` levels, for YAML and JSON alike (JSON nested
  200 000 deep would otherwise end in ``RecursionError``).

Every failure raises the caller's :class:`~sapnav_bt.core.errors.FileFormatError` subclass
(or :class:`~sapnav_bt.core.errors.ConfigError`) with the path, so one bad file is one clear
line, never a traceback.
"""

from __future__ import annotations

import json
import re
from pathlib import Path, PurePosixPath, PureWindowsPath
from typing import Any

import numpy as np
import yaml

from .errors import ConfigError, FileFormatError

MAX_BYTES = 64 * 1024 * 1024
"""Largest file read (bytes)."""
MAX_NODES = 2_000_000
"""Largest document, counted with every YAML alias expanded (scalars, sequences, mappings)."""
MAX_DEPTH = 100
"""Deepest nesting of sequences / mappings."""

ErrorType = type[FileFormatError] | type[ConfigError]


def _fail(error: ErrorType, message: str, source: str) -> Exception:
    if issubclass(error, FileFormatError):
        return error(message, path=source)
    return error(f"{source}: {message}")


def read_text(path: str | Path, error: ErrorType = FileFormatError) -> str:
    """The UTF-8 text of a file, bounded in size; ``error`` names the file when it is not."""
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_BYTES:
            raise _fail(
                error, f"file is {size} bytes, more than the {MAX_BYTES}-byte limit", str(p)
            )
        raw = p.read_bytes()
    except OSError as exc:
        raise _fail(error, f"cannot read: {exc.strerror or exc}", str(p)) from None
    return decode_text(raw, str(p), error)


def decode_text(raw: bytes, source: str, error: ErrorType = FileFormatError) -> str:
    """``raw`` as UTF-8 (BOM allowed), or ``error`` saying where it is not."""
    try:
        return raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        hint = " (it looks like UTF-16)" if raw[:2] in (b"\xff\xfe", b"\xfe\xff") else ""
        raise _fail(
            error,
            f"not UTF-8 text: invalid byte at offset {exc.start}{hint}; save it as UTF-8",
            source,
        ) from None


def _expanded_size(root: yaml.Node, source: str, error: ErrorType) -> None:
    """Refuse a node graph whose alias-expanded size or depth is over the limits."""
    sizes: dict[int, int] = {}
    depths: dict[int, int] = {}
    # iterative post-order over the DAG (aliases share nodes), memoised by node identity
    stack: list[tuple[yaml.Node, bool]] = [(root, False)]
    on_path: set[int] = set()
    while stack:
        node, done = stack.pop()
        key = id(node)
        if key in sizes:
            continue
        children: list[yaml.Node] = []
        if isinstance(node, yaml.SequenceNode):
            children = list(node.value)
        elif isinstance(node, yaml.MappingNode):
            children = [n for pair in node.value for n in pair]
        if not done:
            if key in on_path:  # a recursive alias (the node contains itself)
                raise _fail(error, "recursive YAML alias (a node contains itself)", source)
            on_path.add(key)
            stack.append((node, True))
            stack.extend((c, False) for c in children if id(c) not in sizes)
            continue
        on_path.discard(key)
        total = 1 + sum(sizes[id(c)] for c in children)
        depth = 1 + max((depths[id(c)] for c in children), default=0)
        if total > MAX_NODES:
            raise _fail(
                error,
                f"the YAML expands to more than {MAX_NODES} nodes once its aliases (*name) are "
                "expanded; refused (an alias bomb?)",
                source,
            )
        if depth > MAX_DEPTH:
            raise _fail(error, f"nested more than {MAX_DEPTH} levels deep; refused", source)
        sizes[key] = total
        depths[key] = depth


#: libyaml's safe loader where PyYAML was built with it (the wheels are), else the pure-Python
#: one: the same safe subset of YAML, parsed about ten times faster (shipped tree files are
#: read at every start).
_SafeLoader: type[yaml.SafeLoader] = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _event_depth(text: str, source: str, error: ErrorType) -> None:
    """Refuse YAML nested more than :data:`MAX_DEPTH` levels, from the parser's event stream.

    PyYAML's parser is a state machine, but its composer builds nodes recursively, so a file
    nested a few thousand levels deep would raise ``RecursionError`` before
    :func:`_expanded_size` could see it. Counting collection start/end events first bounds the
    depth in time linear in the file, without recursion.
    """
    depth = 0
    scanner = _SafeLoader(text)
    try:
        while scanner.check_event():
            event = scanner.get_event()  # type: ignore[no-untyped-call]
            if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
                depth += 1
                if depth > MAX_DEPTH:
                    mark = event.start_mark
                    where = f" (line {mark.line + 1})" if mark is not None else ""
                    raise _fail(
                        error, f"nested more than {MAX_DEPTH} levels deep{where}; refused", source
                    )
            elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
                depth -= 1
    finally:
        scanner.dispose()


def parse_yaml(text: str, source: str, error: ErrorType = FileFormatError) -> Any:
    """YAML text → data (``SafeLoader``), bounded in expanded size and depth."""
    loader: yaml.SafeLoader | None = None
    try:
        _event_depth(text, source, error)  # the composer recurses: bound depth before it runs
        loader = _SafeLoader(text)  # the reader rejects control characters here
        node = loader.get_single_node()
        if node is None:
            return None
        _expanded_size(node, source, error)
        return loader.construct_document(node)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f"line {mark.line + 1}, column {mark.column + 1}: " if mark is not None else ""
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise _fail(error, f"YAML syntax error: {where}{problem}", source) from None
    finally:
        if loader is not None:
            loader.dispose()


_JSON_STRINGS = re.compile(r'"(?:[^"\\]|\\.)*"', re.S)


def json_depth(text: str) -> int:
    """The deepest bracket nesting of JSON text (strings ignored), without recursion."""
    bare = _JSON_STRINGS.sub('""', text).encode("utf-8", "replace")
    arr = np.frombuffer(bare, dtype=np.uint8)
    steps = np.zeros(arr.size, dtype=np.int32)
    steps[(arr == ord("[")) | (arr == ord("{"))] = 1
    steps[(arr == ord("]")) | (arr == ord("}"))] = -1
    return int(np.cumsum(steps).max(initial=0))


def parse_json(text: str, source: str, error: ErrorType = FileFormatError) -> Any:
    """JSON text → data, bounded in depth (no ``RecursionError``)."""
    depth = json_depth(text)
    if depth > MAX_DEPTH:
        raise _fail(error, f"nested {depth} levels deep, more than {MAX_DEPTH}; refused", source)
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise _fail(error, f"not valid JSON: {exc}", source) from None
    except RecursionError:  # pragma: no cover - the depth check comes first
        raise _fail(error, "nested too deeply; refused", source) from None


def load_structured(path: str | Path, error: ErrorType = FileFormatError) -> Any:
    """A ``.yaml`` / ``.yml`` / ``.json`` file → data, with every bound of this module."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in (".yaml", ".yml", ".json"):
        raise _fail(error, "unknown extension; use .yaml, .yml or .json", str(p))
    text = read_text(p, error)
    return parse_json(text, str(p), error) if suffix == ".json" else parse_yaml(text, str(p), error)


def check_relative_path(
    name: str, *, path: str | Path, field: str, error: type[FileFormatError] = FileFormatError
) -> PurePosixPath:
    """A path named inside a data file, checked to be relative without ``..``.

    Returns it as a POSIX path; raises ``error`` (naming ``path`` and ``field``) for an empty,
    absolute (POSIX or Windows) or parent-escaping path.
    """
    if not name or not name.strip():
        raise error("empty path", path=str(path), field=field)
    posix = PurePosixPath(name.replace("\\", "/"))
    if posix.is_absolute() or PureWindowsPath(name).is_absolute() or PureWindowsPath(name).drive:
        raise error(
            f"absolute path {name!r} not allowed: paths must be relative to the folder of "
            f"{Path(path).name} (the dataset root)",
            path=str(path),
            field=field,
        )
    if ".." in posix.parts:
        raise error(
            f"path {name!r} escapes the dataset root ('..' not allowed)",
            path=str(path),
            field=field,
        )
    return posix


def resolve_within_root(
    root: str | Path,
    name: str,
    *,
    path: str | Path,
    field: str,
    error: type[FileFormatError] = FileFormatError,
) -> Path:
    """Resolve ``name`` (from a data file) under ``root``; refuse anything outside it.

    Rejects absolute paths and ``..`` components, and (after resolving symbolic links) any
    result that is not inside ``root``.
    """
    rel = check_relative_path(name, path=path, field=field, error=error)
    base = Path(root).resolve()
    target = (base / Path(*rel.parts)).resolve()
    if not target.is_relative_to(base):
        raise error(
            f"path {name!r} resolves outside the dataset root {base}", path=str(path), field=field
        )
    return target
