"""Episodes for the embedded simulator at the four granularities, and episode files.

Instructions follow LangMap's templates (scene "Find the {category}", room "Find the
{category} in the {room}", region "Find the {category} in the {room} that has {description}",
instance "Find the {description}").  Every description is built from the house's own contents
and is true of exactly the episode's targets under the ground truth below:

* room level: the category also exists in rooms of other types;
* region level: the described room has a sibling of the same type that also holds the
  category, and the description ("a red armchair", "a lamp beside the bed") is true of exactly
  one room of that type;
* instance level: several objects of the category exist (counting every category it covers)
  and the description — attributes, a relation to a nearby anchor ("the black cabinet at the
  foot of the bed", "the cup on the white dresser"), or both — is true of exactly one.

The generator checks both, and (given the rule parser) that the instruction it writes parses
back to a goal with the same structured meaning; a description the parser would misread is
not emitted.

**Ground truth** (:class:`GroundTruth`): a goal's category accepts an object whose category
it covers in the vocabulary hierarchy (``Vocabulary.covers``; a category outside the
vocabulary accepts what its ``vocabulary_matches`` cover); attributes compare with the
object's own; each structured relation (``Goal.relations``) must hold
(:func:`sapnav_bt.sim.relations.relation_holds`) towards an anchor in the same room whose
category the anchor's covers and whose attributes hold.  A goal's flat ``relation``
attributes are the mirror of its relations and are judged by them; a goal with flat relation
attributes and no structured relations (episode files written before relations existed) reads
"near" as it always did — centre distance within :data:`RELATION_RADIUS`, any room.

View points are positions on a 0.25 m lattice (as HM3D-OVON's) that are navigable, within
1.0 m of a target's footprint and from which the camera sees enough of it
(``sim/visibility.py``: ray-cast samples of its exposed surface, ``MIN_VIEW_PIXELS``).
Start poses lie 1–30 m geodesic from the nearest view point, most of them in a room that
holds no target.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from itertools import combinations
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from ..core.config import CameraConfig, SapNavConfig
from ..core.errors import EpisodeFileError, UnknownCategoryError
from ..core.records import (
    confine_house_paths,
    read_records,
    relative_house_paths,
    validate_records,
)
from ..core.types import (
    Anchor,
    AttributeSpec,
    Episode,
    Goal,
    Granularity,
    HouseRef,
    Pose,
    Relation,
    adopt_classic_furnishing,
)
from ..core.vocabulary import Vocabulary, load_vocabulary
from .house import House, HouseObject
from .navgrid import NavGrid
from .raster import WorldRaster, rasterize_cached
from .relations import relation_holds
from .visibility import MIN_VIEW_PIXELS, surface_samples, visible_pixels

log = logging.getLogger(__name__)

ATTRIBUTE_KINDS = ("colour", "material", "size", "shape")
WHERE_LIMIT = 8
"""How many matching objects an "unsatisfiable instruction" error lists by name."""
RELATION_RADIUS = 1.5
"""m: centre distance of the first generator's "near the X" — kept only for goals written
before structured relations existed (a flat ``near`` attribute and no ``Goal.relations``)."""
VIEW_POINT_SPACING = 0.25  # m, as HM3D-OVON's view point grid
VIEW_POINT_RADIUS = 1.0  # m from the footprint

GoalParser = Callable[[str], Goal]
"""An instruction parser (``RuleBasedParser().parse``): the simulator may not import the
perception package, so the callers that have one pass it in."""

FLAT_NEAR_PHRASES = frozenset({"near", "next to", "beside", "by", "close to", "near to"})
"""Relation phrases whose flat mirror attribute the rule parser writes as ``near`` whatever
their structured kind (``perception.lexicon.LEGACY_NEAR``; a test checks they agree)."""

_ORDER = {"size": 0, "shape": 1, "colour": 2, "material": 3}  # English adjective order


# -- matching: which objects satisfy a goal (ground truth) ---------------------------------


def _article(phrase: str) -> str:
    return ("an " if phrase[:1] in "aeiou" else "a ") + phrase


def object_room_type(house: House, obj: HouseObject) -> str:
    """The functional room type an object stands in."""
    return house.object_room_type(obj)


def _near(a: HouseObject, b: HouseObject, radius: float = RELATION_RADIUS) -> bool:
    """The first generator's "near": centre distance (legacy goals only, see module doc)."""
    return a.id != b.id and math.hypot(a.x - b.x, a.y - b.y) <= radius


def _mirrors(attr: AttributeSpec, relations: Sequence[Relation]) -> bool:
    """Whether a flat relation attribute is the mirror of one of ``relations``: same anchor
    category (or its first vocabulary match) and the same kind, or ``near`` as the parser
    writes for "next to" / "beside" / "by" (a relation those phrases state implies "near")."""
    for rel in relations:
        if attr.relation != rel.relation and attr.relation not in (None, "near"):
            continue
        for a in rel.anchors:
            if attr.value in (a.category, *a.vocabulary_matches):
                return True
    return False


