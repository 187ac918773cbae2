"""Episodes for the embedded simulator at the four granularities, and episode files.

Instructions follow LangMap's templates (scene "Find the {category}", room "Find the
{category} in the {room}", region "Find the {category} in the {room} that has {description}",
instance "Find the {description}").  Every description is built from the house's own contents
and is true of exactly the episode's targets:

* room level: the category also exists in rooms of other types;
* region level: the described room has a sibling of the same type that also holds the
  category, and the description names something only the described room has;
* instance level: several instances of the category exist and exactly one matches.

View points are positions on a 0.25 m lattice (as HM3D-OVON's) that are navigable, within
1.0 m of a target's footprint and see it at camera height.  Start poses lie 1–30 m geodesic
from the nearest view point, most of them in a room that holds no target.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ..core.config import CameraConfig, SapNavConfig
from ..core.errors import EpisodeFileError
from ..core.records import (
    confine_house_paths,
    read_records,
    relative_house_paths,
    validate_records,
)
from ..core.types import AttributeSpec, Episode, Goal, Granularity, HouseRef, Pose
from .house import House, HouseObject
from .navgrid import NavGrid
from .raster import WorldRaster, rasterize_cached
from .visibility import MIN_VIEW_PIXELS, surface_samples, visible_pixels

log = logging.getLogger(__name__)

ATTRIBUTE_KINDS = ("colour", "material", "size", "shape")
RELATION_RADIUS = 1.5  # m: how close a reference object must be for "near the X"
VIEW_POINT_SPACING = 0.25  # m, as HM3D-OVON's view point grid
VIEW_POINT_RADIUS = 1.0  # m from the footprint


# -- matching: which objects satisfy a goal (ground truth) ---------------------------------


def _article(phrase: str) -> str:
    return ("an " if phrase[:1] in "aeiou" else "a ") + phrase


def object_room_type(house: House, obj: HouseObject) -> str:
    """The functional room type an object stands in."""
    return house.object_room_type(obj)


def _near(a: HouseObject, b: HouseObject, radius: float = RELATION_RADIUS) -> bool:
    return a.id != b.id and math.hypot(a.x - b.x, a.y - b.y) <= radius


def object_has_attribute(house: House, obj: HouseObject, attr: AttributeSpec) -> bool:
    """Whether ``obj`` has ``attr`` in the ground truth."""
    if attr.kind == "relation":
        return any(o.category == attr.value and _near(obj, o) for o in house.objects)
    return obj.attributes[attr.kind] == attr.value


@dataclass(frozen=True)
class RegionSpec:
    """What a region description names: a category, optionally with attributes."""

    category: str
    attributes: tuple[tuple[str, str], ...] = ()

    def text(self) -> str:
        """The description as it reads in the instruction ("a red armchair")."""
        words = [v for _, v in self.attributes]
        return _article(" ".join([*words, self.category]))

    def matches(self, obj: HouseObject) -> bool:
        """Whether an object fits the description."""
        return obj.category == self.category and all(
            obj.attributes[k] == v for k, v in self.attributes
        )


def rooms_matching_region(house: House, room_type: str, spec: RegionSpec) -> list[str]:
    """Room ids whose ``room_type`` area holds an object fitting ``spec``."""
    out = []
    for room in house.rooms:
        if room_type not in room.types:
            continue
        for o in house.objects:
            if o.room == room.id and object_room_type(house, o) == room_type and spec.matches(o):
                out.append(room.id)
                break
    return out


def matching_targets(house: House, goal: Goal, region: RegionSpec | None = None) -> list[str]:
    """Ids of the objects that satisfy ``goal`` in the ground truth of ``house``."""
    objs = [o for o in house.objects if o.category == goal.category]
    if goal.granularity in (Granularity.ROOM, Granularity.REGION):
        objs = [o for o in objs if object_room_type(house, o) == goal.room_type]
    if goal.granularity == Granularity.REGION:
        if region is None:
            raise ValueError("region goals need the RegionSpec to be matched")
        assert goal.room_type is not None
        rooms = set(rooms_matching_region(house, goal.room_type, region))
        objs = [o for o in objs if o.room in rooms]
    for attr in goal.attributes:
        objs = [o for o in objs if object_has_attribute(house, o, attr)]
    return [o.id for o in objs]


# -- view points -------------------------------------------------------------------------


def view_points_for(
    raster: WorldRaster,
    nav: NavGrid,
    obj: HouseObject,
    camera_height: float = 0.88,
    radius: float = VIEW_POINT_RADIUS,
    spacing: float = VIEW_POINT_SPACING,
    min_pixels: float = MIN_VIEW_PIXELS,
    camera: CameraConfig | None = None,
) -> list[tuple[float, float]]:
    """Lattice points within ``radius`` of ``obj``'s footprint, navigable, from which the camera
    sees at least ``min_pixels`` of it (:func:`visible_pixels`, ray-cast against the raster).

    What the camera sees is what counts: a mug on a counter above the camera shows its sides,
    a wall-mounted object that never reached its wall shows nothing.  ``camera`` defaults to
    the default camera at ``camera_height``; ``min_pixels`` is for a 640×480, 79° camera and is
    scaled by ``fx·fy`` for another one.
    """
    parts = [np.asarray(p, dtype=np.float64) for p in obj.footprint_parts()]
    allpts = np.concatenate(parts)
    x0, y0 = allpts.min(axis=0) - radius
    x1, y1 = allpts.max(axis=0) + radius
    gx = np.arange(math.floor(x0 / spacing), math.ceil(x1 / spacing) + 1) * spacing
    gy = np.arange(math.floor(y0 / spacing), math.ceil(y1 / spacing) + 1) * spacing
    mx, my = np.meshgrid(gx, gy)
    xx, yy = mx.ravel(), my.ravel()
    # distance from each lattice point to the footprint (a union of convex parts)
    d = np.min([_distance_to_polygon(xx, yy, p) for p in parts], axis=0)
    keep = d <= radius
    xx, yy = xx[keep], yy[keep]
    if xx.size == 0:
        return []
    nav_ok = np.asarray(nav.navigable_at(xx, yy), dtype=bool)
    xx, yy = xx[nav_ok], yy[nav_ok]
    if xx.size == 0:
        return []
    iid = raster.object_iid[obj.id]
    samples = surface_samples(raster, iid)
    if samples.size == 0:
        return []
    cam = camera if camera is not None else CameraConfig(height_m=camera_height)
    ref = CameraConfig().intrinsics
    scale = (cam.intrinsics.fx * cam.intrinsics.fy) / (ref.fx * ref.fy)
    seen = visible_pixels(raster, xx, yy, samples, cam) >= min_pixels * scale
    return [
        (round(float(a), 4), round(float(b), 4)) for a, b in zip(xx[seen], yy[seen], strict=True)
    ]


def _distance_to_polygon(
    x: npt.NDArray[np.float64], y: npt.NDArray[np.float64], poly: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]:
    """Euclidean distance from points to a convex polygon (0 inside)."""
    n = len(poly)
    dmin = np.full(x.shape, np.inf)
    inside = np.ones(x.shape, dtype=bool)
    area = 0.5 * float(
        np.sum(poly[:, 0] * np.roll(poly[:, 1], -1) - np.roll(poly[:, 0], -1) * poly[:, 1])
    )
    sign = 1.0 if area >= 0 else -1.0
    for i in range(n):
        ax, ay = poly[i]
        bx, by = poly[(i + 1) % n]
        ex, ey = bx - ax, by - ay
        L2 = ex * ex + ey * ey
        t = np.clip(((x - ax) * ex + (y - ay) * ey) / L2, 0.0, 1.0)
        px, py = ax + t * ex, ay + t * ey
        dmin = np.minimum(dmin, np.hypot(x - px, y - py))
        inside &= sign * (ex * (y - ay) - ey * (x - ax)) >= 0
    return np.where(inside, 0.0, dmin)


# -- generation ------------------------------------------------------------------------


@dataclass
class _Scene:
    house: House
    raster: WorldRaster
    nav: NavGrid
    view_points: dict[str, list[tuple[float, float]]]

    def reachable(self, ids: Iterable[str]) -> list[str]:
        return [i for i in ids if self.view_points.get(i)]


def _scene(house: House, config: SapNavConfig) -> _Scene:
    raster = rasterize_cached(house, config.sim.resolution)
    nav = NavGrid.from_raster(raster, agent_radius=config.agent.radius)
    vps = {
        o.id: view_points_for(raster, nav, o, camera_height=config.camera.height_m)
        for o in house.objects
    }
    return _Scene(house, raster, nav, vps)


def _instruction(goal: Goal, region: RegionSpec | None = None, description: str = "") -> str:
    g = goal.granularity
    if g == Granularity.SCENE:
        return f"Find the {goal.category}"
    if g == Granularity.ROOM:
        return f"Find the {goal.category} in the {goal.room_type}"
    if g == Granularity.REGION:
        assert region is not None
        return f"Find the {goal.category} in the {goal.room_type} that has {region.text()}"
    return f"Find the {description}"


def _instance_description(
    house: House, obj: HouseObject, others: list[HouseObject], rng: np.random.Generator
) -> tuple[str, tuple[AttributeSpec, ...]] | None:
    """The shortest attribute description true of ``obj`` and of no other same-category object."""
    kinds = list(ATTRIBUTE_KINDS)
    rng.shuffle(kinds)
    combos: list[tuple[str, ...]] = [(k,) for k in kinds]
    combos += [(a, b) for i, a in enumerate(kinds) for b in kinds[i + 1 :]]
    order = {"size": 0, "shape": 1, "colour": 2, "material": 3}  # English adjective order
    for combo in combos:
        if all(any(o.attributes[k] != obj.attributes[k] for k in combo) for o in others):
            ks = sorted(combo, key=order.__getitem__)
            attrs = tuple(AttributeSpec(kind=k, value=obj.attributes[k]) for k in ks)
            words = " ".join(obj.attributes[k] for k in ks)
            return f"{words} {obj.category}", attrs
    # a relation to a nearby object that no other instance is near
    near = sorted(
        {o.category for o in house.objects if _near(obj, o) and o.category != obj.category}
    )
    rng.shuffle(near)
    for cat in near:
        rel = AttributeSpec(kind="relation", value=cat, relation="near")
        if not any(object_has_attribute(house, o, rel) for o in others):
            return f"{obj.category} near the {cat}", (rel,)
    return None


def _start_pose(
    scene: _Scene,
    targets: Sequence[str],
    rng: np.random.Generator,
    p_other_room: float,
    min_d: float = 1.0,
    max_d: float = 30.0,
) -> tuple[Pose, float] | None:
    sources = [vp for t in targets for vp in scene.view_points[t]]
    field = scene.nav.distance_field(sources)
    spec = scene.nav.spec
    rows, cols = np.nonzero(scene.nav.navigable)
    if rows.size == 0:
        return None
    xs, ys = spec.cell_to_world(rows, cols)
    target_rooms = {scene.house.object(t).room for t in targets}
    room_ids = [r.id for r in scene.house.rooms]
    ri = scene.raster.room_index[rows, cols]
    other = np.array([idx >= 0 and room_ids[idx] not in target_rooms for idx in ri.tolist()])
    want_other = rng.random() < p_other_room
    for attempt in range(200):
        pool = np.nonzero(other)[0] if (want_other and attempt < 150) else np.arange(rows.size)
        if pool.size == 0:
            pool = np.arange(rows.size)
        k = int(pool[rng.integers(pool.size)])
        x, y = float(xs[k]), float(ys[k])
        d = field.value(x, y)
        if min_d <= d <= max_d:
            yaw = float(rng.uniform(-math.pi, math.pi))
            return Pose(x=round(x, 4), y=round(y, 4), yaw=round(yaw, 6)), d
    return None


def generate_episodes(
    house: House,
    per_level: int,
    seed: int = 0,
    house_ref: HouseRef | None = None,
    config: SapNavConfig | None = None,
    levels: Sequence[Granularity] = tuple(Granularity),
    p_other_room: float = 0.85,
) -> list[Episode]:
    """Up to ``per_level`` episodes per granularity for ``house`` (fewer where impossible).

    ``house_ref`` says how the episode file refers to the house (defaults to its seed).
    """
    cfg = config or SapNavConfig()
    if house_ref is None:
        if house.seed is None:
            raise ValueError("house has no seed: pass house_ref=HouseRef(path=...)")
        house_ref = HouseRef(seed=house.seed)
    rng = np.random.default_rng(seed)
    scene = _scene(house, cfg)
    makers = {
        Granularity.SCENE: _scene_goals,
        Granularity.ROOM: _room_goals,
        Granularity.REGION: _region_goals,
        Granularity.INSTANCE: _instance_goals,
    }
    episodes: list[Episode] = []
    for level in levels:
        candidates = makers[level](scene, rng)
        candidates = [candidates[i] for i in rng.permutation(len(candidates))]
        made = 0
        seen: set[str] = set()
        for goal, instruction, targets, info in candidates:
            if made >= per_level:
                break
            if instruction in seen and len(candidates) > per_level:
                continue
            start = _start_pose(scene, targets, rng, p_other_room)
            if start is None:
                continue
            pose, dist = start
            vps = tuple(vp for t in targets for vp in scene.view_points[t])
            ep_seed = int(rng.integers(2**31 - 1))
            episodes.append(
                Episode(
                    episode_id=f"{house.name}-{level.value}-{made:03d}",
                    house=house_ref,
                    start=pose,
                    instruction=instruction,
                    granularity=level,
                    goal=goal,
                    target_ids=tuple(targets),
                    view_points=vps,
                    geodesic_distance=round(dist, 4),
                    max_steps=cfg.agent.max_steps,
                    success_distance=cfg.agent.success_distance,
                    seed=ep_seed,
                    info=info,
                )
            )
            seen.add(instruction)
            made += 1
        if made < per_level:
            log.info("%s: only %d %s-level episodes possible", house.name, made, level.value)
    return episodes


_Cand = tuple[Goal, str, list[str], dict[str, Any]]


def _by_category(scene: _Scene) -> dict[str, list[HouseObject]]:
    out: dict[str, list[HouseObject]] = {}
    for o in scene.house.objects:
        out.setdefault(o.category, []).append(o)
    return out


def _scene_goals(scene: _Scene, rng: np.random.Generator) -> list[_Cand]:
    out: list[_Cand] = []
    for cat, objs in sorted(_by_category(scene).items()):
        targets = scene.reachable(o.id for o in objs)
        if targets and len(targets) == len(objs):
            goal = Goal(granularity=Granularity.SCENE, category=cat)
            out.append((goal, _instruction(goal), targets, {}))
    return out


def _room_goals(scene: _Scene, rng: np.random.Generator) -> list[_Cand]:
    out: list[_Cand] = []
    h = scene.house
    for cat, objs in sorted(_by_category(scene).items()):
        types = sorted({object_room_type(h, o) for o in objs})
        if len(types) < 2:
            continue  # the category must also exist in rooms of other types
        for t in types:
            goal = Goal(granularity=Granularity.ROOM, category=cat, room_type=t)
            ids = matching_targets(h, goal)
            targets = scene.reachable(ids)
            if targets and len(targets) == len(ids):
                out.append((goal, _instruction(goal), targets, {}))
    return out


def _region_goals(scene: _Scene, rng: np.random.Generator) -> list[_Cand]:
    out: list[_Cand] = []
    h = scene.house
    for t in sorted({a.type for r in h.rooms for a in r.areas}):
        rooms = [r for r in h.rooms if t in r.types]
        if len(rooms) < 2:
            continue
        contents = {
            r.id: [o for o in h.objects if o.room == r.id and object_room_type(h, o) == t]
            for r in rooms
        }
        for room in rooms:
            siblings = [r for r in rooms if r.id != room.id]
            # a distinguishing description: something only this room (of type t) has
            specs: list[RegionSpec] = []
            for o in contents[room.id]:
                for attrs in ((), (("colour", o.colour),)):
                    spec = RegionSpec(o.category, attrs)
                    if rooms_matching_region(h, t, spec) == [room.id]:
                        specs.append(spec)
                        break
            if not specs:
                continue
            for cat in sorted({o.category for o in contents[room.id]}):
                # the sibling must also hold the category, so the room type alone is not enough
                if not any(o.category == cat for s in siblings for o in contents[s.id]):
                    continue
                usable = [s for s in specs if s.category != cat]
                if not usable:
                    continue
                spec = usable[int(rng.integers(len(usable)))]
                goal = Goal(
                    granularity=Granularity.REGION,
                    category=cat,
                    room_type=t,
                    region_description=spec.text(),
                )
                ids = matching_targets(h, goal, spec)
                targets = scene.reachable(ids)
                if targets and len(targets) == len(ids):
                    info = {
                        "region_room_id": room.id,
                        "region_has": {
                            "category": spec.category,
                            "attributes": dict(spec.attributes),
                        },
                    }
                    out.append((goal, _instruction(goal, spec), targets, info))
    return out


def _instance_goals(scene: _Scene, rng: np.random.Generator) -> list[_Cand]:
    out: list[_Cand] = []
    h = scene.house
    for cat, objs in sorted(_by_category(scene).items()):
        if len(objs) < 2:
            continue
        for obj in objs:
            if not scene.view_points.get(obj.id):
                continue
            others = [o for o in objs if o.id != obj.id]
            desc = _instance_description(h, obj, others, rng)
            if desc is None:
                continue
            text, attrs = desc
            goal = Goal(granularity=Granularity.INSTANCE, category=cat, attributes=attrs)
            if matching_targets(h, goal) != [obj.id]:
                continue
            out.append((goal, _instruction(goal, description=text), [obj.id], {}))
    return out


def region_spec_of(episode: Episode) -> RegionSpec | None:
    """The structured region description stored with a generated region-level episode."""
    has = episode.info.get("region_has")
    if not has:
        return None
    return RegionSpec(str(has["category"]), tuple(sorted(dict(has.get("attributes", {})).items())))


# -- files -------------------------------------------------------------------------------


def save_episodes(episodes: Sequence[Episode], path: str | Path) -> Path:
    """Write episodes as JSON (``{"episodes": [...]}``) or JSON Lines (``.jsonl``).

    House files are written relative to the output's folder
    (:func:`~sapnav_bt.core.records.relative_house_paths`); one outside it is refused."""
    p = Path(path)
    if p.suffix.lower() not in (".json", ".jsonl"):
        raise EpisodeFileError("unknown extension; use .json or .jsonl", path=str(p))
    episodes = relative_house_paths(episodes, p, EpisodeFileError)
    p.parent.mkdir(parents=True, exist_ok=True)
    if p.suffix.lower() == ".jsonl":
        p.write_text("".join(e.model_dump_json() + "\n" for e in episodes), encoding="utf-8")
    elif p.suffix.lower() == ".json":
        data = {
            "format": "sapnav-episodes",
            "version": 1,
            "episodes": [e.model_dump(mode="json") for e in episodes],
        }
        p.write_text(json.dumps(data, indent=1), encoding="utf-8")
    else:
        raise EpisodeFileError("unknown extension; use .json or .jsonl", path=str(p))
    return p


def load_episodes(path: str | Path) -> list[Episode]:
    """Read an episode file written by :func:`save_episodes` (or by hand), validated.

    House files are named relative to the episode file's folder and may not leave it
    (:func:`~sapnav_bt.core.records.confine_house_paths`)."""
    records = read_records(path, "episodes", EpisodeFileError)
    episodes = validate_records(
        records, Episode, lambda e: e.episode_id, EpisodeFileError, path, "episode_id"
    )
    return confine_house_paths(records, episodes, EpisodeFileError, path)


# -- episodes from a free instruction ------------------------------------------------------


def region_spec_from_text(description: str) -> RegionSpec:
    """Read a region description like "a red armchair" into a :class:`RegionSpec`."""
    from ..core.vocabulary import load_vocabulary

    voc = load_vocabulary()
    words = [
        w for w in description.lower().replace("-", " ").split() if w not in ("a", "an", "the")
    ]
    for n in (3, 2, 1):
        for i in range(len(words) - n, -1, -1):
            phrase = " ".join(words[i : i + n])
            if voc.is_category(phrase):
                attrs = tuple(("colour", w) for w in words[:i] if w in voc.colours)
                return RegionSpec(voc.canonical_category(phrase), attrs)
    raise ValueError(f"no object category in region description {description!r}")


def episode_for_goal(
    house: House,
    instruction: str,
    goal: Goal,
    seed: int = 0,
    house_ref: HouseRef | None = None,
    config: SapNavConfig | None = None,
    start: Pose | None = None,
) -> Episode:
    """An episode for a user's instruction: targets from the ground truth of ``goal``.

    ``goal`` is the reference parse (evaluation code parses the instruction for it); the
    start pose is drawn as for generated episodes unless given. Raises ``ValueError`` when
    nothing in the house satisfies the goal.
    """
    cfg = config or SapNavConfig()
    scene = _scene(house, cfg)
    region = (
        region_spec_from_text(goal.region_description)
        if goal.granularity == Granularity.REGION and goal.region_description
        else None
    )
    ids = matching_targets(house, goal, region)
    targets = scene.reachable(ids)
    if not targets:
        raise ValueError(_unsatisfiable(house, instruction, goal, len(ids)))
    rng = np.random.default_rng(seed)
    if start is None:
        found = _start_pose(scene, targets, rng, p_other_room=0.85)
        if found is None:
            raise ValueError("no start pose 1-30 m from the targets")
        start, dist = found
    else:
        sources = [vp for t in targets for vp in scene.view_points[t]]
        dist = scene.nav.distance_field(sources).value(start.x, start.y)
        if not math.isfinite(dist):
            raise ValueError(f"start ({start.x}, {start.y}) cannot reach any target")
    info: dict[str, Any] = {}
    if region is not None:
        info = {"region_has": {"category": region.category, "attributes": dict(region.attributes)}}
    if house_ref is None:
        house_ref = HouseRef(seed=house.seed) if house.seed is not None else HouseRef(path="?")
    return Episode(
        episode_id=f"{house.name}-custom-{seed}",
        house=house_ref,
        start=start,
        instruction=instruction,
        granularity=goal.granularity,
        goal=goal,
        target_ids=tuple(targets),
        view_points=tuple(vp for t in targets for vp in scene.view_points[t]),
        geodesic_distance=round(float(dist), 4),
        max_steps=cfg.agent.max_steps,
        success_distance=cfg.agent.success_distance,
        seed=seed,
        info=info,
    )


def _unsatisfiable(house: House, instruction: str, goal: Goal, n_matching: int) -> str:
    """Why nothing in ``house`` fits ``instruction``, in plain words, with what it has."""
    from .describe import category_summary, where_category_is

    head = f"nothing in {house.name} satisfies {instruction!r}"
    see = f"(`sapnav sim show {house.seed if house.seed is not None else house.name} --list` "
    see += "lists every room and object)"
    if n_matching:
        return (
            f"{head}: {n_matching} object(s) fit it, but none has a view point — a navigable "
            "spot within 1 m of the object from which the camera sees it, where a STOP would "
            f"count as a success (it may stand out of reach or out of sight) {see}"
        )
    if not house.objects_of(goal.category):
        return f"{head}: it has no {goal.category!r}; it has {category_summary(house)} {see}"
    return (
        f"{head}: its {goal.category} objects are not where the instruction says — "
        f"{where_category_is(house, goal.category)} {see}"
    )
