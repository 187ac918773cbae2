"""Issue 14 (language): the parser corpus per level, both parsers on it, every relation kind,
every error message, plurals by inflect, LangMap room names, and the episode generator's
instructions parsed exactly as the first parser parsed them."""

from __future__ import annotations

import json
import re
import sys
from pathlib import Path
from typing import Any

import pytest

sys.path.insert(0, str(Path(__file__).parent))  # the corpus helper and the legacy parser
from legacy_parser import RuleBasedParser as LegacyParser
from parse_corpus import LEVELS, Item, load_corpus, mismatches, score

from sapnav_bt.core.errors import InputError
from sapnav_bt.core.types import (
    RELATION_KINDS,
    Anchor,
    AttributeSpec,
    Episode,
    Goal,
    Granularity,
    HouseRef,
    Relation,
)
from sapnav_bt.perception.openai import OpenAIConfig, OpenAIVLM
from sapnav_bt.perception.parser import RuleBasedParser

P = RuleBasedParser()
CORPUS = load_corpus()
ROOT = Path(__file__).resolve().parents[2]

# Floors set from measurement (docs/language.md): the tuning part of the corpus scores
# 100 % per level, the held-out part (written after the parser was frozen) less.
FLOORS = {"scene": 0.98, "room": 0.98, "region": 0.98, "instance": 0.98}
HELD_OUT_FLOORS = {"scene": 0.9, "room": 0.9, "region": 0.9, "instance": 0.9}

AGENT_FIELDS = ("granularity", "category", "room_type", "region_description", "attributes")
"""What the agent reads of a goal (perceive, candidate, verify, qssr, trees.agent)."""


def test_corpus_is_large_and_covers_every_level() -> None:
    assert len(CORPUS) >= 300
    counts = {lvl: sum(i.level == lvl for i in CORPUS) for lvl in LEVELS}
    assert min(counts.values()) >= 50, counts
    texts = [i.text for i in CORPUS]
    assert len(set(texts)) == len(texts), "duplicate corpus instructions"


@pytest.mark.parametrize("section", ["tuning", "held_out"])
def test_rule_parser_accuracy_per_level(section: str) -> None:
    items = [i for i in CORPUS if (i.section == "held_out") == (section == "held_out")]
    floors = HELD_OUT_FLOORS if section == "held_out" else FLOORS
    per, failures = score(P.parse, items)
    for level, (ok, n) in per.items():
        assert n > 0
        assert ok / n >= floors[level], (level, ok, n, [(f.text, w) for f, w in failures])


# -- the LLM parser on the same corpus ----------------------------------------------------
def _attrs(pairs: frozenset[tuple[str, str]]) -> list[dict[str, Any]]:
    return [{"kind": k, "value": v, "relation": None} for k, v in sorted(pairs)]


def llm_reply(item: Item) -> dict[str, Any]:
    """The answer a model following the prompt gives for ``item`` (its expected goal)."""
    return {
        "granularity": item.level,
        "category": item.category,
        "room_type": item.rooms[0] if item.rooms else None,
        "other_room_types": list(item.rooms[1:]),
        "region_description": item.region,
        "attributes": _attrs(item.attributes),
        "relations": [
            {
                "relation": rel,
                "anchors": [
                    {"category": a.category, "attributes": _attrs(a.attributes)} for a in anchors
                ],
            }
            for rel, anchors in item.relations
        ],
    }


@pytest.fixture
def llm(fake_server: Any, monkeypatch: pytest.MonkeyPatch) -> OpenAIVLM:
    monkeypatch.delenv("SAPNAV_TEST_VLM_KEY", raising=False)
    cfg = OpenAIConfig(
        base_url=fake_server.base_url,
        model=fake_server.model,
        api_key_env="SAPNAV_TEST_VLM_KEY",
        timeout_s=2.0,
        max_retries=1,
        backoff_initial_s=0.001,
        backoff_max_s=0.01,
        max_schema_retries=1,
    )
    return OpenAIVLM(cfg)