class GroundTruth:
    """What satisfies goals and region descriptions in one house (answers memoised).

    One instance per house: the episode generator asks it thousands of questions, and each
    relation between two objects is computed once.
    """

    def __init__(self, house: House, vocabulary: Vocabulary | None = None) -> None:
        self.house = house
        self.vocabulary = vocabulary or load_vocabulary()
        self._covers: dict[tuple[str, tuple[str, ...]], frozenset[str]] = {}
        self._relations: dict[tuple[str, str, tuple[str, ...]], bool] = {}
        self._by_room: dict[str, list[HouseObject]] = {}
        self._area_type: dict[str, str] = {}
        for o in house.objects:
            self._by_room.setdefault(o.room, []).append(o)

    def room_type_of(self, obj: HouseObject) -> str:
        """The functional room type ``obj`` stands in (memoised :func:`object_room_type`)."""
        hit = self._area_type.get(obj.id)
        if hit is None:
            hit = self._area_type[obj.id] = object_room_type(self.house, obj)
        return hit

    # -- categories and attributes ------------------------------------------------------
    def covered(self, category: str, matches: Sequence[str] = ()) -> frozenset[str]:
        """The object categories a request for ``category`` accepts: those it covers, or, for
        a phrase outside the vocabulary, those its ``matches`` cover (none without any)."""
        key = (category, tuple(matches))
        hit = self._covers.get(key)
        if hit is not None:
            return hit
        voc = self.vocabulary
        present = {o.category for o in self.house.objects}
        heads = [category] if voc.is_category(category) else [m for m in matches]
        out: set[str] = set()
        for h in heads:
            try:
                out |= {c for c in present if voc.covers(h, c)}
            except UnknownCategoryError:
                continue
        frozen = frozenset(out)
        self._covers[key] = frozen
        return frozen

    def objects_covered(self, category: str, matches: Sequence[str] = ()) -> list[HouseObject]:
        """Every object whose category ``category`` (or its matches) covers."""
        cats = self.covered(category, matches)
        return [o for o in self.house.objects if o.category in cats]

    def room_objects(self, room_id: str) -> list[HouseObject]:
        """The objects of one room."""
        return self._by_room.get(room_id, [])

    @staticmethod
    def own_attribute(obj: HouseObject, attr: AttributeSpec) -> bool:
        """A non-relation attribute: compared with the object's own (kinds the world does not
        model — pattern, state, … — never hold)."""
        return obj.has_attribute(attr.kind, attr.value)  # each of several colours counts

    # -- relations ----------------------------------------------------------------------
    def holds(self, kind: str, target: HouseObject, anchors: Sequence[HouseObject]) -> bool:
        """:func:`~sapnav_bt.sim.relations.relation_holds`, memoised per object ids."""
        key = (kind, target.id, tuple(a.id for a in anchors))
        hit = self._relations.get(key)
        if hit is None:
            hit = relation_holds(kind, target, anchors)
            self._relations[key] = hit
        return hit

    def anchor_fits(self, anchor: Anchor, obj: HouseObject) -> bool:
        """Whether ``obj`` is what ``anchor`` names: a covered category, its attributes hold."""
        if obj.category not in self.covered(anchor.category, anchor.vocabulary_matches):
            return False
        return all(self.attribute(obj, a, legacy=False) for a in anchor.attributes)

    def anchors_for(self, anchor: Anchor, room_id: str) -> list[HouseObject]:
        """The objects of a room that ``anchor`` names."""
        return [o for o in self.room_objects(room_id) if self.anchor_fits(anchor, o)]

    def relation_true(self, relation: Relation, obj: HouseObject) -> bool:
        """Whether ``obj`` stands in ``relation`` to objects of its own room that its anchors
        name (two different ones for ``between``)."""
        if relation.relation == "between":
            a0, a1 = relation.anchors
            firsts = self.anchors_for(a0, obj.room)
            seconds = self.anchors_for(a1, obj.room)
            return any(
                self.holds("between", obj, [a, b])
                for a in firsts
                for b in seconds
                if a.id != b.id and a.id != obj.id and b.id != obj.id
            )
        return any(
            self.holds(relation.relation, obj, [a])
            for a in self.anchors_for(relation.anchors[0], obj.room)
            if a.id != obj.id
        )

    def attribute(self, obj: HouseObject, attr: AttributeSpec, legacy: bool) -> bool:
        """One attribute of a goal; a flat relation attribute is read as a relation to an
        anchor of that category without attributes (``legacy``: the first generator's
        centre-distance "near", for goals without structured relations)."""
        if attr.kind != "relation":
            return self.own_attribute(obj, attr)
        kind = attr.relation or "near"
        if legacy and kind == "near":
            # the first generator's anchor: exactly that category (old files keep meaning it)
            cat = self.vocabulary.canonical_category(attr.value)
            return any(o.category == cat and _near(obj, o) for o in self.house.objects)
        anchor = Anchor(category=attr.value)
        if kind == "between":  # a lone flat "between": the other anchor may be anything
            others = [o for o in self.room_objects(obj.room) if o.id != obj.id]
            return any(
                self.holds("between", obj, [a, b])
                for a in self.anchors_for(anchor, obj.room)
                for b in others
                if a.id != b.id and a.id != obj.id
            )
        return self.relation_true(Relation(relation=kind, anchors=(anchor,)), obj)

    def fits(
        self,
        obj: HouseObject,
        attributes: Sequence[AttributeSpec],
        relations: Sequence[Relation],
    ) -> bool:
        """Whether ``obj`` has every attribute and stands in every relation (flat relation
        attributes that mirror ``relations`` are judged by them)."""
        legacy = not relations
        for a in attributes:
            if a.kind == "relation" and relations and _mirrors(a, relations):
                continue
            if not self.attribute(obj, a, legacy):
                return False
        return all(self.relation_true(r, obj) for r in relations)

    # -- goals and regions --------------------------------------------------------------
    def region_rooms(self, room_type: str, spec: RegionSpec) -> list[str]:
        """Room ids whose ``room_type`` area holds an object fitting ``spec``."""
        out = []
        for room in self.house.rooms:
            if room_type not in room.types:
                continue
            for o in self.room_objects(room.id):
                if self.room_type_of(o) == room_type and spec.matches(o, self):
                    out.append(room.id)
                    break
        return out

    def targets(self, goal: Goal, region: RegionSpec | None = None) -> list[str]:
        """Ids of the objects that satisfy ``goal`` (region goals need the ``RegionSpec``)."""
        objs = self.objects_covered(goal.category, goal.vocabulary_matches)
        if goal.granularity == Granularity.ROOM:
            types = set(goal.room_types)
            objs = [o for o in objs if self.room_type_of(o) in types]
        elif goal.granularity == Granularity.REGION:
            if region is None:
                raise ValueError("region goals need the RegionSpec to be matched")
            assert goal.room_type is not None
            objs = [o for o in objs if self.room_type_of(o) == goal.room_type]
            rooms = set(self.region_rooms(goal.room_type, region))
            objs = [o for o in objs if o.room in rooms]
        return [o.id for o in objs if self.fits(o, goal.attributes, goal.relations)]


