"""Shared pieces of the external dataset loaders: Habitat's frame, checked file reading.

**Frames.** Habitat's world is y-up: x right, y up, −z forward; an agent at the identity
rotation faces −z.  This project's world is z-up with yaw counter-clockwise from +x.  The
conversion happens here, at the dataset / adapter boundary, and nowhere else:

* position: ``(x, y) = (habitat_x, −habitat_z)`` (the height ``habitat_y`` is dropped);
* rotation: a quaternion ``[x, y, z, w]`` rotating by ``θ`` about Habitat's +y turns the
  agent ``θ`` to the left (counter-clockwise seen from above), so it faces
  ``(−sin θ, −cos θ)`` in Habitat's x/z, i.e. ``(−sin θ, cos θ)`` here: ``yaw = θ + π/2``.
  The identity faces our +y (``yaw = π/2``); ``[0, sin 45°, 0, cos 45°]`` faces −x (``π``).

**Checked reading.** :class:`FieldReader` pulls typed values out of parsed JSON and raises
:class:`~sapnav_bt.core.errors.EpisodeFileError` naming the file and the dotted field path
(``episodes_by_room_level.3.start_rotation: expected 4 numbers``) instead of a bare
``KeyError``; :func:`read_json_gz` reads gzip-compressed JSON; :func:`resolve_within` keeps
paths named inside dataset files inside the dataset root.
"""

from __future__ import annotations

import gzip
import logging
import math
import zlib
from collections.abc import Mapping
from collections.abc import Sequence as SequenceABC
from pathlib import Path, PurePosixPath
from typing import Any

from ...core.errors import EpisodeFileError
from ...core.loading import (
    MAX_BYTES,
    check_relative_path,
    decode_text,
    parse_json,
    resolve_within_root,
)
from ...core.types import wrap_angle

log = logging.getLogger(__name__)

SUCCESS_DISTANCE = 0.25
"""Success radius around the view points (m), in both LangMap's and HM3D-OVON's code."""

MAX_STEPS = 500
"""Action budget per (sub)task in both benchmarks."""

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]

# -- frames ------------------------------------------------------------------------------


def habitat_to_world(position: SequenceABC[float]) -> tuple[float, float]:
    """A Habitat y-up position ``[x, y, z]`` as this project's floor-plane ``(x, y)``."""
    if len(position) != 3:
        raise ValueError(f"expected a 3-vector [x, y, z], got {len(position)} values")
    return (float(position[0]) + 0.0, 0.0 - float(position[2]))


def world_to_habitat(xy: SequenceABC[float], height: float = 0.0) -> Vec3:
    """The inverse of :func:`habitat_to_world`: ``(x, y)`` and a height as ``[x, y, z]``."""
    if len(xy) != 2:
        raise ValueError(f"expected (x, y), got {len(xy)} values")
    return (float(xy[0]) + 0.0, float(height) + 0.0, 0.0 - float(xy[1]))


def _rotate(q: Quat, v: Vec3) -> Vec3:
    """Rotate ``v`` by the unit quaternion ``q = (x, y, z, w)``."""
    qx, qy, qz, qw = q
    vx, vy, vz = v
    # t = 2 (u × v); v' = v + w t + u × t
    tx = 2.0 * (qy * vz - qz * vy)
    ty = 2.0 * (qz * vx - qx * vz)
    tz = 2.0 * (qx * vy - qy * vx)
    return (
        vx + qw * tx + (qy * tz - qz * ty),
        vy + qw * ty + (qz * tx - qx * tz),
        vz + qw * tz + (qx * ty - qy * tx),
    )


def habitat_quat_to_yaw(q: SequenceABC[float]) -> float:
    """Our yaw (CCW from +x, z-up) of an agent with Habitat rotation ``q = [x, y, z, w]``.

    The agent's forward axis (Habitat −z) is rotated by ``q`` and projected onto the floor, so
    small off-axis components (numerical noise) do no harm.  Raises ``ValueError`` for a
    quaternion that is not 4 finite numbers, is zero, or points the agent straight up/down.
    """
    if len(q) != 4:
        raise ValueError(f"expected 4 numbers [x, y, z, w], got {len(q)}")
    vals = tuple(float(c) for c in q)
    if not all(math.isfinite(c) for c in vals):
        raise ValueError(f"non-finite quaternion {list(vals)}")
    norm = math.sqrt(sum(c * c for c in vals))
    if norm < 1e-9:
        raise ValueError("zero quaternion")
    unit: Quat = (vals[0] / norm, vals[1] / norm, vals[2] / norm, vals[3] / norm)
    fx, _fy, fz = _rotate(unit, (0.0, 0.0, -1.0))
    if math.hypot(fx, fz) < 1e-6:
        raise ValueError(f"quaternion {list(vals)} points the agent vertically: no heading")
    return wrap_angle(math.atan2(-fz, fx))


def yaw_to_habitat_quat(yaw: float) -> Quat:
    """The inverse of :func:`habitat_quat_to_yaw`: a rotation about Habitat's +y, ``[x,y,z,w]``."""
    theta = wrap_angle(yaw - math.pi / 2.0)
    return (0.0, math.sin(theta / 2.0), 0.0, math.cos(theta / 2.0))


# -- files -------------------------------------------------------------------------------


