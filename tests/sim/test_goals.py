"""Goals with the vocabulary hierarchy and relations: what satisfies them (ground truth), and
the generator's descriptions, true of exactly one object or area and read back by the parser."""

from __future__ import annotations

import json
import shutil
from collections import Counter
from functools import cache
from importlib import resources
from pathlib import Path
from typing import Any

import pytest
import yaml

from sapnav_bt.core.types import Anchor, AttributeSpec, Episode, Goal, Granularity, Relation
from sapnav_bt.core.vocabulary import Vocabulary, load_vocabulary
from sapnav_bt.perception import lexicon
from sapnav_bt.perception.parser import RuleBasedParser
from sapnav_bt.sim import episodes as episodes_mod
from sapnav_bt.sim.episodes import (
    FLAT_NEAR_PHRASES,
    RELATION_PHRASES,
    GroundTruth,
    RegionSpec,
    episode_for_goal,
    generate_episodes,
    goal_meaning,
    load_episodes,
    matching_targets,
    object_has_attribute,
    region_spec_from_text,
    region_spec_of,
    rooms_matching_region,
    save_episodes,
)
from sapnav_bt.sim.generator import GeneratorConfig, generate_house
from sapnav_bt.sim.house import Area, House, HouseObject, Room, save_house
from sapnav_bt.sim.relations import relation_holds

P = RuleBasedParser()


def _obj(oid: str, cat: str, x: float, y: float, **kw: Any) -> HouseObject:
    base: dict[str, Any] = dict(
        id=oid,
        category=cat,
        room=kw.pop("room", "bed_1"),
        x=x,
        y=y,
        width=0.5,
        depth=0.5,
        top=0.8,
        colour="white",
        material="wood",
        size="medium",
        shape="square",
    )
    base.update(kw)
    return HouseObject(**base)


def _bedrooms() -> House:
    """Two bedrooms (0..5 and 6..11 in x): a bed each; cabinets at the foot of one bed and
    beside the other; lamps on nightstands of two colours; a rug and a chair."""
    rooms = [
        Room(id="bed_1", areas=[Area(type="bedroom", rects=[(0.0, 0.0, 5.0, 5.0)])]),
        Room(id="bed_2", areas=[Area(type="bedroom", rects=[(6.0, 0.0, 11.0, 5.0)])]),
    ]
    objs = [
        # bed_1: a bed against the top wall, foot facing -y (front_yaw -pi/2)
        _obj("bed_a", "bed", 2.5, 3.9, width=1.6, depth=2.0, top=0.5, front_yaw=-1.5708),
        _obj("cab_foot", "cabinet", 2.5, 2.3, width=0.8, depth=0.4, colour="black"),
        _obj("cab_far", "cabinet", 0.4, 0.4, width=0.6, depth=0.4, colour="black"),
        _obj("ns_white", "nightstand", 1.2, 4.5, width=0.45, depth=0.4, top=0.55),
        _obj("ns_brown", "nightstand", 3.8, 4.5, width=0.45, depth=0.4, top=0.55, colour="brown"),
        _obj(
            "lamp_w",
            "lamp",
            1.2,
            4.5,
            width=0.2,
            depth=0.2,
            bottom=0.55,
            top=0.9,
            supported_by="ns_white",
        ),
        _obj(
            "lamp_b",
            "lamp",
            3.8,
            4.5,
            width=0.2,
            depth=0.2,
            bottom=0.55,
            top=0.9,
            supported_by="ns_brown",
        ),
        _obj("sofa", "sofa", 4.3, 1.0, width=1.4, depth=0.8),
        _obj("armchair", "armchair", 1.5, 1.0, width=0.8, depth=0.8),
        _obj("stool_mid", "stool", 2.9, 1.0, width=0.4, depth=0.4, top=0.45),
        # bed_2
        _obj("bed_b", "bed", 8.5, 3.9, width=1.6, depth=2.0, top=0.5, front_yaw=-1.5708),
        _obj("cab_side", "cabinet", 10.0, 4.3, width=0.6, depth=0.4, colour="black", room="bed_2"),
        _obj("rug", "rug", 8.5, 1.5, width=1.2, depth=0.8, top=0.01, room="bed_2"),
        _obj(
            "cup_rug",
            "cup",
            8.5,
            1.5,
            width=0.1,
            depth=0.1,
            bottom=0.01,
            top=0.12,
            supported_by="rug",
            room="bed_2",
        ),
    ]
    for o in objs:
        if o.x > 6.0 and o.room != "bed_2":
            objs[objs.index(o)] = o.model_copy(update={"room": "bed_2"})
    return House(name="two-bedrooms", rooms=rooms, objects=objs)


