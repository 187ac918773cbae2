"""Viewpoint selection: ring sampling, filters, 2.5-D visibility and the choice of v*."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
import pytest

from sapnav_bt.avv.viewpoints import (
    ViewpointSelector,
    min_view_distance,
    sample_viewpoints,
    subsample_footprint,
    vertical_fov,
    visibility_scores,
)
from sapnav_bt.core.config import AVVConfig
from sapnav_bt.core.errors import InputError
from sapnav_bt.mapping.grid_maps import MapStack

H_CAM = 0.88
VFOV = vertical_fov(math.radians(79.0), 640, 480)  # ≈ 63.5°, Habitat's HM3D camera
RES = 0.05


def make_maps(size_m: float = 8.0) -> MapStack:
    """An 8 × 8 m map around the origin: all explored, navigable floor of known height 0."""
    maps = MapStack(resolution=RES, centre=(0.0, 0.0), initial_size_m=size_m)
    maps.add_layer("explored", np.bool_, True)
    maps.add_layer("navigable", np.bool_, True)
    maps.add_layer("obstacle", np.bool_, False)
    maps.add_layer("height", np.float32, 0.0)
    maps.add_layer("height_known", np.bool_, True)
    return maps


def box(maps: MapStack, x0: float, y0: float, x1: float, y1: float, height: float) -> None:
    """An obstacle of ``height`` over the box (not navigable)."""
    rs, cs = maps.window(x0, y0, x1 - 1e-6, y1 - 1e-6)
    maps["height"][rs, cs] = height
    maps["obstacle"][rs, cs] = True
    maps["navigable"][rs, cs] = False


def footprint(
    maps: MapStack, x0: float, y0: float, x1: float, y1: float, height: float
) -> tuple[npt.NDArray[np.int64], npt.NDArray[np.int64]]:
    """Target footprint cells of an object of ``height`` over the box."""
    box(maps, x0, y0, x1, y1, height)
    rs, cs = maps.window(x0, y0, x1 - 1e-6, y1 - 1e-6)
    rr, cc = np.mgrid[rs, cs]
    return rr.ravel().astype(np.int64), cc.ravel().astype(np.int64)


def vis_from(
    maps: MapStack, vx: float, vy: float, fr: np.ndarray, fc: np.ndarray, h: float
) -> float:
    out = visibility_scores(maps, np.array([[vx, vy]]), fr, fc, H_CAM, np.full(fr.size, h))
    return float(out[0])


# -- sampling --------------------------------------------------------------------------------
def test_sample_viewpoints_matches_the_paper() -> None:
    cfg = AVVConfig()
    c = (1.3, -0.7)
    pts = sample_viewpoints(c, cfg.ring_radii, cfg.n_theta)
    assert pts.shape == (120, 2)
    rel = pts - np.array(c)
    for i, r in enumerate(cfg.ring_radii):
        ring = rel[i * 24 : (i + 1) * 24]
        np.testing.assert_allclose(np.hypot(ring[:, 0], ring[:, 1]), r)
        ang = np.mod(np.arctan2(ring[:, 1], ring[:, 0]), 2 * np.pi)
        np.testing.assert_allclose(ang, 2 * np.pi * np.arange(24) / 24, atol=1e-9)


def test_min_view_distance() -> None:
    assert abs(math.degrees(VFOV) - 63.45) < 0.1
    assert min_view_distance(H_CAM, 0.2, VFOV) == pytest.approx(0.68 / math.tan(VFOV / 2))
    assert min_view_distance(H_CAM, 1.5, VFOV) == 0.0
    with pytest.raises(InputError):
        min_view_distance(H_CAM, 0.2, 0.0)


# -- filters ---------------------------------------------------------------------------------
def test_low_objects_push_the_inner_ring_away() -> None:
    sel = ViewpointSelector(AVVConfig(), H_CAM, VFOV, agent_radius=0.18)
    for top, inner_kept in ((0.2, False), (0.8, True)):
        maps = make_maps()
        fr, fc = footprint(maps, -0.1, -0.1, 0.1, 0.1, top)
        choice = sel.select(maps, fr, fc, top, agent_xy=(3.0, 0.0))
        assert choice is not None
        ring0 = slice(0, 24)
        assert bool(choice.kept[ring0].all()) is inner_kept
        if not inner_kept:
            assert set(choice.reasons[ring0]) == {"too close"}
            assert choice.min_distance == pytest.approx(1.10, abs=0.01)
        assert choice.kept[24:].all()  # 1.2 m and beyond: far enough for both


def test_obstacle_and_unexplored_viewpoints_are_dropped() -> None:
    maps = make_maps()
    fr, fc = footprint(maps, -0.1, -0.1, 0.1, 0.1, 0.8)
    box(maps, 1.0, -0.2, 1.4, 0.2, 1.0)  # covers the 1.2 m sample at θ = 0
    rs, cs = maps.window(-2.6, -0.2, -1.8, 0.2)  # samples at θ = π, r = 2.0 / 2.4
    maps["explored"][rs, cs] = False
    maps["navigable"][rs, cs] = False
    sel = ViewpointSelector(AVVConfig(), H_CAM, VFOV, agent_radius=0.18)
    choice = sel.select(maps, fr, fc, 0.8, agent_xy=(0.0, 3.0))
    assert choice is not None
    assert choice.reasons[24 + 0] == "not navigable" and not choice.kept[24]
    assert choice.reasons[3 * 24 + 12] == "unexplored"
    assert choice.reasons[4 * 24 + 12] == "unexplored"
    assert np.isnan(choice.visibility[24])
    assert choice.n_kept == 120 - 3


def test_off_grid_viewpoints_count_as_unexplored() -> None:
    maps = make_maps(size_m=4.0)
    fr, fc = footprint(maps, 1.0, -0.1, 1.2, 0.1, 0.8)
    sel = ViewpointSelector(AVVConfig(), H_CAM, VFOV, agent_radius=0.18)
    choice = sel.select(maps, fr, fc, 0.8, agent_xy=(0.0, 0.0))
    assert choice is not None
    assert choice.reasons[4 * 24 + 0] == "unexplored"  # x ≈ 3.5, off the 4 m grid


# -- visibility on hand-built height maps ------------------------------------------------------
def test_wall_hides_open_line_sees() -> None:
    maps = make_maps()
    fr, fc = footprint(maps, -0.1, -0.1, 0.1, 0.1, 0.8)
    assert vis_from(maps, 1.5, 0.0, fr, fc, 0.8) == 1.0
    box(maps, 0.7, -1.0, 0.8, 1.0, 2.5)
    assert vis_from(maps, 1.5, 0.0, fr, fc, 0.8) == 0.0
    assert vis_from(maps, -1.5, 0.0, fr, fc, 0.8) == 1.0  # the other side is open


def test_low_obstacle_does_not_hide_a_taller_target() -> None:
    maps = make_maps()
    fr, fc = footprint(maps, -0.1, -0.1, 0.1, 0.1, 0.8)
    box(maps, 0.2, -0.5, 0.5, 0.5, 0.3)
    assert vis_from(maps, 1.5, 0.0, fr, fc, 0.8) == 1.0
    # but a 0.1 m target behind the same box is hidden (the ray is below 0.3 m there)
    assert vis_from(maps, 1.5, 0.0, fr, fc, 0.1) == 0.0


def test_half_wall_hides_half_the_footprint() -> None:
    maps = make_maps()
    fr, fc = footprint(maps, -0.05, -0.25, 0.05, 0.25, 0.8)  # 10 rows × 2 cols
    box(maps, 0.75, 0.0, 0.85, 1.0, 2.5)  # only rays to y > 0 cross it
    assert vis_from(maps, 1.5, 0.0, fr, fc, 0.8) == pytest.approx(0.5, abs=0.05)


def test_unknown_cells_block_only_with_the_flag() -> None:
    maps = make_maps()
    fr, fc = footprint(maps, -0.1, -0.1, 0.1, 0.1, 0.8)
    rs, cs = maps.window(0.6, -1.0, 0.9, 1.0)
    maps["height_known"][rs, cs] = False
    layers = (maps.spec, maps["height"], maps["height_known"])
    vp = np.array([[1.5, 0.0]])
    th = np.full(fr.size, 0.8)
    assert visibility_scores(layers, vp, fr, fc, H_CAM, th)[0] == 1.0
    assert visibility_scores(layers, vp, fr, fc, H_CAM, th, unknown_blocks=True)[0] == 0.0


def test_own_and_footprint_cells_do_not_block() -> None:
    maps = make_maps()
    # a tall object (1.6 m, above the camera): its front cells must not hide its back cells
    fr, fc = footprint(maps, -0.3, -0.3, 0.3, 0.3, 1.6)
    assert vis_from(maps, 1.5, 0.0, fr, fc, 1.6) == 1.0
    box(maps, 1.5, 0.0, 1.55, 0.05, 2.0)  # the viewpoint's own cell is tall
    assert vis_from(maps, 1.5, 0.0, fr, fc, 1.6) == 1.0


def test_matches_a_fine_brute_force_reference() -> None:
    rng = np.random.default_rng(3)
    maps = make_maps()
    fr, fc = footprint(maps, -0.2, -0.2, 0.2, 0.2, 0.7)
    for _ in range(25):
        x, y = rng.uniform(-3.0, 3.0, 2)
        if math.hypot(x, y) > 0.6:
            w, d = rng.uniform(0.1, 0.6, 2)
            box(maps, x, y, x + w, y + d, float(rng.uniform(0.2, 2.0)))
    vp = sample_viewpoints((0.0, 0.0), AVVConfig().ring_radii, 24)
    th = np.full(fr.size, 0.7)
    got = visibility_scores(maps, vp, fr, fc, H_CAM, th)
    spec, hm = maps.spec, maps["height"]
    fp = set(zip(fr.tolist(), fc.tolist(), strict=True))
    ref = np.zeros(len(vp))
    fx, fy = spec.cell_to_world(fr, fc)
    for i, (vx, vy) in enumerate(vp):
        own = spec.cell_of(vx, vy)
        seen = 0
        for x1, y1 in zip(fx, fy, strict=True):
            t = np.linspace(0, 1, 400)[1:-1]
            rr, cc = spec.world_to_cell(vx + t * (x1 - vx), vy + t * (y1 - vy))
            prof = H_CAM + t * (0.7 - H_CAM)
            ok = True
            for r, c, p in zip(rr.tolist(), cc.tolist(), prof, strict=True):
                if (r, c) in fp or (r, c) == own:
                    continue
                if hm[r, c] >= p:
                    ok = False
                    break
            seen += ok
        ref[i] = seen / fr.size
    # viewpoints inside obstacles (never selected) are left out: for one exactly on a cell
    # edge, which cell is "its own" depends on float rounding
    free = maps["navigable"][spec.world_to_cell(vp[:, 0], vp[:, 1])]
    err = np.abs(got - ref)[free]
    assert err.mean() < 0.02
    assert err.max() < 0.15


def test_large_footprints_are_subsampled_deterministically() -> None:
    rr, cc = np.mgrid[0:40, 0:30]
    r, c = subsample_footprint(rr.ravel(), cc.ravel(), 200)
    r2, c2 = subsample_footprint(rr.ravel(), cc.ravel(), 200)
    assert r.size == 200 and np.array_equal(r, r2) and np.array_equal(c, c2)
    assert r.min() == 0 and r.max() == 39  # spread over the whole footprint
    maps = make_maps()
    fr, fc = footprint(maps, -1.0, -0.75, 1.0, 0.75, 0.8)  # 40 × 30 = 1200 cells
    v = visibility_scores(maps, np.array([[2.5, 0.0]]), fr, fc, H_CAM, np.full(fr.size, 0.8))
    assert v[0] == 1.0


def test_empty_inputs() -> None:
    maps = make_maps()
    e = np.zeros(0, dtype=np.int64)
    assert visibility_scores(maps, np.array([[1.0, 0.0]]), e, e, H_CAM, np.zeros(0))[0] == 0.0
    sel = ViewpointSelector(AVVConfig(), H_CAM, VFOV, agent_radius=0.18)
    assert sel.select(maps, e, e, 0.8, agent_xy=(0.0, 0.0)) is None


# -- choosing v* -------------------------------------------------------------------------------
def test_v_star_picks_the_unoccluded_side() -> None:
    maps = make_maps()
    fr, fc = footprint(maps, -0.1, -0.1, 0.1, 0.1, 0.8)
    box(maps, 0.4, -3.0, 0.5, 3.0, 2.5)  # a wall on the +x side
    sel = ViewpointSelector(AVVConfig(), H_CAM, VFOV, agent_radius=0.18)
    choice = sel.select(maps, fr, fc, 0.8, agent_xy=(3.0, 0.0))  # agent behind the wall
    assert choice is not None
    assert choice.best[0] < 0.4 and choice.best_visibility == 1.0
    assert np.nanmax(choice.visibility[choice.points[:, 0] > 0.5]) == 0.0
    yaw_to_c = math.atan2(choice.centre[1] - choice.best[1], choice.centre[0] - choice.best[0])
    assert choice.yaw == pytest.approx(yaw_to_c)


def test_ties_broken_by_path_cost_else_agent_distance() -> None:
    maps = make_maps()
    fr, fc = footprint(maps, -0.1, -0.1, 0.1, 0.1, 0.8)
    sel = ViewpointSelector(AVVConfig(), H_CAM, VFOV, agent_radius=0.18)
    plain = sel.select(maps, fr, fc, 0.8, agent_xy=(3.0, 0.1))
    assert plain is not None and plain.best == pytest.approx((2.4, 0.0))

    goal = np.array([0.0, -3.0])  # e.g. the only door is south: paths go that way

    def cost(points: Sequence[tuple[float, float]]) -> list[float]:
        return [float(np.hypot(*(np.array(p) - goal))) for p in points]

    with_cost = sel.select(maps, fr, fc, 0.8, agent_xy=(3.0, 0.1), path_cost=cost)
    assert with_cost is not None and with_cost.best == pytest.approx((0.0, -2.4), abs=1e-9)
    assert with_cost.path_costs is not None


def test_unreachable_viewpoints_are_dropped() -> None:
    maps = make_maps()
    fr, fc = footprint(maps, -0.1, -0.1, 0.1, 0.1, 0.8)
    sel = ViewpointSelector(AVVConfig(), H_CAM, VFOV, agent_radius=0.18)

    def cost(points: Sequence[tuple[float, float]]) -> list[float]:
        return [math.inf if p[0] > 0 else 1.0 for p in points]

    choice = sel.select(maps, fr, fc, 0.8, agent_xy=(3.0, 0.0), path_cost=cost)
    assert choice is not None and choice.best[0] <= 0.0
    assert "unreachable" in choice.reasons


def test_motion_cost_extension_trades_visibility_for_path() -> None:
    maps = make_maps()
    fr, fc = footprint(maps, -0.05, -0.25, 0.05, 0.25, 0.8)
    box(maps, 0.5, 0.0, 0.6, 3.0, 2.5)  # hides half the footprint from the +x side
    agent = np.array([3.0, 0.0])

    def cost(points: Sequence[tuple[float, float]]) -> list[float]:
        return [float(np.hypot(*(np.array(p) - agent))) for p in points]

    base = ViewpointSelector(AVVConfig(), H_CAM, VFOV, 0.18)
    ext = ViewpointSelector(AVVConfig(motion_cost_lambda=1.0), H_CAM, VFOV, 0.18)
    a = base.select(maps, fr, fc, 0.8, (3.0, 0.0), path_cost=cost)
    b = ext.select(maps, fr, fc, 0.8, (3.0, 0.0), path_cost=cost)
    assert a is not None and b is not None
    assert a.best_visibility == 1.0
    assert b.best_visibility < a.best_visibility
    assert b.path_costs is not None and a.path_costs is not None
    assert b.path_costs[b.best_index] < a.path_costs[a.best_index]
    with pytest.raises(InputError):
        ext.select(maps, fr, fc, 0.8, (3.0, 0.0))


def test_avv_breaks_ties_by_distance_to_the_agent_after_skipping_tried_points() -> None:
    """docs/method.md: ``v*`` is the nearest of the best (not the first ring-major sample)."""
    from dataclasses import replace

    from sapnav_bt.avv.service import AVV
    from sapnav_bt.core.config import SapNavConfig
    from sapnav_bt.core.types import Intrinsics, Pose
    from sapnav_bt.mapping.world import WorldModel
    from sapnav_bt.testing import make_candidate, make_viewpoint_choice

    cfg = SapNavConfig()
    world = WorldModel(cfg, Intrinsics(), 0.88, (0.5, 5.0), Pose(x=0.0, y=0.0, yaw=0.0))
    avv = AVV(cfg, world, 0.88, 0.8)
    pts = np.array([[3.0, 0.0], [1.0, 0.0], [2.0, 0.0], [0.5, 2.0]])
    vis = np.array([0.9, 0.9, 0.9, 0.5])
    choice = replace(
        make_viewpoint_choice((3.0, 0.0), (2.0, 2.0)),
        points=pts,
        visibility=vis,
        objective=vis.copy(),
        kept=np.ones(4, dtype=bool),
        reasons=("",) * 4,
    )
    avv.selector.select = lambda *a, **k: choice  # type: ignore[method-assign]
    cand = make_candidate(5, centre=(2.0, 2.0))
    agent = Pose(x=0.0, y=0.0, yaw=0.0)
    first = avv.choose_viewpoint(cand, agent)
    assert first is not None and first.best == (1.0, 0.0)  # nearest of the three tied at 0.9
    second = avv.choose_viewpoint(cand, agent)  # (1, 0) was tried: the next nearest tie
    assert second is not None and second.best == (2.0, 0.0)