def object_has_attribute(house: House, obj: HouseObject, attr: AttributeSpec) -> bool:
    """Whether ``obj`` has ``attr`` in the ground truth (a flat relation attribute: the
    relation towards an object of that category in its room, as :class:`GroundTruth` reads
    it for a goal with structured relations)."""
    return GroundTruth(house).attribute(obj, attr, legacy=False)


@dataclass(frozen=True)
class RegionSpec:
    """What a region description names: a category, optionally with attributes and relations
    to anchors in the same room ("a lamp beside the white bed")."""

    category: str
    attributes: tuple[tuple[str, str], ...] = ()
    relations: tuple[Relation, ...] = ()
    vocabulary_matches: tuple[str, ...] = ()

    def text(self) -> str:
        """The description as it reads in the instruction ("a red armchair")."""
        words = [v for _, v in self.attributes]
        head = _article(" ".join([*words, self.category]))
        rels = [r.text or r.phrase() for r in self.relations]
        return " ".join([head, *rels])

    def matches(self, obj: HouseObject, truth: GroundTruth | None = None) -> bool:
        """Whether an object fits the description (relations need the house's truth)."""
        attrs = tuple(AttributeSpec(kind=k, value=v) for k, v in self.attributes)
        if truth is None:
            if self.relations:
                raise ValueError("a region description with relations needs the GroundTruth")
            voc = load_vocabulary()
            cat_ok = (
                voc.covers(self.category, obj.category)
                if voc.is_category(self.category)
                else any(voc.covers(m, obj.category) for m in self.vocabulary_matches)
            )
            return cat_ok and all(GroundTruth.own_attribute(obj, a) for a in attrs)
        if obj.category not in truth.covered(self.category, self.vocabulary_matches):
            return False
        return truth.fits(obj, attrs, self.relations)

    def as_info(self) -> dict[str, Any]:
        """The structured form stored in an episode's ``info["region_has"]``."""
        out: dict[str, Any] = {"category": self.category, "attributes": dict(self.attributes)}
        if self.relations:
            out["relations"] = [r.model_dump(mode="json") for r in self.relations]
        if self.vocabulary_matches:
            out["vocabulary_matches"] = list(self.vocabulary_matches)
        return out


def rooms_matching_region(house: House, room_type: str, spec: RegionSpec) -> list[str]:
    """Room ids whose ``room_type`` area holds an object fitting ``spec``."""
    return GroundTruth(house).region_rooms(room_type, spec)


def matching_targets(
    house: House,
    goal: Goal,
    region: RegionSpec | None = None,
    truth: GroundTruth | None = None,
) -> list[str]:
    """Ids of the objects that satisfy ``goal`` in the ground truth of ``house``."""
    return (truth or GroundTruth(house)).targets(goal, region)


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
    truth: GroundTruth = field(init=False)

    def __post_init__(self) -> None:
        self.truth = GroundTruth(self.house)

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


RELATION_PHRASES: dict[str, tuple[str, ...]] = {
    "on": ("on", "on top of"),
    "with": ("with",),
    "under": ("under", "underneath"),
    "above": ("above", "over"),
    "below": ("below",),
    "inside": ("inside",),
    "at_foot_of": ("at the foot of",),
    "at_head_of": ("at the head of",),
    "left_of": ("to the left of",),
    "right_of": ("to the right of",),
    "in_front_of": ("in front of",),
    "behind": ("behind",),
    "beside": ("next to", "beside", "by"),
    "against": ("against",),
    "facing": ("facing",),
    "across_from": ("across from", "opposite"),
    "between": ("between",),
    "near": ("near",),
}
"""How the generator writes each relation kind it uses (the rule parser reads every phrase
back to its kind: tested).  ``around`` ("the chair around the table" names no single chair)
and ``in_corner_of`` (its anchor is a room) are never generated."""

P_ATTRIBUTES_ONLY = 0.3
"""Chance an instance description uses attributes alone when it also could use a relation
(LangMap tells most instances apart by relations to nearby objects)."""
P_REGION_RELATION = 0.5
"""Chance a region description states a relation ("a lamp beside the bed") when one fits."""
REDUNDANT_WEIGHT = 0.25
"""Weight of a description with one attribute more than it needs (as people write them)."""
ANCHOR_ATTRIBUTE_WEIGHT = 0.6
"""Weight factor per attribute an anchor needs to pick out one object of its room."""

_FRONTED = frozenset(
    {"bed", "crib", "sofa", "armchair", "desk", "dresser", "wardrobe", "tv stand", "fireplace",
     "sideboard", "bookshelf", "counter", "stove", "refrigerator", "dishwasher",
     "washing machine", "dryer", "toilet", "sink", "bathtub", "piano", "cabinet",
     "filing cabinet", "tool cabinet", "nightstand", "bench", "toy chest", "kitchen island",
     "shoe rack", "tv", "treadmill"}
)  # fmt: skip
"""Furniture with a front a person reads left / right / in front of / behind from."""
_SEATS = frozenset({"sofa", "armchair", "chair", "office chair", "bench", "stool"})
_FACED = frozenset(
    {"tv", "fireplace", "tv stand", "desk", "piano", "computer", "sofa", "armchair", "bed",
     "coffee table", "dining table", "kitchen island", "counter"}
)  # fmt: skip
"""What a seat is said to face (a chair facing the dining table, an armchair facing the tv)."""
_BEDS = frozenset({"bed"})


def _is(voc: Vocabulary, category: str, group: frozenset[str]) -> bool:
    """Whether ``category`` is in ``group`` or a kind of one of its members."""
    return category in group or bool(voc.ancestors(category) & group)


def _floor(o: HouseObject) -> bool:
    return o.supported_by is None and not o.wall_mounted and o.bottom <= 0.05