def test_llm_parser_fills_the_same_structured_goal_on_the_corpus(
    fake_server: Any, llm: OpenAIVLM
) -> None:
    """Each corpus item answered as the prompt asks: the goal equals the expected one, and
    on the fields both fill, the rule parser's goal for the same instruction."""
    wrong = []
    for item in CORPUS:
        fake_server.answer(llm_reply(item), expect_schema="parse_instruction", expect_images=0)
        goal = llm.parse(item.text)
        bad = mismatches(item, goal)
        if bad:
            wrong.append((item.text, bad))
    assert not wrong, wrong[:10]
    assert len(fake_server.requests) == len(CORPUS)
    schema = fake_server.requests[0]["response_format"]["json_schema"]["schema"]
    rel = schema["properties"]["relations"]["items"]["properties"]["relation"]
    assert rel["enum"] == list(RELATION_KINDS)


def test_llm_parser_canonicalises_loose_answers(fake_server: Any, llm: OpenAIVLM) -> None:
    fake_server.answer(
        {
            "granularity": "instance",
            "category": "Kitchen Cabinets",
            "room_type": None,
            "other_room_types": [],
            "region_description": None,
            "attributes": [{"kind": "colour", "value": "Gray", "relation": None}],
            "relations": [
                {
                    "relation": "at_foot_of",
                    "anchors": [
                        {
                            "category": "beds",
                            "attributes": [
                                {"kind": "material", "value": "wooden", "relation": None}
                            ],
                        }
                    ],
                },
                {
                    "relation": "between",
                    "anchors": [
                        {"category": "couch", "attributes": []},
                        {"category": "TV", "attributes": []},
                    ],
                },
            ],
        }
    )
    g = llm.parse("Find the gray kitchen cabinets at the foot of the wooden bed")
    assert g.category == "kitchen cabinet" and g.vocabulary_matches == ()
    assert g.attributes[0] == AttributeSpec(kind="colour", value="grey")
    anchor = g.relations[0].anchors[0]
    assert anchor.category == "bed"
    assert anchor.attributes == (AttributeSpec(kind="material", value="wood"),)
    assert [a.category for a in g.relations[1].anchors] == ["sofa", "tv"]
    assert [(a.value, a.relation) for a in g.attributes[1:]] == [
        ("bed", "at_foot_of"),
        ("sofa", "between"),
        ("tv", "between"),
    ]


def test_llm_parser_reasks_an_unreadable_anchor(fake_server: Any, llm: OpenAIVLM) -> None:
    base = {
        "granularity": "instance",
        "category": "chair",
        "room_type": None,
        "other_room_types": [],
        "region_description": None,
        "attributes": [],
    }
    fake_server.answer(
        {
            **base,
            "relations": [{"relation": "near", "anchors": [{"category": "the", "attributes": []}]}],
        }
    )
    fake_server.answer(
        {
            **base,
            "relations": [{"relation": "near", "anchors": [{"category": "bed", "attributes": []}]}],
        }
    )
    g = llm.parse("Find the chair near the bed")
    assert g.relations[0].anchors[0].category == "bed" and len(fake_server.requests) == 2


# -- relations ------------------------------------------------------------------------------
RELATION_EXAMPLES = {
    "near": "the lamp near the sofa",
    "beside": "the lamp next to the sofa",
    "on": "the lamp on top of the sofa",
    "under": "the lamp underneath the sofa",
    "above": "the lamp above the sofa",
    "below": "the lamp below the sofa",
    "in_front_of": "the lamp in front of the sofa",
    "behind": "the lamp behind the sofa",
    "between": "the lamp between the sofa and the tv",
    "left_of": "the lamp to the left of the sofa",
    "right_of": "the lamp to the right of the sofa",
    "at_foot_of": "the lamp at the foot of the sofa",
    "at_head_of": "the lamp at the head of the sofa",
    "with": "the lamp with a sofa",
    "against": "the lamp against the sofa",
    "facing": "the lamp facing the sofa",
    "across_from": "the lamp across from the sofa",
    "inside": "the lamp inside the sofa",
    "in_corner_of": "the lamp in the corner of the sofa",
    "around": "the lamp around the sofa",
}


def test_every_relation_kind_has_an_example() -> None:
    assert set(RELATION_EXAMPLES) == set(RELATION_KINDS)