def _goal(category: str, *attrs: AttributeSpec, relations: tuple[Relation, ...] = ()) -> Goal:
    return Goal(
        granularity=Granularity.INSTANCE,
        category=category,
        attributes=tuple(attrs),
        relations=relations,
    )


def _rel(kind: str, *anchors: str, attrs: tuple[AttributeSpec, ...] = ()) -> Relation:
    return Relation(
        relation=kind,
        anchors=tuple(
            Anchor(category=a, attributes=attrs if i == 0 else ()) for i, a in enumerate(anchors)
        ),
    )


BLACK = AttributeSpec(kind="colour", value="black")


# -- ground truth ---------------------------------------------------------------------------


def test_a_relation_picks_the_instance_the_attributes_cannot() -> None:
    h = _bedrooms()
    # three black cabinets: the colour alone matches all three
    assert sorted(matching_targets(h, _goal("cabinet", BLACK))) == [
        "cab_far",
        "cab_foot",
        "cab_side",
    ]
    foot = _goal("cabinet", BLACK, relations=(_rel("at_foot_of", "bed"),))
    assert matching_targets(h, foot) == ["cab_foot"]
    # the parser's goal for the sentence means the same
    parsed = P.parse("Find the black cabinet at the foot of the bed")
    assert matching_targets(h, parsed) == ["cab_foot"]


def test_anchor_attributes_must_hold_of_the_anchor() -> None:
    h = _bedrooms()
    white = AttributeSpec(kind="colour", value="white")
    brown = AttributeSpec(kind="colour", value="brown")
    assert sorted(matching_targets(h, _goal("lamp", relations=(_rel("on", "nightstand"),)))) == [
        "lamp_b",
        "lamp_w",
    ]
    on_white = _goal("lamp", relations=(_rel("on", "nightstand", attrs=(white,)),))
    on_brown = _goal("lamp", relations=(_rel("on", "nightstand", attrs=(brown,)),))
    assert matching_targets(h, on_white) == ["lamp_w"]
    assert matching_targets(h, on_brown) == ["lamp_b"]
    assert matching_targets(h, P.parse("Find the lamp on the brown nightstand")) == ["lamp_b"]
    red = AttributeSpec(kind="colour", value="red")
    assert (
        matching_targets(h, _goal("lamp", relations=(_rel("on", "nightstand", attrs=(red,)),)))
        == []
    )


def test_between_needs_two_different_anchors_either_side() -> None:
    h = _bedrooms()
    goal = _goal("stool", relations=(_rel("between", "armchair", "sofa"),))
    assert matching_targets(h, goal) == ["stool_mid"]
    assert matching_targets(h, P.parse("Find the stool between the armchair and the sofa")) == [
        "stool_mid"
    ]
    assert matching_targets(h, _goal("stool", relations=(_rel("between", "sofa", "sofa"),))) == []


def test_anchors_are_in_the_targets_room() -> None:
    """A lamp 0.3 m from a bed on the other side of a wall is not "beside the bed"."""
    rooms = [
        Room(id="a", areas=[Area(type="bedroom", rects=[(0.0, 0.0, 3.0, 3.0)])]),
        Room(id="b", areas=[Area(type="office", rects=[(3.0, 0.0, 6.0, 3.0)])]),
    ]
    objs = [
        _obj("lamp_a", "lamp", 2.8, 1.5, room="a", width=0.3, depth=0.3),
        _obj("bed_b", "bed", 4.1, 1.5, room="b", width=1.6, depth=1.6, top=0.5),
        _obj("lamp_b", "lamp", 5.6, 1.5, room="b", width=0.3, depth=0.3),
    ]
    h = House(name="wall", rooms=rooms, objects=objs)
    beside_bed = _goal("lamp", relations=(_rel("beside", "bed"),))
    near_bed = _goal("lamp", relations=(_rel("near", "bed"),))
    assert relation_holds("beside", h.object("lamp_a"), [h.object("bed_b")])  # geometry alone
    assert matching_targets(h, beside_bed) == []
    assert matching_targets(h, near_bed) == ["lamp_b"]


