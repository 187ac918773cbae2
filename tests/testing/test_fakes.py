"""The fakes of sapnav_bt.testing: they satisfy the ports, and so do the real services."""

from __future__ import annotations

import inspect
import math
import subprocess
import sys
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from sapnav_bt.avv.service import AVV, VerificationView
from sapnav_bt.blackboard.ports import AVVPort, ObjectsPort, PerceptionPort, QSSRPort, WorldPort
from sapnav_bt.core import Action, AttributeSpec, Goal, Granularity, ModelServerError, PlanningError
from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.errors import InputError, PerceptionError
from sapnav_bt.core.types import Intrinsics
from sapnav_bt.mapping.object_map import ObjectCandidate
from sapnav_bt.mapping.world import WorldModel
from sapnav_bt.perception.answers import RegionMatch, RoomClassification
from sapnav_bt.perception.suite import PerceptionSuite
from sapnav_bt.qssr.query import QueryVerdict
from sapnav_bt.qssr.service import QSSR, SnapshotStep
from sapnav_bt.testing import (
    FakeAVV,
    FakeObjects,
    FakePerception,
    FakeQSSR,
    FakeWorld,
    ScriptError,
    VerifyAnswer,
    box_detection,
    make_candidate,
    make_frontier,
    make_view,
    make_viewpoint_choice,
    pose,
    sufficiency_of,
    wall_observation,
)

CFG = SapNavConfig()
K = Intrinsics()
ROOM_GOAL = Goal(granularity=Granularity.ROOM, category="lamp", room_type="bedroom")
RED = AttributeSpec(kind="colour", value="red")
BIG = AttributeSpec(kind="size", value="large", text="big")


def members(port: type) -> set[str]:
    """A protocol's own members (methods and properties)."""
    return {n for n in vars(port) if not n.startswith("_")}


def _real_world() -> WorldModel:
    return WorldModel(CFG, K, 0.88, (0.5, 5.0), pose())


def _real_services() -> dict[type, object]:
    world = _real_world()
    suite = PerceptionSuite(*[object() for _ in range(8)])  # type: ignore[arg-type]
    return {
        WorldModel: world,
        QSSR: QSSR(CFG, world, K, 0.88, 5.0),
        AVV: AVV(CFG, world, 0.88, K.vfov),
        PerceptionSuite: suite,
    }


FAKES: list[tuple[Callable[[], object], type]] = [
    (FakeObjects, ObjectsPort),
    (FakeWorld, WorldPort),
    (FakePerception, PerceptionPort),
    (FakeQSSR, QSSRPort),
    (FakeAVV, AVVPort),
]
REAL: list[tuple[type, type]] = [
    (WorldModel, WorldPort),
    (QSSR, QSSRPort),
    (AVV, AVVPort),
    (PerceptionSuite, PerceptionPort),
]
INSTANCE_ATTRIBUTES: dict[type, set[str]] = {WorldModel: {"objects"}}
"""Port members a real service sets in ``__init__`` (not on the class)."""


# -- conformance -----------------------------------------------------------------------


@pytest.mark.parametrize(("make", "port"), FAKES, ids=lambda x: getattr(x, "__name__", ""))
def test_each_fake_is_an_instance_of_its_port(make: Callable[[], object], port: type) -> None:
    assert isinstance(make(), port)
    assert not isinstance(object(), port)  # the check is not vacuous


def test_fake_world_objects_is_an_objects_port() -> None:
    assert isinstance(FakeWorld().objects, ObjectsPort)


@pytest.mark.parametrize(("cls", "port"), REAL, ids=lambda x: x.__name__)
def test_real_service_classes_have_every_port_member(cls: type, port: type) -> None:
    on_class = members(port) - set(dir(cls))
    assert on_class == INSTANCE_ATTRIBUTES.get(cls, set()), f"{cls.__name__} lacks {on_class}"
    instance = _real_services()[cls]
    assert all(hasattr(instance, m) for m in members(port))
    assert isinstance(instance, port)


def _params(fn: Any) -> list[inspect.Parameter]:
    return list(inspect.signature(fn).parameters.values())[1:]  # without self


