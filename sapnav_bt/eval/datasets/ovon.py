"""HM3D-OVON episode files as :class:`~sapnav_bt.core.types.Episode` objects.

A split (``train``, ``val_seen``, ``val_unseen_easy``, ``val_unseen_hard``, ...) is a folder
``{split}/`` holding ``{split}.json.gz`` and per-scene ``content/*.json.gz`` (dataset type
``OVON-v1``).  Each file has ``episodes`` (``episode_id``, ``scene_id``, ``start_position``,
``start_rotation`` [x, y, z, w], ``info.geodesic_distance``, ``object_category``,
``children_object_categories``, empty ``goals``) and ``goals_by_category``: key
``basename(scene_id) + "_" + object_category`` → goals (``object_category``, ``object_id``
— an integer after its last ``_`` — ``position``, ``view_points`` [{``agent_state``, ``iou``}]).

OVON is scene-level: every instance of the category counts, the instruction is
``Find the {object_category}``.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping
from pathlib import Path, PurePosixPath
from typing import Any

from pydantic import ValidationError

from ...core.errors import EpisodeFileError, format_pydantic_error
from ...core.types import Episode, Goal, Granularity, HouseRef, Pose
from .common import (
    MAX_STEPS,
    SUCCESS_DISTANCE,
    FieldReader,
    check_relative,
    dedupe,
    habitat_to_world,
    read_json_gz,
    resolve_within,
)

log = logging.getLogger(__name__)


def parse_object_id(value: Any, r: FieldReader, where: str) -> int:
    """OVON's ``object_id``: an integer, or a string whose part after the last ``_`` is one."""
    if isinstance(value, bool):
        raise r.error(f"expected an object id, got {value!r}", where)
    if isinstance(value, int):
        return value
    if isinstance(value, str):
        tail = value.rsplit("_", 1)[-1]
        if tail.isdigit():
            return int(tail)
    raise r.error(f"expected an integer after the last '_', got {value!r}", where)


def goals_key(scene_id: str, category: str) -> str:
    """The ``goals_by_category`` key of an episode: ``basename(scene_id) + "_" + category``."""
    return f"{PurePosixPath(scene_id.replace(chr(92), '/')).name}_{category}"


def _split(
    split_dir_or_file: str | Path, scenes: Iterable[str] | None
) -> tuple[Path | None, list[Path]]:
    p = Path(split_dir_or_file)
    if p.is_file():
        root, main = p.parent, p
    elif p.is_dir():
        root, main = p, p / f"{p.name}.json.gz"
    else:
        raise EpisodeFileError("no such file or folder", path=str(p))
    content: list[Path] = []
    if scenes is not None:
        for k, scene in enumerate(scenes):
            where = f"scenes.{k}"
            check_relative(scene, path=str(root), field=where)
            if "/" in scene or "\\" in scene:
                raise EpisodeFileError(
                    f"scene name {scene!r} must not contain a path separator",
                    path=str(root),
                    field=where,
                )
            content.append(
                resolve_within(root, f"content/{scene}.json.gz", path=str(root), field=where)
            )
    elif p.is_dir() and (root / "content").is_dir():
        for f in sorted((root / "content").glob("*.json.gz")):
            content.append(
                resolve_within(root, f"content/{f.name}", path=str(root), field="content")
            )
    has_main = main.is_file()
    if not has_main and not content:
        raise EpisodeFileError(
            f"no {main.name} and no content/*.json.gz episode files", path=str(root)
        )
    return (main if has_main else None), content


def split_files(split_dir_or_file: str | Path, scenes: Iterable[str] | None = None) -> list[Path]:
    """The files of a split: ``{split}.json.gz`` (if present) then ``content/*.json.gz``.

    ``split_dir_or_file`` is the split folder or one of its files (a file alone is read
    alone).  ``scenes`` limits the content files to ``content/<scene>.json.gz`` for the
    named scenes; the names are checked not to escape the split folder (no absolute paths,
    ``..`` or separators).  Listed content files must resolve inside the split folder too (a
    symbolic link out of it is refused).
    """
    main, content = _split(split_dir_or_file, scenes)
    return ([main] if main is not None else []) + content


