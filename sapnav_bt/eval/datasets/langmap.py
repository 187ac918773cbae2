"""LangMap annotation files as :class:`~sapnav_bt.core.types.Episode` objects.

LangMap (hierarchical open-vocabulary navigation on HM3D-Sem val scenes 00800–00899) ships one
gzip JSON file per scene, ``annotations/<scene>.json.gz``, with

* ``goals``: targets (``object_id``, ``object_category``, ``position``, ``view_points``
  [{``agent_state``: {``position``, ``rotation``}}], ``annot_unique_concise_description``,
  ``annot_unique_detailed_description``);
* ``region_annotation``: ``region_id`` → ``region_category``, ``concise_description``,
  ``detailed_description``;
* ``episodes_by_object_level`` / ``_room_level`` / ``_region_level`` / ``_instance_level``
  (LangMap's ``object`` level is our ``scene`` level);
* ``episode_by_sequence`` (or ``episodes_by_sequence``): 5-subtask runs whose
  ``task_sequence`` is ``[[level, index], ...]`` into the level lists.

Instructions are LangMap's templates verbatim; goals are built from the file's fields, not
parsed, and categories need not be in this package's vocabulary (LangMap has 414).  LangMap's
files carry no geodesic distance, so unless an episode has ``info.geodesic_distance`` the
episode's ``geodesic_distance`` is the Euclidean distance from the start to the nearest view
point — a lower bound — and ``info["geodesic_distance_source"]`` says so.
"""

from __future__ import annotations

import logging
import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ...core.errors import EpisodeFileError, InputError, format_pydantic_error
from ...core.types import Episode, Goal, Granularity, HouseRef, Pose
from .common import (
    MAX_STEPS,
    SUCCESS_DISTANCE,
    FieldReader,
    dedupe,
    habitat_to_world,
    nearest_distance,
    read_json_gz,
)

log = logging.getLogger(__name__)

LEVEL_KEYS: dict[Granularity, str] = {
    Granularity.SCENE: "episodes_by_object_level",
    Granularity.ROOM: "episodes_by_room_level",
    Granularity.REGION: "episodes_by_region_level",
    Granularity.INSTANCE: "episodes_by_instance_level",
}
"""The top-level key of each granularity's single-goal episodes."""

SEQUENCE_KEYS = ("episode_by_sequence", "episodes_by_sequence")
"""Both spellings of the multi-goal sequence key (the first one found is read)."""

SEQUENCE_LENGTH = 5
"""Subtasks per LangMap sequence (others load, with a warning)."""

LOWER_BOUND = "euclidean lower bound"

Description = Literal["concise", "detailed"]

_LEVEL_NAMES: dict[str, Granularity] = {
    "object": Granularity.SCENE,
    **{g.value: g for g in Granularity},
    **{key: g for g, key in LEVEL_KEYS.items()},
}
_SCENE_RE = re.compile(r"^\d{5}-([A-Za-z0-9]+)$")


def level_of(name: str | Granularity) -> Granularity:
    """A LangMap level name (``object``, ``room``, ...), ours or a level key, as a granularity."""
    if isinstance(name, Granularity):
        return name
    try:
        return _LEVEL_NAMES[str(name)]
    except KeyError:
        raise InputError(
            f"unknown level {name!r}; use one of {', '.join(sorted(_LEVEL_NAMES))}", field="levels"
        ) from None


def langmap_scene_id(scene: str) -> str:
    """The HM3D scene path of a LangMap scene name, as habitat's HM3D configs spell it.

    ``00800-TEEsavR23oF`` → ``hm3d/val/00800-TEEsavR23oF/TEEsavR23oF.basis.glb``; a name of
    another shape is returned unchanged.
    """
    m = _SCENE_RE.match(scene)
    return f"hm3d/val/{scene}/{m.group(1)}.basis.glb" if m else scene


