"""Tests of the top-down map and the PNG helpers."""

from __future__ import annotations

import math
from pathlib import Path

import cv2
import numpy as np

from sapnav_bt.core.config import CameraConfig
from sapnav_bt.core.types import Pose
from sapnav_bt.sim.house import Area, Door, House, HouseObject, Room, Wall
from sapnav_bt.sim.raster import rasterize
from sapnav_bt.sim.topdown import (
    draw_topdown,
    draw_topdown_layout,
    render_views,
    save_png,
)


def make_house() -> House:
    """A 6×4 m open-plan room (living + dining) joined by a door to a 4×4 m bedroom."""
    rooms = [
        Room(
            id="main",
            areas=[
                Area(type="living room", rects=[(0.0, 0.0, 3.5, 4.0)]),
                Area(type="dining room", rects=[(3.5, 0.0, 6.0, 4.0)]),
            ],
        ),
        Room(
            id="bed",
            areas=[Area(type="bedroom", rects=[(6.0, 0.0, 10.0, 4.0)])],
            floor_colour=(120, 140, 170),
        ),
    ]
    walls = [
        Wall(id="ws", x0=0, y0=0, x1=10, y1=0),
        Wall(id="wn", x0=0, y0=4, x1=10, y1=4),
        Wall(id="ww", x0=0, y0=0, x1=0, y1=4),
        Wall(id="we", x0=10, y0=0, x1=10, y1=4),
        Wall(id="wm", x0=6, y0=0, x1=6, y1=4),
    ]
    doors = [Door(id="d1", x=6.0, y=2.0, axis="y", rooms=("main", "bed"))]
    objects = [
        HouseObject(
            id="sofa1",
            category="sofa",
            room="main",
            x=1.5,
            y=1.0,
            width=2.0,
            depth=0.9,
            top=0.8,
            colour="green",
            material="fabric",
            size="large",
            shape="rectangular",
        )
    ]
    return House(rooms=rooms, walls=walls, doors=doors, objects=objects)


def test_topdown_draws_house_and_agent(tmp_path: Path) -> None:
    raster = rasterize(make_house())
    agent = Pose(x=8.0, y=1.0, yaw=math.pi / 2)
    img, layout = draw_topdown_layout(
        raster,
        scale_px_per_m=40,
        agent=agent,
        trajectory=[(2.0, 2.0), (5.0, 2.0), (8.0, 1.0)],
        view_points=[(1.5, 2.0)],
        highlight_ids={"sofa1"},
    )
    x0, y0, x1, y1 = raster.spec.extent
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert img.shape[1] == round((x1 - x0) * 40)
    assert len(np.unique(img.reshape(-1, 3), axis=0)) > 20  # not blank
    # the agent marker (red) is drawn where the agent stands; image up is +y
    title = layout.body_origin[0]
    col = round((agent.x - x0) * 40)
    row = title + round((y1 - agent.y) * 40)
    patch = img[row - 3 : row + 4, col - 3 : col + 4].reshape(-1, 3).astype(int)
    assert ((patch[:, 0] > 180) & (patch[:, 1] < 80) & (patch[:, 2] < 80)).sum() > 10
    # the red marker is not at the mirrored position (rows are flipped)
    mrow = title + round((agent.y - y0) * 40)
    mpatch = img[mrow - 3 : mrow + 4, col - 3 : col + 4].reshape(-1, 3).astype(int)
    assert ((mpatch[:, 0] > 180) & (mpatch[:, 1] < 80) & (mpatch[:, 2] < 80)).sum() == 0
    path = tmp_path / "map.png"
    save_png(path, img)
    back = cv2.imread(str(path))
    assert back is not None
    back = back[:, :, ::-1]
    np.testing.assert_array_equal(back, img)
    plain = draw_topdown(raster, labels=False, scale_px_per_m=20)
    assert plain.shape[1] == round((x1 - x0) * 20)
    assert draw_topdown(raster).shape[1] == round((x1 - x0) * 80)  # the default: 80 px/m


def test_render_views_png_ready() -> None:
    raster = rasterize(make_house())
    views = render_views(raster, CameraConfig(width=80, height=60), Pose(x=2.0, y=2.0, yaw=0.0))
    assert set(views) == {"rgb", "depth", "instance"}
    for im in views.values():
        assert im.shape == (60, 80, 3) and im.dtype == np.uint8
    again = render_views(raster, CameraConfig(width=80, height=60), Pose(x=2.0, y=2.0, yaw=0.0))
    np.testing.assert_array_equal(views["instance"], again["instance"])


def _boxes_overlap(a: tuple[int, int, int, int], b: tuple[int, int, int, int]) -> bool:
    return not (a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1])


def test_generated_house_labels_never_overlap_and_the_legend_covers_what_is_drawn() -> None:
    from sapnav_bt.sim.generator import generate_house

    for seed in (0, 3, 146):  # 146: the largest generated house (14 rooms)
        house = generate_house(seed)
        raster = rasterize(house)
        target = house.objects[0].id
        agent = Pose(x=house.rooms[0].areas[0].rects[0][0] + 0.5, y=1.0, yaw=0.0)
        _, layout = draw_topdown_layout(
            raster,
            agent=agent,
            trajectory=[(agent.x, agent.y), (agent.x + 1.0, agent.y)],
            view_points=[(agent.x, agent.y + 0.5)],
            highlight_ids={target},
        )
        boxes = layout.label_boxes
        assert len(boxes) == len(layout.labels) > 10
        for i, a in enumerate(boxes):
            for b in boxes[i + 1 :]:
                assert not _boxes_overlap(a, b), (seed, a, b)
        # the target's label is always placed, whatever else had to go
        assert house.objects[0].category in layout.labels
        assert layout.used_kinds == layout.legend_kinds
        assert {"door", "target", "path", "start", "agent", "view point"} <= layout.legend_kinds


def test_a_house_only_picture_has_no_legend_for_marks_it_lacks() -> None:
    _, layout = draw_topdown_layout(rasterize(make_house()))
    assert layout.legend_kinds == {"door"}
    assert not layout.dropped or all(isinstance(t, str) for t in layout.dropped)
