"""What real homes have, in house files: docs/examples/real_home.yaml loaded and rendered."""

from __future__ import annotations

import hashlib
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from sapnav_bt.core.config import CameraConfig
from sapnav_bt.core.errors import HouseFileError
from sapnav_bt.core.types import Pose
from sapnav_bt.sim.house import House, house_from_dict, house_to_dict, load_house, save_house
from sapnav_bt.sim.navgrid import NavGrid
from sapnav_bt.sim.raster import WINDOW_GLASS_COLOUR, WorldRaster, rasterize
from sapnav_bt.sim.relations import relation_holds
from sapnav_bt.sim.render import Renderer

EXAMPLE = Path("docs/examples/real_home.yaml")
TWO_ROOMS = Path("docs/examples/two_rooms.yaml")
#: sha256 of four renders of two_rooms.yaml taken before this feature work (commit 525537e)
TWO_ROOMS_DIGEST = "697a532b3bb71c8320a3ab22c9e7711da13f9bb7f00fcb51f4b05f2333f69225"


@pytest.fixture(scope="module")
def house() -> House:
    return load_house(EXAMPLE)


@pytest.fixture(scope="module")
def raster(house: House) -> WorldRaster:
    return rasterize(house)


def _cell(raster: WorldRaster, x: float, y: float) -> tuple[int, int]:
    return raster.spec.cell_of(x, y)


def test_existing_house_renders_byte_identical() -> None:
    r = Renderer(rasterize(load_house(TWO_ROOMS)), CameraConfig())
    h = hashlib.sha256()
    for x, y, yaw in [(2.0, 1.0, 1.2), (6.0, 1.5, 0.0), (8.0, 0.5, 2.0), (3.0, 1.5, 3.14)]:
        o = r.render(Pose(x=x, y=y, yaw=yaw))
        h.update(o.rgb.tobytes())
        h.update(o.instance.tobytes())
        h.update(o.depth_raw.tobytes())
    assert h.hexdigest() == TWO_ROOMS_DIGEST


def test_existing_house_saves_as_before(tmp_path: Path) -> None:
    house = load_house(TWO_ROOMS)
    data = house_to_dict(house)
    for o in data["objects"]:
        assert not {"parts", "colours", "materials", "open_top", "hidden"} & set(o)
    assert all("state" not in d for d in data["doors"])


def test_round_trip_with_every_feature(house: House, tmp_path: Path) -> None:
    for ext in ("yaml", "json"):
        again = load_house(save_house(house, tmp_path / f"h.{ext}"))
        assert again == house


def test_doors_closed_exterior_open(house: House, raster: WorldRaster) -> None:
    nav = NavGrid.from_raster(raster, agent_radius=0.18)
    assert bool(nav.navigable_at(np.array([5.0]), np.array([1.0]))[0])  # open d0
    assert not bool(nav.navigable_at(np.array([5.0]), np.array([3.0]))[0])  # closed d1
    r, c = _cell(raster, 5.0, 3.0)
    assert raster.instances[int(raster.layer_id[r, c, 0])].name == "d1"
    assert raster.top[r, c] >= house.doors[1].height - 1e-6
    # the front door: its doorway is a gap, the outside beyond it is not navigable
    r, c = _cell(raster, 3.6, 0.0)
    assert raster.top[r, c] == 0.0
    assert not bool(nav.navigable_at(np.array([3.6]), np.array([-0.3]))[0])
    assert house.doors[2].is_exterior and not house.doors[1].is_open
    # seen from inside, the closed door is rendered and hides the nursery
    ren = Renderer(raster, CameraConfig())
    out = ren.render(Pose(x=4.3, y=3.0, yaw=0.0))
    assert out.stats is not None
    assert out.stats.pixels[raster.door_iid["d1"]] > 1000
    assert out.stats.pixels[raster.object_iid["crib0"]] == 0


