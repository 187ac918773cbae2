"""Core types validate their input and name the bad field."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sapnav_bt.core import (
    Action,
    AttributeSpec,
    Episode,
    EpisodeResult,
    Goal,
    Granularity,
    HouseRef,
    InputError,
    Intrinsics,
    Observation,
    ObservationError,
    Pose,
    SapNavError,
    wrap_angle,
)


def _obs(**kw: object) -> Observation:
    args: dict[str, object] = {
        "rgb": np.zeros((4, 6, 3), np.uint8),
        "depth": np.ones((4, 6), np.float32),
        "pose": Pose(x=0, y=0, yaw=0),
    }
    args.update(kw)
    return Observation(**args)  # type: ignore[arg-type]


def test_observation_accepts_valid_input() -> None:
    o = _obs()
    assert o.shape == (4, 6)


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"rgb": np.zeros((4, 6, 3), np.float32)}, "rgb"),
        ({"rgb": np.zeros((4, 6), np.uint8)}, "rgb"),
        ({"depth": np.ones((4, 6), np.float64)}, "depth"),
        ({"depth": np.ones((4, 5), np.float32)}, "depth"),
        ({"depth": np.full((4, 6), np.nan, np.float32)}, "depth"),
        ({"depth": np.full((4, 6), np.inf, np.float32)}, "depth"),
        ({"depth": -np.ones((4, 6), np.float32)}, "depth"),
        ({"depth": np.ones((4, 6, 1), np.float32)}, "depth"),
        ({"depth": [[1.0]]}, "depth"),
        ({"step": -1}, "step"),
        ({"pose": (0, 0, 0)}, "pose"),
    ],
)
def test_observation_rejects_bad_input_naming_the_field(kw: dict[str, object], field: str) -> None:
    with pytest.raises(ObservationError) as exc:
        _obs(**kw)
    assert exc.value.field == field
    assert field in str(exc.value)
    assert isinstance(exc.value, SapNavError)


def test_pose_wraps_yaw_and_rejects_nan() -> None:
    p = Pose(x=1, y=2, yaw=3 * math.pi)
    assert math.isclose(abs(p.yaw), math.pi)
    with pytest.raises(ValueError, match="x"):
        Pose(x=float("nan"), y=0)
    assert math.isclose(wrap_angle(-math.pi), math.pi)
    assert math.isclose(Pose(x=0, y=0).distance_to(Pose(x=3, y=4)), 5.0)


def test_intrinsics_match_habitat() -> None:
    k = Intrinsics()
    assert math.isclose(k.fx, 640 / (2 * math.tan(math.radians(79) / 2)))
    assert math.isclose(math.degrees(k.vfov), 2 * math.degrees(math.atan(240 / k.fy)))
    assert 60 < math.degrees(k.vfov) < 66
    with pytest.raises(ValueError, match="hfov_deg"):
        Intrinsics(hfov_deg=200)


def test_action_numbers_are_habitat_ids() -> None:
    assert [Action.STOP, Action.MOVE_FORWARD, Action.TURN_LEFT, Action.TURN_RIGHT] == [0, 1, 2, 3]


def test_goal_requires_level_fields() -> None:
    Goal(granularity=Granularity.SCENE, category="sofa")
    with pytest.raises(ValueError, match="room_type"):
        Goal(granularity=Granularity.ROOM, category="lamp")
    with pytest.raises(ValueError, match="region_description"):
        Goal(granularity=Granularity.REGION, category="lamp", room_type="bedroom")
    g = Goal(
        granularity=Granularity.INSTANCE,
        category="chair",
        attributes=(AttributeSpec(kind="colour", value="red"),),
    )
    assert g.attributes[0].phrase() == "red"
    with pytest.raises(ValueError):
        AttributeSpec(kind="smell", value="nice")  # type: ignore[arg-type]


def _episode(**kw: object) -> Episode:
    args: dict[str, object] = {
        "episode_id": "e0",
        "house": HouseRef(seed=1),
        "start": Pose(x=0, y=0),
        "instruction": "Find the sofa",
        "granularity": Granularity.SCENE,
        "goal": Goal(granularity=Granularity.SCENE, category="sofa"),
        "target_ids": ("o1",),
        "view_points": ((1.0, 1.0),),
        "geodesic_distance": 3.0,
    }
    args.update(kw)
    return Episode(**args)  # type: ignore[arg-type]


def test_episode_round_trips_and_validates() -> None:
    e = _episode()
    assert Episode.model_validate_json(e.model_dump_json()) == e
    with pytest.raises(ValueError, match="target_ids"):
        _episode(target_ids=())
    with pytest.raises(ValueError, match="geodesic_distance"):
        _episode(geodesic_distance=-1.0)
    with pytest.raises(ValueError, match="granularity"):
        _episode(granularity=Granularity.ROOM)
    with pytest.raises(ValueError, match="exactly one"):
        HouseRef()
    with pytest.raises(ValueError, match="exactly one"):
        HouseRef(seed=1, path="a.yaml")


def test_episode_result_allows_unreachable_distance() -> None:
    r = EpisodeResult(
        episode_id="e",
        granularity=Granularity.SCENE,
        success=False,
        spl=0.0,
        soft_spl=0.0,
        distance_to_goal=math.inf,
        geodesic_distance=3.0,
        path_length=0.0,
        steps=0,
        stop_called=False,
        failure_cause="stuck",
    )
    assert math.isinf(r.distance_to_goal)
    with pytest.raises(ValueError):
        EpisodeResult(
            episode_id="e",
            granularity=Granularity.SCENE,
            success=True,
            spl=1.5,
            soft_spl=0.0,
            distance_to_goal=0.0,
            geodesic_distance=1.0,
            path_length=0.0,
            steps=0,
            stop_called=True,
        )


def test_input_error_is_value_error() -> None:
    assert issubclass(InputError, ValueError)
