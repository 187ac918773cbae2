"""SapNavConfig loads YAML strictly; the vocabulary canonicalises names."""

from __future__ import annotations

from pathlib import Path

import pytest

from sapnav_bt.core import ConfigError, UnknownCategoryError
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.vocabulary import load_vocabulary


def test_config_defaults_are_habitat_objectnav() -> None:
    c = SapNavConfig()
    assert (c.camera.width, c.camera.height, c.camera.hfov_deg) == (640, 480, 79.0)
    assert (c.camera.height_m, c.camera.min_depth, c.camera.max_depth) == (0.88, 0.5, 5.0)
    assert (c.agent.radius, c.agent.forward_step, c.agent.turn_angle_deg) == (0.18, 0.25, 30.0)
    assert (c.agent.max_steps, c.agent.success_distance) == (500, 0.25)


def test_config_yaml_round_trip(tmp_path: Path) -> None:
    p = tmp_path / "c.yaml"
    p.write_text("camera:\n  width: 320\n  height: 240\n")
    c = SapNavConfig.from_yaml(p)
    assert c.camera.width == 320 and c.agent.radius == 0.18
    p2 = tmp_path / "full.yaml"
    p2.write_text(c.to_yaml())
    assert SapNavConfig.from_yaml(p2) == c


@pytest.mark.parametrize(
    ("text", "needle"),
    [
        ("camera:\n  widht: 3\n", "camera.widht"),
        ("camera:\n  width: -3\n", "camera.width"),
        ("camera:\n  min_depth: 6\n", "max_depth"),
        ("- 1\n- 2\n", "mapping"),
        ("camera: [unclosed\n", "YAML syntax error: line 2"),
        ("agent:\n  radius: .nan\n", "agent.radius"),
    ],
)
def test_bad_config_names_file_and_field(tmp_path: Path, text: str, needle: str) -> None:
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises(ConfigError) as exc:
        SapNavConfig.from_yaml(p)
    assert str(p) in str(exc.value) and needle in str(exc.value)


def test_missing_config_file(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read"):
        SapNavConfig.from_yaml(tmp_path / "nope.yaml")


def test_vocabulary_size_and_synonyms() -> None:
    v = load_vocabulary()
    assert len(v.categories) >= 60 and len(v.room_types) >= 12
    assert v.canonical_category("Couch") == "sofa"
    assert v.canonical_category("televisions") == "tv"
    assert v.canonical_category("TV") == "tv"
    assert v.canonical_room_type("Bed Room") == "bedroom"
    assert v.are_confusable("armchair", "sofa") and v.are_confusable("cup", "mug")
    assert v.are_confusable("cabinet", "nightstand")
    assert not v.are_confusable("toilet", "sofa")
    assert "sofa" not in v.confusable("sofa")


def test_unknown_category_lists_nearest() -> None:
    with pytest.raises(UnknownCategoryError, match="nearest: sofa"):
        load_vocabulary().canonical_category("sofaa")
