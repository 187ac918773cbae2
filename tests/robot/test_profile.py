"""Robot profiles: the shipped example is valid and documented; errors name the field."""

from __future__ import annotations

from pathlib import Path

import pytest

from sapnav_bt.core.errors import ConfigError
from sapnav_bt.robot.profile import RobotProfile, example_profile_path, load_profile


def test_the_shipped_example_loads_and_documents_every_field() -> None:
    path = example_profile_path()
    assert path.is_file()
    profile = load_profile(None)
    assert profile.name == "rgbd-base" and profile.motion.mode == "discrete"
    assert profile.safety.stale_after_s == 0.5  # the default
    text = path.read_text(encoding="utf-8")
    for section in ("topics", "frames", "camera", "motion", "safety", "bridge"):
        model = getattr(profile, section)
        for name in type(model).model_fields:
            assert f"  {name}:" in text, f"{section}.{name} is not in the example profile"


def test_a_misspelt_key_is_an_error_naming_it(tmp_path: Path) -> None:
    p = tmp_path / "robot.yaml"
    p.write_text("motion:\n  linear_sped: 0.3\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"robot\.yaml: motion\.linear_sped: Extra inputs"):
        RobotProfile.from_yaml(p)


def test_speed_above_its_limit_and_bad_ranges_are_rejected() -> None:
    with pytest.raises(ConfigError, match=r"linear_speed 0\.9 exceeds max_linear_speed 0\.5"):
        RobotProfile.from_dict({"motion": {"linear_speed": 0.9}})
    with pytest.raises(ConfigError, match="camera: Value error, max_depth must exceed"):
        RobotProfile.from_dict({"camera": {"min_depth": 3.0, "max_depth": 2.0}})
    with pytest.raises(ConfigError, match=r"safety\.stale_after_s"):
        RobotProfile.from_dict({"safety": {"stale_after_s": -1}})
    with pytest.raises(ConfigError, match=r"motion\.mode"):
        RobotProfile.from_dict({"motion": {"mode": "teleport"}})


def test_files_that_are_not_profiles(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read"):
        RobotProfile.from_yaml(tmp_path / "absent.yaml")
    bad = tmp_path / "bad.yaml"
    bad.write_text("topics: [unclosed\n", encoding="utf-8")
    with pytest.raises(ConfigError, match="not valid YAML"):
        RobotProfile.from_yaml(bad)
    unsafe = tmp_path / "unsafe.yaml"
    unsafe.write_text("!!python/object/apply:os.system ['true']\n", encoding="utf-8")
    with pytest.raises(ConfigError, match="not valid YAML"):  # safe_load refuses the tag
        RobotProfile.from_yaml(unsafe)
    listy = tmp_path / "list.yaml"
    listy.write_text("- a\n", encoding="utf-8")
    with pytest.raises(ConfigError, match="a mapping, got list"):
        RobotProfile.from_yaml(listy)
    empty = tmp_path / "empty.yaml"
    empty.write_text("", encoding="utf-8")
    assert RobotProfile.from_yaml(empty) == RobotProfile()


def test_goal_frame_defaults_to_odometry() -> None:
    assert RobotProfile().goal_frame == "odom"
    assert RobotProfile.from_dict({"frames": {"goal": "map"}}).goal_frame == "map"