def read_json_gz(path: str | Path) -> Any:
    """Parse a gzip-compressed JSON file; any failure is an ``EpisodeFileError`` naming it."""
    p = Path(path)
    try:
        with gzip.open(p, "rb") as fh:
            raw = fh.read(MAX_BYTES + 1)  # a gzip bomb stops here
        if len(raw) > MAX_BYTES:
            raise EpisodeFileError(
                f"decompresses to more than the {MAX_BYTES}-byte limit; refused", path=str(p)
            )
    except FileNotFoundError as exc:
        raise EpisodeFileError("file not found", path=str(p)) from exc
    except (OSError, EOFError, zlib.error) as exc:
        raise EpisodeFileError(f"not a readable gzip file ({exc})", path=str(p)) from exc
    return parse_json(decode_text(raw, str(p), EpisodeFileError), str(p), EpisodeFileError)


def check_relative(name: str, *, path: str | Path, field: str) -> PurePosixPath:
    """A path named inside a dataset file, checked to be relative without ``..``
    (:func:`sapnav_bt.core.loading.check_relative_path` raising ``EpisodeFileError``)."""
    return check_relative_path(name, path=path, field=field, error=EpisodeFileError)


def resolve_within(root: str | Path, name: str, *, path: str | Path, field: str) -> Path:
    """Resolve ``name`` (from a dataset file) under ``root``; refuse anything outside it
    (:func:`sapnav_bt.core.loading.resolve_within_root` raising ``EpisodeFileError``)."""
    return resolve_within_root(root, name, path=path, field=field, error=EpisodeFileError)


def _join(where: str, key: str | int) -> str:
    return f"{where}.{key}" if where else str(key)


class FieldReader:
    """Typed access to parsed JSON, raising ``EpisodeFileError(path=..., field=...)`` on bad data.

    Every method takes the dotted field path of the value it reads (``where``), so the error
    says exactly which field of which file is wrong.
    """

    def __init__(self, path: str | Path) -> None:
        self.path = str(path)

    def error(self, message: str, where: str) -> EpisodeFileError:
        """An ``EpisodeFileError`` for this file and ``where``."""
        return EpisodeFileError(message, path=self.path, field=where or None)

    def mapping(self, value: Any, where: str) -> Mapping[str, Any]:
        """``value`` as a JSON object."""
        if not isinstance(value, Mapping):
            raise self.error(f"expected an object, got {type(value).__name__}", where)
        return value

    def get(self, obj: Mapping[str, Any], key: str, where: str) -> Any:
        """``obj[key]``, required."""
        if key not in obj:
            raise self.error("missing required key", _join(where, key))
        return obj[key]

    def list(self, value: Any, where: str) -> list[Any]:
        """``value`` as a JSON array."""
        if not isinstance(value, list):
            raise self.error(f"expected a list, got {type(value).__name__}", where)
        return value

    def string(self, value: Any, where: str) -> str:
        """``value`` as a non-empty string."""
        if not isinstance(value, str) or not value.strip():
            raise self.error(f"expected a non-empty string, got {value!r}", where)
        return value

    def ident(self, value: Any, where: str) -> str:
        """An id (a non-empty string or an integer) as a string."""
        if isinstance(value, bool) or not isinstance(value, (str, int)):
            raise self.error(f"expected a string or integer id, got {value!r}", where)
        text = str(value)
        if not text.strip():
            raise self.error("empty id", where)
        return text

    def number(self, value: Any, where: str, *, minimum: float | None = None) -> float:
        """``value`` as a finite number (optionally ``>= minimum``)."""
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise self.error(f"expected a number, got {value!r}", where)
        v = float(value)
        if not math.isfinite(v):
            raise self.error(f"expected a finite number, got {value!r}", where)
        if minimum is not None and v < minimum:
            raise self.error(f"expected a number >= {minimum}, got {v}", where)
        return v

    def numbers(self, value: Any, where: str, n: int) -> tuple[float, ...]:
        """``value`` as a list of exactly ``n`` finite numbers."""
        if (
            not isinstance(value, list)
            or len(value) != n
            or any(isinstance(c, bool) or not isinstance(c, (int, float)) for c in value)
        ):
            raise self.error(f"expected {n} numbers, got {value!r}", where)
        vals = tuple(float(c) for c in value)
        if not all(math.isfinite(c) for c in vals):
            raise self.error(f"expected {n} finite numbers, got {value!r}", where)
        return vals

    def position(self, value: Any, where: str) -> tuple[float, float]:
        """A Habitat ``[x, y, z]`` position converted to our ``(x, y)``."""
        return habitat_to_world(self.numbers(value, where, 3))

    def yaw(self, value: Any, where: str) -> float:
        """A Habitat ``[x, y, z, w]`` rotation converted to our yaw."""
        q = self.numbers(value, where, 4)
        try:
            return habitat_quat_to_yaw(q)
        except ValueError as exc:
            raise self.error(str(exc), where) from exc


def nearest_distance(start: tuple[float, float], points: SequenceABC[tuple[float, float]]) -> float:
    """Euclidean floor-plane distance from ``start`` to the nearest of ``points``."""
    return min(math.hypot(px - start[0], py - start[1]) for px, py in points)


def dedupe(points: SequenceABC[tuple[float, float]]) -> tuple[tuple[float, float], ...]:
    """``points`` without exact duplicates, order kept."""
    seen: set[tuple[float, float]] = set()
    out: list[tuple[float, float]] = []
    for p in points:
        if p not in seen:
            seen.add(p)
            out.append(p)
    return tuple(out)
