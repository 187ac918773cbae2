"""LangMap and HM3D-OVON loaders on the synthetic fixtures; frame conversions; bad files."""

from __future__ import annotations

import copy
import gzip
import json
import math
from pathlib import Path
from typing import Any

import pytest

from sapnav_bt.core.errors import EpisodeFileError, InputError
from sapnav_bt.core.types import Granularity
from sapnav_bt.eval.datasets import (
    Sequence,
    habitat_quat_to_yaw,
    habitat_to_world,
    load_langmap,
    load_langmap_sequences,
    load_ovon,
    world_to_habitat,
    yaw_to_habitat_quat,
)
from sapnav_bt.eval.datasets.common import resolve_within
from sapnav_bt.eval.datasets.langmap import langmap_scene_id
from sapnav_bt.eval.datasets.ovon import goals_key, parse_object_id, split_files

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures"
LANGMAP = FIXTURES / "langmap"
LANGMAP_FILE = LANGMAP / "annotations" / "00800-TEEsavR23oF.json.gz"
OVON = FIXTURES / "ovon" / "val_unseen"
OVON_CONTENT = OVON / "content" / "TEEsavR23oF.json.gz"
S45 = math.sin(math.pi / 4)


def read(path: Path) -> Any:
    return json.loads(gzip.decompress(path.read_bytes()))


def write(path: Path, data: Any) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(gzip.compress(json.dumps(data).encode(), mtime=0))
    return path


def langmap_copy(tmp_path: Path, mutate: Any) -> Path:
    data = copy.deepcopy(read(LANGMAP_FILE))
    mutate(data)
    return write(tmp_path / "annotations" / LANGMAP_FILE.name, data)


def ovon_copy(tmp_path: Path, mutate: Any) -> Path:
    root = tmp_path / "val_unseen"
    write(root / "val_unseen.json.gz", read(OVON / "val_unseen.json.gz"))
    data = copy.deepcopy(read(OVON_CONTENT))
    mutate(data)
    write(root / "content" / OVON_CONTENT.name, data)
    return root


# -- frames ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("quat", "yaw"),
    [
        ([0.0, 0.0, 0.0, 1.0], math.pi / 2),  # faces habitat −z = our +y
        ([0.0, S45, 0.0, S45], math.pi),  # +90° about +y: faces −x
        ([0.0, -S45, 0.0, S45], 0.0),  # −90° about +y: faces +x
        ([0.0, 1.0, 0.0, 0.0], -math.pi / 2),  # 180°: faces habitat +z = our −y
        ([0.0, math.sin(math.pi / 12), 0.0, math.cos(math.pi / 12)], math.pi / 2 + math.pi / 6),
        ([0.0, 2 * S45, 0.0, 2 * S45], math.pi),  # not normalised
    ],
)
def test_quat_to_yaw_known_values(quat: list[float], yaw: float) -> None:
    got = habitat_quat_to_yaw(quat)
    assert math.isclose(math.cos(got), math.cos(yaw), abs_tol=1e-9)
    assert math.isclose(math.sin(got), math.sin(yaw), abs_tol=1e-9)


@pytest.mark.parametrize(
    "bad", [[0.0, 0.0, 1.0], [0.0, 0.0, 0.0, 0.0], [math.nan, 0, 0, 1], [S45, 0.0, 0.0, S45]]
)
def test_quat_to_yaw_rejects_bad(bad: list[float]) -> None:
    with pytest.raises(ValueError):
        habitat_quat_to_yaw(bad)


def test_positions_and_round_trips() -> None:
    assert habitat_to_world([1.0, 0.5, -2.0]) == (1.0, 2.0)
    assert habitat_to_world([-3.0, 9.0, 4.0]) == (-3.0, -4.0)
    assert world_to_habitat((1.0, 2.0), 0.5) == (1.0, 0.5, -2.0)
    for xy in [(0.0, 0.0), (1.5, -2.25), (-7.0, 3.0)]:
        assert habitat_to_world(world_to_habitat(xy, 0.1)) == xy
    for k in range(-12, 13):
        yaw = k * math.pi / 6 + 0.01
        back = habitat_quat_to_yaw(yaw_to_habitat_quat(yaw))
        assert math.isclose(math.cos(back), math.cos(yaw), abs_tol=1e-9)
        assert math.isclose(math.sin(back), math.sin(yaw), abs_tol=1e-9)
    q = yaw_to_habitat_quat(math.pi)
    assert q == pytest.approx((0.0, S45, 0.0, S45))