@pytest.mark.parametrize(("kind", "text"), sorted(RELATION_EXAMPLES.items()))
def test_every_relation_kind_parses(kind: str, text: str) -> None:
    g = P.parse(f"Find {text}.")
    assert g.granularity is Granularity.INSTANCE and g.category == "lamp"
    assert [r.relation for r in g.relations] == [kind]
    anchors = [a.category for a in g.relations[0].anchors]
    assert anchors == (["sofa", "tv"] if kind == "between" else ["sofa"])
    assert [a.value for a in g.attributes if a.kind == "relation"] == anchors
    assert g.relations[0].phrase().startswith(("near", "beside", "on", "under", "above",
        "below", "in", "behind", "between", "to the", "at the", "with", "against", "facing",
        "across", "around"))  # fmt: skip


def test_relation_anchor_keeps_its_attributes_and_unknown_nouns() -> None:
    g = P.parse("Find the gold-framed picture on the white dresser")
    assert g.category == "picture"
    assert g.attributes[0] == AttributeSpec(kind="colour", value="gold", text="gold-framed")
    assert g.relations == (
        Relation(
            relation="on",
            anchors=(
                Anchor(
                    category="dresser",
                    attributes=(AttributeSpec(kind="colour", value="white"),),
                    text="white dresser",
                ),
            ),
            text="on the white dresser",
        ),
    )
    g = P.parse("Find the toilet with a tissue box")
    assert g.category == "toilet"
    assert g.relations[0].anchors[0].category == "tissue box"
    assert g.relations[0].anchors[0].vocabulary_matches == ()  # a vocabulary category
    assert g.relations[0].phrase() == "with the tissue box"


def test_relation_model_checks_kind_and_arity() -> None:
    sofa = Anchor(category="sofa")
    with pytest.raises(ValueError, match="unknown relation 'atop'"):
        Relation(relation="atop", anchors=(sofa,))
    with pytest.raises(ValueError, match="exactly two anchors"):
        Relation(relation="between", anchors=(sofa,))
    with pytest.raises(ValueError, match="exactly two anchors"):
        Relation(relation="near", anchors=(sofa, sofa))
    assert AttributeSpec(kind="relation", value="bed", relation="at_foot_of").phrase() == (
        "at the foot of the bed"
    )


# -- unknown nouns are kept -------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "category", "matches"),
    [
        ("the bath vanity", "vanity", ()),  # a synonym of the vocabulary's "vanity"
        ("the bed table", "bed table", ("table",)),  # kept; a bed table is a table
        ("the shower curtain", "shower curtain", ()),
        ("the side table", "side table", ()),
        ("the kitchen cabinet", "kitchen cabinet", ()),
        ("the corner cabinet", "corner cabinet", ("cabinet",)),
        ("the radiator", "radiator", ()),
    ],
)
def test_unknown_head_nouns_are_kept_never_replaced_by_a_modifier(
    text: str, category: str, matches: tuple[str, ...]
) -> None:
    g = P.parse(f"Find {text}")
    assert (g.category, g.vocabulary_matches, g.granularity) == (
        category,
        matches,
        Granularity.SCENE,
    )


# -- attributes -----------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("words", "attrs"),
    [
        ("teal", [("colour", "teal")]),
        ("dark blue", [("colour", "dark blue")]),
        ("off-white", [("colour", "off-white")]),
        ("light gray", [("colour", "light grey")]),
        ("cornflower blue", [("colour", "cornflower blue")]),
        ("blue-green", [("colour", "blue-green")]),
        ("reddish", [("colour", "reddish")]),
        ("wooden", [("material", "wood")]),
        ("marble", [("material", "marble")]),
        ("huge", [("size", "large")]),
        ("oval", [("shape", "oval")]),
        ("striped", [("pattern", "striped")]),
        ("open", [("state", "open")]),
        ("made", [("state", "made")]),
        ("left", [("position", "left")]),
        ("antique", [("style", "antique")]),
        ("small round grey", [("size", "small"), ("shape", "round"), ("colour", "grey")]),
        ("medium purple", [("size", "medium"), ("colour", "purple")]),
    ],
)
def test_attribute_lexicon(words: str, attrs: list[tuple[str, str]]) -> None:
    g = P.parse(f"Find the {words} chair")
    assert g.category == "chair"
    assert [(a.kind, a.value) for a in g.attributes] == attrs