class Sequence(BaseModel):
    """A LangMap multi-goal run: 5 subtasks, each starting where the previous one ended.

    ``subtasks[0]`` starts at ``start``; later subtasks keep their source episode's start pose
    and ``geodesic_distance`` (from that start) and carry
    ``info["starts_where_previous_ended"] = True``: a sequence runner continues from the
    previous subtask's final pose.  SeqSR@K is the share of sequences whose first K subtasks
    all succeed.
    """

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

    episode_id: str = Field(min_length=1)
    scene: str = Field(min_length=1)
    start: Pose
    subtasks: list[Episode] = Field(min_length=1)
    info: dict[str, Any] = Field(default_factory=dict)


@dataclass(frozen=True)
class _Target:
    object_id: str
    category: str
    view_points: tuple[tuple[float, float], ...]
    habitat_view_points: tuple[tuple[float, ...], ...]
    concise: str | None
    detailed: str | None
    where: str


@dataclass(frozen=True)
class _Region:
    category: str
    concise: str | None
    detailed: str | None
    where: str


class _SceneFile:
    """One parsed annotation file: its goals and regions indexed, episodes built on demand."""

    def __init__(self, path: Path, description: Description) -> None:
        self.path = path
        self.scene = path.name.removesuffix(".json.gz")
        self.scene_id = langmap_scene_id(self.scene)
        self.description = description
        self.r = FieldReader(path)
        self.data = self.r.mapping(read_json_gz(path), "")
        self.targets = self._targets()
        self.regions = self._regions()
        self._cache: dict[tuple[Granularity, int], Episode] = {}

    # -- goals and regions -------------------------------------------------------------
    def _targets(self) -> dict[str, _Target]:
        r = self.r
        out: dict[str, _Target] = {}
        for i, raw in enumerate(r.list(r.get(self.data, "goals", ""), "goals")):
            w = f"goals.{i}"
            g = r.mapping(raw, w)
            oid = r.ident(r.get(g, "object_id", w), f"{w}.object_id")
            if oid in out:
                raise r.error(f"duplicate object_id {oid!r}", f"{w}.object_id")
            vps = r.list(r.get(g, "view_points", w), f"{w}.view_points")
            if not vps:
                raise r.error("a goal needs at least one view point", f"{w}.view_points")
            xy: list[tuple[float, float]] = []
            raw3: list[tuple[float, ...]] = []
            for j, vp in enumerate(vps):
                vw = f"{w}.view_points.{j}"
                state = r.mapping(r.get(r.mapping(vp, vw), "agent_state", vw), f"{vw}.agent_state")
                pos = r.numbers(
                    r.get(state, "position", f"{vw}.agent_state"), f"{vw}.agent_state.position", 3
                )
                xy.append(habitat_to_world(pos))
                raw3.append(pos)
            out[oid] = _Target(
                object_id=oid,
                category=r.string(r.get(g, "object_category", w), f"{w}.object_category"),
                view_points=dedupe(xy),
                habitat_view_points=tuple(raw3),
                concise=_opt_str(r, g, "annot_unique_concise_description", w),
                detailed=_opt_str(r, g, "annot_unique_detailed_description", w),
                where=w,
            )
        return out

    def _regions(self) -> dict[str, _Region]:
        r = self.r
        raw = self.data.get("region_annotation", {})
        regions = r.mapping(raw, "region_annotation")
        out: dict[str, _Region] = {}
        for rid, value in regions.items():
            w = f"region_annotation.{rid}"
            reg = r.mapping(value, w)
            out[str(rid)] = _Region(
                category=r.string(r.get(reg, "region_category", w), f"{w}.region_category"),
                concise=_opt_str(r, reg, "concise_description", w),
                detailed=_opt_str(r, reg, "detailed_description", w),
                where=w,
            )
        return out

    # -- episodes ----------------------------------------------------------------------
    def level_list(self, level: Granularity) -> list[Any]:
        """The raw episodes of one level (an absent key means none)."""
        key = LEVEL_KEYS[level]
        if key not in self.data:
            return []
        return self.r.list(self.data[key], key)

    def episodes(self, level: Granularity) -> list[Episode]:
        """Every episode of one level."""
        return [self.episode(level, i) for i in range(len(self.level_list(level)))]

    def episode(self, level: Granularity, index: int, where_ref: str | None = None) -> Episode:
        """Episode ``index`` of ``level`` (``where_ref`` names the reference, for errors)."""
        key = (level, index)
        if key in self._cache:
            return self._cache[key]
        items = self.level_list(level)
        if not 0 <= index < len(items):
            raise self.r.error(
                f"{LEVEL_KEYS[level]} has no episode {index} ({len(items)} episodes)",
                where_ref or f"{LEVEL_KEYS[level]}.{index}",
            )
        ep = self._build(level, index, items[index])
        self._cache[key] = ep
        return ep

    def _build(self, level: Granularity, index: int, raw: Any) -> Episode:
        r = self.r
        w = f"{LEVEL_KEYS[level]}.{index}"
        e = r.mapping(raw, w)
        source_id = r.ident(r.get(e, "episode_id", w), f"{w}.episode_id")
        start_pos = r.numbers(r.get(e, "start_position", w), f"{w}.start_position", 3)
        start_rot = r.numbers(r.get(e, "start_rotation", w), f"{w}.start_rotation", 4)
        sx, sy = habitat_to_world(start_pos)
        start = Pose(x=sx, y=sy, yaw=r.yaw(list(start_rot), f"{w}.start_rotation"))
        ids_raw = r.list(r.get(e, "target_object_ids", w), f"{w}.target_object_ids")
        if not ids_raw:
            raise r.error("no target ids", f"{w}.target_object_ids")
        target_ids = tuple(r.ident(t, f"{w}.target_object_ids.{k}") for k, t in enumerate(ids_raw))
        targets = []
        for k, tid in enumerate(target_ids):
            if tid not in self.targets:
                raise r.error(
                    f"target id {tid!r} has no entry in goals", f"{w}.target_object_ids.{k}"
                )
            targets.append(self.targets[tid])

        info: dict[str, Any] = {
            "dataset": "langmap",
            "scene": self.scene,
            "scene_id": self.scene_id,
            "level": "object" if level == Granularity.SCENE else level.value,
            "index": index,
            "source_episode_id": source_id,
            "description": self.description,
            "habitat_start_position": list(start_pos),
            "habitat_start_rotation": list(start_rot),
        }
        instruction, goal = self._goal(level, e, w, info)
        view_points = dedupe([vp for t in targets for vp in t.view_points])
        info["habitat_view_points"] = [list(p) for t in targets for p in t.habitat_view_points]
        geo = _file_geodesic(r, e, w)
        if geo is None:
            geo = nearest_distance(start.xy, view_points)
            info["geodesic_distance_source"] = LOWER_BOUND
        else:
            info["geodesic_distance_source"] = "file"
        try:
            return Episode(
                episode_id=f"{self.scene}-{info['level']}-{index:03d}",
                house=HouseRef(path=self.scene_id),
                start=start,
                instruction=instruction,
                granularity=level,
                goal=goal,
                target_ids=target_ids,
                view_points=view_points,
                geodesic_distance=geo,
                max_steps=MAX_STEPS,
                success_distance=SUCCESS_DISTANCE,
                info=info,
            )
        except ValidationError as exc:
            raise r.error(format_pydantic_error(exc), w) from exc

    def _goal(
        self, level: Granularity, e: Mapping[str, Any], w: str, info: dict[str, Any]
    ) -> tuple[str, Goal]:
        r = self.r
        detailed = self.description == "detailed"
        if level == Granularity.INSTANCE:
            iid = r.ident(r.get(e, "instance_id", w), f"{w}.instance_id")
            if iid not in self.targets:
                raise r.error(f"instance id {iid!r} has no entry in goals", f"{w}.instance_id")
            t = self.targets[iid]
            text = t.detailed if detailed else t.concise
            if not text:
                key = f"annot_unique_{self.description}_description"
                raise r.error(f"instance goal has no {key}", f"{t.where}.{key}")
            info["instance_id"] = iid
            return f"Find the {text}", self._make_goal(level, t.category, None, None, w)
        category = r.string(r.get(e, "object_category", w), f"{w}.object_category")
        if level == Granularity.SCENE:
            return f"Find the {category}", self._make_goal(level, category, None, None, w)
        if level == Granularity.ROOM:
            room = r.string(r.get(e, "room_name", w), f"{w}.room_name")
            info["room_name"] = room
            return (
                f"Find the {category} in the {room}",
                self._make_goal(level, category, room, None, w),
            )
        rid = r.ident(r.get(e, "region_id", w), f"{w}.region_id")
        if rid not in self.regions:
            raise r.error(f"region id {rid!r} has no entry in region_annotation", f"{w}.region_id")
        reg = self.regions[rid]
        desc = reg.detailed if detailed else reg.concise
        if not desc:
            raise r.error(
                f"region has no {self.description}_description",
                f"{reg.where}.{self.description}_description",
            )
        info["region_id"] = rid
        return (
            f"Find the {category} in the {reg.category} that has {desc}",
            self._make_goal(level, category, reg.category, desc, w),
        )

    def _make_goal(
        self,
        level: Granularity,
        category: str,
        room: str | None,
        region: str | None,
        w: str,
    ) -> Goal:
        try:
            return Goal(
                granularity=level, category=category, room_type=room, region_description=region
            )
        except ValidationError as exc:
            raise self.r.error(format_pydantic_error(exc), w) from exc

    # -- sequences ---------------------------------------------------------------------
    def sequences(self) -> list[Sequence]:
        """Every multi-goal sequence of the file."""
        r = self.r
        key = next((k for k in SEQUENCE_KEYS if k in self.data), None)
        if key is None:
            return []
        out: list[Sequence] = []
        for i, raw in enumerate(r.list(self.data[key], key)):
            out.append(self._sequence(key, i, raw))
        return out

    def _sequence(self, key: str, i: int, raw: Any) -> Sequence:
        r = self.r
        w = f"{key}.{i}"
        s = r.mapping(raw, w)
        sid = r.ident(r.get(s, "episode_id", w), f"{w}.episode_id")
        pos = r.numbers(r.get(s, "start_position", w), f"{w}.start_position", 3)
        rot = r.numbers(r.get(s, "start_rotation", w), f"{w}.start_rotation", 4)
        sx, sy = habitat_to_world(pos)
        start = Pose(x=sx, y=sy, yaw=r.yaw(list(rot), f"{w}.start_rotation"))
        tasks = r.list(r.get(s, "task_sequence", w), f"{w}.task_sequence")
        if not tasks:
            raise r.error("empty task sequence", f"{w}.task_sequence")
        if len(tasks) != SEQUENCE_LENGTH:
            log.warning(
                "%s: %s has %d subtasks (LangMap uses %d)",
                self.path,
                w,
                len(tasks),
                SEQUENCE_LENGTH,
            )
        subtasks: list[Episode] = []
        for k, task in enumerate(tasks):
            tw = f"{w}.task_sequence.{k}"
            pair = r.list(task, tw)
            if len(pair) != 2:
                raise r.error(f"expected [level, index], got {pair!r}", tw)
            try:
                level = level_of(r.string(pair[0], f"{tw}.0"))
            except InputError as exc:
                raise r.error(str(exc), f"{tw}.0") from exc
            idx = pair[1]
            if isinstance(idx, bool) or not isinstance(idx, int):
                raise r.error(f"expected an integer index, got {idx!r}", f"{tw}.1")
            src = self.episode(level, idx, where_ref=f"{tw}.1")
            sub_id = f"{self.scene}-seq{sid}-{k}"
            info = {
                **src.info,
                "sequence_id": sid,
                "subtask_index": k,
                "source_episode": src.episode_id,
                "starts_where_previous_ended": k > 0,
            }
            if k == 0:
                info["geodesic_distance_source"] = LOWER_BOUND
                info["habitat_start_position"] = list(pos)
                info["habitat_start_rotation"] = list(rot)
                sub = src.model_copy(
                    update={
                        "episode_id": sub_id,
                        "start": start,
                        "geodesic_distance": nearest_distance(start.xy, src.view_points),
                        "info": info,
                    }
                )
            else:
                sub = src.model_copy(update={"episode_id": sub_id, "info": info})
            subtasks.append(sub)
        return Sequence(
            episode_id=f"{self.scene}-seq{sid}",
            scene=self.scene,
            start=start,
            subtasks=subtasks,
            info={"dataset": "langmap", "scene_id": self.scene_id, "source_episode_id": sid},
        )