def test_the_flat_mirror_agrees_with_the_structured_relation() -> None:
    h = _bedrooms()
    truth = GroundTruth(h)
    for text in (
        "Find the lamp on the nightstand",
        "Find the black cabinet at the foot of the bed",
        "Find the cup on the rug",
        "Find the cabinet next to the bed",
    ):
        g = P.parse(text)
        flat_only = g.model_copy(update={"relations": ()})
        structured = truth.targets(g)
        # the flat attributes alone (anchor attributes dropped) accept at least as much
        if all(a.relation != "near" for a in g.attributes if a.kind == "relation"):
            assert set(structured) <= set(truth.targets(flat_only)), text
        for o in h.objects:
            for a in g.attributes:
                if a.kind == "relation" and a.relation != "near" and o.id in structured:
                    assert object_has_attribute(h, o, a), (text, o.id)


def test_old_goals_without_relations_keep_the_centre_distance_near() -> None:
    """A goal of an episode file written before structured relations (a flat "near", no
    ``relations``) means what it meant: centre distance within RELATION_RADIUS."""
    h = _bedrooms()
    near_bed = AttributeSpec(kind="relation", value="bed", relation="near")
    old = _goal("cabinet", near_bed)
    # cab_foot's centre is 1.6 m from bed_a's: its footprint gap is 0.4 m (near), the old
    # 1.5 m centre radius is not met
    assert "cab_foot" not in matching_targets(h, old)
    new = _goal("cabinet", near_bed, relations=(_rel("near", "bed"),))
    assert "cab_foot" in matching_targets(h, new)


def test_old_near_goals_match_what_the_first_generator_matched() -> None:
    """The first generator's definition (copied here): an instance of the category whose
    centre is within 1.5 m of another object of the reference category, anywhere."""
    import math

    house = generate_house(5, GeneratorConfig(furnishing="classic"))  # the first world
    cats = sorted({o.category for o in house.objects})
    voc = load_vocabulary()
    n = 0
    for cat in cats:
        if any(c != cat and voc.covers(cat, c) for c in cats):
            continue  # "cabinet" now also means a wardrobe: targets follow the hierarchy
        for ref in cats:
            if ref == cat:
                continue
            attr = AttributeSpec(kind="relation", value=ref, relation="near")
            old = [
                o.id
                for o in house.objects
                if o.category == cat
                and any(
                    r.category == ref and r.id != o.id and math.hypot(o.x - r.x, o.y - r.y) <= 1.5
                    for r in house.objects
                )
            ]
            assert matching_targets(house, _goal(cat, attr)) == old, (cat, ref)
            n += bool(old)
    assert n >= 20


def test_recorded_dev_episodes_still_mean_their_targets() -> None:
    """Every instance episode of a recorded dev run of suite version 1 (written by the first
    generator) is matched by exactly its stored targets."""
    root = Path(__file__).resolve().parents[2]
    files = [  # runs of suite version 1 (the first generator); suite.json says the version
        f
        for f in sorted(root.glob("results/dev*/episodes.jsonl"))
        if not (f.parent / "suite.json").is_file()
        or json.loads((f.parent / "suite.json").read_text(encoding="utf-8")).get("version") == 1
    ]
    if not files:
        pytest.skip("no recorded dev run")
    eps = [e for e in load_episodes(files[-1]) if e.granularity == Granularity.INSTANCE]
    houses: dict[int, House] = {}
    n = 0
    for e in eps[:40]:
        assert e.house.seed is not None
        assert e.house.furnishing == "classic"  # a file from before the field
        h = houses.setdefault(
            e.house.seed, generate_house(e.house.seed, GeneratorConfig(furnishing="classic"))
        )
        ids = matching_targets(h, e.goal)
        reachable = [i for i in ids if i in e.target_ids]
        assert reachable == list(e.target_ids), e.instruction
        n += 1
    assert n >= 10


