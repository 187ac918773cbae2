"""Simulated perception, issue 14: text prompts with graded similarity, relation verification.

Rates over >= 200 seeded draws per condition, margins far wider than the sampling error (as in
``test_sim_perception.py``, whose scene helpers this file reuses).
"""

from __future__ import annotations

import math
from collections.abc import Iterator
from importlib import resources

import numpy as np
import pytest
import yaml

from sapnav_bt.core.types import (
    RELATION_KINDS,
    Anchor,
    AttributeSpec,
    Episode,
    Goal,
    Granularity,
    HouseRef,
    Observation,
    Pose,
    Relation,
)
from sapnav_bt.core.vocabulary import Vocabulary
from sapnav_bt.perception.sim import (
    SimDetector,
    SimImageTextScorer,
    SimPerceptionConfig,
    SimTargetVerifier,
)
from sapnav_bt.perception.sim.vlm import view_quality
from sapnav_bt.sim.env import SimPrivileged
from sapnav_bt.sim.house import Area, House, Room
from sapnav_bt.sim.relations import relation_holds

from .test_sim_perception import (
    DRAWS,
    E,
    N,
    World,
    _mask_detection,
    box_walls,
    facing,
    hall_house,
    majority,
    obj,
)

S = -math.pi / 2


def lounge_house() -> House:
    """An 8 × 6 m lounge: a sofa facing north, a coffee table in front of it, a desk and a
    side table against the east wall, a bed in the far west corner."""
    objs = [
        obj("sofa", "sofa", "r", 4.0, 0.8, 2.0, 0.9, 0.8, N, colour="grey", material="fabric"),
        obj("table", "coffee table", "r", 4.0, 2.2, 1.0, 0.6, 0.45, N),
        obj("desk", "desk", "r", 6.0, 3.6, 1.2, 0.6, 0.75, math.pi),
        obj("bed", "bed", "r", 1.0, 5.0, 1.6, 2.0, 0.6, E, colour="white"),
    ]
    room = Room(id="r", areas=[Area(type="living room", rects=[(0.0, 0.0, 8.0, 6.0)])])
    return House(rooms=[room], walls=box_walls("r", 0.0, 0.0, 8.0, 6.0), objects=objs)


def episode_with(goal: Goal, seed: int) -> Episode:
    return Episode(
        episode_id=f"p{seed}",
        house=HouseRef(path="test.yaml"),
        start=Pose(x=1.0, y=1.0),
        instruction="Find it",
        granularity=goal.granularity,
        goal=goal,
        target_ids=("x",),
        view_points=((1.0, 1.0),),
        geodesic_distance=1.0,
        seed=seed,
    )


def observe(world: World, pose: Pose, goal: Goal, seed: int = 0, step: int = 0) -> Observation:
    out = world.frame(pose)
    priv = SimPrivileged(
        world.house, world.raster, out.instance, pose, episode_with(goal, seed), stats=out.stats
    )
    return Observation(rgb=out.rgb, depth=out.depth, pose=pose, step=step, privileged=priv)


SOFA_GOAL = Goal(granularity=Granularity.SCENE, category="sofa")


@pytest.fixture(scope="module")
def lounge() -> World:
    return World(lounge_house())


@pytest.fixture
def table_vocabulary(monkeypatch: pytest.MonkeyPatch) -> Iterator[Vocabulary]:
    """The package vocabulary plus a small hierarchy: "table" over coffee / dining table (0.9)
    and desk (0.6). Every module of the simulated perception reads it."""
    text = resources.files("sapnav_bt.core").joinpath("data/vocabulary.yaml").read_text("utf-8")
    data = yaml.safe_load(text)
    cats = data["categories"]
    cats["table"] = {"synonyms": []}
    cats["coffee table"] = {**(cats["coffee table"] or {}), "is_a": {"table": 0.9}}
    cats["dining table"] = {**(cats["dining table"] or {}), "is_a": {"table": 0.9}}
    cats["desk"] = {**(cats["desk"] or {}), "is_a": {"table": 0.6}}
    voc = Vocabulary.from_dict(data, source="test vocabulary")
    import sapnav_bt.perception.sim.detector as det_mod
    import sapnav_bt.perception.sim.evidence as ev_mod
    import sapnav_bt.perception.sim.prompts as pr_mod
    import sapnav_bt.perception.sim.vlm as vlm_mod

    for mod in (det_mod, ev_mod, pr_mod, vlm_mod):
        monkeypatch.setattr(mod, "load_vocabulary", lambda: voc)
    yield voc