def signature_problems(port: type, cls: type) -> list[str]:
    """Port methods whose parameters ``cls`` does not accept under the same names."""
    problems: list[str] = []
    for name in sorted(members(port)):
        declared = inspect.getattr_static(port, name)
        impl = inspect.getattr_static(cls, name, None)
        if isinstance(declared, property):
            if impl is not None and not isinstance(impl, property):
                problems.append(f"{name}: a property in the port")
            continue
        if impl is None:
            problems.append(f"{name}: missing")
            continue
        want, got = _params(declared), _params(getattr(cls, name))
        if [p.name for p in got[: len(want)]] != [p.name for p in want]:
            problems.append(
                f"{name}: parameters {[p.name for p in got]} != {[p.name for p in want]}"
            )
            continue
        if any(p.default is inspect.Parameter.empty for p in got[len(want) :]):
            problems.append(f"{name}: extra required parameters")
        for w, g in zip(want, got, strict=False):
            if w.default is not inspect.Parameter.empty and g.default is inspect.Parameter.empty:
                problems.append(f"{name}: {w.name} needs a default")
    return problems


@pytest.mark.parametrize(
    ("cls", "port"),
    [*REAL, *((f, p) for f, p in FAKES)],
    ids=lambda x: getattr(x, "__name__", ""),
)
def test_methods_take_the_ports_parameters(cls: type, port: type) -> None:
    assert signature_problems(port, cls) == []


def test_signature_check_catches_a_renamed_parameter() -> None:
    class Renamed(FakeQSSR):
        def mark_investigated(self, cid: int) -> None:
            pass

    assert signature_problems(QSSRPort, Renamed) == [
        "mark_investigated: parameters ['cid'] != ['candidate_id']"
    ]


