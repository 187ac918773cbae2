"""Save what an agent learnt about a scene, and start a later mission with it (opt-in).

``save_world(agent, directory)`` writes:

* ``maps.npz`` — every :class:`~sapnav_bt.mapping.grid_maps.MapStack` layer (obstacles,
  explored area, navigability, heights, value map and confidence, QSSR's ``room_id`` labels
  and sub-room field ``Φ``), ``np.savez_compressed``;
* ``rooms.npz`` — per classified room, the cells it had at its last classification;
* ``manifest.json`` — format and versions, the ``GridSpec``, each layer's dtype, shape and
  fill value, and the room memory's ``C_k`` per room (types, confidences, area).

No pickle anywhere (``np.load(..., allow_pickle=False)``). Snapshot frames (``V_k``'s
images) and the object map's candidates are not saved: a later mission re-detects objects,
and a room whose snapshot frames are gone keeps its types ``C_k`` (the spatial query needs
only those) but cannot be re-asked region questions until it is snapshotted again.

``load_world(agent, directory)`` is called right after ``agent.reset(...)`` (``run_mission``
does it with ``world_dir=``): the grid grows to cover the saved one and the saved layers are
pasted in; ``C_k`` is restored into the agent's QSSR when it has one. A malformed manifest,
a missing or misshapen layer or a resolution mismatch raises ``SapNavError`` naming the file.
"""

from __future__ import annotations

import json
import logging
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt
from pydantic import ValidationError

from .._version import __version__
from ..core.errors import FileFormatError, SapNavError
from ..core.grid import GridSpec
from ..qssr.rooms import RoomRecord
from .agent import NavAgent

log = logging.getLogger(__name__)

WORLD_FORMAT = "sapnav-world"
WORLD_FORMAT_VERSION = 1
MANIFEST = "manifest.json"
MAPS = "maps.npz"
ROOMS = "rooms.npz"


class WorldFileError(FileFormatError):
    """A saved world (manifest, maps or rooms file) is malformed."""


def _json_scalar(v: Any) -> bool | int | float:
    if isinstance(v, bool | np.bool_):
        return bool(v)
    if isinstance(v, int | np.integer):
        return int(v)
    return float(v)


def save_world(agent: NavAgent, directory: str | Path, scene: str | None = None) -> Path:
    """Write the agent's maps and QSSR room types to ``directory``; returns the manifest path.

    ``scene`` (optional) labels the scene; :func:`load_world` can check it. Raises
    ``SapNavError`` when the agent has no world yet (before its first reset).
    """
    world = agent.world
    if world is None:
        raise SapNavError("save_world: the agent has no maps yet (call reset first)")
    d = Path(directory)
    d.mkdir(parents=True, exist_ok=True)
    maps = world.maps
    fills: dict[str, Any] = maps.fills
    layers = {name: np.ascontiguousarray(maps[name]) for name in maps.layer_names}
    np.savez_compressed(d / MAPS, **layers)  # type: ignore[arg-type]
    rooms: list[dict[str, Any]] = []
    cells: dict[str, npt.NDArray[np.int64]] = {}
    if agent.qssr is not None:
        for rec in agent.qssr.memory.records():
            if not rec.types:
                continue
            rooms.append(
                {
                    "room_id": rec.room_id,
                    "types": sorted(rec.types),
                    "type_confidence": rec.type_confidence(),
                    "area_at_classification": rec.area_at_classification,
                    "classified_version": rec.classified_version,
                    "snapshots": len(rec.snapshots),
                }
            )
            if rec.cells_at_classification is not None:
                cells[f"room_{rec.room_id}"] = np.asarray(rec.cells_at_classification, np.int64)
    np.savez_compressed(d / ROOMS, **cells)  # type: ignore[arg-type]
    manifest = {
        "format": WORLD_FORMAT,
        "version": WORLD_FORMAT_VERSION,
        "sapnav_bt_version": __version__,
        "scene": scene,
        "tree": agent.tree_name,
        "grid": maps.spec.model_dump(),
        "layers": {
            name: {
                "dtype": str(arr.dtype),
                "shape": list(arr.shape),
                "fill": _json_scalar(fills.get(name, 0)),
            }
            for name, arr in layers.items()
        },
        "rooms": rooms,
    }
    path = d / MANIFEST
    path.write_text(json.dumps(manifest, indent=1), encoding="utf-8")
    log.info("saved world: %d layers on %s, %d rooms -> %s", len(layers), maps.spec, len(rooms), d)
    return path


def _read_manifest(path: Path) -> dict[str, Any]:
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise WorldFileError(f"cannot read: {exc.strerror}", path=str(path)) from exc
    except json.JSONDecodeError as exc:
        raise WorldFileError(f"not valid JSON: {exc}", path=str(path)) from exc
    if not isinstance(data, dict):
        raise WorldFileError("expected a JSON object", path=str(path))
    if data.get("format") != WORLD_FORMAT:
        raise WorldFileError(
            f"expected {WORLD_FORMAT!r}, got {data.get('format')!r}", path=str(path), field="format"
        )
    if data.get("version") != WORLD_FORMAT_VERSION:
        raise WorldFileError(
            f"unsupported version {data.get('version')!r}", path=str(path), field="version"
        )
    for key, typ in (("grid", dict), ("layers", dict), ("rooms", list)):
        if not isinstance(data.get(key), typ):
            raise WorldFileError(f"missing or not a {typ.__name__}", path=str(path), field=key)
    return data