def _hierarchy() -> Vocabulary:
    """The package vocabulary with "cabinet" covering filing and tool cabinets, and a "seat"
    covering chairs, armchairs, sofas, stools and benches."""
    text = resources.files("sapnav_bt.core").joinpath("data/vocabulary.yaml").read_text()
    data = yaml.safe_load(text)
    cats = data["categories"]
    for c in ("filing cabinet", "tool cabinet"):
        cats[c] = {**(cats[c] or {}), "is_a": {"cabinet": 0.8}}
    cats["seat"] = {"synonyms": []}
    for c in ("chair", "armchair", "sofa", "stool", "bench", "office chair"):
        cats[c] = {**(cats[c] or {}), "is_a": ["seat"]}
    return Vocabulary.from_dict(data, source="test hierarchy")


def test_the_hierarchy_decides_what_a_category_and_an_anchor_accept() -> None:
    h = _bedrooms()
    voc = _hierarchy()
    truth = GroundTruth(h, voc)
    seat = Goal(granularity=Granularity.SCENE, category="seat")
    assert sorted(truth.targets(seat)) == ["armchair", "sofa", "stool_mid"]
    # an anchor "seat" accepts the armchair and the sofa
    between = _goal("stool", relations=(_rel("between", "seat", "seat"),))
    assert truth.targets(between) == ["stool_mid"]
    # the package vocabulary has its own "seat" (issue 14's 227 categories): the same answer
    assert GroundTruth(h).targets(between) == ["stool_mid"]
    # a phrase outside the vocabulary accepts what its matches cover
    oov = Goal(granularity=Granularity.SCENE, category="reading seat", vocabulary_matches=("seat",))
    assert sorted(truth.targets(oov)) == ["armchair", "sofa", "stool_mid"]
    none = Goal(granularity=Granularity.SCENE, category="hammock")
    assert truth.targets(none) == []