def natural_relations(truth: GroundTruth, t: HouseObject, a: HouseObject) -> list[str]:
    """The one-anchor relation kinds a person would use to place ``t`` by ``a`` that hold.

    An object resting on another is "on" it (and the support is "with" it); otherwise
    vertical relations, the bed's foot and head, a piece of furniture's left / right / front
    / back, beside, against, a seat facing or across from something; "near" only when
    nothing more specific holds.
    """
    voc = truth.vocabulary
    h = truth.holds
    if h("on", t, [a]):
        return ["on"]
    if h("on", a, [t]) or h("inside", a, [t]):
        return ["with"] if h("with", t, [a]) else []
    if h("inside", t, [a]):
        return ["inside"]
    kinds: list[str] = []
    if h("under", t, [a]):
        kinds.append("under")
    if h("above", t, [a]) and (t.wall_mounted or t.bottom >= a.top + 0.15):
        kinds.append("above")
    if a.wall_mounted and h("below", t, [a]):
        kinds.append("below")
    if kinds:
        return kinds
    bed = _is(voc, a.category, _BEDS) and _floor(a)
    if bed and _floor(t) and h("at_foot_of", t, [a]):
        kinds.append("at_foot_of")
    if bed and not t.wall_mounted and h("at_head_of", t, [a]):
        kinds.append("at_head_of")
    if _is(voc, a.category, _FRONTED) and _floor(a):
        kinds += [k for k in ("left_of", "right_of") if h(k, t, [a])]
        if "at_foot_of" not in kinds and h("in_front_of", t, [a]):
            kinds.append("in_front_of")
        if "at_head_of" not in kinds and h("behind", t, [a]):
            kinds.append("behind")
    if h("beside", t, [a]):
        kinds.append("beside")
    if _floor(t) and _floor(a) and h("against", t, [a]):
        kinds.append("against")
    seat = _floor(t) and _is(voc, t.category, _SEATS)
    if seat and _is(voc, a.category, _FACED) and h("facing", t, [a]):
        kinds.append("facing")
    furn = _FRONTED | _SEATS
    if (
        _floor(t)
        and _floor(a)
        and _is(voc, t.category, furn)
        and _is(voc, a.category, furn)
        and h("across_from", t, [a])
    ):
        kinds.append("across_from")
    if not kinds and h("near", t, [a]):
        kinds.append("near")
    return kinds


def _attribute_specs(obj: HouseObject, kinds: Sequence[str]) -> tuple[AttributeSpec, ...]:
    ks = sorted(kinds, key=_ORDER.__getitem__)
    return tuple(AttributeSpec(kind=k, value=obj.attributes[k]) for k in ks)


def _distinguishing(
    obj: HouseObject, others: Sequence[HouseObject], allow_empty: bool
) -> list[tuple[tuple[str, ...], int]]:
    """Attribute kind combinations (at most two) telling ``obj`` from every one of
    ``others``: those of the smallest size (extra 0) and one larger (extra 1)."""
    sizes = [0, 1, 2] if allow_empty else [1, 2]
    found: list[tuple[tuple[str, ...], int]] = []
    smallest: int | None = None
    for n in sizes:
        if smallest is not None and n > smallest + 1:
            break
        for combo in combinations(ATTRIBUTE_KINDS, n):
            # a distractor with several colours is excluded only if none of them is the target's
            if all(any(not o.has_attribute(k, obj.attributes[k]) for k in combo) for o in others):
                if smallest is None:
                    smallest = n
                found.append((combo, n - smallest))
    return found


def _phrased_relations(
    truth: GroundTruth, target: HouseObject, anchor: HouseObject, rng: np.random.Generator
) -> list[tuple[str, str, Anchor]]:
    """Every natural relation of ``target`` to ``anchor`` with each phrasing of the anchor,
    each worded by one seeded draw among its phrases (instance and region descriptions)."""
    kinds = natural_relations(truth, target, anchor)
    if not kinds:
        return []
    phrasings = _anchor_phrasings(truth, anchor, target)
    out: list[tuple[str, str, Anchor]] = []
    for kind in kinds:
        phrases = RELATION_PHRASES[kind]
        for a in phrasings:
            out.append((kind, phrases[int(rng.integers(len(phrases)))], a))
    return out


def _anchor_phrasings(truth: GroundTruth, a: HouseObject, target: HouseObject) -> list[Anchor]:
    """Ways to name ``a`` so that the phrase picks out one object of its room (the target
    aside): its category, with the fewest attributes that need be added."""
    cats = truth.covered(a.category)
    same = [
        o
        for o in truth.room_objects(a.room)
        if o.id not in (a.id, target.id) and o.category in cats
    ]
    out = []
    for combo, extra in _distinguishing(a, same, allow_empty=True):
        if extra:
            continue
        attrs = _attribute_specs(a, combo)
        text = " ".join([*(x.value for x in attrs), a.category])
        out.append(Anchor(category=a.category, attributes=attrs, text=text))
    return out


def _relation(kind: str, phrase: str, anchors: Sequence[Anchor]) -> Relation:
    """A relation written ``phrase`` (its text as the rule parser keeps it)."""
    if kind == "between":
        text = f"{phrase} the {anchors[0].text} and the {anchors[1].text}"
    elif kind == "with":
        text = f"{phrase} {_article(anchors[0].text)}"
    else:
        text = f"{phrase} the {anchors[0].text}"
    return Relation(relation=kind, anchors=tuple(anchors), text=text)


def _mirror(relation: Relation, phrase: str) -> list[AttributeSpec]:
    """The flat ``relation`` attributes the rule parser writes for ``relation``."""
    kind = "near" if phrase in FLAT_NEAR_PHRASES else relation.relation
    return [
        AttributeSpec(kind="relation", value=a.category, relation=kind) for a in relation.anchors
    ]


@dataclass(frozen=True)
class _Desc:
    """One way to describe an instance: its attributes and at most one relation."""

    kind: str  # "attributes" or the relation kind
    attrs: tuple[AttributeSpec, ...]
    relation: Relation | None
    phrase: str
    weight: float

    def goal_and_text(self, category: str) -> tuple[Goal, str]:
        words = [*(a.value for a in self.attrs), category]
        attrs = list(self.attrs)
        rels: tuple[Relation, ...] = ()
        if self.relation is not None:
            words.append(self.relation.text)
            attrs += _mirror(self.relation, self.phrase)
            rels = (self.relation,)
        goal = Goal(
            granularity=Granularity.INSTANCE,
            category=category,
            attributes=tuple(attrs),
            relations=rels,
        )
        return goal, " ".join(words)