def test_window_rendered_bright_and_a_landmark(house: House, raster: WorldRaster) -> None:
    win = house.object("win0")
    assert win.category == "window" and win.wall_mounted
    out = Renderer(raster, CameraConfig()).render(Pose(x=2.0, y=2.0, yaw=math.pi))
    iid = raster.object_iid["win0"]
    assert out.stats is not None and out.stats.pixels[iid] > 1000
    assert raster.instances[iid].colour == WINDOW_GLASS_COLOUR
    assert np.median(out.rgb[out.instance == iid].astype(float)) > 180
    assert relation_holds("near", house.object("counter0"), [win])
    assert not relation_holds("near", house.object("crib0"), [win])


def test_objects_inside_furniture_are_seen(house: House, raster: WorldRaster) -> None:
    ren = Renderer(raster, CameraConfig())
    out = ren.render(Pose(x=3.0, y=2.6, yaw=math.pi / 2))
    assert out.stats is not None
    for b in ("book0", "book1"):
        assert out.stats.pixels[raster.object_iid[b]] > 200, b
    # the crib is hollow inside its rim: its toy is the top of the interior column
    r, c = _cell(raster, 6.5, 3.4)
    assert raster.instances[int(raster.layer_id[r, c, -1])].name == "toy0"
    r, c = _cell(raster, 6.7, 3.4)
    assert raster.top[r, c] == pytest.approx(0.35)


def test_l_shaped_footprint(house: House, raster: WorldRaster) -> None:
    sofa = house.object("sofa0")
    assert len(sofa.footprint_parts()) == 2
    iid = raster.object_iid["sofa0"]
    # front_yaw +y: the back strip spans the width, the notch (front right) is empty
    r, c = _cell(raster, 1.5, 0.9)
    assert raster.layer_id[r, c, 0] == iid
    r, c = _cell(raster, 2.1, 2.0)
    assert raster.top[r, c] == 0.0
    r, c = _cell(raster, 0.8, 2.0)
    assert raster.layer_id[r, c, 0] == iid


def test_several_colours(house: House) -> None:
    vase = house.object("vase0")
    assert vase.colour == "white" and vase.has_attribute("colour", "blue")
    assert vase.has_attribute("colour", "white") and not vase.has_attribute("colour", "red")
    assert house.object("book1").attribute_values("material") == ["fabric", "wood"]


def test_each_of_several_colours_satisfies_a_goal(house: House) -> None:
    """The episode ground truth counts every colour of a multi-coloured object."""
    from sapnav_bt.core.types import AttributeSpec, Goal, Granularity
    from sapnav_bt.sim.episodes import matching_targets

    for colour in ("white", "blue"):
        goal = Goal(
            granularity=Granularity.INSTANCE,
            category="vase",
            attributes=(AttributeSpec(kind="colour", value=colour),),
        )
        assert "vase0" in matching_targets(house, goal)
    red = Goal(
        granularity=Granularity.INSTANCE,
        category="vase",
        attributes=(AttributeSpec(kind="colour", value="red"),),
    )
    assert "vase0" not in matching_targets(house, red)


def _data() -> dict[str, Any]:
    data = yaml.safe_load(EXAMPLE.read_text(encoding="utf-8"))
    assert isinstance(data, dict)
    return data


def _obj(data: dict[str, Any], oid: str) -> dict[str, Any]:
    found: dict[str, Any] = next(o for o in data["objects"] if o["id"] == oid)
    return found


def test_hidden_decoy_opt_out_and_refusal() -> None:
    data = _data()
    del _obj(data, "toy1")["hidden"]
    with pytest.raises(HouseFileError, match=r"toy1 in room r0 is covered on every side.*box0"):
        house_from_dict(data, "h.yaml")