def _opt_str(r: FieldReader, obj: Mapping[str, Any], key: str, where: str) -> str | None:
    value = obj.get(key)
    if value is None:
        return None
    return r.string(value, f"{where}.{key}")


def _file_geodesic(r: FieldReader, e: Mapping[str, Any], w: str) -> float | None:
    info = e.get("info")
    if not isinstance(info, Mapping) or info.get("geodesic_distance") is None:
        return None
    return r.number(info["geodesic_distance"], f"{w}.info.geodesic_distance", minimum=0.0)


def annotation_files(path_or_dir: str | Path) -> list[Path]:
    """The annotation files under a LangMap root, its ``annotations/`` folder, or one file."""
    p = Path(path_or_dir)
    if p.is_file():
        return [p]
    if not p.is_dir():
        raise EpisodeFileError("no such file or folder", path=str(p))
    folder = p / "annotations" if (p / "annotations").is_dir() else p
    files = sorted(f for f in folder.glob("*.json.gz") if f.is_file())
    if not files:
        raise EpisodeFileError("no <scene>.json.gz annotation files found", path=str(folder))
    return files


def _check_description(description: str) -> Description:
    if description not in ("concise", "detailed"):
        raise InputError(
            f"expected 'concise' or 'detailed', got {description!r}", field="description"
        )
    return "concise" if description == "concise" else "detailed"