def test_noun_like_colours_need_another_modifier() -> None:
    assert P.parse("Find the linen closet").category == "linen closet"
    assert P.parse("Find the light switch").category == "light switch"
    assert P.parse("Find the light grey rug").attributes[0].value == "light grey"


# -- plurals, determiners -------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "category"),
    [
        ("Find the sinks", "sink"),
        ("Find the TVs", "tv"),
        ("Find the flower pots", "plant"),
        ("Find the shelves", "shelf"),
        ("Find the bookshelves", "bookshelf"),
        ("Find the boxes", "box"),
        ("Find the chests of drawers", "dresser"),
        ("Find the knives", "knife"),
        ("Find the clothes", "clothes"),
        ("Find one of the couches", "sofa"),
        ("Find any of those dining chairs", "chair"),
        ("Find my glasses", "glass"),
    ],
)
def test_plurals_and_determiners(text: str, category: str) -> None:
    assert P.parse(text).category == category


def test_error_hints_never_list_made_up_plurals() -> None:
    for text in ("Find the sinkes near the spaceship", "Find the red one", "Find the tves"):
        try:
            P.parse(text)
        except InputError as exc:
            msg = str(exc)
        else:
            msg = ""
        assert not re.search(r"\b(sinkes|tves|flower potes|boxs)\b", msg.replace(text, "")), msg
    suggestions = P.nearest_categories(["sinkes", "tves", "flower potes"])
    assert "sinkes" not in suggestions and "tves" not in suggestions
    assert "sink" in suggestions and "flower pot" in suggestions


# -- rooms ----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("room", "types"),
    [
        ("rec room", ("playroom",)),
        ("Office", ("office",)),
        ("TV room", ("living room",)),
        ("foyer", ("hallway",)),
        ("toilet", ("bathroom",)),
        ("bedrom", ("bedroom",)),
        ("Tie: kitchen & living room", ("kitchen", "living room")),
        ("tie: Dining Room and kitchen", ("dining room", "kitchen")),
    ],
)
def test_langmap_room_names(room: str, types: tuple[str, ...]) -> None:
    g = P.parse(f"Find the side table in the {room}")
    assert g.granularity is Granularity.ROOM and g.room_types == types
    assert g.category == "side table"


def test_annotator_notes_and_ties_leave_the_region_description() -> None:
    g = P.parse(
        "Find the rug in the Tie: kitchen & living room that has a sofa beside the tv "
        "(the annotators could not split this open-plan area). Note: also a dining table"
    )
    assert g.granularity is Granularity.REGION
    assert g.room_types == ("kitchen", "living room")
    assert g.region_description == "a sofa beside the tv"
    text, notes = P.strip_notes("a crib [annotator: the small one] by the window")
    assert text == "a crib by the window" and notes == ["[annotator: the small one]"]


# -- every error message --------------------------------------------------------------------
@pytest.mark.parametrize(
    ("text", "pattern"),
    [
        ("", r"^instruction: empty instruction$"),
        ("   ", r"^instruction: empty instruction$"),
        ("please", r"no object in 'please'; name one, e\.g\. bed"),
        ("Find the", r"the target: there is no object phrase in 'Find the'; name an object"),
        ("Find the red one", r"'red one' .* names no object, only attributes \(red\); name"),
        ("Find the big", r"'big' .* names no object, only attributes \(big\)"),
        ("Find the chair near the", r"the relation 'near' in .* has no object after it"),
        ("Find the lamp between the sofa", r"'between' in .* needs two objects"),
        ("Find the lamp on the big", r"the object after 'on': 'big' .* names no object"),
        ("Find the lamp in the ballroom", r"unknown room 'ballroom' .*nearest room types: "),
        ("Find the lamp in the attic", r"unknown room 'attic' .*nearest room types: bedroom"),
        (
            "Find the sofa in the Tie: kitchen & dungeon",
            r"unknown room 'dungeon' in the two-room area 'Tie: kitchen & dungeon'",
        ),
    ],
)
def test_every_error_message(text: str, pattern: str) -> None:
    with pytest.raises(InputError, match=pattern) as info:
        P.parse(text)
    assert info.value.field == "instruction"