def test_wall_mounted_off_wall_refused() -> None:
    data = _data()
    _obj(data, "win0")["x"] = 0.6
    with pytest.raises(
        HouseFileError, match=r"wall-mounted win0 in room r0 is 0.55 m off its wall"
    ):
        house_from_dict(data, "h.yaml")
    _obj(data, "win0")["hidden"] = True
    house_from_dict(data, "h.yaml")


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda d: _obj(d, "win0").update(wall_mounted=False), "a window is wall-mounted"),
        (lambda d: _obj(d, "vase0").update(colour="red"), "must be the first of colours"),
        (lambda d: _obj(d, "vase0").update(colours=["white", "teal"]), "unknown colour 'teal'"),
        (lambda d: _obj(d, "sofa0").update(parts=[[-0.8, -1.0, 0.9, 1.0]]), "leaves the depth"),
        (lambda d: _obj(d, "crib0").update(open_top=0.9), "open_top"),
        (lambda d: _obj(d, "book0").update(x=2.0), "stands inside bk0"),
        (lambda d: d["doors"][0].update(rooms=["r0", "nowhere"]), "unknown room 'nowhere'"),
        (lambda d: d["doors"][0].update(state="closed"), "no door path"),
        (lambda d: d["rooms"][1].update(id="outside"), "reserved"),
    ],
)
def test_feature_errors(edit, message: str) -> None:  # type: ignore[no-untyped-def]
    data = _data()
    edit(data)
    with pytest.raises(HouseFileError, match=message):
        house_from_dict(data, "h.yaml")


def test_things_under_a_slab_table_show(house: House, raster: WorldRaster) -> None:
    """A desk top on legs: the box under it renders, the floor under it is open in the
    rendering columns, navigation still treats the footprint as an obstacle."""
    assert raster.overhang is not None
    r, c = _cell(raster, 7.2, 1.3)  # under the slab, between the legs, beside the box
    assert raster.top[r, c] == 0.0
    assert raster.overhang.top[r, c] == pytest.approx(0.75)
    nav = NavGrid.from_raster(raster, agent_radius=0.18)
    assert not bool(nav.navigable_at(np.array([7.2]), np.array([1.3]))[0])
    ren = Renderer(raster, CameraConfig())
    out = ren.render(Pose(x=6.0, y=1.2, yaw=0.3))
    assert out.stats is not None
    for oid in ("box1", "desk0", "bottle0"):
        assert out.stats.pixels[raster.object_iid[oid]] > 500, oid
    # the composed frame's statistics are those of its instance image
    assert np.array_equal(
        out.stats.pixels[: int(out.instance.max()) + 1], np.bincount(out.instance.ravel())
    )
    assert int((out.stats.run_r1 - out.stats.run_r0).sum()) == out.instance.size
    # the slab hides the box from above: its top face is under the slab
    from sapnav_bt.sim.visibility import all_surface_samples

    s = all_surface_samples(raster, raster.object_iid["box1"])
    assert s.size and (s.nz > 0).any()
    # depth back-projects onto the slab's top where the slab shows
    iid = raster.object_iid["desk0"]
    v, u = np.argwhere(out.instance == iid)[0]
    assert np.isfinite(out.depth_raw[v, u])


def test_slab_errors() -> None:
    data = _data()
    _obj(data, "desk0")["slab"] = 0.9
    with pytest.raises(HouseFileError, match="slab"):
        house_from_dict(data, "h.yaml")


def test_second_pass_skipped_only_when_it_changes_nothing(
    raster: WorldRaster, monkeypatch: pytest.MonkeyPatch
) -> None:
    ren = Renderer(raster, CameraConfig())
    poses = [
        Pose(x=x, y=y, yaw=a) for x, y in ((6.0, 1.2), (2.5, 2.5)) for a in np.arange(0, 6.3, 0.7)
    ]
    culled = [ren.render(p) for p in poses]
    assert 0 < sum(not ren._overhang_in_view(p) for p in poses) < len(poses)
    monkeypatch.setattr(Renderer, "_overhang_in_view", lambda self, pose: True)
    for p, a in zip(poses, culled, strict=True):
        b = ren.render(p)
        assert np.array_equal(a.instance, b.instance) and np.array_equal(a.rgb, b.rgb)
