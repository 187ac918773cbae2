"""A region VQA "no" is only as sure as ``V_k`` is complete: it is weighed by the share of the
room the snapshot frames show, a "no" unsure for that reason sends the agent to look at the
rest of the room (a coverage snapshot), and a "no" from views of the whole room stays final."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from py_trees.common import Status

from sapnav_bt.behaviours.qssr_leaves import SpatialQuery
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Goal, Granularity, Intrinsics, Observation, Pose
from sapnav_bt.mapping.world import WorldModel
from sapnav_bt.qssr.coverage import covered_cells, no_given_coverage, view_coverage
from sapnav_bt.qssr.query import QueryVerdict
from sapnav_bt.qssr.rooms import Snapshot
from sapnav_bt.qssr.service import QSSR
from sapnav_bt.testing import FakePerception, FakeQSSR, FakeWorld, LeafHarness, make_candidate

K = Intrinsics(width=64, height=48, hfov_deg=90.0)
CFG = SapNavConfig()
GOAL = Goal(
    granularity=Granularity.REGION,
    category="plant",
    room_type="bedroom",
    region_description="a blue bed",
)


def _view(x: float, y: float, yaw: float, depth_m: float) -> Observation:
    return Observation(
        rgb=np.zeros((48, 64, 3), np.uint8),
        depth=np.full((48, 64), depth_m, np.float32),
        pose=Pose(x=x, y=y, yaw=yaw),
    )


def test_cells_in_the_cone_and_in_range_are_covered() -> None:
    xs = np.array([2.0, 4.0, -2.0, 2.0, 2.0])
    ys = np.array([0.0, 0.0, 0.0, 1.9, 2.1])  # ahead, beyond the wall, behind, inside, outside
    seen = covered_cells((xs, ys), [_view(0, 0, 0.0, 3.0)], K, 5.0)
    assert seen.tolist() == [True, False, False, True, False]
    # turning the camera round covers what was behind it
    both = covered_cells((xs, ys), [_view(0, 0, 0.0, 3.0), _view(0, 0, math.pi, 3.0)], K, 5.0)
    assert both.tolist() == [True, False, True, True, False]


def test_no_valid_depth_covers_nothing_and_no_cells_are_fully_covered() -> None:
    xs, ys = np.array([1.0]), np.array([0.0])
    assert view_coverage((xs, ys), [_view(0, 0, 0.0, 0.0)], K, 5.0) == 0.0
    assert view_coverage((np.array([]), np.array([])), [], K, 5.0) == 1.0


@pytest.mark.parametrize("q", [0.6, 0.9, 0.99])
def test_the_sureness_of_a_no_runs_from_a_coin_flip_to_the_model_confidence(q: float) -> None:
    assert no_given_coverage(q, 1.0) == pytest.approx(q)
    assert no_given_coverage(q, 0.0) == pytest.approx(0.5)
    values = [no_given_coverage(q, c) for c in np.linspace(0, 1, 11)]
    assert all(a <= b + 1e-12 for a, b in itertools.pairwise(values))


def test_with_the_default_threshold_a_confident_no_needs_three_quarters_of_the_room() -> None:
    t = CFG.qssr.reject_min_confidence
    assert no_given_coverage(0.9, 0.74) < t <= no_given_coverage(0.9, 0.76)


def _qssr(answers: list[QueryVerdict], coverage: float, config: SapNavConfig = CFG) -> QSSR:
    world = WorldModel(config, K, 0.88, (0.5, 5.0), Pose(x=0.0, y=0.0, yaw=0.0))
    q = QSSR(config, world, K, 0.88, 5.0)
    script = list(answers)
    q._check = lambda *a, **kw: script.pop(0)  # type: ignore[method-assign]
    q._coverage_of = lambda room_id: (coverage, (3.0, 4.0))  # type: ignore[method-assign]
    return q


class _Cand:
    """What QSSR reads of a candidate: its footprint and centre."""

    def __init__(self, x: float, y: float) -> None:
        self.rows, self.cols = np.array([1]), np.array([1])
        self.centre = (x, y)


def _place(q: QSSR, cid: int, x: float, y: float) -> None:
    cands = {cid: _Cand(x, y)}
    q.world.objects.get = cands.get  # type: ignore[method-assign,assignment]


def _region_no(conf: float = 0.9, room: int = 3) -> QueryVerdict:
    return QueryVerdict(
        False, "region does not match 'a blue bed'", room, confidence=conf, stage="region"
    )


def _ask(q: QSSR, cid: int = 7) -> QueryVerdict:
    return q.check(GOAL, cid, np.array([1]), np.array([1]), FakePerception())


def test_a_confident_no_from_part_of_the_room_is_suspended_and_asks_for_views() -> None:
    q = _qssr([_region_no(0.9)], coverage=0.4)
    _place(q, 7, 3.0, 4.0)
    v = _ask(q)
    assert v.ok is False and v.suspended and "V_k shows 40% of the room" in v.reason
    # no frame shows the candidate (no views at all here): the coverage counts half
    assert v.confidence == pytest.approx(no_given_coverage(0.9, 0.2))
    assert q.needs_views(7) and q.stats["coverage_suspended"] == 1
    # in the room, away from its earlier snapshots: a snapshot toward the unseen part is due
    due = q._coverage_due(3, Pose(x=0.0, y=0.0, yaw=0.0))
    assert due is not None and due.reason == "coverage" and due.for_candidate == 7
    assert due.heading == pytest.approx(math.atan2(4.0, 3.0))
    q.mark_investigated(7)
    assert not q.needs_views(7)


def test_a_no_from_views_of_the_whole_room_and_the_candidate_is_final() -> None:
    q = _qssr([_region_no(0.9)], coverage=1.0)
    q._weigh_by_coverage = lambda v, r, c: v  # type: ignore[method-assign]  (all seen)
    v = _ask(q)
    assert v.ok is False and not v.suspended and not q.needs_views(7)


def test_a_no_from_views_that_never_show_the_candidate_is_unsure() -> None:
    q = _qssr([_region_no(0.9)], coverage=1.0)
    v = _ask(q)
    assert v.suspended and "never shows the candidate from close by" in v.reason
    assert v.confidence == pytest.approx(no_given_coverage(0.9, 0.5))


def _snapshot_at_candidate(q: QSSR, room: int = 3) -> None:
    """A snapshot of ``room`` whose frame stands on the candidate's cell, looking at it."""
    xs, ys = q.world.maps.spec.cell_to_world(np.array([1]), np.array([1]))
    frame = _view(float(xs[0]) - 1.0, float(ys[0]), 0.0, 3.0)
    q.memory.add_snapshot(room, Snapshot(frames=(frame,), step=0, reason="entry", heading=0.0))