def test_non_string_instruction_is_an_input_error() -> None:
    with pytest.raises(InputError, match="empty instruction"):
        P.parse(None)  # type: ignore[arg-type]


def test_llm_and_rule_parser_give_the_same_unknown_relation_error() -> None:
    with pytest.raises(InputError, match="unknown relation 'astride'; use one of near"):
        P.relation_kind("astride")
    with pytest.raises(InputError, match="empty colour value"):
        P.attribute("colour", " - ")


# -- goals serialise as before ---------------------------------------------------------------
def test_goal_dumps_leave_out_empty_new_fields() -> None:
    g = Goal(granularity=Granularity.ROOM, category="sofa", room_type="kitchen")
    assert set(json.loads(g.model_dump_json())) == {
        "granularity",
        "category",
        "room_type",
        "region_description",
        "attributes",
    }
    full = P.parse("Find the cabinet at the foot of the bed in the Tie: bedroom & office")
    assert Goal.model_validate_json(full.model_dump_json()) == full
    assert full.other_room_types == ("office",)
    with pytest.raises(ValueError, match="other_room_types needs room_type"):
        Goal(granularity=Granularity.SCENE, category="sofa", other_room_types=("kitchen",))


# -- the benchmark's instructions parse as before --------------------------------------------
def _version_1_episode_files(root: Path) -> list[Path]:
    """Recorded episode files of suite version 1 (the first generator): a run folder's
    ``suite.json`` says its version; folders without one predate versions."""
    out = []
    for path in sorted((root / "results").glob("*/episodes.jsonl")):
        meta = path.parent / "suite.json"
        if meta.is_file() and json.loads(meta.read_text(encoding="utf-8")).get("version") != 1:
            continue
        out.append(path)
    return out


def _recorded_episodes() -> list[Episode]:
    out: dict[str, Episode] = {}
    for path in _version_1_episode_files(ROOT):
        for line in path.read_text(encoding="utf-8").splitlines():
            e = Episode.model_validate_json(line)
            out.setdefault(e.instruction, e)
    return list(out.values())


def _same_for_the_agent(old: Goal, new: Goal) -> None:
    for f in AGENT_FIELDS:
        assert getattr(new, f) == getattr(old, f), (f, old, new)
    assert new.vocabulary_matches == () and new.other_room_types == ()
    # relations appear exactly where the old goal had a relation attribute, and mirror it
    old_rel = [(a.value, a.relation) for a in old.attributes if a.kind == "relation"]
    assert [(r.anchors[0].category, "near") for r in new.relations] == old_rel


def test_dev_suite_instructions_parse_exactly_as_before() -> None:
    """Every recorded episode of suite version 1 (results/*/episodes.jsonl, record for record;
    version 2's generator writes forms the first parser never read)."""
    legacy = LegacyParser()
    episodes = _recorded_episodes()
    assert len(episodes) >= 150
    for e in episodes:
        old = legacy.parse(e.instruction)
        assert old == e.goal  # the generator's reference goal
        new = P.parse(e.instruction)
        _same_for_the_agent(old, new)
        # what the agent's prompt and the verifier's seed see is unchanged
        assert [a.model_dump_json() for a in new.attributes] == [
            a.model_dump_json() for a in old.attributes
        ]


def _first_generator_form(e: Episode) -> bool:
    """Whether the first generator could have written ``e``'s instruction: no relation but
    "near" (regions: none). Since issue 14 the generator also writes "the black cabinet at the
    foot of the bed" and "... that has a lamp beside the bed", which the first parser never
    read; those are checked against the generator's own goal instead."""
    rel_kinds = {r.relation for r in e.goal.relations}
    region_rels = e.info.get("region_has", {}).get("relations")
    near_only = all(" near the " in e.instruction for _ in e.goal.relations)
    return rel_kinds <= {"near"} and near_only and not region_rels