def test_resolve_within_refuses_escapes(tmp_path: Path) -> None:
    assert resolve_within(tmp_path, "content/a.json.gz", path="f", field="x") == (
        tmp_path.resolve() / "content" / "a.json.gz"
    )
    for bad in ["/etc/passwd", "../x.json.gz", "content/../../x", "C:\\x", ""]:
        with pytest.raises(EpisodeFileError) as err:
            resolve_within(tmp_path, bad, path="f", field="x")
        assert err.value.field == "x"
    (tmp_path / "content").mkdir()
    (tmp_path / "content" / "link.json.gz").symlink_to(tmp_path.parent)
    with pytest.raises(EpisodeFileError, match="outside"):
        resolve_within(tmp_path, "content/link.json.gz", path="f", field="x")


# -- LangMap -----------------------------------------------------------------------------


def test_langmap_counts_ids_and_houses() -> None:
    eps = load_langmap(LANGMAP)
    assert [e.granularity for e in eps] == [
        Granularity.SCENE,
        Granularity.SCENE,
        Granularity.ROOM,
        Granularity.ROOM,
        Granularity.REGION,
        Granularity.REGION,
        Granularity.INSTANCE,
        Granularity.INSTANCE,
    ]
    assert eps[0].episode_id == "00800-TEEsavR23oF-object-000"
    assert len({e.episode_id for e in eps}) == 8
    scene_id = "hm3d/val/00800-TEEsavR23oF/TEEsavR23oF.basis.glb"
    assert all(e.house.path == scene_id for e in eps)
    assert langmap_scene_id("00800-TEEsavR23oF") == scene_id
    assert all(e.max_steps == 500 and e.success_distance == 0.25 for e in eps)
    # the same from the file, or the annotations folder; level filters take either name
    assert load_langmap(LANGMAP_FILE) == eps
    assert load_langmap(LANGMAP / "annotations", levels=["object"]) == eps[:2]
    assert load_langmap(LANGMAP, levels=[Granularity.SCENE, "region"]) == eps[:2] + eps[4:6]
    with pytest.raises(InputError):
        load_langmap(LANGMAP, levels=["floor"])


def test_langmap_instructions_follow_templates() -> None:
    eps = load_langmap(LANGMAP)
    assert [e.instruction for e in eps] == [
        "Find the chair",
        "Find the bed",
        "Find the chair in the office",
        "Find the wardrobe in the Tie: bedroom & closet",
        "Find the bed in the bedroom that has a double bed beside the window",
        "Find the side table in the office that has computer desk beside couch",
        "Find the tall wardrobe near white-sheeted bed",
        "Find the small side table next to the sofa",
    ]
    room, tie, region = eps[2].goal, eps[3].goal, eps[5].goal
    assert (room.category, room.room_type) == ("chair", "office")
    assert tie.room_type == "Tie: bedroom & closet"
    assert (region.category, region.room_type) == ("side table", "office")
    assert region.region_description == "computer desk beside couch"
    inst = eps[6].goal
    assert (inst.category, inst.attributes, inst.room_type) == ("wardrobe", (), None)
    assert eps[6].info["instance_id"] == "104"
    detailed = load_langmap(LANGMAP, levels=["region", "instance"], description="detailed")
    assert detailed[0].instruction == (
        "Find the bed in the bedroom that has a double bed with white sheets beside a large window"
    )
    assert detailed[2].instruction == "Find the tall brown wardrobe near the white bed"
    with pytest.raises(InputError):
        load_langmap(LANGMAP, description="long")  # type: ignore[arg-type]