def load_ovon(split_dir_or_file: str | Path, scenes: Iterable[str] | None = None) -> list[Episode]:
    """Read an HM3D-OVON split (or one of its files) as scene-level episodes.

    Episode ids are ``<scene>-<episode_id>`` (``<scene>`` the scene file's stem, e.g.
    ``TEEsavR23oF``); ``house`` is ``HouseRef(path=scene_id)``; ``target_ids`` are the parsed
    integer object ids (as strings); ``view_points`` every goal's view points in our frame;
    ``geodesic_distance`` the file's ``info.geodesic_distance``.  Goals are looked up in the
    episode's own file first, then in ``{split}.json.gz``.  Raises :class:`EpisodeFileError`
    naming the file and field of any malformed entry, an episode whose category has no goals
    entry, or a ``scene_id`` that is absolute or contains ``..``.
    """
    main, content = _split(split_dir_or_file, scenes)
    shared_goals: Mapping[str, Any] = {}
    episodes: list[Episode] = []
    seen: set[str] = set()
    for path in ([main] if main is not None else []) + content:
        r = FieldReader(path)
        data = r.mapping(read_json_gz(path), "")
        goals = r.mapping(data.get("goals_by_category", {}), "goals_by_category")
        if path == main:
            shared_goals = goals
        items = r.list(r.get(data, "episodes", ""), "episodes")
        for i, raw in enumerate(items):
            ep = _episode(r, raw, f"episodes.{i}", goals, shared_goals)
            if ep.episode_id in seen:
                raise r.error(f"duplicate episode {ep.episode_id!r}", f"episodes.{i}.episode_id")
            seen.add(ep.episode_id)
            episodes.append(ep)
        log.info("%s: %d episodes", path, len(items))
    return episodes


def _episode(
    r: FieldReader,
    raw: Any,
    w: str,
    goals: Mapping[str, Any],
    shared_goals: Mapping[str, Any],
) -> Episode:
    e = r.mapping(raw, w)
    source_id = r.ident(r.get(e, "episode_id", w), f"{w}.episode_id")
    scene_id = r.string(r.get(e, "scene_id", w), f"{w}.scene_id")
    scene_path = check_relative(scene_id, path=r.path, field=f"{w}.scene_id")
    scene = scene_path.name.split(".", 1)[0]
    pos = r.numbers(r.get(e, "start_position", w), f"{w}.start_position", 3)
    rot = r.numbers(r.get(e, "start_rotation", w), f"{w}.start_rotation", 4)
    sx, sy = habitat_to_world(pos)
    start = Pose(x=sx, y=sy, yaw=r.yaw(list(rot), f"{w}.start_rotation"))
    info_raw = r.mapping(r.get(e, "info", w), f"{w}.info")
    geo = r.number(
        r.get(info_raw, "geodesic_distance", f"{w}.info"), f"{w}.info.geodesic_distance", minimum=0
    )
    category = r.string(r.get(e, "object_category", w), f"{w}.object_category")
    key = goals_key(scene_id, category)
    if key in goals:
        entries, gw = goals[key], f"goals_by_category.{key}"
    elif key in shared_goals:
        entries, gw = shared_goals[key], f"goals_by_category.{key}"
    else:
        raise r.error(
            f"category {category!r} has no goals_by_category entry {key!r}", f"{w}.object_category"
        )
    target_ids: list[str] = []
    view_points: list[tuple[float, float]] = []
    ious: list[float] = []
    for j, g_raw in enumerate(r.list(entries, gw)):
        gwj = f"{gw}.{j}"
        g = r.mapping(g_raw, gwj)
        target_ids.append(str(parse_object_id(r.get(g, "object_id", gwj), r, f"{gwj}.object_id")))
        for k, vp in enumerate(r.list(r.get(g, "view_points", gwj), f"{gwj}.view_points")):
            vw = f"{gwj}.view_points.{k}"
            v = r.mapping(vp, vw)
            state = r.mapping(r.get(v, "agent_state", vw), f"{vw}.agent_state")
            view_points.append(
                r.position(
                    r.get(state, "position", f"{vw}.agent_state"), f"{vw}.agent_state.position"
                )
            )
            if "iou" in v:
                ious.append(r.number(v["iou"], f"{vw}.iou"))
    if not target_ids:
        raise r.error("no goals for this category", gw)
    if not view_points:
        raise r.error("the goals have no view points", gw)
    children = e.get("children_object_categories", [])
    info: dict[str, Any] = {
        "dataset": "hm3d-ovon",
        "scene": scene,
        "scene_id": scene_id,
        "source_episode_id": source_id,
        "geodesic_distance_source": "file",
        "children_object_categories": list(r.list(children, f"{w}.children_object_categories")),
        "habitat_start_position": list(pos),
        "habitat_start_rotation": list(rot),
    }
    if "euclidean_distance" in info_raw:
        info["euclidean_distance"] = r.number(
            info_raw["euclidean_distance"], f"{w}.info.euclidean_distance", minimum=0
        )
    if "scene_dataset_config" in e:
        info["scene_dataset_config"] = e["scene_dataset_config"]
    if ious:
        info["max_view_point_iou"] = max(ious)
    try:
        return Episode(
            episode_id=f"{scene}-{source_id}",
            house=HouseRef(path=scene_id),
            start=start,
            instruction=f"Find the {category}",
            granularity=Granularity.SCENE,
            goal=Goal(granularity=Granularity.SCENE, category=category),
            target_ids=tuple(dict.fromkeys(target_ids)),
            view_points=dedupe(view_points),
            geodesic_distance=geo,
            max_steps=MAX_STEPS,
            success_distance=SUCCESS_DISTANCE,
            info=info,
        )
    except ValidationError as exc:
        raise r.error(format_pydantic_error(exc), w) from exc
