"""House files validate, round-trip exactly, and bad files name the path and the field."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import yaml

from sapnav_bt.core import HouseFileError
from sapnav_bt.sim.house import (
    Area,
    Door,
    House,
    HouseObject,
    Room,
    Wall,
    house_to_dict,
    load_house,
    save_house,
)
from sapnav_bt.sim.raster import rasterize

DOCS_EXAMPLE = Path(__file__).resolve().parents[2] / "docs" / "examples" / "two_rooms.yaml"


def small_house() -> House:
    return House(
        name="two-rooms",
        rooms=[
            Room(id="r0", areas=[Area(type="bedroom", rects=[(0, 0, 4, 3)])]),
            Room(
                id="r1",
                areas=[
                    Area(type="living room", rects=[(4, 0, 7, 3)]),
                    Area(type="dining room", rects=[(7, 0, 9, 3)]),
                ],
            ),
        ],
        walls=[
            Wall(id="w0", x0=0, y0=0, x1=9, y1=0),
            Wall(id="w1", x0=0, y0=3, x1=9, y1=3),
            Wall(id="w2", x0=0, y0=0, x1=0, y1=3),
            Wall(id="w3", x0=9, y0=0, x1=9, y1=3),
            Wall(id="w4", x0=4, y0=0, x1=4, y1=3),
        ],
        doors=[Door(id="d0", x=4, y=1.5, axis="y", rooms=("r0", "r1"))],
        objects=[
            HouseObject(
                id="bed0",
                category="bed",
                room="r0",
                x=1.2,
                y=1.5,
                width=1.6,
                depth=2.0,
                top=0.55,
                colour="white",
                material="fabric",
                size="large",
                shape="rectangular",
            ),
            HouseObject(
                id="sofa0",
                category="couch",
                room="r1",
                x=5.5,
                y=0.6,
                width=2.0,
                depth=0.9,
                front_yaw=1.5708,
                top=0.8,
                colour="blue",
                material="fabric",
                size="large",
                shape="rectangular",
            ),
        ],
    )


@pytest.mark.parametrize("suffix", [".yaml", ".yml", ".json"])
def test_round_trip_is_exact(tmp_path: Path, suffix: str) -> None:
    h = small_house()
    p = save_house(h, tmp_path / f"h{suffix}")
    h2 = load_house(p)
    assert h2 == h
    assert house_to_dict(h2) == house_to_dict(h)
    assert h.objects[1].category == "sofa"  # synonyms are canonicalised on load


def test_house_queries() -> None:
    h = small_house()
    assert h.room_at(1, 1) is not None and h.room_at(1, 1).id == "r0"  # type: ignore[union-attr]
    assert h.area_type_at(8, 1) == "dining room"
    assert h.rooms[1].is_open_plan and h.rooms[1].types == ["living room", "dining room"]
    assert h.doors[0].inward_normal(h.rooms[0]) == (-1.0, 0.0)
    assert h.doors[0].inward_normal(h.rooms[1]) == (1.0, 0.0)
    assert h.floor_area_m2 == pytest.approx(27.0)
    assert [o.id for o in h.objects_of("sofa")] == ["sofa0"]


def _write(tmp_path: Path, data: object, name: str = "bad.yaml") -> Path:
    p = tmp_path / name
    p.write_text(yaml.safe_dump(data))
    return p


@pytest.mark.parametrize(
    ("mutate", "field"),
    [
        (lambda d: d["objects"][0].update(top="high"), "objects.0.top"),
        (lambda d: d["objects"][0].update(category="spaceship"), "objects.0.category"),
        (lambda d: d["objects"][0].update(colour="plaid"), "objects.0.colour"),
        (lambda d: d["objects"][0].update(top=0.0), "objects.0"),
        (lambda d: d["rooms"][0]["areas"][0].update(type="dungeon"), "rooms.0.areas.0.type"),
        (lambda d: d["rooms"][0]["areas"][0].update(rects=[[0, 0, -1, 3]]), "rooms.0.areas.0"),
        (lambda d: d["doors"][0].update(rooms=["r0", "r9"]), "doors.0"),
        (lambda d: d["objects"][0].update(x=50.0), "objects.0"),
        (lambda d: d.update(colour="x"), "colour"),
        (lambda d: d["rooms"][0].update(floor_colour=[300, 0, 0]), "rooms.0.floor_colour"),
    ],
)
def test_bad_file_names_path_and_field(tmp_path: Path, mutate, field: str) -> None:  # type: ignore[no-untyped-def]
    d = house_to_dict(small_house())
    mutate(d)
    p = _write(tmp_path, d)
    with pytest.raises(HouseFileError) as exc:
        load_house(p)
    assert str(p) in str(exc.value)
    assert field in str(exc.value)


def test_unreadable_and_malformed_files(tmp_path: Path) -> None:
    with pytest.raises(HouseFileError, match="cannot read"):
        load_house(tmp_path / "missing.yaml")
    p = tmp_path / "x.json"
    p.write_text("{not json")
    with pytest.raises(HouseFileError, match="not valid JSON"):
        load_house(p)
    p = tmp_path / "x.txt"
    p.write_text("{}")
    with pytest.raises(HouseFileError, match="extension"):
        load_house(p)
    p = _write(tmp_path, [1, 2])
    with pytest.raises(HouseFileError, match="mapping"):
        load_house(p)
    p = tmp_path / "dup.json"
    d = house_to_dict(small_house())
    d["walls"][1]["id"] = "w0"
    p.write_text(json.dumps(d))
    with pytest.raises(HouseFileError, match="duplicate id"):
        load_house(p)


def test_raster_paints_walls_doors_objects_and_stacks() -> None:
    h = small_house().model_copy(deep=True)
    h.objects.append(
        HouseObject(
            id="ns",
            category="nightstand",
            room="r0",
            x=3.5,
            y=2.6,
            width=0.4,
            depth=0.4,
            top=0.55,
            colour="brown",
            material="wood",
            size="small",
            shape="square",
        )
    )
    h.objects.append(
        HouseObject(
            id="lamp",
            category="lamp",
            room="r0",
            x=3.5,
            y=2.6,
            width=0.2,
            depth=0.2,
            bottom=0.55,
            top=1.0,
            supported_by="ns",
            colour="yellow",
            material="metal",
            size="small",
            shape="tall",
        )
    )
    h.objects.append(
        HouseObject(
            id="pic",
            category="picture",
            room="r0",
            x=2.0,
            y=2.96,
            width=0.8,
            depth=0.1,
            bottom=1.2,
            top=1.7,
            wall_mounted=True,
            colour="red",
            material="wood",
            size="medium",
            shape="rectangular",
        )
    )
    h = House.model_validate(h.model_dump())
    ras = rasterize(h)
    spec = ras.spec
    r, c = spec.cell_of(3.5, 2.6)
    assert ras.layer_id[r, c, 0] == ras.object_iid["ns"]
    assert ras.top[r, c] == pytest.approx(1.0)
    import numpy as np

    z = np.array([0.3, 0.8])
    ids = ras.instance_at_height(np.array([r, r]), np.array([c, c]), z)
    assert list(ids) == [ras.object_iid["ns"], ras.object_iid["lamp"]]
    # the picture splits the wall it hangs on
    r, c = spec.cell_of(2.0, 2.98)
    ids = ras.instance_at_height(np.array([r] * 3), np.array([c] * 3), np.array([0.5, 1.5, 2.2]))
    assert ids[1] == ras.object_iid["pic"] and ids[0] == ids[2] != ids[1]
    # the door gap is open floor, its jambs carry the door id
    r, c = spec.cell_of(4.0, 1.5)
    assert ras.top[r, c] == 0 and ras.room_index[r, c] >= 0
    r, c = spec.cell_of(4.0, 1.5 + 0.45 + 0.02)
    assert ras.layer_id[r, c, 0] == ras.door_iid["d0"]
    # the open-plan room's areas keep their types
    r, c = spec.cell_of(8.0, 1.5)
    assert ras.room_index[r, c] == 1


def test_docs_example_loads() -> None:
    h = load_house(DOCS_EXAMPLE)
    assert len(h.rooms) >= 2 and h.doors and h.objects


def test_yaml_boolean_key_is_explained(tmp_path: Path) -> None:
    text = DOCS_EXAMPLE.read_text().replace("supported_by: ns0", "on: ns0")
    p = tmp_path / "h.yaml"
    p.write_text(text)
    with pytest.raises(HouseFileError, match="supported_by") as exc:
        load_house(p)
    assert "objects.2" in str(exc.value)


def _two_rooms() -> dict[str, object]:
    from sapnav_bt.sim.generator import generate_house
    from sapnav_bt.sim.house import house_to_dict

    return house_to_dict(generate_house(3))


def _overlap(d: Any) -> None:
    first = d["rooms"][0]["areas"][0]["rects"][0]
    d["rooms"][1]["areas"][0]["rects"].append(list(first))


def _door_off_wall(d: Any) -> None:
    d["doors"][0].update(x=d["doors"][0]["x"] + 2.0, y=d["doors"][0]["y"] + 2.0)


def _huge(d: Any) -> None:
    d["rooms"][0]["areas"][0]["rects"][0][2] = 100000.0


@pytest.mark.parametrize(
    ("edit", "needle"),
    [
        (_overlap, "overlap"),
        (_door_off_wall, "a door must sit on the wall"),
        (lambda d: d["objects"][0].update(x=True), "got the boolean true"),
        (lambda d: d.update(doors=[]), "have no door path"),
        (_huge, "the house spans"),
        # found by the CI fuzz run: a wall end at 1e308 overflowed the rasteriser
        (lambda d: d["walls"][0].update(x0=1e308), "lies more than 1 m outside"),
        (lambda d: d["doors"][0].update(y=-1e300), "lies more than 1 m outside"),
    ],
)
def test_semantically_wrong_houses_are_refused(edit: Any, needle: str) -> None:
    from sapnav_bt.core.errors import HouseFileError
    from sapnav_bt.sim.house import house_from_dict

    data = _two_rooms()
    edit(data)
    with pytest.raises(HouseFileError, match=needle):
        house_from_dict(data, "hostile.yaml")


def test_a_supported_by_cycle_is_refused() -> None:
    from sapnav_bt.core.errors import HouseFileError
    from sapnav_bt.sim.house import house_from_dict

    data = _two_rooms()
    objs = data["objects"]  # type: ignore[index]
    a, b = objs[0], objs[1]  # type: ignore[index]
    b["room"], b["x"], b["y"] = a["room"], a["x"], a["y"]
    a["supported_by"], b["supported_by"] = b["id"], a["id"]
    with pytest.raises(HouseFileError, match="supported_by cycle"):
        house_from_dict(data, "cycle.yaml")