def _pair_relations(
    truth: GroundTruth, t: HouseObject, rng: np.random.Generator
) -> list[tuple[str, str, tuple[Anchor, ...]]]:
    """(kind, phrase, anchors) of every natural relation of ``t`` to objects of its room
    (``between``: two floor-standing objects either side of it)."""
    voc = truth.vocabulary
    own = truth.covered(t.category)
    room = [
        o
        for o in truth.room_objects(t.room)
        if o.id != t.id and o.category not in own and not voc.covers(o.category, t.category)
    ]
    out: list[tuple[str, str, tuple[Anchor, ...]]] = []
    for a in room:
        for kind, phrase, anchor in _phrased_relations(truth, t, a, rng):
            out.append((kind, phrase, (anchor,)))
    if not t.wall_mounted:
        near = [o for o in room if _floor(o) and math.hypot(o.x - t.x, o.y - t.y) <= 3.0]
        for a, b in combinations(near, 2):
            if a.category == b.category or not truth.holds("between", t, [a, b]):
                continue
            pa, pb = _anchor_phrasings(truth, a, t), _anchor_phrasings(truth, b, t)
            if pa and pb:
                out.append(("between", "between", (pa[0], pb[0])))
    return out


def _instance_options(truth: GroundTruth, t: HouseObject, rng: np.random.Generator) -> list[_Desc]:
    """Every valid description of ``t`` (true of it and of no other object its category
    covers, under the ground truth's relation reading), weighted."""
    others = [o for o in truth.objects_covered(t.category) if o.id != t.id]
    out: list[_Desc] = []
    for combo, extra in _distinguishing(t, others, allow_empty=False):
        w = 1.0 if extra == 0 else REDUNDANT_WEIGHT
        out.append(_Desc("attributes", _attribute_specs(t, combo), None, "", w))
    for kind, phrase, anchors in _pair_relations(truth, t, rng):
        rel = _relation(kind, phrase, anchors)
        related = [o for o in others if truth.relation_true(rel, o)]
        n_anchor_attrs = sum(len(a.attributes) for a in anchors)
        for combo, extra in _distinguishing(t, related, allow_empty=True):
            w = (1.0 if extra == 0 else REDUNDANT_WEIGHT) * ANCHOR_ATTRIBUTE_WEIGHT**n_anchor_attrs
            out.append(_Desc(kind, _attribute_specs(t, combo), rel, phrase, w))
    return out


def _pick(
    options: dict[str, list[Any]],
    weights: dict[str, list[float]],
    rng: np.random.Generator,
    p_plain: float,
    plain: str,
) -> tuple[str, int]:
    """A kind (``plain`` with probability ``p_plain`` when there are others, else uniform
    among the rest), then one of its options by weight."""
    kinds = sorted(options)
    rel_kinds = [k for k in kinds if k != plain]
    if plain in options and (not rel_kinds or rng.random() < p_plain):
        k = plain
    else:
        k = rel_kinds[int(rng.integers(len(rel_kinds)))]
    w = np.asarray(weights[k], dtype=np.float64)
    return k, int(rng.choice(len(w), p=w / w.sum()))


def _relation_meaning(relations: Sequence[Relation]) -> list[tuple[Any, ...]]:
    return [
        (
            r.relation,
            tuple(
                (a.category, a.vocabulary_matches, tuple((x.kind, x.value) for x in a.attributes))
                for a in r.anchors
            ),
        )
        for r in relations
    ]


def goal_meaning(goal: Goal) -> tuple[Any, ...]:
    """What a goal says, without its texts: level, category, rooms, region text, attributes
    (flat mirrors included) and relations with their anchors' categories and attributes."""
    return (
        goal.granularity,
        goal.category,
        goal.vocabulary_matches,
        goal.room_types,
        goal.region_description,
        tuple((a.kind, a.value, a.relation) for a in goal.attributes),
        tuple(_relation_meaning(goal.relations)),
    )


def _region_reads_back(spec: RegionSpec, parser: GoalParser) -> bool:
    """Whether the parser reads ``spec``'s text as ``spec`` (category, attributes, relations)."""
    try:
        g = parser("find " + spec.text())
    except ValueError:
        return False
    attrs = tuple((a.kind, a.value) for a in g.attributes if a.kind != "relation")
    return (
        g.category == spec.category
        and g.vocabulary_matches == spec.vocabulary_matches
        and attrs == spec.attributes
        and _relation_meaning(g.relations) == _relation_meaning(spec.relations)
    )


def _reads_back(
    instruction: str, goal: Goal, parser: GoalParser | None, region: RegionSpec | None = None
) -> Goal | None:
    """The goal to store when ``instruction`` parses back to ``goal``'s meaning (the parsed
    one: the reference parse is then the agent's own), ``None`` when it would be misread."""
    if parser is None:
        return goal
    try:
        parsed = parser(instruction)
    except ValueError:
        log.debug("generated instruction %r does not parse", instruction)
        return None
    if goal_meaning(parsed) != goal_meaning(goal):
        log.debug("generated instruction %r parses as %s", instruction, parsed)
        return None
    if region is not None and not _region_reads_back(region, parser):
        log.debug("region description %r parses differently", region.text())
        return None
    return parsed


def _start_pose(
    scene: _Scene,
    targets: Sequence[str],
    rng: np.random.Generator,
    p_other_room: float,
    min_d: float = 1.0,
    max_d: float = 30.0,
) -> tuple[Pose, float] | None:
    sources = [vp for t in targets for vp in scene.view_points[t]]
    field_ = scene.nav.distance_field(sources)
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
        d = field_.value(x, y)
        if min_d <= d <= max_d:
            yaw = float(rng.uniform(-math.pi, math.pi))
            return Pose(x=round(x, 4), y=round(y, 4), yaw=round(yaw, 6)), d
    return None


def _episode_house_ref(house: House, ref: HouseRef | None, furnishing: str) -> HouseRef:
    """How an episode file names ``house``: ``ref``, else its seed (``HouseRef(path="?")``
    for a house with neither); a seed reference always records its furnishing, so the file
    means that house whatever configuration later runs it."""
    if ref is None:
        if house.seed is None:
            return HouseRef(path="?")
        ref = HouseRef(seed=house.seed)
    if ref.seed is not None and ref.furnishing is None:
        ref = ref.model_copy(update={"furnishing": furnishing})
    return ref