def load_langmap(
    path_or_dir: str | Path,
    levels: Iterable[Granularity | str] | None = None,
    description: Description = "concise",
) -> list[Episode]:
    """Read LangMap's single-goal episodes from one annotation file or a folder of them.

    ``levels`` selects granularities (ours or LangMap's names; default all four, in the order
    scene, room, region, instance per file); ``description`` picks the concise or detailed
    region/instance descriptions for instructions and goals.  Episode ids are
    ``<scene>-<level>-<index>`` with LangMap's level names; ``info`` keeps the source id.
    Raises :class:`EpisodeFileError` naming the file and field of any malformed entry.
    """
    desc = _check_description(description)
    wanted = [level_of(x) for x in levels] if levels is not None else list(LEVEL_KEYS)
    episodes: list[Episode] = []
    for path in annotation_files(path_or_dir):
        scene = _SceneFile(path, desc)
        for level in LEVEL_KEYS:
            if level in wanted:
                episodes.extend(scene.episodes(level))
        log.info("%s: %d episodes so far", path.name, len(episodes))
    return episodes


def load_langmap_sequences(
    path_or_dir: str | Path, description: Description = "concise"
) -> list[Sequence]:
    """Read LangMap's multi-goal sequences (``episode_by_sequence`` / ``episodes_by_sequence``)."""
    desc = _check_description(description)
    out: list[Sequence] = []
    for path in annotation_files(path_or_dir):
        out.extend(_SceneFile(path, desc).sequences())
    return out