# -- text prompts ---------------------------------------------------------------------------

VIEW = facing(4.0, 5.0, 5.5, 2.5)  # the coffee table, the desk and the sofa in view


def fire_rates(
    world: World, pose: Pose, queries: list[str], goal: Goal = SOFA_GOAL
) -> tuple[dict[tuple[str, str], float], dict[tuple[str, str], float]]:
    """Per (label, object id): the rate it was reported and its mean score when reported."""
    det = SimDetector()
    ids = {v: k for k, v in world.raster.object_iid.items()}
    hits: dict[tuple[str, str], list[float]] = {}
    for k in range(DRAWS):
        o = observe(world, pose, goal, seed=11, step=k)
        for d in det.detect(o, queries):
            hits.setdefault((d.label, ids.get(majority(o, d), "?")), []).append(d.score)
    rates = {k: len(v) / DRAWS for k, v in hits.items()}
    scores = {k: float(np.mean(v)) for k, v in hits.items()}
    return rates, scores


def test_broader_prompt_fires_graded(lounge: World, table_vocabulary: Vocabulary) -> None:
    exact, _ = fire_rates(lounge, VIEW, ["coffee table", "desk"])
    broad, broad_scores = fire_rates(lounge, VIEW, ["table"])
    assert exact[("coffee table", "table")] > 0.6 and exact[("desk", "desk")] > 0.6
    # relative to the exact prompts, "table" fires on the coffee table at about 0.9 and on the
    # desk at about 0.6 (its link weights; a confused label keeps its own weight)
    ratio_coffee = broad[("table", "table")] / exact[("coffee table", "table")]
    ratio_desk = broad[("table", "desk")] / exact[("desk", "desk")]
    assert ratio_coffee == pytest.approx(0.9, abs=0.12)
    assert ratio_desk == pytest.approx(0.6, abs=0.12)
    assert ratio_coffee > ratio_desk + 0.15
    _, exact_scores = fire_rates(lounge, VIEW, ["desk"])
    assert broad_scores[("table", "desk")] < exact_scores[("desk", "desk")] - 0.1
    assert not any(obj_id == "sofa" for _, obj_id in broad)  # unrelated: never


def test_prompts_with_the_hierarchy_pick_the_best_phrase(
    lounge: World, table_vocabulary: Vocabulary
) -> None:
    rates, _ = fire_rates(lounge, VIEW, ["table", "coffee table"])
    # both prompts asked: the coffee table is reported as the exact phrase
    assert rates.get(("coffee table", "table"), 0.0) > 0.6
    assert rates.get(("table", "table"), 0.0) < 0.05


def test_perfect_profile_fires_on_what_a_prompt_covers(
    lounge: World, table_vocabulary: Vocabulary
) -> None:
    det = SimDetector(SimPerceptionConfig.profile("perfect"))
    ids = {v: k for k, v in lounge.raster.object_iid.items()}
    o = observe(lounge, VIEW, SOFA_GOAL)
    got = {(d.label, ids[majority(o, d)]) for d in det.detect(o, ["table"])}
    assert got == {("table", "table"), ("table", "desk")}
    got = {(d.label, ids[majority(o, d)]) for d in det.detect(o, ["coffee table"])}
    assert got == {("coffee table", "table")}  # a narrower prompt: not the desk