def generate_episodes(
    house: House,
    per_level: int,
    seed: int = 0,
    house_ref: HouseRef | None = None,
    config: SapNavConfig | None = None,
    levels: Sequence[Granularity] = tuple(Granularity),
    p_other_room: float = 0.85,
    parser: GoalParser | None = None,
) -> list[Episode]:
    """Up to ``per_level`` episodes per granularity for ``house`` (fewer where impossible).

    ``house_ref`` says how the episode file refers to the house (defaults to its seed).
    ``parser`` (``RuleBasedParser().parse``; the suites and the command line pass it) reads
    every instruction back: one whose parse means something else is not emitted, and the
    stored goal is the parse.  Every description is checked against the ground truth
    (:class:`GroundTruth`) either way.
    """
    cfg = config or SapNavConfig()
    if house_ref is None and house.seed is None:
        raise ValueError("house has no seed: pass house_ref=HouseRef(path=...)")
    house_ref = _episode_house_ref(house, house_ref, cfg.sim.furnishing)
    rng = np.random.default_rng(seed)
    scene = _scene(house, cfg)
    makers: dict[
        Granularity, Callable[[_Scene, np.random.Generator, GoalParser | None], list[_Cand]]
    ]
    makers = {
        Granularity.SCENE: _scene_goals,
        Granularity.ROOM: _room_goals,
        Granularity.REGION: _region_goals,
        Granularity.INSTANCE: _instance_goals,
    }
    episodes: list[Episode] = []
    for level in levels:
        candidates = makers[level](scene, rng, parser)
        candidates = [candidates[i] for i in rng.permutation(len(candidates))]
        if level in (Granularity.INSTANCE, Granularity.REGION):
            p_plain = P_ATTRIBUTES_ONLY if level == Granularity.INSTANCE else 1 - P_REGION_RELATION
            candidates = _spread_kinds(candidates, rng, p_plain)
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


def _cand_kind(cand: _Cand) -> str:
    """The relation kind a candidate's description states ("" for none)."""
    goal, _, _, info = cand
    if goal.relations:
        return goal.relations[0].relation
    rels = info.get("region_has", {}).get("relations")
    return str(rels[0]["relation"]) if rels else ""


def _spread_kinds(cands: list[_Cand], rng: np.random.Generator, p_plain: float) -> list[_Cand]:
    """``cands`` reordered so that the first ones a level takes use every relation kind
    available in turn (a description without a relation with probability ``p_plain`` per
    place): rare kinds (a chair facing the tv, a box at the foot of the bed) get emitted."""
    groups: dict[str, list[_Cand]] = {}
    for c in cands:
        groups.setdefault(_cand_kind(c), []).append(c)
    plain = groups.pop("", [])
    kinds = [k for k in sorted(groups)]
    kinds = [kinds[i] for i in rng.permutation(len(kinds))]
    out: list[_Cand] = []
    turn = 0
    while plain or kinds:
        if plain and (not kinds or rng.random() < p_plain):
            out.append(plain.pop(0))
            continue
        k = kinds[turn % len(kinds)]
        out.append(groups[k].pop(0))
        if groups[k]:
            turn += 1
        else:
            kinds.remove(k)
    return out


def _by_category(scene: _Scene) -> dict[str, list[HouseObject]]:
    out: dict[str, list[HouseObject]] = {}
    for o in scene.house.objects:
        out.setdefault(o.category, []).append(o)
    return out


def _scene_goals(scene: _Scene, rng: np.random.Generator, parser: GoalParser | None) -> list[_Cand]:
    out: list[_Cand] = []
    for cat in sorted(_by_category(scene)):
        goal = Goal(granularity=Granularity.SCENE, category=cat)
        ids = scene.truth.targets(goal)
        targets = scene.reachable(ids)
        if targets and len(targets) == len(ids):
            instruction = _instruction(goal)
            stored = _reads_back(instruction, goal, parser)
            if stored is not None:
                out.append((stored, instruction, targets, {}))
    return out


def _room_goals(scene: _Scene, rng: np.random.Generator, parser: GoalParser | None) -> list[_Cand]:
    out: list[_Cand] = []
    h = scene.house
    for cat in sorted(_by_category(scene)):
        objs = scene.truth.objects_covered(cat)
        types = sorted({object_room_type(h, o) for o in objs})
        if len(types) < 2:
            continue  # the category must also exist in rooms of other types
        for t in types:
            goal = Goal(granularity=Granularity.ROOM, category=cat, room_type=t)
            ids = scene.truth.targets(goal)
            targets = scene.reachable(ids)
            if targets and len(targets) == len(ids):
                instruction = _instruction(goal)
                stored = _reads_back(instruction, goal, parser)
                if stored is not None:
                    out.append((stored, instruction, targets, {}))
    return out


def _region_specs(
    scene: _Scene,
    room_id: str,
    room_type: str,
    contents: Sequence[HouseObject],
    rng: np.random.Generator,
) -> list[RegionSpec]:
    """Descriptions true of room ``room_id`` and of no other room of ``room_type``: an object
    only it holds (with its colour if need be), or an object in a relation to another."""
    truth = scene.truth
    specs: list[RegionSpec] = []
    for o in contents:
        for attrs in ((), (("colour", o.colour),)):
            spec = RegionSpec(o.category, attrs)
            if truth.region_rooms(room_type, spec) == [room_id]:
                specs.append(spec)
                break
    voc = truth.vocabulary
    for o in contents:
        for a in truth.room_objects(room_id):
            if (
                a.id == o.id
                or voc.covers(o.category, a.category)
                or voc.covers(a.category, o.category)
            ):
                continue
            for kind, phrase, anchor in _phrased_relations(truth, o, a, rng):
                spec = RegionSpec(o.category, (), (_relation(kind, phrase, (anchor,)),))
                if truth.region_rooms(room_type, spec) == [room_id]:
                    specs.append(spec)
    return specs


