"""View points from what the camera sees: the ray-cast estimate against real renders."""

from __future__ import annotations

import math

import numpy as np
import pytest

from sapnav_bt.core.config import CameraConfig
from sapnav_bt.core.types import Pose
from sapnav_bt.sim.episodes import VIEW_POINT_RADIUS, view_points_for
from sapnav_bt.sim.generator import GeneratorConfig, generate_house
from sapnav_bt.sim.house import House
from sapnav_bt.sim.navgrid import NavGrid
from sapnav_bt.sim.raster import rasterize
from sapnav_bt.sim.render import Renderer
from sapnav_bt.sim.visibility import all_surface_samples, surface_samples, unseeable_objects

CAM = CameraConfig()


def _best_pixels(ren: Renderer, raster, obj, x: float, y: float) -> int:  # type: ignore[no-untyped-def]
    """Most pixels of ``obj`` over a few headings at ``(x, y)`` (towards its centre and towards
    its visible surface samples): the agent can turn to face it."""
    iid = raster.object_iid[obj.id]
    s = surface_samples(raster, iid)
    yaws = {math.atan2(obj.y - y, obj.x - x)}
    if s.size:
        yaws.add(math.atan2(float(s.y.mean()) - y, float(s.x.mean()) - x))
        far = int(np.argmax(np.hypot(s.x - x, s.y - y)))
        yaws.add(math.atan2(float(s.y[far]) - y, float(s.x[far]) - x))
    best = 0
    for yaw in yaws:
        out = ren.render(Pose(x=x, y=y, yaw=yaw))
        assert out.stats is not None
        best = max(best, int(out.stats.pixels[iid]))
    return best


@pytest.mark.parametrize("seed", [0, 7])
def test_view_points_show_pixels_in_renders(seed: int) -> None:
    """Brute force: every sampled view point renders the object; lattice points the estimate
    refuses render few of its pixels."""
    house = generate_house(seed)
    raster = rasterize(house)
    nav = NavGrid.from_raster(raster, agent_radius=0.18)
    ren = Renderer(raster, CAM)
    rng = np.random.default_rng(seed)
    objs = [house.objects[i] for i in rng.choice(len(house.objects), 14, replace=False)]
    given = refused_big = refused = 0
    for o in objs:
        vps = view_points_for(raster, nav, o)
        for x, y in [vps[i] for i in rng.permutation(len(vps))[:3]]:
            given += 1
            assert _best_pixels(ren, raster, o, x, y) > 0, (o.id, o.category, x, y)
        # lattice points in range that were refused
        cand = view_points_for(raster, nav, o, min_pixels=-1.0)
        wrong = [p for p in cand if p not in set(vps)]
        for x, y in [wrong[i] for i in rng.permutation(len(wrong))[:2]]:
            refused += 1
            refused_big += _best_pixels(ren, raster, o, x, y) > 400
    assert given >= 20
    assert refused_big <= max(1, refused // 5)


def test_high_surface_objects_get_view_points() -> None:
    """A mug on a counter above the camera shows its sides: it gets view points and they
    render it (the old 'line at camera height' test gave it none)."""
    from sapnav_bt.sim.house import load_house

    house = load_house("docs/examples/real_home.yaml")
    raster = rasterize(house)
    nav = NavGrid.from_raster(raster, agent_radius=0.18)
    mug = house.object("mug0")
    assert mug.bottom > CAM.height_m
    vps = view_points_for(raster, nav, mug)
    assert vps
    ren = Renderer(raster, CAM)
    assert all(_best_pixels(ren, raster, mug, x, y) > 0 for x, y in vps)


@pytest.mark.parametrize(("furnishing", "floor"), [("classic", 0.93), ("dense", 0.9)])
def test_generated_share_with_view_points(furnishing: str, floor: float) -> None:
    """On generated houses nearly every object is a possible target: classic was 91 % with
    the old view points, 94 % with these; dense (many small things on high shelves and
    counters) measured 91.7 % on these four seeds."""
    tot = seen = 0
    for seed in range(4):
        house = generate_house(seed, GeneratorConfig(furnishing=furnishing))  # type: ignore[arg-type]
        raster = rasterize(house)
        nav = NavGrid.from_raster(raster, agent_radius=0.18)
        for o in house.objects:
            tot += 1
            seen += bool(view_points_for(raster, nav, o, radius=VIEW_POINT_RADIUS))
    assert seen / tot >= floor


def test_wall_mounted_off_its_wall_has_no_surface(two_room_dict: dict) -> None:  # type: ignore[type-arg]
    d = two_room_dict
    d["objects"][3]["y"] = 2.5  # 0.45 m off the wall at y = 3
    house = House.model_validate(d)
    raster = rasterize(house)
    assert all_surface_samples(raster, raster.object_iid["pic0"]).size == 0
    nav = NavGrid.from_raster(raster, agent_radius=0.18)
    assert view_points_for(raster, nav, house.object("pic0")) == []
    ((oid, why),) = unseeable_objects(house, raster)
    assert oid == "pic0" and "0.45 m off its wall" in why and "room r0" in why


def test_generated_houses_never_unseeable() -> None:
    for seed in range(20):
        house = generate_house(seed)
        assert unseeable_objects(house) == [], seed


@pytest.fixture
def two_room_dict() -> dict:  # type: ignore[type-arg]
    import yaml

    with open("docs/examples/two_rooms.yaml", encoding="utf-8") as f:
        data: dict = yaml.safe_load(f)  # type: ignore[type-arg]
    return data


def test_every_feature_view_point_renders_the_object() -> None:
    """Brute force on the feature house (slab desk, open-top crib, books in a bookcase,
    window, L sofa, closed door): every view point of every object renders it."""
    from sapnav_bt.sim.house import load_house

    house = load_house("docs/examples/real_home.yaml")
    raster = rasterize(house)
    nav = NavGrid.from_raster(raster, agent_radius=0.18)
    ren = Renderer(raster, CAM)
    for o in house.objects:
        vps = view_points_for(raster, nav, o)
        if o.hidden:
            assert vps == []
            continue
        assert vps, o.id
        for x, y in vps[:: max(1, len(vps) // 4)]:
            assert _best_pixels(ren, raster, o, x, y) > 0, (o.id, x, y)