def test_out_of_vocabulary_phrase_fires_through_its_matches(lounge: World) -> None:
    # the episode's goal maps its phrase to the vocabulary (the simulator's own mapping)
    goal = Goal(
        granularity=Granularity.SCENE, category="loveseat thing", vocabulary_matches=("sofa",)
    )
    exact, _ = fire_rates(lounge, VIEW, ["sofa"], goal)
    phrase, _ = fire_rates(lounge, VIEW, ["loveseat thing"], goal)
    k = ("loveseat thing", "sofa")
    assert phrase[k] == pytest.approx(0.7 * exact[("sofa", "sofa")], abs=0.1)
    # a phrase the goal does not map: the rule parser's reading of its head noun
    headed, _ = fire_rates(lounge, VIEW, ["grey fabric sofa"])
    assert headed[("grey fabric sofa", "sofa")] == pytest.approx(
        0.7 * exact[("sofa", "sofa")], abs=0.1
    )
    # a phrase naming nothing in the vocabulary fires on nothing
    none, _ = fire_rates(lounge, VIEW, ["flibbert"])
    assert none == {}


def test_in_vocabulary_answers_unchanged_by_a_prompt_matcher_without_links(
    lounge: World,
) -> None:
    """Without is_a links a vocabulary prompt fires exactly as before: only on its own
    category (plus confusions / false positives of confusable ones)."""
    rates, _ = fire_rates(lounge, VIEW, ["coffee table"])
    assert {obj_id for _, obj_id in rates} == {"table", "desk"}  # the desk: a confusable


def test_verifier_accepts_what_a_prompt_covers(lounge: World, table_vocabulary: Vocabulary) -> None:
    ver = SimTargetVerifier()
    o0 = observe(lounge, VIEW, SOFA_GOAL)
    desk = _mask_detection(o0, lounge.iid("desk"))
    yes_table = yes_coffee = 0
    for k in range(DRAWS):
        o = observe(lounge, VIEW, SOFA_GOAL, seed=2, step=k)
        yes_table += ver.verify(o, desk, "table").category_match
        yes_coffee += ver.verify(o, desk, "coffee table").category_match
    assert yes_table / DRAWS > 0.8  # a desk is a table
    assert yes_coffee / DRAWS < 0.5  # a sibling: a look-alike, accepted at poor views only
    assert yes_coffee / DRAWS > 0.0


# -- relation verification ------------------------------------------------------------------


def rel(kind: str, *anchors: str, **attrs: str) -> Relation:
    specs = tuple(AttributeSpec(kind=k, value=v) for k, v in attrs.items())
    return Relation(
        relation=kind, anchors=tuple(Anchor(category=a, attributes=specs) for a in anchors)
    )


def test_each_relation_kind_is_judged_by_relation_holds(lounge: World) -> None:
    perfect = SimTargetVerifier(SimPerceptionConfig.profile("perfect"))
    o = observe(lounge, VIEW, SOFA_GOAL)
    table = _mask_detection(o, lounge.iid("table"))
    objs = {x.id: x for x in lounge.house.objects}
    checked = 0
    for kind in RELATION_KINDS:
        if kind in ("between", "in_corner_of"):
            continue
        r = rel(kind, "sofa")
        v = perfect.verify(o, table, "coffee table", (), [r])
        assert len(v.attributes) == 1 and v.attributes[0].attribute.text == r.phrase()
        truth = relation_holds(kind, objs["table"], [objs["sofa"]])
        assert v.attributes[0].holds == truth, kind
        checked += 1
    assert checked == len(RELATION_KINDS) - 2
    between = perfect.verify(o, table, "coffee table", (), [rel("between", "sofa", "desk")])
    assert between.attributes[0].holds == relation_holds(
        "between", objs["table"], [objs["sofa"], objs["desk"]]
    )
    # concretely: the coffee table is in front of and near the sofa, not on it or left of it
    want = {"in_front_of": True, "near": True, "on": False, "left_of": False, "under": False}
    for kind, truth in want.items():
        assert (
            perfect.verify(o, table, "coffee table", (), [rel(kind, "sofa")]).attributes[0].holds
            is truth
        ), kind
    # anchor attributes must hold too: there is a grey sofa, no red one
    assert perfect.verify(
        o, table, "coffee table", (), [rel("near", "sofa", colour="grey")]
    ).accepted
    red = perfect.verify(o, table, "coffee table", (), [rel("near", "sofa", colour="red")])
    assert red.attributes[0].confidence == pytest.approx(0.6)  # unseen: no red sofa in view