def test_langmap_targets_view_points_and_start() -> None:
    eps = load_langmap(LANGMAP)
    scene = eps[0]
    assert scene.target_ids == ("102", "103")
    # goal 102 view points (3.5, ., −1.0), (3.0, ., −0.5); goal 103 (−2.0, ., −3.5)
    assert scene.view_points == ((3.5, 1.0), (3.0, 0.5), (-2.0, 3.5))
    assert (scene.start.x, scene.start.y) == (0.0, 0.0)
    assert scene.start.yaw == pytest.approx(math.pi / 2)  # identity quaternion
    assert eps[1].start.xy == (2.0, 1.0)
    assert eps[1].start.yaw == pytest.approx(math.pi)  # 90° about +y
    assert eps[2].start.yaw == pytest.approx(-math.pi / 2)  # 180°
    assert eps[3].start.yaw == pytest.approx(0.0, abs=1e-9)  # −90°
    # no geodesic in LangMap: Euclidean distance to the nearest view point, labelled
    assert scene.geodesic_distance == pytest.approx(math.hypot(3.0, 0.5))
    assert scene.info["geodesic_distance_source"] == "euclidean lower bound"
    assert scene.info["source_episode_id"] == "0"
    assert scene.info["habitat_start_rotation"] == [0.0, 0.0, 0.0, 1.0]


def test_langmap_file_geodesic_is_used_when_present(tmp_path: Path) -> None:
    def add(d: dict[str, Any]) -> None:
        d["episodes_by_object_level"][0]["info"] = {"geodesic_distance": 7.5}

    eps = load_langmap(langmap_copy(tmp_path, add), levels=["object"])
    assert eps[0].geodesic_distance == 7.5
    assert eps[0].info["geodesic_distance_source"] == "file"


def test_langmap_sequences() -> None:
    seqs = load_langmap_sequences(LANGMAP)
    assert len(seqs) == 1
    seq = seqs[0]
    assert isinstance(seq, Sequence)
    assert seq.episode_id == "00800-TEEsavR23oF-seq0"
    assert len(seq.subtasks) == 5
    assert seq.start.xy == (0.5, -0.5)
    assert seq.start.yaw == pytest.approx(0.0, abs=1e-9)
    assert [s.instruction for s in seq.subtasks] == [
        "Find the chair",
        "Find the wardrobe in the Tie: bedroom & closet",
        "Find the bed in the bedroom that has a double bed beside the window",
        "Find the small side table next to the sofa",
        "Find the bed",
    ]
    first = seq.subtasks[0]
    assert first.start == seq.start
    assert first.geodesic_distance == pytest.approx(math.hypot(2.5, 1.0))  # to (3.0, 0.5)
    assert [s.info["starts_where_previous_ended"] for s in seq.subtasks] == [
        False,
        True,
        True,
        True,
        True,
    ]
    assert seq.subtasks[3].info["source_episode"] == "00800-TEEsavR23oF-instance-001"
    assert len({s.episode_id for s in seq.subtasks}) == 5


def test_langmap_sequence_other_spelling(tmp_path: Path) -> None:
    def rename(d: dict[str, Any]) -> None:
        d["episodes_by_sequence"] = d.pop("episode_by_sequence")

    assert len(load_langmap_sequences(langmap_copy(tmp_path, rename))[0].subtasks) == 5


def _assert_error(exc: EpisodeFileError, path: Path, field: str) -> None:
    assert exc.path == str(path)
    assert exc.field == field
    assert str(path) in str(exc) and field in str(exc)