def test_a_room_type_no_from_a_snapshot_showing_the_candidate_is_not_weighed() -> None:
    no = QueryVerdict(False, "room type 'kitchen' ≠ 'bedroom'", 3, confidence=0.9)
    q = _qssr([no], coverage=0.1)
    _snapshot_at_candidate(q)
    v = q.check(GOAL, 7, np.array([1]), np.array([1]), FakePerception())
    assert v.confidence == pytest.approx(0.9) and not v.suspended


def test_a_room_type_no_from_snapshots_elsewhere_is_unsure_and_asks_for_a_look() -> None:
    no = QueryVerdict(False, "room type 'kitchen' ≠ 'bedroom'", 3, confidence=0.9)
    q = _qssr([no], coverage=1.0)
    v = q.check(GOAL, 7, np.array([1]), np.array([1]), FakePerception())
    assert v.suspended and v.confidence == pytest.approx(no_given_coverage(0.9, 0.5))
    assert q.needs_views(7)
    off = SapNavConfig.from_dict({"qssr": {"room_no_by_view": False}})
    q = _qssr([no], coverage=1.0, config=off)
    v = q.check(GOAL, 7, np.array([1]), np.array([1]), FakePerception())
    assert v.confidence == pytest.approx(0.9) and not v.suspended


def test_weighing_can_be_switched_off() -> None:
    cfg = SapNavConfig.from_dict({"qssr": {"region_no_by_coverage": False}})
    v = _qssr([_region_no(0.9)], coverage=0.1, config=cfg).check(
        GOAL, 7, np.array([1]), np.array([1]), FakePerception()
    )
    assert not v.suspended and v.confidence == pytest.approx(0.9)


def test_asking_again_on_the_same_views_never_makes_an_unsure_no_final() -> None:
    # an unsure "no" (the model drew "no" against its own belief), asked three times on the
    # same V_k while only the map around the room changed: it stays suspended
    q = _qssr([_region_no(0.2)] * 5, coverage=1.0)
    for _ in range(4):
        v = _ask(q)
        assert v.suspended
        q._suspended.clear()  # released by a map change, V_k unchanged
    assert q.stats["suspended"] == 1
    # a new snapshot of the room: a new answer that counts
    q.memory.record(3).version += 1
    assert _ask(q).suspended and q.stats["suspended"] == 2


def test_a_candidate_that_moved_to_another_room_is_asked_again() -> None:
    q = _qssr([_region_no(0.2)], coverage=1.0)
    _place(q, 7, 1.0, 1.0)
    assert _ask(q).suspended and q.suspended(7)
    q.room_of = lambda rows, cols: 5  # type: ignore[method-assign]  (a door re-cut the rooms)
    q._release_suspensions()
    assert not q.suspended(7)


def test_coverage_snapshots_are_bounded_per_candidate() -> None:
    q = _qssr([_region_no(0.9)], coverage=0.4)
    _place(q, 7, 3.0, 4.0)
    _ask(q)
    frames = [_view(float(i), 0.0, 0.0, 3.0) for i in range(5)]
    for i in range(CFG.qssr.coverage_snapshots):
        pose = Pose(x=10.0 * (i + 1), y=0.0, yaw=0.0)  # far from every earlier snapshot
        q.pending = q._coverage_due(3, pose)
        assert q.pending is not None
        q.classify_snapshot(3, frames, "coverage", 0.0, FakePerception(rooms=["bedroom"]))
    assert q._coverage_due(3, Pose(x=99.0, y=0.0, yaw=0.0)) is None
    assert q.stats["coverage_snapshots"] == CFG.qssr.coverage_snapshots