def test_relation_anchor_out_of_view_gives_the_unseen_answer(lounge: World) -> None:
    away = facing(4.0, 5.0, 7.5, 3.0)  # the desk ahead, the bed behind the camera
    o0 = observe(lounge, away, SOFA_GOAL)
    desk = _mask_detection(o0, lounge.iid("desk"))
    assert lounge.iid("bed") not in set(np.unique(o0.privileged.instance).tolist())
    for p_yes in (0.0, 1.0):
        cfg = SimPerceptionConfig.from_dict(
            {
                **SimPerceptionConfig.profile("perfect").model_dump(),
                "verifier": {
                    **SimPerceptionConfig.profile("perfect").verifier.model_dump(),
                    "relation_unseen_yes": p_yes,
                },
            }
        )
        ver = SimTargetVerifier(cfg)
        answers = {
            ver.verify(
                observe(lounge, away, SOFA_GOAL, step=k), desk, "desk", (), [rel("near", "bed")]
            )
            .attributes[0]
            .holds
            for k in range(20)
        }
        assert answers == {bool(p_yes)}
    rate = np.mean(
        [
            SimTargetVerifier()
            .verify(
                observe(lounge, away, SOFA_GOAL, step=k), desk, "desk", (), [rel("near", "bed")]
            )
            .attributes[0]
            .holds
            for k in range(DRAWS)
        ]
    )
    assert abs(rate - 0.4) < 0.1


def test_relation_accuracy_rises_with_view_quality(lounge: World) -> None:
    """The coffee table judged "near" (true) and "left of" (false) the sofa from views at many
    distances and angles: right answers are more frequent at good views. The relation curve is
    widened to 0.5–1.0 (from the realistic 0.6–0.92) so that the rise, 0.5 × the spread of
    view quality between the bins (≈ 0.25 here), stands far above the sampling error."""
    base = SimPerceptionConfig().model_dump()
    base["verifier"]["relation"] = {"p_min": 0.5, "p_max": 1.0}
    ver = SimTargetVerifier(SimPerceptionConfig.from_dict(base))
    suff = ver.config.sufficiency
    near, left = rel("near", "sofa"), rel("left_of", "sofa")
    results: list[tuple[float, bool]] = []
    for dist in (1.3, 2.0, 2.8, 3.6):
        for ang in (-1.0, -0.5, 0.0, 0.5, 1.0):
            x = 4.0 + dist * math.sin(ang)
            y = 2.2 + dist * math.cos(ang)
            if not (0.3 < x < 7.7 and 0.3 < y < 5.7):
                continue
            pose = facing(x, y, 4.0, 1.6)
            o0 = observe(lounge, pose, SOFA_GOAL)
            ids = set(np.unique(o0.privileged.instance).tolist())
            if lounge.iid("table") not in ids or lounge.iid("sofa") not in ids:
                continue
            table = _mask_detection(o0, lounge.iid("table"))
            ev = ver.cache.get(o0)
            pt, ps = ev.position(lounge.iid("table")), ev.position(lounge.iid("sofa"))
            assert pt is not None and ps is not None
            q = 0.25 * (sum(view_quality(ev, pt, suff)) + sum(view_quality(ev, ps, suff)))
            for k in range(60):
                o = observe(lounge, pose, SOFA_GOAL, seed=7, step=k)
                v = ver.verify(o, table, "coffee table", (), [near, left])
                results.append((q, v.attributes[0].holds is True))
                results.append((q, v.attributes[1].holds is False))
    qs = np.array([r[0] for r in results])
    ok = np.array([r[1] for r in results])
    lo, hi = qs <= np.quantile(qs, 0.33), qs >= np.quantile(qs, 0.67)
    assert lo.sum() >= 200 and hi.sum() >= 200
    assert qs[hi].mean() > qs[lo].mean() + 0.15
    assert ok[hi].mean() > ok[lo].mean() + 0.06
    assert ok.mean() > 0.7