def _check_generated(e: Episode, legacy: LegacyParser) -> bool:
    from sapnav_bt.sim.episodes import goal_meaning

    new = P.parse(e.instruction)
    if _first_generator_form(e):
        _same_for_the_agent(legacy.parse(e.instruction), new)
        return True
    assert goal_meaning(new) == goal_meaning(e.goal), e.instruction
    return False


@pytest.mark.slow
def test_generated_instructions_over_many_seeds_parse_exactly_as_before() -> None:
    from sapnav_bt.sim.episodes import generate_episodes
    from sapnav_bt.sim.generator import generate_house

    legacy = LegacyParser()
    n = 0
    for seed in range(300, 312):
        house = generate_house(seed)
        for e in generate_episodes(house, 4, seed=seed, house_ref=HouseRef(seed=seed)):
            n += _check_generated(e, legacy)
    assert n >= 120


def test_the_dev_suite_itself_parses_exactly_as_before() -> None:
    """The dev suite's first houses regenerated now (not read from a file)."""
    from sapnav_bt.eval.suites import get_suite
    from sapnav_bt.sim.episodes import generate_episodes
    from sapnav_bt.sim.generator import generate_house

    suite = get_suite("dev")
    legacy = LegacyParser()
    cfg = suite.config()
    for seed in suite.house_seeds[:3]:
        eps = generate_episodes(
            generate_house(seed),
            suite.per_level,
            seed=suite.house_episode_seed(seed),
            house_ref=HouseRef(seed=seed),
            config=cfg,
        )
        for e in eps:
            _check_generated(e, legacy)


def test_out_of_vocabulary_target_in_the_simulator_is_a_text_prompt() -> None:
    """The simulated detector takes text prompts (issue 14): an episode whose instruction names
    an object outside the vocabulary runs (the phrase is the detector's prompt), no error."""
    from sapnav_bt.core.config import SapNavConfig
    from sapnav_bt.eval.runner import run_episode
    from sapnav_bt.perception.sim.factory import make_sim_suite
    from sapnav_bt.sim.env import SimEnv
    from sapnav_bt.sim.episodes import generate_episodes
    from sapnav_bt.sim.generator import generate_house
    from sapnav_bt.trees.agent import NavAgent

    cfg = SapNavConfig.from_dict({"camera": {"width": 160, "height": 120}})
    house = generate_house(7)
    env = SimEnv(cfg, house_loader=lambda _r: house)
    (ep,) = generate_episodes(house, 1, seed=7, config=cfg, levels=(Granularity.SCENE,))
    agent = NavAgent(
        "sapnav",
        make_sim_suite("perfect"),
        env.intrinsics,
        cfg,
        env.camera_height,
        env.depth_range,
    )
    ep = ep.model_copy(update={"instruction": "Find the hammock", "max_steps": 5})
    r = run_episode(env, agent, ep)
    assert r.failure_cause != "error" and r.error is None, r.error


@pytest.mark.parametrize("description", ["concise", "detailed"])
def test_langmap_fixture_instructions_parse_to_the_files_goals(description: str) -> None:
    """LangMap's own instructions (the loader's fixture files): the parsed level and target
    are the annotation's, and a tie room gives both rooms."""
    from sapnav_bt.eval.datasets.langmap import load_langmap

    eps = load_langmap(ROOT / "tests/fixtures/langmap/annotations", description=description)
    assert eps
    for e in eps:
        g = P.parse(e.instruction)
        assert (g.granularity, g.category) == (e.goal.granularity, e.goal.category.lower())
        if e.goal.room_type and e.goal.room_type.lower().startswith("tie:"):
            assert len(g.room_types) == 2
        elif e.goal.room_type:
            assert g.room_types == (e.goal.room_type.lower(),)


def test_simulated_verifier_names_an_attribute_kind_it_does_not_model() -> None:
    """A "striped" goal in the embedded world: a clear error, not a KeyError."""
    from sapnav_bt.perception.sim import SimTargetVerifier

    goal = P.parse("Find the striped pillow")
    assert goal.attributes[0].kind == "pattern"
    msg = r"models colour, size, shape, material, relation attributes, not 'pattern'"
    with pytest.raises(InputError, match=msg):
        SimTargetVerifier()._p_right("pattern", 0.5)
