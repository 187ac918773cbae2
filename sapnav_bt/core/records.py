"""Reading files of validated records: JSON Lines (one record a line) or JSON lists.

Episode files and mission files share this reader, so both give the same errors: the path,
and ``line N`` (JSONL) or ``<key>.N`` (JSON) for the record that is wrong.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError

from .errors import FileFormatError, first_error_field, format_pydantic_error
from .loading import parse_json, read_text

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
