"""Episodes: instructions are true of exactly their targets; files validate and round-trip."""

from __future__ import annotations

import json
import math
from functools import cache
from pathlib import Path

import pytest

from sapnav_bt.core import Episode, EpisodeFileError, Granularity
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.vocabulary import load_vocabulary
from sapnav_bt.perception.parser import RuleBasedParser
from sapnav_bt.sim.episodes import (
    _distance_to_polygon,
    generate_episodes,
    load_episodes,
    matching_targets,
    object_room_type,
    region_spec_of,
    save_episodes,
)
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.sim.house import House
from sapnav_bt.sim.navgrid import NavGrid
from sapnav_bt.sim.raster import rasterize_cached

SEEDS = (0, 1, 2, 3, 4, 5)


@cache
def _episodes(seed: int) -> tuple[House, tuple[Episode, ...]]:
    house = generate_house(seed)
    return house, tuple(generate_episodes(house, 4, seed=seed))


def _all() -> list[tuple[House, Episode]]:
    return [(h, e) for s in SEEDS for h, eps in [_episodes(s)] for e in eps]


def test_every_level_is_generated() -> None:
    levels = {e.granularity for _, e in _all()}
    assert levels == set(Granularity)


def test_targets_are_exactly_the_matching_instances() -> None:
    parser = RuleBasedParser()
    for house, ep in _all():
        goal = parser.parse(ep.instruction)
        assert goal == ep.goal, ep.instruction
        region = region_spec_of(ep)
        assert sorted(matching_targets(house, goal, region)) == sorted(ep.target_ids)


def test_level_conditions_hold() -> None:
    for house, ep in _all():
        cat = ep.goal.category
        voc = load_vocabulary()  # "table" counts every kind it covers (issue 14)
        objs = [o for o in house.objects if voc.covers(cat, o.category)]
        if ep.granularity == Granularity.ROOM:
            types = {object_room_type(house, o) for o in objs}
            assert len(types) >= 2, "the category must also exist in rooms of other types"
        elif ep.granularity == Granularity.REGION:
            room_id = ep.info["region_room_id"]
            siblings = [r for r in house.rooms if ep.goal.room_type in r.types and r.id != room_id]
            assert any(
                o.room == s.id and object_room_type(house, o) == ep.goal.room_type
                for s in siblings
                for o in objs
            ), "a sibling room of the same type must hold the category"
            assert all(house.object(t).room == room_id for t in ep.target_ids)
        elif ep.granularity == Granularity.INSTANCE:
            assert len(objs) >= 2 and len(ep.target_ids) == 1


def test_starts_view_points_and_distances() -> None:
    cfg = SapNavConfig()
    other_room = 0
    total = 0
    for house, ep in _all():
        raster = rasterize_cached(house, cfg.sim.resolution)
        nav = NavGrid.from_raster(raster, cfg.agent.radius)
        assert nav.is_navigable(ep.start.x, ep.start.y)
        assert 1.0 <= ep.geodesic_distance <= 30.0
        field = nav.distance_field(list(ep.view_points))
        assert field.value(ep.start.x, ep.start.y) == pytest.approx(ep.geodesic_distance, abs=0.05)
        import numpy as np

        for vx, vy in ep.view_points:
            assert nav.is_navigable(vx, vy)
            near = min(
                float(
                    _distance_to_polygon(
                        np.array([vx]),
                        np.array([vy]),
                        np.asarray(house.object(t).footprint_polygon()),
                    )[0]
                )
                for t in ep.target_ids
            )
            assert near <= 1.0 + 1e-6
        start_room = house.room_at(ep.start.x, ep.start.y)
        total += 1
        if start_room is not None and all(
            house.object(t).room != start_room.id for t in ep.target_ids
        ):
            other_room += 1
    assert other_room / total >= 0.6, f"only {other_room}/{total} starts in another room"


def test_generation_is_deterministic() -> None:
    h = generate_house(3)
    a = generate_episodes(h, 2, seed=7)
    b = generate_episodes(h, 2, seed=7)
    assert [e.model_dump() for e in a] == [e.model_dump() for e in b]


@pytest.mark.parametrize("suffix", [".json", ".jsonl"])
def test_episode_files_round_trip(tmp_path: Path, suffix: str) -> None:
    _, eps = _episodes(0)
    p = save_episodes(list(eps), tmp_path / f"e{suffix}")
    assert load_episodes(p) == list(eps)


def test_bad_episode_files(tmp_path: Path) -> None:
    _, eps = _episodes(0)
    good = json.loads(eps[0].model_dump_json())
    p = tmp_path / "bad.jsonl"
    bad = dict(good, geodesic_distance=-1)
    p.write_text(json.dumps(good) + "\n" + json.dumps(bad) + "\n")
    with pytest.raises(EpisodeFileError, match=r"line 2.*geodesic_distance"):
        load_episodes(p)
    p.write_text(json.dumps(good) + "\n{oops\n")
    with pytest.raises(EpisodeFileError, match="line 2: not valid JSON"):
        load_episodes(p)
    p.write_text(json.dumps(good) + "\n" + json.dumps(good) + "\n")
    with pytest.raises(EpisodeFileError, match="duplicate episode_id"):
        load_episodes(p)
    p2 = tmp_path / "bad.json"
    p2.write_text(json.dumps({"episodes": {"a": 1}}))
    with pytest.raises(EpisodeFileError, match="episodes"):
        load_episodes(p2)
    p2.write_text(json.dumps({"episodes": [dict(good, granularity="galaxy")]}))
    with pytest.raises(EpisodeFileError, match="granularity"):
        load_episodes(p2)
    with pytest.raises(EpisodeFileError, match="cannot read"):
        load_episodes(tmp_path / "missing.json")
    with pytest.raises(EpisodeFileError, match="extension"):
        save_episodes(list(eps), tmp_path / "x.txt")
    assert math.isfinite(eps[0].geodesic_distance)