@pytest.mark.parametrize(
    ("mutate", "field"),
    [
        (lambda d: d.pop("goals"), "goals"),
        (
            lambda d: d["episodes_by_room_level"][1].__setitem__("start_rotation", [0, 0, 1]),
            "episodes_by_room_level.1.start_rotation",
        ),
        (
            lambda d: d["episodes_by_room_level"][0].pop("room_name"),
            "episodes_by_room_level.0.room_name",
        ),
        (
            lambda d: d["episodes_by_object_level"][0]["target_object_ids"].append(999),
            "episodes_by_object_level.0.target_object_ids.2",
        ),
        (
            lambda d: d["episodes_by_region_level"][0].__setitem__("region_id", "7"),
            "episodes_by_region_level.0.region_id",
        ),
        (
            lambda d: d["episodes_by_instance_level"][1].__setitem__("instance_id", 5),
            "episodes_by_instance_level.1.instance_id",
        ),
        (
            lambda d: d["goals"][2]["view_points"][0]["agent_state"].pop("position"),
            "goals.2.view_points.0.agent_state.position",
        ),
        (
            lambda d: d["episodes_by_object_level"][1].__setitem__("start_position", [0, "a", 1]),
            "episodes_by_object_level.1.start_position",
        ),
    ],
)
def test_langmap_malformed_fields(tmp_path: Path, mutate: Any, field: str) -> None:
    path = langmap_copy(tmp_path, mutate)
    with pytest.raises(EpisodeFileError) as err:
        load_langmap(path)
    _assert_error(err.value, path, field)


def test_langmap_malformed_sequence(tmp_path: Path) -> None:
    def bad(d: dict[str, Any]) -> None:
        d["episode_by_sequence"][0]["task_sequence"][2] = ["room", 9]

    path = langmap_copy(tmp_path, bad)
    with pytest.raises(EpisodeFileError) as err:
        load_langmap_sequences(path)
    _assert_error(err.value, path, "episode_by_sequence.0.task_sequence.2.1")


def test_langmap_bad_files(tmp_path: Path) -> None:
    truncated = tmp_path / "a" / "00801-x.json.gz"
    truncated.parent.mkdir()
    truncated.write_bytes(LANGMAP_FILE.read_bytes()[:200])
    with pytest.raises(EpisodeFileError, match="gzip") as err:
        load_langmap(truncated)
    assert err.value.path == str(truncated)
    plain = tmp_path / "b.json.gz"
    plain.write_text("{}")
    with pytest.raises(EpisodeFileError, match="gzip"):
        load_langmap(plain)
    not_json = tmp_path / "c.json.gz"
    not_json.write_bytes(gzip.compress(b"{not json"))
    with pytest.raises(EpisodeFileError, match="JSON"):
        load_langmap(not_json)
    top_list = write(tmp_path / "d.json.gz", [1, 2])
    with pytest.raises(EpisodeFileError, match="object"):
        load_langmap(top_list)
    (tmp_path / "empty").mkdir()
    with pytest.raises(EpisodeFileError, match="no <scene>"):
        load_langmap(tmp_path / "empty")
    with pytest.raises(EpisodeFileError, match="no such"):
        load_langmap(tmp_path / "missing")


# -- HM3D-OVON ---------------------------------------------------------------------------


def test_ovon_loads_content_files() -> None:
    assert [p.name for p in split_files(OVON)] == ["val_unseen.json.gz", "TEEsavR23oF.json.gz"]
    eps = load_ovon(OVON)
    assert [e.episode_id for e in eps] == ["TEEsavR23oF-0", "TEEsavR23oF-1", "TEEsavR23oF-2"]
    assert all(e.granularity == Granularity.SCENE for e in eps)
    assert [e.instruction for e in eps] == [
        "Find the chair",
        "Find the potted plant",
        "Find the chair",
    ]
    chair = eps[0]
    assert chair.house.path == "hm3d/val/00800-TEEsavR23oF/TEEsavR23oF.basis.glb"
    assert chair.target_ids == ("12", "17")  # "TEEsavR23oF.basis.glb_12" → 12
    # goal 12 at habitat (3, ., −1): view points (3.5, ., −1) and (3, ., −0.5)
    assert chair.view_points[:2] == ((3.5, 1.0), (3.0, 0.5))
    assert len(chair.view_points) == 4
    assert chair.geodesic_distance == 4.2
    assert chair.start.yaw == pytest.approx(math.pi / 2)
    assert eps[1].start.xy == (1.0, 1.0) and eps[1].start.yaw == pytest.approx(math.pi)
    assert chair.info["source_episode_id"] == "0"
    assert chair.info["max_view_point_iou"] == pytest.approx(0.3)
    assert (chair.max_steps, chair.success_distance) == (500, 0.25)
    # the content file alone, and the content of named scenes only
    assert load_ovon(OVON_CONTENT) == eps
    assert load_ovon(OVON, scenes=["TEEsavR23oF"]) == eps