def read_world(
    directory: str | Path,
) -> tuple[dict[str, Any], GridSpec, dict[str, npt.NDArray[Any]], dict[int, npt.NDArray[np.int64]]]:
    """Read and validate a saved world: ``(manifest, grid, layers, room cells)``."""
    d = Path(directory)
    mpath = d / MANIFEST
    manifest = _read_manifest(mpath)
    try:
        spec = GridSpec.model_validate(manifest["grid"])
    except ValidationError as exc:
        raise WorldFileError(str(exc).splitlines()[0], path=str(mpath), field="grid") from exc
    layers: dict[str, npt.NDArray[Any]] = {}
    maps_path = d / MAPS
    try:
        with np.load(maps_path, allow_pickle=False) as npz:
            for name, meta in manifest["layers"].items():
                if name not in npz.files:
                    raise WorldFileError(
                        f"layer {name!r} of the manifest is missing", path=str(maps_path)
                    )
                arr = npz[name]
                shape = tuple(meta.get("shape", ())) if isinstance(meta, dict) else ()
                if arr.shape != shape or arr.shape[:2] != spec.shape:
                    raise WorldFileError(
                        f"layer {name!r} has shape {arr.shape}; the manifest says {shape} on a "
                        f"{spec.shape} grid",
                        path=str(maps_path),
                        field=name,
                    )
                if str(arr.dtype) != meta.get("dtype"):
                    raise WorldFileError(
                        f"layer {name!r} is {arr.dtype}, the manifest says {meta.get('dtype')}",
                        path=str(maps_path),
                        field=name,
                    )
                layers[name] = arr
    except (OSError, ValueError) as exc:
        if isinstance(exc, WorldFileError):
            raise
        raise WorldFileError(f"cannot read: {exc}", path=str(maps_path)) from exc
    cells: dict[int, npt.NDArray[np.int64]] = {}
    rooms_path = d / ROOMS
    if rooms_path.exists():
        try:
            with np.load(rooms_path, allow_pickle=False) as npz:
                for key in npz.files:
                    cells[int(key.removeprefix("room_"))] = np.asarray(npz[key], np.int64)
        except (OSError, ValueError) as exc:
            raise WorldFileError(f"cannot read: {exc}", path=str(rooms_path)) from exc
    for i, room in enumerate(manifest["rooms"]):
        if not (
            isinstance(room, dict)
            and isinstance(room.get("room_id"), int)
            and isinstance(room.get("types"), list)
        ):
            raise WorldFileError(
                "each room needs an int room_id and a list of types",
                path=str(mpath),
                field=f"rooms.{i}",
            )
    return manifest, spec, layers, cells


def load_world(agent: NavAgent, directory: str | Path, scene: str | None = None) -> None:
    """Paste a saved world into the agent's current maps (call right after ``reset``).

    The agent's grid grows to cover the saved grid (same lattice: resolutions must match)
    and each saved layer overwrites its window; layers the agent lacks are added. Room types
    ``C_k`` are restored into the agent's QSSR (and its segmenter keeps the saved room ids).
    ``scene``, when given, must equal the one the world was saved with.
    """
    world = agent.world
    if world is None:
        raise SapNavError("load_world: call agent.reset(...) before loading a world")
    d = Path(directory)
    manifest, spec, layers, cells = read_world(d)
    mpath = str(d / MANIFEST)
    if scene is not None and manifest.get("scene") not in (None, scene):
        raise WorldFileError(
            f"saved for scene {manifest.get('scene')!r}, not {scene!r}", path=mpath, field="scene"
        )
    maps = world.maps
    if abs(maps.spec.resolution - spec.resolution) > 1e-9:
        raise WorldFileError(
            f"resolution {spec.resolution} differs from the agent's {maps.spec.resolution}",
            path=mpath,
            field="grid.resolution",
        )
    x0, y0, x1, y1 = spec.extent
    eps = spec.resolution * 1e-3
    maps.ensure_covers(x0 + eps, y0 + eps, x1 - eps, y1 - eps)
    dr, dc = spec.offset_in(maps.spec)
    for name, arr in layers.items():
        if name not in maps:
            meta = manifest["layers"][name]
            channels = arr.shape[2] if arr.ndim == 3 else None
            maps.add_layer(name, arr.dtype, meta.get("fill", 0), channels=channels)
        target = maps[name]
        if target.shape[2:] != arr.shape[2:]:
            raise WorldFileError(
                f"layer {name!r} has {arr.shape[2:]} channels, the agent's {target.shape[2:]}",
                path=str(d / MAPS),
                field=name,
            )
        target[dr : dr + spec.rows, dc : dc + spec.cols] = arr.astype(target.dtype, copy=False)
    maps.version += 1
    world.version += 1
    world.plan_version += 1
    world.invalidate_frontiers()
    restored = 0
    if agent.qssr is not None:
        memory = agent.qssr.memory
        for room in manifest["rooms"]:
            rid = int(room["room_id"])
            rec: RoomRecord = memory.record(rid)
            rec.types |= {str(t) for t in room["types"]}
            area = room.get("area_at_classification")
            rec.area_at_classification = float(area) if area is not None else 0.0
            rec.classified_version = room.get("classified_version")
            if rid in cells:
                rec.cells_at_classification = cells[rid]
            rec.version += 1
            restored += 1
        memory.version += 1
        seg = agent.qssr.segmenter
        if "room_id" in layers and layers["room_id"].size:
            seg.reserve_ids(int(layers["room_id"].max()) + 1)
    elif manifest["rooms"]:
        log.warning(
            "load_world: the agent has no QSSR; %d room types not restored", len(manifest["rooms"])
        )
    log.info("loaded world from %s: %d layers, %d rooms", d, len(layers), restored)