def test_structured_relations_replace_their_flat_mirror(lounge: World) -> None:
    perfect = SimTargetVerifier(SimPerceptionConfig.profile("perfect"))
    o = observe(lounge, VIEW, SOFA_GOAL)
    table = _mask_detection(o, lounge.iid("table"))
    flat = AttributeSpec(kind="relation", value="sofa", relation="in_front_of")
    colour = AttributeSpec(kind="colour", value="brown")
    v = perfect.verify(o, table, "coffee table", (colour, flat), [rel("in_front_of", "sofa")])
    assert [a.attribute.kind for a in v.attributes] == ["colour", "relation"]
    assert v.accepted
    # a flat relation without structured ones is judged as the relation it names
    old = perfect.verify(o, table, "coffee table", (flat,))
    assert old.attributes[0].holds is True
    assert (
        perfect.verify(
            o, table, "coffee table", (AttributeSpec(kind="relation", value="sofa", relation="on"),)
        )
        .attributes[0]
        .holds
        is False
    )


def test_hall_cup_on_table_holds(tmp_path: object) -> None:
    hall = World(hall_house())
    perfect = SimTargetVerifier(SimPerceptionConfig.profile("perfect"))
    pose = facing(4.2, 4.0, 3.0, 4.0)
    o = observe(hall, pose, SOFA_GOAL)
    cup = _mask_detection(o, hall.iid("cup"))
    assert perfect.verify(o, cup, "cup", (), [rel("on", "coffee table")]).accepted
    assert not perfect.verify(o, cup, "cup", (), [rel("under", "coffee table")]).accepted


def test_image_text_scores_the_target_text_with_the_same_similarity(
    lounge: World, table_vocabulary: Vocabulary
) -> None:
    its = SimImageTextScorer()
    desk_view = facing(4.0, 4.5, 6.0, 3.6)
    o = observe(lounge, desk_view, SOFA_GOAL)
    visible = set(np.unique(o.privileged.instance).tolist())
    assert lounge.iid("desk") in visible and lounge.iid("table") not in visible
    desk = its.clean_score(o, "Seems like there is a desk ahead.")
    table = its.clean_score(o, "Seems like there is a table ahead.")
    bed = its.clean_score(o, "Seems like there is a toilet ahead.")
    assert desk > table > bed  # "table" on a desk: weaker than "desk", far above unrelated


def test_image_text_reads_an_out_of_vocabulary_goal_phrase(lounge: World) -> None:
    its = SimImageTextScorer()
    goal = Goal(
        granularity=Granularity.SCENE, category="loveseat thing", vocabulary_matches=("sofa",)
    )
    o = observe(lounge, VIEW, goal)
    phrase = its.clean_score(o, "Seems like there is a loveseat thing ahead.")
    other = its.clean_score(o, "Seems like there is a flibbert ahead.")
    sofa = its.clean_score(o, "Seems like there is a sofa ahead.")
    assert sofa >= phrase > other + 0.2


def test_an_anchor_in_another_room_is_not_related() -> None:
    """Objects of two rooms are not related (as in the episode ground truth): a sofa in the
    neighbouring open-plan room is in view, yet 'the coffee table near the sofa' is a guess."""
    base = lounge_house()
    objs = [o.model_copy(update={"room": "r2"}) if o.id == "sofa" else o for o in base.objects]
    rooms = [
        Room(id="r", areas=[Area(type="living room", rects=[(0.0, 1.5, 8.0, 6.0)])]),
        Room(id="r2", areas=[Area(type="living room", rects=[(0.0, 0.0, 8.0, 1.5)])]),
    ]
    split = World(House(rooms=rooms, walls=base.walls, objects=objs))
    perfect = SimTargetVerifier(SimPerceptionConfig.profile("perfect"))
    for world, related in ((World(base), True), (split, False)):
        o = observe(world, VIEW, SOFA_GOAL)
        table = _mask_detection(o, world.iid("table"))
        v = perfect.verify(o, table, "coffee table", (), [rel("near", "sofa")])
        if related:
            assert v.attributes[0].holds and v.attributes[0].confidence > 0.9
        else:
            # the unseen answer: yes with relation_unseen_yes, either way at its chance level
            assert round(v.attributes[0].confidence, 6) in (0.4, 0.6)