def _region_goals(
    scene: _Scene, rng: np.random.Generator, parser: GoalParser | None
) -> list[_Cand]:
    out: list[_Cand] = []
    h = scene.house
    truth = scene.truth
    voc = truth.vocabulary
    for t in sorted({a.type for r in h.rooms for a in r.areas}):
        rooms = [r for r in h.rooms if t in r.types]
        if len(rooms) < 2:
            continue
        contents = {
            r.id: [o for o in truth.room_objects(r.id) if truth.room_type_of(o) == t] for r in rooms
        }
        for room in rooms:
            siblings = [r for r in rooms if r.id != room.id]
            specs = _region_specs(scene, room.id, t, contents[room.id], rng)
            if not specs:
                continue
            for cat in sorted({o.category for o in contents[room.id]}):
                # the sibling must also hold the category, so the room type alone is not enough
                if not any(voc.covers(cat, o.category) for s in siblings for o in contents[s.id]):
                    continue
                usable = [
                    s
                    for s in specs
                    if not voc.covers(cat, s.category)
                    and not any(voc.covers(cat, a.category) for r in s.relations for a in r.anchors)
                ]
                options: dict[str, list[RegionSpec]] = {}
                for s in usable:
                    options.setdefault(s.relations[0].relation if s.relations else "", []).append(s)
                while options:
                    weights = {k: [1.0] * len(v) for k, v in options.items()}
                    kind, i = _pick(options, weights, rng, 1.0 - P_REGION_RELATION, "")
                    spec = options[kind].pop(i)
                    if not options[kind]:
                        del options[kind]
                    goal = Goal(
                        granularity=Granularity.REGION,
                        category=cat,
                        room_type=t,
                        region_description=spec.text(),
                    )
                    ids = truth.targets(goal, spec)
                    targets = scene.reachable(ids)
                    if not targets or len(targets) != len(ids):
                        continue
                    instruction = _instruction(goal, spec)
                    stored = _reads_back(instruction, goal, parser, spec)
                    if stored is None:
                        continue
                    info = {"region_room_id": room.id, "region_has": spec.as_info()}
                    out.append((stored, instruction, targets, info))
                    break
    return out


def _instance_goals(
    scene: _Scene, rng: np.random.Generator, parser: GoalParser | None
) -> list[_Cand]:
    out: list[_Cand] = []
    truth = scene.truth
    for cat, objs in sorted(_by_category(scene).items()):
        if len(truth.objects_covered(cat)) < 2:
            continue
        for obj in objs:
            if not scene.view_points.get(obj.id):
                continue
            found = _describe_instance(truth, obj, rng, parser)
            if found is not None:
                goal, text = found
                out.append((goal, _instruction(goal, description=text), [obj.id], {}))
    return out


def _describe_instance(
    truth: GroundTruth, obj: HouseObject, rng: np.random.Generator, parser: GoalParser | None
) -> tuple[Goal, str] | None:
    """A description true of ``obj`` alone, sampled among the valid ones (a kind first —
    attributes alone, or one of the relation kinds that fit — then one by weight); each is
    checked against the ground truth and, given a parser, read back."""
    options: dict[str, list[_Desc]] = {}
    for d in _instance_options(truth, obj, rng):
        options.setdefault(d.kind, []).append(d)
    while options:
        weights = {k: [d.weight for d in v] for k, v in options.items()}
        kind, i = _pick(options, weights, rng, P_ATTRIBUTES_ONLY, "attributes")
        d = options[kind].pop(i)
        if not options[kind]:
            del options[kind]
        goal, text = d.goal_and_text(obj.category)
        if truth.targets(goal) != [obj.id]:
            log.debug("description %r is not unique in %s", text, truth.house.name)
            continue
        stored = _reads_back(_instruction(goal, description=text), goal, parser)
        if stored is not None:
            return stored, text
    return None


def region_spec_of(episode: Episode) -> RegionSpec | None:
    """The structured region description stored with a generated region-level episode."""
    has = episode.info.get("region_has")
    if not has:
        return None
    return RegionSpec(
        str(has["category"]),
        tuple(sorted(dict(has.get("attributes", {})).items())),
        tuple(Relation.model_validate(r) for r in has.get("relations", [])),
        tuple(str(m) for m in has.get("vocabulary_matches", [])),
    )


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


def _adopt_old_house_paths(records: list[tuple[str, Any]], path: str | Path) -> None:
    """Episode files written before house paths were relative to the file named them as given
    on the command line: absolute, or relative to the working directory of that run.  Such a
    path that names an existing house file inside the episode file's folder is rewritten, in
    place, to the path relative to that folder (and said in the log); anything else is left
    for :func:`~sapnav_bt.core.records.confine_house_paths` to judge, which refuses a file
    outside the folder as before."""
    root = Path(path).resolve().parent
    for where, rec in records:
        house = rec.get("house") if isinstance(rec, dict) else None
        name = house.get("path") if isinstance(house, dict) else None
        if not isinstance(name, str) or not name.strip() or "\\" in name:
            continue
        p = Path(name)
        if not p.is_absolute() and (".." in p.parts or (root / p).exists()):
            continue  # a relative path under the root (or one the check will refuse)
        try:
            target = p.resolve()
        except (OSError, RuntimeError):
            continue
        if not target.is_file() or not target.is_relative_to(root):
            continue
        rel = target.relative_to(root).as_posix()
        log.warning(
            "%s, %s: house path %r written by an older sapnav (%s); read as %r, relative to "
            "the episode file (save the file again to store it so)",
            path,
            where,
            name,
            "absolute" if p.is_absolute() else "relative to the working directory",
            rel,
        )
        assert isinstance(house, dict)
        house["path"] = rel


def load_episodes(path: str | Path) -> list[Episode]:
    """Read an episode file written by :func:`save_episodes` (or by hand), validated.

    House files are named relative to the episode file's folder and may not leave it
    (:func:`~sapnav_bt.core.records.confine_house_paths`); an older file's absolute or
    working-directory-relative path to a house inside that folder is read as the relative
    path it names (:func:`_adopt_old_house_paths`)."""
    records = read_records(path, "episodes", EpisodeFileError)
    _adopt_old_house_paths(records, path)
    if adopt_classic_furnishing(records):
        log.info("%s: seed houses without 'furnishing' read as classic (an older file)", path)
    episodes = validate_records(
        records, Episode, lambda e: e.episode_id, EpisodeFileError, path, "episode_id"
    )
    return confine_house_paths(records, episodes, EpisodeFileError, path)


