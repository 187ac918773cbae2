"""Simulated perception: every noise curve's direction, determinism and the error contract.

Rates are measured over >= 200 seeded draws per condition, with margins far wider than the
sampling error (std of a rate over 200 draws is at most 0.035), so these tests cannot flake:
the draws are seeded, and the margins would hold for any seed.  Scenes are small hand-built
houses rendered at 320×240.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from sapnav_bt.core.config import CameraConfig
from sapnav_bt.core.errors import ConfigError, PerceptionError, UnknownCategoryError
from sapnav_bt.core.types import (
    AttributeSpec,
    Episode,
    Goal,
    Granularity,
    HouseRef,
    Observation,
    Pose,
)
from sapnav_bt.core.vocabulary import load_vocabulary
from sapnav_bt.perception.answers import Detection
from sapnav_bt.perception.sim import (
    EvidenceCache,
    SimDetector,
    SimImageTextScorer,
    SimPerceptionConfig,
    SimRegionMatcher,
    SimRoomClassifier,
    SimSceneEncoder,
    SimSufficiencyScorer,
    SimTargetVerifier,
    make_sim_suite,
    stable_hash,
)
from sapnav_bt.perception.sim.evidence import room_evidence_from_dict
from sapnav_bt.sim.env import SimPrivileged
from sapnav_bt.sim.house import Area, House, HouseObject, Room, Wall
from sapnav_bt.sim.raster import rasterize
from sapnav_bt.sim.render import Renderer, RenderOutput

E, N, W_, S = 0.0, math.pi / 2, math.pi, -math.pi / 2
DRAWS = 300


def obj(
    i: str,
    cat: str,
    room: str,
    x: float,
    y: float,
    w: float,
    d: float,
    top: float,
    yaw: float = 0.0,
    bottom: float = 0.0,
    colour: str = "brown",
    material: str = "wood",
    shape: str = "rectangular",
    on: str | None = None,
    **kw: Any,
) -> HouseObject:
    return HouseObject(
        id=i,
        category=cat,
        room=room,
        x=x,
        y=y,
        width=w,
        depth=d,
        top=top,
        bottom=bottom,
        front_yaw=yaw,
        colour=colour,
        material=material,
        size="medium",
        shape=shape,
        supported_by=on,
        **kw,
    )


def box_walls(prefix: str, x0: float, y0: float, x1: float, y1: float) -> list[Wall]:
    return [
        Wall(id=f"{prefix}_s", x0=x0, y0=y0, x1=x1, y1=y0),
        Wall(id=f"{prefix}_n", x0=x0, y0=y1, x1=x1, y1=y1),
        Wall(id=f"{prefix}_w", x0=x0, y0=y0, x1=x0, y1=y1),
        Wall(id=f"{prefix}_e", x0=x1, y0=y0, x1=x1, y1=y1),
    ]


ROOM_TYPES = ("bedroom", "kitchen", "bathroom", "living room", "office")


def rooms_house() -> House:
    """Five furnished 5 × 5 m rooms in a row (x0 = 5.5 k), each closed by its own walls."""
    rooms, walls, objs = [], [], []
    for k, t in enumerate(ROOM_TYPES):
        r = f"r{k}"
        x0 = 5.5 * k
        rooms.append(Room(id=r, areas=[Area(type=t, rects=[(x0, 0.0, x0 + 5.0, 5.0)])]))
        walls += box_walls(r, x0, 0.0, x0 + 5.0, 5.0)

        def o(
            i: str,
            cat: str,
            x: float,
            *a: Any,
            k: int = k,
            r: str = r,
            x0: float = x0,
            **kw: Any,
        ) -> HouseObject:
            return obj(f"{i}{k}", cat, r, x0 + x, *a, **kw)

        if t == "bedroom":
            objs += [
                o("bed", "bed", 2.5, 4.0, 1.6, 2.0, 0.6, S, colour="white", material="fabric"),
                o("ns1", "nightstand", 1.3, 4.7, 0.5, 0.4, 0.55, S),
                o("ns2", "nightstand", 3.7, 4.7, 0.5, 0.4, 0.55, S),
                o("wardrobe", "wardrobe", 0.35, 1.5, 1.2, 0.6, 2.0, E),
                o("dresser", "dresser", 4.7, 1.2, 1.0, 0.5, 0.9, W_),
            ]
        elif t == "kitchen":
            objs += [
                o("counter", "counter", 2.5, 4.65, 3.0, 0.6, 0.9, S, material="stone"),
                o("stove", "stove", 0.35, 2.5, 0.7, 0.6, 0.9, E, material="metal"),
                o("fridge", "refrigerator", 4.6, 1.0, 0.8, 0.7, 1.8, W_, material="metal"),
                o("island", "kitchen island", 2.5, 1.1, 1.6, 0.9, 0.9, N, material="stone"),
            ]
        elif t == "bathroom":
            objs += [
                o("toilet", "toilet", 4.6, 4.4, 0.4, 0.7, 0.8, W_, material="ceramic"),
                o("tub", "bathtub", 1.0, 4.1, 1.7, 0.8, 0.6, S, material="ceramic"),
                o("sink", "sink", 4.7, 1.5, 0.6, 0.5, 0.9, W_, material="ceramic"),
                o("shower", "shower", 0.5, 0.5, 0.9, 0.9, 2.0, E, material="glass"),
            ]
        elif t == "living room":
            objs += [
                o("sofa", "sofa", 2.5, 4.5, 2.2, 0.9, 0.85, S, colour="blue", material="fabric"),
                o("arm", "armchair", 0.5, 2.5, 0.9, 0.9, 0.9, E, colour="red"),
                o("ctable", "coffee table", 2.5, 3.2, 1.2, 0.6, 0.45, S),
                o("tvstand", "tv stand", 2.5, 0.3, 1.6, 0.45, 0.55, N),
            ]
        else:
            objs += [
                o("desk", "desk", 2.5, 4.6, 1.4, 0.7, 0.75, S),
                o("ochair", "office chair", 2.5, 3.8, 0.6, 0.6, 1.0, N, material="fabric"),
                o("books", "bookshelf", 0.25, 2.5, 1.2, 0.4, 1.9, E),
                o("filing", "filing cabinet", 4.7, 1.0, 0.5, 0.6, 1.0, W_, material="metal"),
            ]
    return House(rooms=rooms, walls=walls, objects=objs)


def hall_house() -> House:
    """An empty 12 × 8 m living room with two red leather armchairs (one half hidden by a box),
    a coffee table with a cup, and a bed in a far corner."""
    objs = [
        obj(
            "arm",
            "armchair",
            "hall",
            10.0,
            2.0,
            0.9,
            0.9,
            0.9,
            W_,
            colour="red",
            material="leather",
        ),
        obj(
            "arm2",
            "armchair",
            "hall",
            10.0,
            6.0,
            0.9,
            0.9,
            0.9,
            W_,
            colour="red",
            material="leather",
        ),
        obj("occ", "box", "hall", 9.1, 5.8, 0.6, 0.5, 1.0, W_),
        obj("table", "coffee table", "hall", 3.0, 4.0, 1.0, 0.6, 0.45, E),
        obj(
            "cup",
            "cup",
            "hall",
            3.0,
            4.0,
            0.08,
            0.08,
            0.55,
            E,
            bottom=0.45,
            on="table",
            shape="round",
            footprint_shape="round",
        ),
        obj("bed", "bed", "hall", 1.2, 7.0, 1.6, 2.0, 0.6, E, colour="white", material="fabric"),
    ]
    room = Room(id="hall", areas=[Area(type="living room", rects=[(0.0, 0.0, 12.0, 8.0)])])
    return House(rooms=[room], walls=box_walls("hall", 0.0, 0.0, 12.0, 8.0), objects=objs)


def episode(seed: int) -> Episode:
    return Episode(
        episode_id=f"e{seed}",
        house=HouseRef(path="test.yaml"),
        start=Pose(x=1.0, y=1.0),
        instruction="Find the sofa",
        granularity=Granularity.SCENE,
        goal=Goal(granularity=Granularity.SCENE, category="sofa"),
        target_ids=("x",),
        view_points=((1.0, 1.0),),
        geodesic_distance=1.0,
        seed=seed,
    )


class World:
    """A house, its raster and a 320×240 renderer; observations carry SimPrivileged."""

    def __init__(self, house: House, width: int = 320, height: int = 240) -> None:
        self.house = house
        self.raster = rasterize(house)
        self.renderer = Renderer(self.raster, CameraConfig(width=width, height=height))
        self._frames: dict[tuple[float, float, float], RenderOutput] = {}

    def frame(self, pose: Pose) -> RenderOutput:
        key = (pose.x, pose.y, pose.yaw)
        if key not in self._frames:
            self._frames[key] = self.renderer.render(pose)
        return self._frames[key]

    def observe(self, pose: Pose, seed: int = 0, step: int = 0) -> Observation:
        out = self.frame(pose)
        priv = SimPrivileged(
            self.house, self.raster, out.instance, pose, episode(seed), stats=out.stats
        )
        return Observation(rgb=out.rgb, depth=out.depth, pose=pose, step=step, privileged=priv)

    def draws(self, pose: Pose, n: int = DRAWS) -> list[Observation]:
        """``n`` observations of one frame that differ only in their seed (step)."""
        return [self.observe(pose, seed=11, step=k) for k in range(n)]

    def iid(self, name: str) -> int:
        return self.raster.object_iid[name]


@pytest.fixture(scope="module")
def hall() -> World:
    return World(hall_house())


@pytest.fixture(scope="module")
def rooms() -> World:
    return World(rooms_house())


def majority(obs: Observation, det: Detection) -> int:
    assert det.mask is not None
    ids = obs.privileged.instance[det.mask]
    return int(np.bincount(ids).argmax())


def report_rates(
    world: World, pose: Pose, queries: list[str], target: str, det: SimDetector | None = None
) -> dict[str, float]:
    """Per label: the fraction of draws in which the target instance was reported so."""
    det = det or SimDetector()
    iid = world.iid(target)
    hits: dict[str, int] = {}
    obs_list = world.draws(pose)
    for o in obs_list:
        for d in det.detect(o, queries):
            if majority(o, d) == iid:
                hits[d.label] = hits.get(d.label, 0) + 1
    return {k: v / len(obs_list) for k, v in hits.items()}


def facing(x: float, y: float, tx: float, ty: float) -> Pose:
    return Pose(x=x, y=y, yaw=math.atan2(ty - y, tx - x))


# -- config and contract --------------------------------------------------------------------


def test_profiles_and_unknown_profile() -> None:
    perfect = SimPerceptionConfig.profile("perfect")
    hard = SimPerceptionConfig.profile("hard")
    real = SimPerceptionConfig.profile("realistic")
    assert real == SimPerceptionConfig(name="realistic")
    assert perfect.detector.confusion_poor == 0.0
    assert hard.detector.r_max < real.detector.r_max <= perfect.detector.r_max
    with pytest.raises(ConfigError, match="hard, perfect, realistic"):
        SimPerceptionConfig.profile("easy")


def test_room_evidence_table_is_validated() -> None:
    voc = load_vocabulary()
    ok = room_evidence_from_dict({"indicativeness": {"couch": {"lounge": 2}}}, voc)
    assert ok.weights[ok.index("sofa"), ok.room_types.index("living room")] == 2.0
    with pytest.raises(ConfigError, match="flibbert"):
        room_evidence_from_dict({"indicativeness": {"flibbert": {"bedroom": 1}}}, voc)
    with pytest.raises(ConfigError, match=r"not in 0\.\.10"):
        room_evidence_from_dict({"indicativeness": {"bed": {"bedroom": -1}}}, voc)


def test_stable_hash_is_process_independent() -> None:
    assert stable_hash("detect|sofa") == stable_hash("detect|sofa")
    assert stable_hash("detect|sofa") == 0x4A16F4386A6E2DFD  # pinned: blake2b, not hash()
    assert stable_hash("a") != stable_hash("b")


def test_needs_sim_privileged(hall: World) -> None:
    o = hall.observe(Pose(x=6.0, y=2.0, yaw=0.0))
    bare = Observation(rgb=o.rgb, depth=o.depth, pose=o.pose)
    det = Detection(label="armchair", score=0.9, box=(0, 0, 10, 10))
    calls: list[Callable[[], object]] = [
        lambda: SimDetector().detect(bare, ["armchair"]),
        lambda: SimRoomClassifier().classify_room([bare]),
        lambda: SimRegionMatcher().match_region([bare], "a red armchair"),
        lambda: SimSufficiencyScorer().score_view(bare, det),
        lambda: SimTargetVerifier().verify(bare, det, "armchair"),
        lambda: SimSceneEncoder().encode(bare),
        lambda: SimImageTextScorer().score(bare, "armchair"),
    ]
    for call in calls:
        with pytest.raises(PerceptionError, match="embedded simulator's observations"):
            call()


def test_out_of_vocabulary_prompt_matches_nothing(hall: World) -> None:
    """A text prompt outside the vocabulary is a prompt like any other (issue 14): one that
    names nothing in the vocabulary fires on nothing and verifies like an unrelated category.
    A region description must still name a category (the region matcher parses it)."""
    o = hall.observe(Pose(x=6.0, y=2.0, yaw=0.0))
    cfg = SimPerceptionConfig.profile("perfect")
    both = SimDetector(cfg).detect(o, ["armchair", "flibbert"])
    alone = SimDetector(cfg).detect(o, ["armchair"])
    assert [d.label for d in both] == [d.label for d in alone] and alone
    assert SimDetector(cfg).detect(o, ["flibbert"]) == []
    arm = _mask_detection(o, hall.iid("arm"))
    assert not SimTargetVerifier(cfg).verify(o, arm, "flibbert").category_match
    assert SimTargetVerifier(cfg).verify(o, arm, "armchair").category_match
    with pytest.raises(UnknownCategoryError):
        SimRegionMatcher().match_region([o], "a shiny thing")


# -- evidence -------------------------------------------------------------------------------


def test_evidence_visible_fraction_and_angle(hall: World) -> None:
    cache = EvidenceCache()
    o = hall.observe(Pose(x=8.5, y=2.0, yaw=0.0))
    ev = cache.get(o)
    i = ev.position(hall.iid("arm"))
    assert i is not None
    assert ev.visible_fraction[i] > 0.8  # unoccluded, in the middle of the image
    assert abs(ev.distance[i] - 1.5) < 1e-6
    assert ev.angle[i] < 0.05  # its front faces the camera
    assert cache.get(o) is ev and cache.hits == 1
    occluded = cache.get(hall.observe(Pose(x=8.5, y=6.0, yaw=0.0)))
    j = occluded.position(hall.iid("arm2"))
    assert j is not None and occluded.visible_fraction[j] < 0.5
    side = cache.get(hall.observe(facing(10.0, 0.5, 10.0, 2.0)))
    k = side.position(hall.iid("arm"))
    assert k is not None and abs(side.angle[k] - math.pi / 2) < 0.05
    assert side.border[k] or side.visible_fraction[k] < 1.0


# -- detector -------------------------------------------------------------------------------


def test_recall_falls_with_distance(hall: World) -> None:
    near = report_rates(hall, Pose(x=8.5, y=2.0, yaw=0.0), ["armchair"], "arm")
    far = report_rates(hall, Pose(x=6.0, y=2.0, yaw=0.0), ["armchair"], "arm")
    assert near.get("armchair", 0.0) > 0.75
    assert far.get("armchair", 0.0) < near.get("armchair", 0.0) - 0.25


def test_recall_falls_with_occlusion(hall: World) -> None:
    clear = report_rates(hall, Pose(x=8.5, y=2.0, yaw=0.0), ["armchair"], "arm")
    hidden = report_rates(hall, Pose(x=8.5, y=6.0, yaw=0.0), ["armchair"], "arm2")
    assert hidden.get("armchair", 0.0) < clear.get("armchair", 0.0) - 0.3


def test_tiny_objects_missed(hall: World) -> None:
    far = report_rates(hall, facing(8.5, 4.0, 3.0, 4.0), ["cup"], "cup")
    assert far == {}  # below the minimum mask size: never detected
    mid = report_rates(hall, facing(5.5, 4.0, 3.0, 4.0), ["cup"], "cup")
    arm = report_rates(hall, facing(7.5, 2.0, 10.0, 2.0), ["armchair"], "arm")
    assert mid.get("cup", 0.0) < arm.get("armchair", 0.0) - 0.3  # small is hard at any distance


def test_confusion_and_false_positives_rise_with_distance(hall: World) -> None:
    qs = ["armchair", "sofa", "chair"]
    near = report_rates(hall, Pose(x=8.5, y=2.0, yaw=0.0), qs, "arm")
    far = report_rates(hall, Pose(x=6.0, y=2.0, yaw=0.0), qs, "arm")

    def wrong_share(r: dict[str, float]) -> float:
        total = sum(r.values())
        return (total - r.get("armchair", 0.0)) / max(total, 1e-9)

    assert wrong_share(far) > wrong_share(near) + 0.1
    fp_near = report_rates(hall, Pose(x=8.5, y=2.0, yaw=0.0), ["sofa"], "arm")
    fp_far = report_rates(hall, Pose(x=6.0, y=2.0, yaw=0.0), ["sofa"], "arm")
    assert fp_far.get("sofa", 0.0) > fp_near.get("sofa", 0.0) + 0.05
    assert report_rates(hall, Pose(x=8.5, y=2.0, yaw=0.0), ["bed"], "arm") == {}


def test_masks_boxes_and_scores(hall: World) -> None:
    det = SimDetector()
    near_scores: list[float] = []
    far_scores: list[float] = []
    for pose, scores in (
        (Pose(x=8.5, y=2.0, yaw=0.0), near_scores),
        (Pose(x=6.0, y=2.0, yaw=0.0), far_scores),
    ):
        for o in hall.draws(pose, 200):
            for d in det.detect(o, ["armchair"]):
                assert d.mask is not None
                truth = o.privileged.instance == hall.iid("arm")
                iou = (d.mask & truth).sum() / (d.mask | truth).sum()
                assert iou > 0.5
                ys, xs = np.nonzero(d.mask)
                assert d.box == (xs.min(), ys.min(), xs.max() + 1, ys.max() + 1)
                scores.append(d.score)
    assert np.mean(near_scores) > np.mean(far_scores) + 0.2


def test_doors_are_detected() -> None:
    rooms = [
        Room(id="a", areas=[Area(type="bedroom", rects=[(0.0, 0.0, 4.0, 4.0)])]),
        Room(id="b", areas=[Area(type="hallway", rects=[(4.0, 0.0, 8.0, 4.0)])]),
    ]
    walls = [
        *box_walls("a", 0.0, 0.0, 4.0, 4.0)[:3],
        *box_walls("b", 4.0, 0.0, 8.0, 4.0)[:2],
        Wall(id="b_e", x0=8.0, y0=0.0, x1=8.0, y1=4.0),
        Wall(id="mid", x0=4.0, y0=0.0, x1=4.0, y1=4.0),
    ]
    from sapnav_bt.sim.house import Door

    house = House(
        rooms=rooms, walls=walls, doors=[Door(id="d", x=4.0, y=2.0, axis="y", rooms=("a", "b"))]
    )
    w = World(house)
    n = 0
    for o in w.draws(Pose(x=1.5, y=2.0, yaw=0.0), 200):
        n += any(d.label == "door" for d in SimDetector().detect(o, ["door"]))
    assert n > 120


# -- room classification --------------------------------------------------------------------


def test_panorama_beats_a_corner_view(rooms: World) -> None:
    rc = SimRoomClassifier()
    pano_ok = single_ok = total = 0
    for k, t in enumerate(ROOM_TYPES):
        cx = 5.5 * k + 2.5
        corners = [
            (0.7, 0.7, -3 * math.pi / 4),
            (4.3, 0.7, -math.pi / 4),
            (4.3, 4.3, math.pi / 4),
            (0.7, 4.3, 3 * math.pi / 4),
        ]
        for s in range(44):
            views = [
                rooms.observe(Pose(x=cx, y=2.5, yaw=j * math.pi / 6), seed=s, step=j)
                for j in range(12)
            ]
            pano_ok += rc.classify_room(views).best == t
            x, y, yaw = corners[s % 4]
            one = rooms.observe(Pose(x=5.5 * k + x, y=y, yaw=yaw), seed=s)
            single_ok += rc.classify_room([one]).best == t
            total += 1
    assert total >= 200
    assert pano_ok / total > 0.85
    assert single_ok / total < 0.4
    assert pano_ok / total > single_ok / total + 0.4


def test_open_plan_view_often_answers_two_types() -> None:
    room = Room(
        id="open",
        areas=[
            Area(type="living room", rects=[(0.0, 0.0, 4.0, 5.0)]),
            Area(type="kitchen", rects=[(4.0, 0.0, 8.0, 5.0)]),
        ],
    )
    objs = [
        obj("sofa", "sofa", "open", 2.0, 4.5, 2.0, 0.9, 0.85, S),
        obj("ct", "coffee table", "open", 2.0, 3.3, 1.0, 0.5, 0.45, S),
        obj("fridge", "refrigerator", "open", 6.0, 4.6, 0.8, 0.7, 1.8, S),
        obj("stove", "stove", "open", 7.0, 4.6, 0.7, 0.6, 0.9, S),
    ]
    w = World(House(rooms=[room], walls=box_walls("open", 0.0, 0.0, 8.0, 5.0), objects=objs))
    rc = SimRoomClassifier()
    both = 0
    for s in range(200):
        ans = rc.classify_room([w.observe(Pose(x=4.0, y=0.6, yaw=N), seed=s)])
        got = {r.room_type for r in ans.room_types}
        both += got == {"living room", "kitchen"}
    assert both / 200 > 0.15


# -- sufficiency and verification -----------------------------------------------------------


def _candidate_views(hall: World) -> list[tuple[Observation, Detection]]:
    """Views of the armchair 'arm' at many distances and angles, with its true mask."""
    out = []
    for dist in (1.2, 2.0, 3.0, 4.5, 6.0):
        for ang in (0.0, 0.5, 1.0, 1.4, 2.0):
            x = 10.0 - dist * math.cos(ang)
            y = 2.0 + dist * math.sin(ang) * (1 if ang < 1.2 else -0.6)
            if not (0.3 < x < 11.7 and 0.3 < y < 7.7):
                continue
            pose = facing(x, y, 10.0, 2.0)
            o = hall.observe(pose)
            m = o.privileged.instance == hall.iid("arm")
            if m.sum() == 0:
                continue
            ys, xs = np.nonzero(m)
            box = (int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1)
            out.append((pose, Detection(label="armchair", score=0.5, box=box, mask=m)))
    return [(hall.observe(p, seed=3, step=k), d) for k in range(14) for p, d in out]


def test_verification_accuracy_rises_with_sufficiency(hall: World) -> None:
    scorer, verifier = SimSufficiencyScorer(), SimTargetVerifier()
    low: list[bool] = []
    high: list[bool] = []
    for o, d in _candidate_views(hall):
        s = scorer.score_view(o, d).score
        right = verifier.verify(o, d, "armchair").category_match
        if s <= 5:
            low.append(right)
        elif s >= 8:
            high.append(right)
    assert len(low) >= 50 and len(high) >= 50
    assert np.mean(high) > np.mean(low) + 0.15
    # the true quality follows distance: a close frontal view beats a far one
    near = hall.observe(Pose(x=8.5, y=2.0, yaw=0.0))
    far = hall.observe(Pose(x=5.0, y=2.0, yaw=0.0))
    dn = _mask_detection(near, hall.iid("arm"))
    df = _mask_detection(far, hall.iid("arm"))
    assert (
        SimSufficiencyScorer(SimPerceptionConfig.profile("perfect")).score_view(near, dn).score
        > SimSufficiencyScorer(SimPerceptionConfig.profile("perfect")).score_view(far, df).score
    )


def _mask_detection(o: Observation, iid: int) -> Detection:
    m = o.privileged.instance == iid
    ys, xs = np.nonzero(m)
    box = (int(xs.min()), int(ys.min()), int(xs.max()) + 1, int(ys.max()) + 1)
    return Detection(label="x", score=0.5, box=box, mask=m)


def test_sufficiency_on_nothing_is_lowest(hall: World) -> None:
    o = hall.observe(Pose(x=6.0, y=2.0, yaw=0.0))
    floor = Detection(label="armchair", score=0.5, box=(0, 200, 40, 240))
    assert SimSufficiencyScorer().true_scores(o, floor) == (1, 1)


def test_colour_easier_than_material_and_confusables(hall: World) -> None:
    verifier = SimTargetVerifier()
    colour = [AttributeSpec(kind="colour", value="red"), AttributeSpec(kind="colour", value="blue")]
    material = [
        AttributeSpec(kind="material", value="leather"),
        AttributeSpec(kind="material", value="wood"),
    ]
    truth = [True, False]
    c_ok, m_ok, sofa_yes, bed_yes = [], [], [], []
    for o, d in _candidate_views(hall):
        v = verifier.verify(o, d, "armchair", [*colour, *material])
        c_ok += [a.holds == t for a, t in zip(v.attributes[:2], truth, strict=True)]
        m_ok += [a.holds == t for a, t in zip(v.attributes[2:], truth, strict=True)]
        sofa_yes.append(verifier.verify(o, d, "sofa").category_match)
        bed_yes.append(verifier.verify(o, d, "bed").category_match)
    assert len(c_ok) >= 400
    assert np.mean(c_ok) > np.mean(m_ok) + 0.05
    assert np.mean(sofa_yes) > np.mean(bed_yes) + 0.05  # a confusable is accepted more often


def test_relation_needs_the_reference_in_view(hall: World) -> None:
    verifier = SimTargetVerifier()
    near_table = AttributeSpec(kind="relation", value="coffee table", relation="near")
    unseen_ok = seen_ok = 0
    # the cup stands on the coffee table (the relation holds); the table is in view here
    cup_view = hall.observe(facing(4.2, 4.0, 3.0, 4.0))
    cup = _mask_detection(cup_view, hall.iid("cup"))
    near_bed = AttributeSpec(kind="relation", value="bed", relation="near")
    arm_view = hall.observe(Pose(x=8.5, y=2.0, yaw=0.0))  # the bed is behind the camera
    arm = _mask_detection(arm_view, hall.iid("arm"))
    for k in range(DRAWS):
        o1 = hall.observe(cup_view.pose, seed=5, step=k)
        seen_ok += verifier.verify(o1, cup, "cup", [near_table]).attributes[0].holds
        o2 = hall.observe(arm_view.pose, seed=5, step=k)
        unseen_ok += not verifier.verify(o2, arm, "armchair", [near_bed]).attributes[0].holds
    assert abs(unseen_ok / DRAWS - 0.5) < 0.15  # near a coin flip (biased to "no")
    assert seen_ok / DRAWS > unseen_ok / DRAWS + 0.15


# -- region matching ------------------------------------------------------------------------


def test_region_matcher(hall: World) -> None:
    rm = SimRegionMatcher()
    near = Pose(x=8.5, y=2.0, yaw=0.0)
    away = Pose(x=8.5, y=2.0, yaw=-N)  # facing the bare south wall

    def rate(pose: Pose, text: str) -> float:
        return float(
            np.mean(
                [
                    rm.match_region([hall.observe(pose, seed=9, step=k)], text).match
                    for k in range(DRAWS)
                ]
            )
        )

    match = rate(near, "a red armchair")
    partial = rate(near, "a blue armchair")
    confusable = rate(near, "a sofa")
    nothing = rate(away, "a red armchair")
    assert match > 0.8
    assert match > partial + 0.4 and match > confusable + 0.4
    assert nothing < 0.15 and partial > nothing


# -- scene encoder and image–text -----------------------------------------------------------


def test_scene_encoder_single_patch_modest_but_above_chance(rooms: World) -> None:
    enc = SimSceneEncoder()
    types = load_vocabulary().room_types
    right = total = 0
    for k, t in enumerate(ROOM_TYPES):
        for j in range(12):
            o = rooms.observe(Pose(x=5.5 * k + 2.5, y=2.5, yaw=j * math.pi / 6), seed=j, step=k)
            pred = enc.encode(o).logits.argmax(axis=2)
            right += int((pred == types.index(t)).sum())
            total += pred.size
    acc = right / total
    assert total >= 600
    assert 2.0 / len(types) < acc < 0.85


def test_image_text_higher_with_target_visible(hall: World) -> None:
    its = SimImageTextScorer()
    seen = [its.score(o, "armchair") for o in hall.draws(Pose(x=8.0, y=2.0, yaw=0.0), 200)]
    unseen = [its.score(o, "armchair") for o in hall.draws(Pose(x=8.0, y=2.0, yaw=-N), 200)]
    assert all(0.0 <= s <= 1.0 for s in seen + unseen)
    assert np.mean(seen) > np.mean(unseen) + 0.3


def test_image_text_context(rooms: World) -> None:
    its = SimImageTextScorer()
    bed_view = rooms.observe(Pose(x=2.5, y=2.0, yaw=N))  # bedroom, looking at the bed
    kit_view = rooms.observe(Pose(x=8.0, y=2.5, yaw=N))  # kitchen
    # a nightstand is expected in a bedroom: context says so even where none is visible
    assert its.clean_score(bed_view, "a towel") < its.clean_score(
        rooms.observe(Pose(x=13.5, y=2.5, yaw=N)), "a towel"
    )
    assert its.clean_score(kit_view, "the kettle in the kitchen") > its.clean_score(
        bed_view, "the kettle in the kitchen"
    )


# -- profiles, determinism, suite -----------------------------------------------------------


def test_perfect_profile_answers_correctly(hall: World, rooms: World) -> None:
    cfg = SimPerceptionConfig.profile("perfect")
    det, rc, ver = SimDetector(cfg), SimRoomClassifier(cfg), SimTargetVerifier(cfg)
    for pose in (Pose(x=8.5, y=2.0, yaw=0.0), Pose(x=4.0, y=2.0, yaw=0.0)):
        for o in hall.draws(pose, 30):
            found = det.detect(o, ["armchair", "sofa", "chair"])
            assert {d.label for d in found} == {"armchair"}
            seen = {hall.iid("arm"), hall.iid("arm2")} & set(np.unique(o.privileged.instance))
            assert {majority(o, d) for d in found} == seen
            d = next(d for d in found if majority(o, d) == hall.iid("arm"))
            v = ver.verify(
                o,
                d,
                "armchair",
                [
                    AttributeSpec(kind="colour", value="red"),
                    AttributeSpec(kind="material", value="wood"),
                ],
            )
            assert v.category_match and [a.holds for a in v.attributes] == [True, False]
            assert not ver.verify(o, d, "sofa").category_match
    for k, t in enumerate(ROOM_TYPES):
        o = rooms.observe(Pose(x=5.5 * k + 2.5, y=2.5, yaw=-N), seed=k)
        assert rc.classify_room([o]).best == t


def test_determinism(hall: World, rooms: World) -> None:
    def answers(seed: int) -> list[Any]:
        cfg = SimPerceptionConfig()
        o = hall.observe(Pose(x=6.0, y=2.0, yaw=0.0), seed=seed, step=4)
        r = rooms.observe(Pose(x=2.5, y=2.5, yaw=0.3), seed=seed, step=4)
        dets = SimDetector(cfg).detect(o, ["armchair", "sofa", "box"])
        d = _mask_detection(o, hall.iid("arm"))
        return [
            [(x.label, x.score, x.box) for x in dets],
            SimRoomClassifier(cfg).classify_room([r]),
            SimRegionMatcher(cfg).match_region([o], "a red armchair"),
            SimSufficiencyScorer(cfg).score_view(o, d),
            SimTargetVerifier(cfg).verify(o, d, "armchair"),
            SimSceneEncoder(cfg).encode(r).logits.tolist(),
            SimImageTextScorer(cfg).score(o, "armchair"),
        ]

    assert answers(1) == answers(1)
    assert answers(1) != answers(2)


class StubParser:
    def parse(self, instruction: str) -> Goal:
        return Goal(granularity=Granularity.SCENE, category="armchair")


def test_make_sim_suite(hall: World) -> None:
    suite = make_sim_suite("hard", parser=StubParser())
    o = hall.observe(Pose(x=8.5, y=2.0, yaw=0.0))
    suite.detect(o, ["armchair"])
    suite.classify_room([o])
    suite.encode_scene(o)
    suite.score_image_text(o, "armchair")
    assert suite.parse("find the armchair").category == "armchair"
    assert suite.stats.total_calls() == 5
    assert isinstance(suite.detector, SimDetector)
    assert suite.detector.config.name == "hard"
    assert suite.detector.cache is suite.verifier.cache  # type: ignore[attr-defined]
    with pytest.raises(ConfigError):
        make_sim_suite("nope", parser=StubParser())