def test_fakes_do_not_import_the_simulator() -> None:
    code = (
        "import sys, sapnav_bt.testing.fakes\n"
        "sim = ('sapnav_bt.sim', 'sapnav_bt.perception.sim')\n"
        "print([m for m in sys.modules if m.startswith(sim)])\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


# -- data builders ---------------------------------------------------------------------


def test_make_candidate_builds_a_real_candidate_with_a_small_footprint() -> None:
    view = make_view(wall_observation(2.0, step=4), label="lamp")
    cand = make_candidate(3, "lamp", centre=(1.0, -2.0), top_height=1.4, best_view=view)
    assert isinstance(cand, ObjectCandidate)
    assert (cand.id, cand.label, cand.centre, cand.top_height) == (3, "lamp", (1.0, -2.0), 1.4)
    assert cand.rows.size == cand.cols.size == 4 and cand.rows.dtype == np.int64
    assert cand.points.shape == (9, 3) and cand.points[:, 2].max() == pytest.approx(1.4)
    assert cand.distance_to(1.0, -2.0) == pytest.approx(0.0)  # its k-d tree works
    assert cand.best_view is not None and cand.best_view.observation is view.observation
    assert cand.best_view.step == 4
    assert make_candidate(4).best_view is None


def test_make_viewpoint_choice_faces_the_centre() -> None:
    c = make_viewpoint_choice((0.0, 0.0), (1.0, 1.0), visibility=0.7)
    assert c.best == (0.0, 0.0) and c.n_kept == 1 and c.best_visibility == 0.7
    assert c.yaw == pytest.approx(math.pi / 4) and c.min_distance == pytest.approx(math.sqrt(2))


def test_sufficiency_of_sums_to_the_score() -> None:
    assert [sufficiency_of(s).score for s in range(2, 11)] == list(range(2, 11))
    with pytest.raises(ValueError, match=r"2\.\.10"):
        sufficiency_of(11)


# -- FakeWorld --------------------------------------------------------------------------


def test_fake_world_moves_and_turns_come_back_in_order() -> None:
    w = FakeWorld(
        make_candidate(1),
        moves=[Action.MOVE_FORWARD, Action.TURN_LEFT, PlanningError("blocked")],
        turns=[Action.TURN_RIGHT],
    )
    p = pose(0.5, 0.0)
    assert w.step_toward(p, [(1.0, 0.0)], tolerance=0.1, goal_key=("a", 1)) == Action.MOVE_FORWARD
    assert w.step_toward(p, [(1.0, 0.0)]) == Action.TURN_LEFT
    with pytest.raises(PlanningError, match="blocked"):
        w.step_toward(p, [(1.0, 0.0)])
    assert w.step_toward(p, [(1.0, 0.0)]) is None  # script empty: arrived
    assert w.face(p, (2.0, 0.0)) == Action.TURN_RIGHT and w.face(p, (2.0, 0.0)) is None
    assert w.step_calls[0].goal_key == ("a", 1) and w.step_calls[0].tolerance == 0.1
    assert w.step_calls[1].goals == ((1.0, 0.0),)
    assert w.calls == ["step_toward"] * 4 + ["face"] * 2


def test_fake_world_approach_points_blacklist_and_objects() -> None:
    a, b = make_candidate(1, centre=(2.0, 0.0)), make_candidate(2, "chair")
    w = FakeWorld(a, b)
    assert w.approach_points(a, 0.8) == [(1.2, 0.0)]
    w.set_approach(2, [])
    assert w.approach_points(b, 0.8) == []
    assert w.approach_calls == [(1, 0.8), (2, 0.8)]
    assert w.objects.get(1) is a and w.objects.get(9) is None
    assert w.objects.candidates("chair") == [b] and len(w.objects.candidates()) == 2
    w.blacklist(2, "not a lamp")
    assert w.is_blacklisted(2) and not w.is_blacklisted(1)
    assert w.blacklist_calls == [(2, "not a lamp")] and w.blacklisted == {2: "not a lamp"}


def test_fake_world_frontiers_keep_the_previous_choice_and_honour_marks() -> None:
    f1, f2, f3 = make_frontier(1), make_frontier(2, (0.0, 3.0)), make_frontier(3)
    w = FakeWorld(frontiers=[f1, f2, f3])
    assert w.best_frontier(None) is f1
    assert w.best_frontier(2) is f2  # hysteresis
    assert w.best_frontier(None, exclude=[1]) is f2
    w.mark_frontier_unreachable(2)
    w.mark_frontier_visited(f1)
    assert w.unreachable_frontiers == frozenset({2}) and w.visited_frontiers == [f1]
    assert w.best_frontier(2) is f2  # like WorldModel: unreachable ones only via exclude
    assert w.best_frontier(2, exclude=w.unreachable_frontiers) is f3
    w.mark_frontier_visited(f3)
    assert w.best_frontier(None, exclude=w.unreachable_frontiers) is None


def test_fake_world_records_map_updates() -> None:
    w = FakeWorld(detections=[[4, 5]])
    obs = wall_observation(2.0, step=7)
    w.update(obs)
    w.update_value(0.3, obs)
    det = box_detection("lamp", (1, 1, 5, 5))
    assert w.add_detections([det], obs) == [4, 5] and w.add_detections([], obs) == []
    assert w.updates == [7] and w.values == [0.3] and w.detection_calls == [[det], []]


# -- FakePerception ---------------------------------------------------------------------


def test_fake_perception_scores_come_back_in_order_and_calls_are_recorded() -> None:
    p = FakePerception(sufficiency=[4, 9, sufficiency_of(6)], image_text=[0.9])
    obs = wall_observation(2.0)
    det = box_detection("lamp", (1, 1, 5, 5))
    assert [p.score_sufficiency(obs, det).score for _ in range(3)] == [4, 9, 6]
    with pytest.raises(ScriptError, match="score_sufficiency"):
        p.score_sufficiency(obs, det)
    assert p.score_image_text(obs, "a lamp") == 0.9 and p.score_image_text(obs, "x") == 0.5
    assert p.detect(obs, ["lamp"]) == []
    assert p.calls == ["sufficiency"] * 4 + ["image_text", "image_text", "detect"]
    assert p.requests[0].views == (obs,) and p.requests[0].args == (det,)
    assert p.count("sufficiency") == 4


def test_fake_perception_verifications() -> None:
    p = FakePerception(
        verifications=[True, False, VerifyAnswer(failed=("red",)), VerifyAnswer(failed=("big",))]
    )
    obs, det = wall_observation(2.0), box_detection("lamp", (1, 1, 5, 5))
    first = p.verify(obs, det, "lamp", [RED, BIG])
    assert first.accepted and [a.holds for a in first.attributes] == [True, True]
    assert not p.verify(obs, det, "lamp", [RED]).category_match
    third = p.verify(obs, det, "lamp", [RED, BIG])
    assert third.category_match and [a.holds for a in third.attributes] == [False, True]
    fourth = p.verify(obs, det, "lamp", [RED, BIG])  # by phrase ("big") as well as by value
    assert [a.holds for a in fourth.attributes] == [True, False] and not fourth.accepted
    assert p.requests[0].args == (det, "lamp", (RED, BIG))
    with pytest.raises(ScriptError):
        p.verify(obs, det, "lamp", [])
    assert FakePerception(default_verification=True).verify(obs, det, "lamp", []).accepted


def test_fake_perception_fails_a_query_on_demand() -> None:
    p = FakePerception(sufficiency=[8], verifications=[ModelServerError("timeout"), True])
    obs, det = wall_observation(2.0), box_detection("lamp", (1, 1, 5, 5))
    p.fail("sufficiency")
    with pytest.raises(PerceptionError, match="scripted model error"):
        p.score_sufficiency(obs, det)
    p.recover("sufficiency")
    assert p.score_sufficiency(obs, det).score == 8  # the failing call consumed nothing
    with pytest.raises(ModelServerError, match="timeout"):  # a scripted error, in its turn
        p.verify(obs, det, "lamp", [])
    assert p.verify(obs, det, "lamp", []).accepted
    assert p.calls == ["sufficiency", "sufficiency", "verify", "verify"]
    with pytest.raises(ValueError, match="unknown query"):
        p.fail("sufficency")


def test_fake_perception_rooms_regions_scenes_and_parse() -> None:
    goal = Goal(granularity=Granularity.SCENE, category="bed")
    p = FakePerception(
        rooms=["bedroom", {"kitchen": 0.4, "dining room": 0.6}],
        regions=[True, RegionMatch(match=False, confidence=0.3)],
        goals={"find a bed": goal},
    )
    views = [wall_observation(2.0, step=i) for i in range(3)]
    first = p.classify_room(views)
    assert isinstance(first, RoomClassification) and first.best == "bedroom"
    assert p.classify_room(views).best == "dining room"
    assert p.match_region(views, "by the window").match is True
    assert p.match_region(views, "by the window").match is False
    assert p.requests[0].views == tuple(views) and p.requests[2].args == ("by the window",)
    logits = p.encode_scene(views[0])
    assert logits.logits.shape[:2] == (2, 2) and len(logits.room_types) > 3
    assert p.parse("find a bed") is goal
    with pytest.raises(InputError):
        p.parse("dance")
    p.reset_episode()
    assert p.requests == [] and p.resets == 1


# -- FakeQSSR -------------------------------------------------------------------------


def test_fake_qssr_verdicts_in_order_with_per_candidate_scripts() -> None:
    q = FakeQSSR([True, False, None, QueryVerdict(True, "custom", 4)])
    q.script_candidate(7, False)
    cand = make_candidate(1)
    ask = [q.check(ROOM_GOAL, cid, cand.rows, cand.cols, FakePerception()) for cid in (1, 7, 1)]
    assert [v.ok for v in ask] == [True, False, False]  # 7 used its own answer
    assert ask[0].reason == "in a bedroom" and ask[2].reason == "not in a bedroom"
    assert q.check(ROOM_GOAL, 1, cand.rows, cand.cols, FakePerception()).ok is None
    assert q.check(ROOM_GOAL, 1, cand.rows, cand.cols, FakePerception()).reason == "custom"
    with pytest.raises(ScriptError, match="candidate 1"):
        q.check(ROOM_GOAL, 1, cand.rows, cand.cols, FakePerception())
    assert q.checks == [1, 7, 1, 1, 1, 1]


def test_fake_qssr_snapshot_schedule_and_investigation() -> None:
    q = FakeQSSR(investigated=[3])
    q.schedule_snapshot(2, [Action.TURN_LEFT, Action.TURN_LEFT])
    obs = wall_observation(2.0, step=5)
    steps = [q.snapshot_step(obs, [], FakePerception()) for _ in range(4)]
    assert [s.action for s in steps] == [Action.TURN_LEFT, Action.TURN_LEFT, None, None]
    assert steps[0].events == ("room 2: entry snapshot",) and steps[1].events == ()
    assert steps[2].events == ("room 2 classified",) and steps[3] == SnapshotStep(None)
    assert q.snapshot_calls == [(5, 0)] * 4
    assert q.investigated(3) and not q.investigated(4)
    q.mark_investigated(4)
    assert q.investigated(4)


def test_fake_qssr_room_type_of_a_footprint() -> None:
    a, b = make_candidate(1, cell=(10, 10)), make_candidate(2, cell=(50, 50))
    q = FakeQSSR(room_type="kitchen")
    q.set_room_type(b, None)
    ra, rb = q.room_type_of(a.rows, a.cols), q.room_type_of(b.rows, b.cols)
    assert ra.room_type == "kitchen" and ra.candidates == frozenset({"kitchen"})
    assert rb.room_type is None and rb.method == "unknown"
    assert q.room_type_calls == [4, 4]


# -- FakeAVV --------------------------------------------------------------------------


def test_fake_avv_scripted_scores_against_tau() -> None:
    avv = FakeAVV(tau=6, scores=[5, 6, PerceptionError("down")])
    cand, obs = make_candidate(1), wall_observation(2.0)
    p = FakePerception()
    results = [avv.evaluate(1, cand, wall_observation(2.0, step=i), p) for i in range(3)]
    assert [(r.sufficient, r.score) for r in results] == [(False, 5), (True, 6), (False, 2)]
    assert results[1].view is not None and results[1].view.score == 6
    assert results[0].view is None and results[0].note == "s = 5 (τ = 6)"
    assert results[2].note.startswith("sufficiency could not be answered (down)")
    assert avv.scored(1) == [5, 6, 2] and avv.log(1).scores == [5, 6, 2]
    assert p.calls == []  # scripted scores: no model call
    with pytest.raises(ScriptError):
        avv.evaluate(1, cand, obs, p)
    # a frame already scored is not scored again (as the real AVV)
    again = wall_observation(2.0, step=9)
    avv2 = FakeAVV(tau=6, scores=[5])
    assert avv2.evaluate(1, cand, again, p).score == 5
    assert avv2.evaluate(1, cand, again, p).note == "this frame" and avv2.scored(1) == [5]


def test_fake_avv_asks_perception_without_a_score_script() -> None:
    avv = FakeAVV()
    p = FakePerception(sufficiency=[8, ModelServerError("gone")])
    cand = make_candidate(1)
    assert avv.evaluate(1, cand, wall_observation(2.0, step=0), p).score == 8
    assert avv.evaluate(1, cand, wall_observation(2.0, step=1), p).score == 2
    assert p.calls == ["sufficiency", "sufficiency"]


def test_fake_avv_not_in_view_scores_nothing_once_recorded_as_two() -> None:
    stored = make_view(wall_observation(2.0, step=1))
    cand = make_candidate(1, best_view=stored)
    avv = FakeAVV(visible=False)
    p = FakePerception()
    r = avv.evaluate(1, cand, wall_observation(2.0, step=2), p)
    avv.evaluate(1, cand, wall_observation(2.0, step=3), p)
    assert (r.sufficient, r.score, r.note) == (False, None, "candidate not in view")
    assert avv.scored(1) == [2] and p.calls == []
    best = avv.best_view(1, cand)
    assert best is not None and best.observation is stored.observation
    avv.set_visible(1)
    assert avv.current_view(1, wall_observation(2.0)) is not None


def test_fake_avv_reposition_routes_and_attempts() -> None:
    avv = FakeAVV(routes=[[Action.TURN_LEFT, Action.MOVE_FORWARD]], route=())
    cand, p0 = make_candidate(1, centre=(2.0, 0.0)), pose()
    assert not avv.repositioning(1) and avv.attempts(1) == 0
    choice = avv.begin_reposition(1, cand, p0)
    assert choice is not None and math.hypot(choice.best[0] - 2.0, choice.best[1]) == pytest.approx(
        1.2
    )
    assert avv.repositioning(1) and avv.attempts(1) == 1
    with pytest.raises(InputError):
        avv.begin_reposition(1, cand, p0)
    r = avv.evaluate(1, cand, wall_observation(2.0), FakePerception())
    assert (r.score, r.note) == (None, "repositioning")
    steps = [avv.reposition_step(1, cand, p0) for _ in range(3)]
    assert steps == [Action.TURN_LEFT, Action.MOVE_FORWARD, None] and not avv.repositioning(1)
    assert avv.begin_reposition(1, cand, p0) is not None
    assert avv.reposition_step(1, cand, p0) is None  # the default route: empty here
    assert avv.attempts(1) == 2 and avv.log(1).repositions == 2 and len(avv.choices) == 2
    with pytest.raises(InputError):
        avv.reposition_step(1, cand, p0)


def test_fake_avv_viewpoint_script_runs_out() -> None:
    avv = FakeAVV(viewpoints=[(1.0, 1.0), None, (0.0, 1.0)])
    cand = make_candidate(1)
    got = avv.begin_reposition(1, cand, pose())
    assert got is not None and got.best == (1.0, 1.0)
    avv.reposition_step(1, cand, pose())
    avv.reposition_step(1, cand, pose())
    assert avv.begin_reposition(1, cand, pose()) is None and avv.attempts(1) == 1
    assert avv.begin_reposition(1, cand, pose()) is not None and avv.attempts(1) == 2


def test_fake_avv_best_view_is_the_first_highest_score() -> None:
    avv = FakeAVV(scores=[4, 6, 5, 6])
    cand = make_candidate(1)
    obs = [wall_observation(2.0, step=i) for i in range(4)]
    for o in obs:
        avv.evaluate(1, cand, o, FakePerception())
    best = avv.best_view(1, cand)
    assert best is not None and best.score == 6 and best.observation is obs[1]
    assert FakeAVV().best_view(1, cand) is None  # nothing scored, nothing stored
    avv.record_verdict(1, False, "not a lamp")
    assert avv.verdicts[1] == (False, "not a lamp") and avv.log(1).verdict is False


def test_fake_avv_mirrors_the_real_avv_evaluate() -> None:
    """The same observations and answers give the same results from the fake and AVV (with
    AVV's projected candidate region off: the fake has no maps to project on)."""
    world = _real_world()
    no_projection = CFG.model_copy(
        update={"avv": CFG.avv.model_copy(update={"project_missed_candidate": False})}
    )
    real = AVV(no_projection, world, 0.88, K.vfov)
    fake = FakeAVV(tau=CFG.avv.tau, visible=False)
    det = box_detection("lamp", (100, 100, 300, 300))
    stored = VerificationView(wall_observation(2.0, step=0), det)
    cand = make_candidate(1, best_view=stored)
    script = [None, 5, None, 8, ModelServerError("gone")]  # None: not in view this step
    answers = [s for s in script if s is not None]
    out: dict[str, list[tuple[bool, int | None, str]]] = {}
    for name, avv in (("real", real), ("fake", fake)):
        p = FakePerception(sufficiency=answers)
        rows = []
        for step, s in enumerate(script, start=1):
            obs = wall_observation(2.0, step=step)
            world.step = step
            world.current_detections = {} if s is None else {1: det}
            if isinstance(avv, FakeAVV):
                avv.set_visible(1, s is not None, det)
            r = avv.evaluate(1, cand, obs, p)
            rows.append((r.sufficient, r.score, r.note.split(" (")[0]))
        out[name] = rows
        best = avv.best_view(1, cand)
        assert best is not None and best.score == 8
    assert out["fake"] == out["real"]
    assert real.logs[1].scores == fake.logs[1].scores == [2, 5, 8, 2]