# -- episodes from a free instruction ------------------------------------------------------

_RELATION_WORDS = frozenset(
    p.split()[0] for phrases in RELATION_PHRASES.values() for p in phrases
) | {"near", "beside", "under", "above", "below", "between", "behind", "with"}


def region_spec_from_text(description: str, parser: GoalParser | None = None) -> RegionSpec:
    """Read a region description like "a red armchair" into a :class:`RegionSpec`.

    With ``parser`` (``RuleBasedParser().parse``) any description it reads ("a lamp beside
    the white bed"): the category, attributes and relations of its parse.  Without, a
    category with colours only; a description that states a relation then raises
    ``ValueError`` (it would be misread)."""
    if parser is not None:
        g = parser("find " + description)
        attrs = tuple((a.kind, a.value) for a in g.attributes if a.kind != "relation")
        return RegionSpec(g.category, attrs, g.relations, g.vocabulary_matches)
    voc = load_vocabulary()
    words = [
        w for w in description.lower().replace("-", " ").split() if w not in ("a", "an", "the")
    ]
    for i in range(len(words)):
        for n in (3, 2, 1):
            phrase = " ".join(words[i : i + n])
            if len(words[i : i + n]) == n and voc.is_category(phrase):
                rest = words[i + n :]
                if rest and rest[0] in _RELATION_WORDS | {"to", "at", "in", "on", "next", "across"}:
                    raise ValueError(
                        f"region description {description!r} states a relation: reading it "
                        "needs the instruction parser (pass parser=RuleBasedParser().parse)"
                    )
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
    parser: GoalParser | None = None,
) -> Episode:
    """An episode for a user's instruction: targets from the ground truth of ``goal``.

    ``goal`` is the reference parse (evaluation code parses the instruction for it); the
    start pose is drawn as for generated episodes unless given; ``parser`` reads a region
    description with relations. Raises ``ValueError`` when nothing in the house satisfies
    the goal, saying what was not found.
    """
    cfg = config or SapNavConfig()
    scene = _scene(house, cfg)
    region = (
        region_spec_from_text(goal.region_description, parser)
        if goal.granularity == Granularity.REGION and goal.region_description
        else None
    )
    ids = scene.truth.targets(goal, region)
    targets = scene.reachable(ids)
    if not targets:
        raise ValueError(_unsatisfiable(house, instruction, goal, len(ids), region, scene.truth))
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
        info = {"region_has": region.as_info()}
    house_ref = _episode_house_ref(house, house_ref, (config or SapNavConfig()).sim.furnishing)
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


def _unsatisfiable(
    house: House,
    instruction: str,
    goal: Goal,
    n_matching: int,
    region: RegionSpec | None = None,
    truth: GroundTruth | None = None,
) -> str:
    """Why nothing in ``house`` fits ``instruction``, in plain words, with what it has: no
    such object, not in that room or area, not with those attributes, or not in that
    relation."""
    from .describe import category_summary, where_category_is

    truth = truth or GroundTruth(house)
    head = f"nothing in {house.name} satisfies {instruction!r}"
    see = f"(`sapnav sim show {house.seed if house.seed is not None else house.name} --list` "
    see += "lists every room and object)"
    if n_matching:
        return (
            f"{head}: {n_matching} object(s) fit it, but none has a view point — a navigable "
            "spot within 1 m of the object from which the camera sees it, where a STOP would "
            f"count as a success (it may stand out of reach or out of sight) {see}"
        )
    objs = truth.objects_covered(goal.category, goal.vocabulary_matches)
    if not objs:
        note = ""
        if not truth.vocabulary.is_category(goal.category):
            read_as = ", ".join(goal.vocabulary_matches)
            note = (
                f" (not in the simulator's vocabulary; read as {read_as})"
                if goal.vocabulary_matches
                else " (not in the simulator's vocabulary, and no category of it fits)"
            )
        return f"{head}: it has no {goal.category!r}{note}; it has {category_summary(house)} {see}"
    # the named category first, then the kinds it covers; a dense house can hold a dozen
    # shampoos under "bottle", so the list stops at WHERE_LIMIT (the --list shows them all)
    kinds = sorted({o.category for o in objs}, key=lambda c: (c != goal.category, c))
    places = [p for c in kinds if (w := where_category_is(house, c)) for p in w.split("; ")]
    where = "; ".join(places[:WHERE_LIMIT]) + (
        f"; … and {len(places) - WHERE_LIMIT} more" if len(places) > WHERE_LIMIT else ""
    )
    in_place = list(objs)
    if goal.granularity in (Granularity.ROOM, Granularity.REGION):
        types = set(goal.room_types)
        in_place = [o for o in objs if object_room_type(house, o) in types]
        if goal.granularity == Granularity.REGION and in_place and region is not None:
            assert goal.room_type is not None
            rooms = set(truth.region_rooms(goal.room_type, region))
            if not rooms:
                return (
                    f"{head}: no {goal.room_type} has {region.text()}; its {goal.category} "
                    f"objects: {where} {see}"
                )
            in_place = [o for o in in_place if o.room in rooms]
    misplaced = f"{head}: its {goal.category} objects are not where the instruction says"
    if not in_place:
        return f"{misplaced} — {where} {see}"
    own = [a for a in goal.attributes if a.kind != "relation"]
    with_attrs = [o for o in in_place if all(truth.own_attribute(o, a) for a in own)]
    if not with_attrs:
        said = " ".join(a.phrase() for a in own)
        return f"{head}: no {goal.category} there is {said} — {where} {see}"
    for rel in goal.relations:
        if not any(truth.relation_true(rel, o) for o in with_attrs):
            return f"{head}: no {goal.category} there stands {rel.phrase()} — {where} {see}"
    return f"{misplaced} — {where} {see}"