def test_no_coverage_snapshot_from_where_a_snapshot_was_taken() -> None:
    q = _qssr([_region_no(0.9)], coverage=0.4)
    _place(q, 7, 3.0, 4.0)
    _ask(q)
    entry = [_view(0.0, 0.0, 0.0, 3.0)]
    q.classify_snapshot(3, entry, "entry", 0.0, FakePerception(rooms=["bedroom"]))
    assert q._coverage_due(3, Pose(x=0.5, y=0.0, yaw=0.0)) is None
    assert q._coverage_due(3, Pose(x=1.5, y=0.0, yaw=0.0)) is not None
    # another room, far from the candidate: nothing
    assert q._coverage_due(9, Pose(x=-20.0, y=0.0, yaw=0.0)) is None


def test_the_leaf_sends_the_agent_to_a_candidate_that_needs_views() -> None:
    world = FakeWorld(make_candidate(7))
    qssr = FakeQSSR(verdicts=[QueryVerdict(False, "unsure", 3, confidence=0.6, suspended=True)] * 2)
    qssr.needs_views_ids.add(7)
    with LeafHarness(
        SpatialQuery(), goal=GOAL, candidate=7, world=world, qssr=qssr, perception=FakePerception()
    ) as h:
        assert h.tick() == Status.FAILURE
        assert h.get("rejection") is None and h.get("pending_query") == 7
    qssr.investigated_ids.add(7)  # it went there once: no second walk
    with LeafHarness(
        SpatialQuery(), goal=GOAL, candidate=7, world=world, qssr=qssr, perception=FakePerception()
    ) as h:
        assert h.tick() == Status.FAILURE and h.get("pending_query") is None


@pytest.mark.parametrize(("distance", "shown"), [(2.0, True), (4.0, False)])
def test_the_candidate_counts_as_shown_only_from_close_by(distance: float, shown: bool) -> None:
    from sapnav_bt.qssr.rooms import Snapshot

    q = _qssr([_region_no(0.9)], coverage=1.0)
    x, y = q.world.maps.spec.cell_to_world(np.array([1]), np.array([1]))
    view = _view(float(x[0]) - distance, float(y[0]), 0.0, 5.0)  # facing it, nothing between
    q.memory.add_snapshot(3, Snapshot(frames=(view,), step=0, reason="entry", heading=0.0))
    v = _ask(q)
    assert ("never shows the candidate" not in v.reason) == shown
    assert v.suspended == (not shown)


def test_the_s3_only_ablation_still_asks_the_region_vqa_on_the_candidates_views() -> None:
    from types import SimpleNamespace

    from sapnav_bt.perception.answers import RegionMatch
    from sapnav_bt.qssr.service import QSSRVariant

    world = WorldModel(CFG, K, 0.88, (0.5, 5.0), Pose(x=0.0, y=0.0, yaw=0.0))
    q = QSSR(CFG, world, K, 0.88, 5.0, QSSRVariant(segmentation=False, snapshots=False, field=True))
    q.query.check_room = lambda fp, rt, candidate_id=None: QueryVerdict(  # type: ignore[method-assign]
        True, "room type 'bedroom' (field) = 'bedroom'", -1
    )
    cand = SimpleNamespace(views=[], rows=np.array([1]), cols=np.array([1]), centre=(0.0, 0.0))
    q.world.objects.get = {7: cand}.get  # type: ignore[method-assign,assignment]
    perception = FakePerception(regions=[RegionMatch(match=False, confidence=0.8)])
    assert _ask(q).ok is None  # no frame of the candidate yet: unknown
    cand.views = [SimpleNamespace(observation=_view(0, 0, 0.0, 3.0))]
    v = q.check(GOAL, 7, np.array([1]), np.array([1]), perception)
    assert v.ok is False and v.stage == "region" and "candidate's 1 view(s)" in v.reason
    assert not v.suspended  # no rooms: every "no" is final
    assert perception.calls.count("match_region") == 1


def test_room_checks_count_how_they_were_decided() -> None:
    from sapnav_bt.qssr.query import RoomTypeAnswer

    world = WorldModel(CFG, K, 0.88, (0.5, 5.0), Pose(x=0.0, y=0.0, yaw=0.0))
    q = QSSR(CFG, world, K, 0.88, 5.0)
    answers = [
        RoomTypeAnswer(3, "bedroom", frozenset({"bedroom", "office"}), {"bedroom": 0.7}, "field"),
        RoomTypeAnswer(3, "bedroom", frozenset({"bedroom"}), {"bedroom": 0.9}, "single"),
    ]
    q.query.room_type_of = lambda r, c: answers.pop(0)  # type: ignore[method-assign]
    fp = (np.array([1]), np.array([1]))
    q.query._check_room(fp, "bedroom")
    q.query._check_room(fp, "bedroom")
    assert q.query.methods == {"field": 1, "single": 1}
    q.query.reset()
    assert q.query.methods == {}