def test_ovon_goals_key_and_object_ids() -> None:
    from sapnav_bt.eval.datasets.common import FieldReader

    scene_id = "hm3d/val/00800-TEEsavR23oF/TEEsavR23oF.basis.glb"
    assert goals_key(scene_id, "potted plant") == "TEEsavR23oF.basis.glb_potted plant"
    r = FieldReader("f")
    assert parse_object_id("TEEsavR23oF.basis.glb_12", r, "x") == 12
    assert parse_object_id("a_b_c_7", r, "x") == 7
    assert parse_object_id(5, r, "x") == 5
    for bad in ["abc", "x_", True, 1.5, None]:
        with pytest.raises(EpisodeFileError):
            parse_object_id(bad, r, "x")


def test_ovon_main_file_goals_are_a_fallback(tmp_path: Path) -> None:
    root = tmp_path / "val"
    content = read(OVON_CONTENT)
    write(
        root / "val.json.gz",
        {"episodes": [], "goals_by_category": content.pop("goals_by_category")},
    )
    write(root / "content" / "TEEsavR23oF.json.gz", content)
    assert len(load_ovon(root)) == 3


@pytest.mark.parametrize(
    ("mutate", "field"),
    [
        (lambda d: d.pop("episodes"), "episodes"),
        (
            lambda d: d["episodes"][1]["info"].pop("geodesic_distance"),
            "episodes.1.info.geodesic_distance",
        ),
        (
            lambda d: d["episodes"][0].__setitem__("start_rotation", [0, 0, 0, 0, 1]),
            "episodes.0.start_rotation",
        ),
        (
            lambda d: d["episodes"][2].__setitem__("object_category", "sofa"),
            "episodes.2.object_category",
        ),
        (
            lambda d: d["goals_by_category"]["TEEsavR23oF.basis.glb_chair"][1].__setitem__(
                "object_id", "chair"
            ),
            "goals_by_category.TEEsavR23oF.basis.glb_chair.1.object_id",
        ),
        (
            lambda d: d["episodes"][0].__setitem__("scene_id", "/data/hm3d/TEEsavR23oF.basis.glb"),
            "episodes.0.scene_id",
        ),
        (
            lambda d: d["episodes"][0].__setitem__("scene_id", "hm3d/../../etc/TEEsavR23oF.glb"),
            "episodes.0.scene_id",
        ),
        (
            lambda d: d["episodes"][1]["info"].__setitem__("geodesic_distance", -1),
            "episodes.1.info.geodesic_distance",
        ),
    ],
)
def test_ovon_malformed_fields(tmp_path: Path, mutate: Any, field: str) -> None:
    root = ovon_copy(tmp_path, mutate)
    with pytest.raises(EpisodeFileError) as err:
        load_ovon(root)
    _assert_error(err.value, root / "content" / OVON_CONTENT.name, field)


def test_ovon_scene_names_cannot_escape(tmp_path: Path) -> None:
    for bad in ["../val_unseen/content/TEEsavR23oF", "/tmp/x", "sub/TEEsavR23oF"]:
        with pytest.raises(EpisodeFileError) as err:
            load_ovon(OVON, scenes=[bad])
        assert err.value.field == "scenes.0"
    root = tmp_path / "split"
    (root / "content").mkdir(parents=True)
    outside = write(tmp_path / "outside.json.gz", read(OVON_CONTENT))
    (root / "content" / "evil.json.gz").symlink_to(outside)
    with pytest.raises(EpisodeFileError, match="outside"):
        load_ovon(root)
    (tmp_path / "none").mkdir()
    with pytest.raises(EpisodeFileError, match=r"no none\.json\.gz"):
        load_ovon(tmp_path / "none")


def test_ovon_truncated_content(tmp_path: Path) -> None:
    root = ovon_copy(tmp_path, lambda d: None)
    path = root / "content" / OVON_CONTENT.name
    path.write_bytes(path.read_bytes()[:-30])
    with pytest.raises(EpisodeFileError) as err:
        load_ovon(root)
    assert err.value.path == str(path)
