"""Episode files record how a seed house was furnished; older files mean the classic world."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Granularity, HouseRef
from sapnav_bt.eval.suites import SUITES, generate_suite_episodes
from sapnav_bt.sim.env import default_house_loader
from sapnav_bt.sim.episodes import generate_episodes, load_episodes, save_episodes
from sapnav_bt.sim.generator import GeneratorConfig, generate_house


def test_generated_episodes_record_the_furnishing(tmp_path: Path) -> None:
    for furnishing in ("classic", "dense"):
        cfg = SapNavConfig.from_dict({"sim": {"furnishing": furnishing}})
        house = generate_house(3, GeneratorConfig(furnishing=furnishing))
        eps = generate_episodes(house, 1, seed=3, config=cfg, levels=(Granularity.SCENE,))
        assert eps and all(e.house.furnishing == furnishing for e in eps)
        path = save_episodes(eps, tmp_path / f"{furnishing}.jsonl")
        assert json.loads(path.read_text().splitlines()[0])["house"]["furnishing"] == furnishing
        assert load_episodes(path) == eps


def test_a_file_without_furnishing_means_the_classic_world(tmp_path: Path) -> None:
    cfg = SapNavConfig.from_dict({"sim": {"furnishing": "classic"}})
    house = generate_house(3, GeneratorConfig(furnishing="classic"))
    (ep,) = generate_episodes(house, 1, seed=3, config=cfg, levels=(Granularity.SCENE,))
    rec = json.loads(ep.model_dump_json())
    del rec["house"]["furnishing"]  # as every file written before the field
    old = tmp_path / "old.jsonl"
    old.write_text(json.dumps(rec) + "\n")
    (back,) = load_episodes(old)
    assert back.house.furnishing == "classic"
    # so the default (dense) configuration still loads the house the file was made in
    loaded = default_house_loader(back.house, furnishing="dense")
    assert loaded.model_dump_json() == house.model_dump_json()
    assert back.target_ids == ep.target_ids


def test_references_made_in_code_follow_the_configuration() -> None:
    ref = HouseRef(seed=3)
    assert "furnishing" not in json.loads(ref.model_dump_json())
    classic = default_house_loader(ref, furnishing="classic")
    dense = default_house_loader(ref, furnishing="dense")
    assert len(dense.objects) > len(classic.objects)
    assert HouseRef(seed=3, furnishing="classic").key() != HouseRef(seed=3).key()
    with pytest.raises(ValueError, match="generated house"):
        HouseRef(path="h.yaml", furnishing="dense")


def test_suite_episodes_carry_the_suite_configs_furnishing() -> None:
    eps = generate_suite_episodes(SUITES["smoke"])
    assert eps and {e.house.furnishing for e in eps} == {"dense"}