def test_generated_instances_count_every_object_their_category_covers(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    voc = _hierarchy()
    monkeypatch.setattr(episodes_mod, "load_vocabulary", lambda: voc)
    checked = 0
    for seed in (0, 4, 7, 8):  # classic houses with cabinets and a filing cabinet
        house = generate_house(seed, GeneratorConfig(furnishing="classic"))
        truth = GroundTruth(house, voc)
        cabinets = {o.id for o in house.objects if voc.covers("cabinet", o.category)}
        assert any(house.object(i).category == "filing cabinet" for i in cabinets)
        assert {o.id for o in truth.objects_covered("cabinet")} == cabinets
        for ep in generate_episodes(house, 8, seed=seed, parser=P.parse):
            assert truth.targets(ep.goal, region_spec_of(ep)) == list(ep.target_ids) or (
                ep.granularity != Granularity.INSTANCE
            ), ep.instruction
            if ep.goal.category != "cabinet":
                continue
            checked += 1
            if ep.granularity == Granularity.SCENE:  # "Find the cabinet": filing cabinets too
                assert set(ep.target_ids) == cabinets
            if ep.granularity == Granularity.INSTANCE:  # unique among cabinets of every kind
                assert truth.targets(ep.goal) == list(ep.target_ids)
                assert GroundTruth(house, voc).targets(ep.goal) == list(ep.target_ids)
    assert checked >= 2


def test_region_relations_are_checked_against_the_room() -> None:
    h = _bedrooms()
    spec = RegionSpec(
        "lamp",
        (),
        (_rel("on", "nightstand", attrs=(AttributeSpec(kind="colour", value="brown"),)),),
    )
    assert rooms_matching_region(h, "bedroom", spec) == ["bed_1"]
    assert rooms_matching_region(h, "bedroom", RegionSpec("cup", (), (_rel("on", "rug"),))) == [
        "bed_2"
    ]
    assert rooms_matching_region(h, "bedroom", RegionSpec("cabinet")) == ["bed_1", "bed_2"]
    read = region_spec_from_text("a lamp on the brown nightstand", P.parse)
    assert rooms_matching_region(h, "bedroom", read) == ["bed_1"]
    with pytest.raises(ValueError, match="needs the instruction parser"):
        region_spec_from_text("a lamp on the brown nightstand")
    assert region_spec_from_text("a red armchair") == RegionSpec("armchair", (("colour", "red"),))


# -- the generator --------------------------------------------------------------------------


def test_every_relation_phrase_reads_back_as_its_kind() -> None:
    for kind, phrases in RELATION_PHRASES.items():
        for phrase in phrases:
            anchors = "the sofa and the lamp" if kind == "between" else "the sofa"
            g = P.parse(f"Find the red chair {phrase} {anchors}")
            assert [r.relation for r in g.relations] == [kind], phrase
            flat = {a.relation for a in g.attributes if a.kind == "relation"}
            assert flat == {"near" if phrase in FLAT_NEAR_PHRASES else kind}, phrase
    # the parser's list of phrases it mirrors as "near" is the generator's
    assert FLAT_NEAR_PHRASES == lexicon.LEGACY_NEAR


@cache
def _generated(seed: int) -> tuple[House, tuple[Episode, ...]]:
    house = generate_house(seed)
    return house, tuple(generate_episodes(house, 8, seed=seed, parser=P.parse))


def _check_houses(seeds: range) -> tuple[int, int, Counter[str], int, int, Counter[str]]:
    n_inst = n_rel = n_reg = n_reg_rel = 0
    kinds: Counter[str] = Counter()
    region_kinds: Counter[str] = Counter()
    for seed in seeds:
        house, eps = _generated(seed)
        truth = GroundTruth(house)
        for ep in eps:
            parsed = P.parse(ep.instruction)
            assert goal_meaning(parsed) == goal_meaning(ep.goal), ep.instruction
            if ep.granularity == Granularity.INSTANCE:
                n_inst += 1
                assert truth.targets(ep.goal) == list(ep.target_ids), ep.instruction
                if ep.goal.relations:
                    n_rel += 1
                    kinds[ep.goal.relations[0].relation] += 1
            elif ep.granularity == Granularity.REGION:
                n_reg += 1
                spec = region_spec_of(ep)
                assert spec is not None and ep.goal.room_type is not None
                assert truth.region_rooms(ep.goal.room_type, spec) == [ep.info["region_room_id"]]
                assert region_spec_from_text(ep.goal.region_description or "", P.parse) == spec
                assert sorted(truth.targets(ep.goal, spec)) == sorted(ep.target_ids)
                if spec.relations:
                    n_reg_rel += 1
                    region_kinds[spec.relations[0].relation] += 1
    return n_inst, n_rel, kinds, n_reg, n_reg_rel, region_kinds


def test_generated_descriptions_are_true_of_exactly_one_and_read_back() -> None:
    n_inst, n_rel, kinds, n_reg, n_reg_rel, _ = _check_houses(range(0, 4))
    assert n_inst >= 20 and n_rel >= 0.4 * n_inst
    assert len(kinds) >= 5
    assert n_reg >= 10 and n_reg_rel >= 3


@pytest.mark.slow
def test_over_many_houses_every_description_is_unique_and_every_relation_kind_occurs(
    capsys: pytest.CaptureFixture[str],
) -> None:
    n_inst, n_rel, kinds, n_reg, n_reg_rel, region_kinds = _check_houses(range(0, 24))
    with capsys.disabled():
        print(
            f"\n24 houses: {n_inst} instance goals, {n_rel} with a relation "
            f"({n_rel / n_inst:.0%}): {dict(kinds.most_common())}; {n_reg} region goals, "
            f"{n_reg_rel} with a relation: {dict(region_kinds.most_common())}"
        )
    assert n_rel >= 0.5 * n_inst and n_reg_rel >= 0.3 * n_reg
    # of the 18 kinds the generator writes, nothing stands inside furniture in generated
    # houses yet, and "behind" a piece of furniture is rare: the others all occur
    assert len(set(kinds) | set(region_kinds)) >= 15, sorted(set(kinds) | set(region_kinds))
    assert set(kinds) | set(region_kinds) <= set(RELATION_PHRASES)


def test_the_constructed_goal_is_the_parse_without_a_parser() -> None:
    house = generate_house(2)
    without = generate_episodes(house, 6, seed=2)
    with_parser = generate_episodes(house, 6, seed=2, parser=P.parse)
    assert [e.model_dump() for e in without] == [e.model_dump() for e in with_parser]


def test_a_description_the_parser_misreads_is_not_emitted() -> None:
    house = generate_house(1)

    def misreads_relations(text: str) -> Goal:
        g = P.parse(text)
        return g.model_copy(update={"relations": ()}) if g.relations else g

    eps = generate_episodes(
        house, 10, seed=1, parser=misreads_relations, levels=(Granularity.INSTANCE,)
    )
    assert eps and all(not e.goal.relations for e in eps)
    normal = generate_episodes(house, 10, seed=1, parser=P.parse, levels=(Granularity.INSTANCE,))
    assert any(e.goal.relations for e in normal)


# -- messages -------------------------------------------------------------------------------


def test_unsatisfiable_goals_say_what_was_not_found() -> None:
    h = _bedrooms()
    h = h.model_copy(update={"seed": None})

    def why(text: str) -> str:
        with pytest.raises(ValueError) as info:
            episode_for_goal(h, text, P.parse(text), parser=P.parse)
        return str(info.value)

    assert "it has no 'piano'; it has" in why("Find the piano")
    assert "not in the simulator's vocabulary" in why("Find the hammock")
    assert "no lamp there is red" in why("Find the red lamp")
    assert "no lamp there stands on the red nightstand" in why(
        "Find the lamp on the red nightstand"
    )
    assert "no cup there stands on the sofa" in why("Find the cup on the sofa")


def test_an_unsatisfiable_error_lists_at_most_a_few_objects_named_kind_first() -> None:
    """A dense house holds many kinds of "bottle": the error names the bottles first and
    stops at WHERE_LIMIT entries, pointing to the full listing."""
    from sapnav_bt.sim.episodes import WHERE_LIMIT

    house = generate_house(0)  # dense: bottles, shampoos, water bottles, ...
    text = "Find the red bottle in my bedroom"
    with pytest.raises(ValueError) as info:
        episode_for_goal(house, text, P.parse(text), parser=P.parse)
    msg = str(info.value)
    listed = msg.split(" — ", 1)[1].split(" (`sapnav sim show")[0]
    entries = listed.split("; ")
    assert entries[-1].startswith("… and ") and len(entries) == WHERE_LIMIT + 1
    assert " bottle in the " in entries[0]  # the named category before the kinds it covers
    assert "--list" in msg


# -- files ----------------------------------------------------------------------------------


def _dataset(root: Path) -> tuple[Path, list[Episode]]:
    house = generate_house(3)
    (root / "houses").mkdir(parents=True)
    hp = save_house(house, root / "houses" / "h3.yaml")
    from sapnav_bt.core.types import HouseRef

    eps = generate_episodes(
        house, 1, seed=3, house_ref=HouseRef(path=str(hp)), levels=(Granularity.ROOM,)
    )
    return hp, eps


def test_a_moved_folder_of_houses_and_episodes_still_loads(tmp_path: Path) -> None:
    from sapnav_bt.sim.env import default_house_loader

    _, eps = _dataset(tmp_path / "data")
    out = save_episodes(eps, tmp_path / "data" / "eps.jsonl")
    assert json.loads(out.read_text().splitlines()[0])["house"]["path"] == "houses/h3.yaml"
    moved = tmp_path / "elsewhere" / "data2"
    moved.parent.mkdir()
    shutil.move(str(tmp_path / "data"), str(moved))
    (ep,) = load_episodes(moved / "eps.jsonl")
    assert ep.house.root == str(moved.resolve())
    assert default_house_loader(ep.house).name == generate_house(3).name


def test_old_absolute_and_working_directory_paths_still_load(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from sapnav_bt.sim.env import default_house_loader

    root = tmp_path / "data"
    hp, eps = _dataset(root)
    rec = json.loads(eps[0].model_dump_json())
    f = root / "eps.jsonl"
    # an older file: the absolute path the command line was given
    rec["house"] = {"seed": None, "path": str(hp.resolve())}
    f.write_text(json.dumps(rec) + "\n")
    (ep,) = load_episodes(f)
    assert ep.house.path == "houses/h3.yaml" and ep.house.root == str(root.resolve())
    assert default_house_loader(ep.house).name == "house-3"
    # ... or a path relative to the folder that run worked in
    monkeypatch.chdir(tmp_path)
    rec["house"] = {"seed": None, "path": "data/houses/h3.yaml"}
    f.write_text(json.dumps(rec) + "\n")
    (ep,) = load_episodes(f)
    assert ep.house.path == "houses/h3.yaml"
    # an absolute path to a file outside the folder is still refused
    outside = tmp_path / "other.yaml"
    shutil.copy(hp, outside)
    rec["house"] = {"seed": None, "path": str(outside)}
    f.write_text(json.dumps(rec) + "\n")
    from sapnav_bt.core.errors import EpisodeFileError

    with pytest.raises(EpisodeFileError, match="absolute path"):
        load_episodes(f)
