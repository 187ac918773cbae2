"""Reading files of validated records: JSON Lines (one record a line) or JSON lists.

Episode files and mission files share this reader, so both give the same errors: the path,
and ``line N`` (JSONL) or ``<key>.N`` (JSON) for the record that is wrong.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from .errors import FileFormatError, first_error_field, format_pydantic_error
from .loading import parse_json, read_text, resolve_within_root

M = TypeVar("M", bound=BaseModel)


def read_records(
    path: str | Path,
    list_key: str,
    error: type[FileFormatError],
    check_header: Callable[[dict[str, Any]], None] | None = None,
) -> list[tuple[str, Any]]:
    """``(where, record)`` pairs of a ``.jsonl`` file or a ``.json`` list / ``{list_key: [...]}``.

    ``check_header`` may inspect a JSON file's top-level mapping (format, version) and raise.
    """
    p = Path(path)
    text = read_text(p, error)
    suffix = p.suffix.lower()
    if suffix == ".jsonl":
        records: list[tuple[str, Any]] = []
        for i, line in enumerate(text.splitlines(), start=1):
            if not line.strip():
                continue
            records.append((f"line {i}", parse_json(line, f"{p}, line {i}", error)))
        return records
    if suffix == ".json":
        data = parse_json(text, str(p), error)
        if isinstance(data, dict):
            if check_header is not None:
                check_header(data)
            items = data.get(list_key)
        else:
            items = data
        if not isinstance(items, list):
            raise error(
                f"expected a list of {list_key} or {{'{list_key}': [...]}}",
                path=str(p),
                field=list_key,
            )
        return [(f"{list_key}.{i}", item) for i, item in enumerate(items)]
    raise error("unknown extension; use .json or .jsonl", path=str(p))


def validate_records(
    records: Iterable[tuple[str, Any]],
    model: type[M],
    id_of: Callable[[M], str],
    error: type[FileFormatError],
    path: str | Path,
    id_field: str,
) -> list[M]:
    """Validate each record into ``model``; duplicate ids are errors naming the record."""
    out: list[M] = []
    ids: set[str] = set()
    for where, rec in records:
        try:
            item = model.model_validate(rec)
        except ValidationError as exc:
            loc = first_error_field(exc)
            raise error(
                f"{where}: {format_pydantic_error(exc)}",
                path=str(path),
                field=f"{where}.{loc}" if loc else where,
            ) from exc
        key = id_of(item)
        if key in ids:
            raise error(
                f"{where}: duplicate {id_field} {key!r}",
                path=str(path),
                field=f"{where}.{id_field}",
            )
        ids.add(key)
        out.append(item)
    return out


def confine_house_paths(
    records: Sequence[tuple[str, Any]],
    items: Sequence[M],
    error: type[FileFormatError],
    path: str | Path,
) -> list[M]:
    """Check every ``house.path`` of validated ``items`` (episodes, missions) against the
    dataset root — the folder of the file ``path`` — and attach that root to each reference.

    An absolute path, a ``..`` component or a link that leads outside the root is refused with
    an ``error`` naming the record; a relative path inside it is kept as written (files stay
    portable) and read relative to the root when the house is loaded.
    """
    root = Path(path).resolve().parent
    out: list[M] = []
    for (where, _), item in zip(records, items, strict=True):
        ref = getattr(item, "house", None)
        name = getattr(ref, "path", None)
        if ref is None or name is None:
            out.append(item)
            continue
        resolve_within_root(root, name, path=path, field=f"{where}.house.path", error=error)
        out.append(item.model_copy(update={"house": ref.with_root(root)}))
    return out


def relative_house_paths(
    items: Sequence[M], out_path: str | Path, error: type[FileFormatError]
) -> list[M]:
    """``items`` with every house file named relative to the folder of ``out_path``, the file
    they are about to be written to (what :func:`confine_house_paths` reads back).

    A reference with a root (read from a file) is the file ``root/path``; one without is a
    path as given on the command line, relative to the working directory. A ``path`` that names
    no existing file and has no root (a Habitat scene id) is written unchanged. A house file
    outside the output's folder is refused: the file could not be read back.
    """
    folder = Path(out_path).resolve().parent
    out: list[M] = []
    for item in items:
        ref = getattr(item, "house", None)
        name = getattr(ref, "path", None)
        if ref is None or name is None:
            out.append(item)
            continue
        root = getattr(ref, "root", None)
        target = (Path(root) / name).resolve() if root is not None else Path(name).resolve()
        if root is None and not target.is_file():
            out.append(item)
            continue
        if not target.is_relative_to(folder):
            raise error(
                f"house file {target} is outside {folder}: episode and mission files name "
                "their houses relative to their own folder, so write this file into a folder "
                "that holds the house files (or one above it)",
                path=str(out_path),
                field="house.path",
            )
        rel = target.relative_to(folder).as_posix()
        out.append(item.model_copy(update={"house": type(ref)(path=rel).with_root(folder)}))
    return out
