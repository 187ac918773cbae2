"""AVV re-detects a candidate the per-step detector missed at ``v*`` before the attempt counts.

The real :class:`~sapnav_bt.avv.service.AVV` on a real :class:`WorldModel` (a wall 2 m ahead, a
lamp candidate on it), driven by sapnav.yaml's ``Retry ×3`` node (``RepositionAttempts`` around
``Reposition → SufficiencyCheck at v*``) in a :class:`LeafHarness`. Only the viewpoint choice is
scripted: the first ``v*`` is where the agent stands (the reposition ends at once, facing the
lamp), the second is 1 m ahead (its first step is ``MOVE_FORWARD``).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Iterable
from types import SimpleNamespace
from typing import Any

import py_trees
import pytest
from py_trees.common import Status

from sapnav_bt.avv.service import AVV, CandidateLog
from sapnav_bt.avv.viewpoints import ViewpointChoice
from sapnav_bt.behaviours.avv_leaves import Reposition, RepositionAttempts, SufficiencyCheck
from sapnav_bt.core import Action, Goal, Granularity, ModelServerError
from sapnav_bt.core.config import AVVConfig, SapNavConfig
from sapnav_bt.core.types import Episode, HouseRef, Intrinsics, Observation, Pose
from sapnav_bt.eval.diagnostics import EpisodeDiagnostics
from sapnav_bt.eval.report import render_markdown, summarize
from sapnav_bt.mapping.object_map import ObjectCandidate
from sapnav_bt.mapping.world import WorldModel
from sapnav_bt.perception.answers import Detection
from sapnav_bt.testing import (
    FakeAVV,
    FakePerception,
    FakeWorld,
    LeafHarness,
    box_detection,
    make_candidate,
    make_viewpoint_choice,
    pose,
    wall_observation,
)

# these tests are about the re-detection alone: the projected region (the next fallback,
# ``avv.project_missed_candidate``) is off, except in the tests at the end that are about it
CFG = SapNavConfig(avv=AVVConfig(project_missed_candidate=False))
OFF = SapNavConfig(avv=AVVConfig(redetect_at_viewpoint=False, project_missed_candidate=False))
PROJECT = SapNavConfig()
K = Intrinsics()
GOAL = Goal(granularity=Granularity.SCENE, category="lamp")
LAMP = box_detection("lamp", (280, 200, 360, 280))  # the candidate, on the wall 2 m ahead
OTHER_LAMP = box_detection("lamp", (0, 200, 60, 280))  # 1.2 m to the left: another object
CHAIR = box_detection("chair", (280, 200, 360, 280))  # the same pixels, another category
HERE, AHEAD = (0.0, 0.0), (1.0, 0.0)


class ScriptedViewpointAVV(AVV):
    """The real AVV whose ``v*`` are scripted points (none left: no valid viewpoint)."""

    def __init__(
        self, config: SapNavConfig, world: WorldModel, viewpoints: Iterable[tuple[float, float]]
    ) -> None:
        super().__init__(config, world, 0.88, K.vfov)
        self.viewpoints = deque(viewpoints)

    def choose_viewpoint(
        self, cand: ObjectCandidate, pose: Pose, avoid_radius: float = 0.4
    ) -> ViewpointChoice | None:
        if not self.viewpoints:
            return None
        return make_viewpoint_choice(self.viewpoints.popleft(), cand.centre)


def _perceive(world: WorldModel, step: int, detections: list[Detection]) -> Observation:
    """What ``Perceive`` does with one frame: update the maps, fuse this step's detections."""
    obs = wall_observation(2.0, step=step)
    world.update(obs)
    world.add_detections(detections, obs)
    return obs


def _scene(
    config: SapNavConfig = CFG, viewpoints: Iterable[tuple[float, float]] = (HERE, AHEAD)
) -> tuple[WorldModel, ScriptedViewpointAVV, Observation]:
    """Step 0: the lamp is detected and its view scores 4 < τ (a reposition is due); step 1:
    this step's detector misses it. Returns the world, AVV and the step-1 observation."""
    world = WorldModel(config, K, 0.88, (0.5, 5.0), pose())
    obs0 = _perceive(world, 0, [LAMP])
    assert [c.id for c in world.objects.candidates()] == [0]
    avv = ScriptedViewpointAVV(config, world, viewpoints)
    first = avv.evaluate(0, _cand(world), obs0, FakePerception(sufficiency=[4]))
    assert (first.sufficient, first.score) == (False, 4)
    obs1 = _perceive(world, 1, [])
    assert world.current_detections == {}
    return world, avv, obs1


def _cand(world: WorldModel) -> ObjectCandidate:
    cand = world.objects.get(0)
    assert cand is not None
    return cand


def _retry(attempts: int = 3) -> RepositionAttempts:
    """sapnav.yaml's ``Retry ×3`` node."""
    child = py_trees.composites.Sequence(
        name="Reposition → SufficiencyCheck",
        memory=True,
        children=[Reposition(), SufficiencyCheck(name="SufficiencyCheck at v*")],
    )
    return RepositionAttempts(child, attempts=attempts)


def _h(world: Any, avv: Any, p: FakePerception, obs: Observation, **keys: Any) -> LeafHarness:
    base: dict[str, Any] = {"goal": GOAL, "config": CFG, "step": obs.step, "candidate": 0}
    base.update(keys)
    return LeafHarness(_retry(), world=world, avv=avv, perception=p, observation=obs, **base)


def _counts(log: CandidateLog) -> tuple[int, int, int]:
    return log.redetects, log.redetect_hits, log.redetect_misses


# -- the config field ------------------------------------------------------------------------


def test_redetect_at_viewpoint_is_on_by_default_and_can_be_turned_off() -> None:
    assert AVVConfig().redetect_at_viewpoint is True
    assert AVVConfig().project_missed_candidate is True
    assert CFG.avv.redetect_at_viewpoint is True
    assert OFF.avv.redetect_at_viewpoint is False
    assert "redetect_at_viewpoint" in AVVConfig.model_json_schema()["properties"]


# -- WorldModel.match_detection --------------------------------------------------------------


def test_match_detection_uses_the_object_maps_association_and_changes_nothing() -> None:
    world, _, obs1 = _scene()
    cand = _cand(world)
    n, points = cand.n_detections, cand.points.shape
    assert world.match_detection(LAMP, obs1) == 0
    assert world.match_detection(OTHER_LAMP, obs1) is None  # would start a new candidate
    assert world.match_detection(CHAIR, obs1) is None  # another label never fuses
    assert [c.id for c in world.objects.candidates()] == [0]
    assert (cand.n_detections, cand.points.shape) == (n, points)
    assert world.current_detections == {}
    world.add_detections([OTHER_LAMP], obs1)  # now the other lamp is a candidate too
    assert world.match_detection(OTHER_LAMP, obs1) == 1
    assert world.match_detection(LAMP, obs1) == 0


def test_fake_world_match_detection_is_scripted_else_by_label() -> None:
    world = FakeWorld(make_candidate(3, "lamp"), make_candidate(4, "chair"), matches=[None])
    obs = wall_observation(2.0)
    assert world.match_detection(LAMP, obs) is None  # scripted
    assert world.match_detection(LAMP, obs) == 3 and world.match_detection(CHAIR, obs) == 4
    sofa = box_detection("sofa", (0, 0, 9, 9))
    assert world.match_detection(sofa, obs) is None  # no candidate of that label
    assert world.match_calls == [LAMP, LAMP, CHAIR, sofa]


# -- (a) found by the re-detection: scored, no extra attempt --------------------------------


def test_a_candidate_missed_at_v_star_but_re_detected_is_scored_without_a_new_attempt() -> None:
    world, avv, obs1 = _scene()
    p = FakePerception(detections=[[OTHER_LAMP, LAMP]], sufficiency=[8])
    with _h(world, avv, p, obs1) as h:
        assert h.tick() == Status.SUCCESS and h.action is None
        assert avv.attempts(0) == 1 and not avv.repositioning(0)
        view = h.get("verify_with")
        assert view.score == 8 and view.observation is obs1 and view.detection is LAMP
    assert p.calls == ["detect", "sufficiency"]
    assert p.requests[0].views == (obs1,) and p.requests[0].args == (("lamp",),)
    assert p.requests[1].args == (LAMP,)  # the re-detection is what was scored
    log = avv.logs[0]
    assert log.scores == [4, 8] and log.repositions == 1
    assert _counts(log) == (1, 1, 0)


def test_a_re_detected_view_below_tau_is_an_ordinary_scored_attempt() -> None:
    world, avv, obs1 = _scene()
    p = FakePerception(detections=[[LAMP]], sufficiency=[5])
    with _h(world, avv, p, obs1) as h:
        # scored (s = 5 < τ): the attempt was used, not lost; attempt 2 starts in this tick
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert avv.attempts(0) == 2 and avv.repositioning(0)
    assert p.calls == ["detect", "sufficiency"]
    assert avv.logs[0].scores == [4, 5] and _counts(avv.logs[0]) == (1, 1, 0)


# -- (b) missed by both: the attempt is lost and the next one starts -------------------------


@pytest.mark.parametrize("answer", [[], [OTHER_LAMP], [CHAIR]], ids=["none", "other", "label"])
def test_b_missed_by_both_loses_the_attempt_and_starts_the_next(answer: list[Detection]) -> None:
    world, avv, obs1 = _scene()
    p = FakePerception(detections=[answer])
    with _h(world, avv, p, obs1) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD  # toward v*₂
        assert avv.attempts(0) == 2 and avv.repositioning(0)
        assert h.get("verify_with") is None
    assert p.calls == ["detect"]  # nothing scored
    log = avv.logs[0]
    assert log.scores == [4] and log.repositions == 2
    assert _counts(log) == (1, 0, 1)


def test_only_the_first_evaluation_after_the_reposition_re_detects() -> None:
    world, avv, obs1 = _scene(viewpoints=[HERE])
    p = FakePerception()
    cand = _cand(world)
    avv.begin_reposition(0, cand, obs1.pose)
    assert avv.reposition_step(0, cand, obs1.pose) is None  # arrived, facing the lamp
    r = avv.evaluate(0, cand, obs1, p)
    assert (r.sufficient, r.score, r.note) == (
        False,
        None,
        "candidate not in view (not re-detected at v*)",
    )
    obs2 = _perceive(world, 2, [])
    assert avv.evaluate(0, cand, obs2, p).note == "candidate not in view"
    assert p.calls == ["detect"] and _counts(avv.logs[0]) == (1, 0, 1)


def test_a_given_up_reposition_does_not_re_detect() -> None:
    config = SapNavConfig(avv=AVVConfig(reposition_max_steps=1, project_missed_candidate=False))
    world, avv, obs1 = _scene(config, viewpoints=[AHEAD])
    p = FakePerception(detections=[[LAMP]])
    with _h(world, avv, p, obs1) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        h.set("observation", _perceive(world, 2, []))  # it did not move: given up, not aimed
        assert h.tick() == Status.FAILURE and avv.attempts(0) == 1
    assert p.calls == [] and _counts(avv.logs[0]) == (0, 0, 0)


# -- (c) an unanswerable re-detection is a miss, not a crash ---------------------------------


def test_c_a_re_detection_model_error_counts_as_a_miss_with_a_note() -> None:
    world, avv, obs1 = _scene()
    p = FakePerception()
    p.fail("detect", ModelServerError("detector down"))
    with _h(world, avv, p, obs1) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert avv.attempts(0) == 2
        events = list(h.get("events") or [])
    assert any("re-detection at v* could not be answered (detector down)" in e for e in events)
    assert p.calls == ["detect"]
    assert avv.logs[0].scores == [4] and _counts(avv.logs[0]) == (1, 0, 1)


# -- (d) the flag off: as before ---------------------------------------------------------------


def test_d_with_the_flag_off_there_is_no_re_detection() -> None:
    world, avv, obs1 = _scene(OFF)
    p = FakePerception(detections=[[LAMP]], sufficiency=[8])
    with _h(world, avv, p, obs1, config=OFF) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert avv.attempts(0) == 2
        assert h.behaviour.feedback_message == "attempt 2/3"
    assert p.calls == []  # no detect call, nothing scored
    assert avv.logs[0].scores == [4] and _counts(avv.logs[0]) == (0, 0, 0)


# -- the fake AVV follows the real one --------------------------------------------------------


@pytest.mark.parametrize(
    ("answer", "expect"),
    [
        ([LAMP], (Status.SUCCESS, None, 1, (1, 1, 0), ["detect", "sufficiency"])),
        ([CHAIR], (Status.RUNNING, Action.MOVE_FORWARD, 2, (1, 0, 1), ["detect"])),
        (ModelServerError("down"), (Status.RUNNING, Action.MOVE_FORWARD, 2, (1, 0, 1), ["detect"])),
    ],
    ids=["hit", "miss", "error"],
)
def test_fake_avv_re_detects_as_the_real_avv(answer: Any, expect: tuple[Any, ...]) -> None:
    out = {}
    for kind in ("real", "fake"):
        p = FakePerception(detections=[answer], sufficiency=[8])
        if kind == "real":
            world, avv, obs = _scene()
            h = _h(world, avv, p, obs)
        else:
            # the first reposition ends at once (aimed), the second's first step is forward
            fake = FakeAVV(visible=False, routes=[[]], route=(Action.MOVE_FORWARD,))
            obs = wall_observation(2.0, step=1)
            h = _h(FakeWorld(make_candidate(0, "lamp")), fake, p, obs)
            avv = fake
        with h:
            out[kind] = (h.tick(), h.action, avv.attempts(0), _counts(avv.log(0)), p.calls)
    assert out["real"] == out["fake"] == expect


def test_fake_avv_without_redetect_never_asks_the_detector() -> None:
    p = FakePerception(detections=[[LAMP]], sufficiency=[8])
    avv = FakeAVV(visible=False, route=(), redetect=False)
    with _h(FakeWorld(make_candidate(0, "lamp")), avv, p, wall_observation(2.0, step=1)) as h:
        assert h.tick() == Status.FAILURE and avv.attempts(0) == 3  # all three lost at once
    assert p.calls == [] and _counts(avv.log(0)) == (0, 0, 0)


# -- diagnostics -------------------------------------------------------------------------------


def test_episode_and_bench_avv_diagnostics_count_attempts_lost_to_missed_detections() -> None:
    world, avv, obs1 = _scene()
    p = FakePerception(detections=[[CHAIR]])  # attempt 1 lost
    with _h(world, avv, p, obs1) as h:
        h.tick()
    avv.log(7).redetects, avv.log(7).redetect_hits = 2, 2  # another candidate: two hits
    episode = Episode(
        episode_id="e",
        house=HouseRef(seed=0),
        start=pose(),
        instruction="find a lamp",
        granularity=Granularity.SCENE,
        goal=GOAL,
        target_ids=("lamp_1",),
        view_points=((1.0, 0.0),),
        geodesic_distance=1.0,
    )
    agent = SimpleNamespace(world=world, avv=avv, qssr=None, blackboard_value=lambda key: None)
    diag = EpisodeDiagnostics(episode).summary(agent)  # type: ignore[arg-type]
    a = diag["avv"]
    assert (a["redetects"], a["redetect_hits"]) == (3, 2)
    assert a["reposition_attempts_lost_to_missed_detection"] == 1
    assert a["projected_views"] == 0  # the projected region is off in CFG
    a = {**a, "projected_views": 1}
    old = {
        k: v
        for k, v in a.items()
        if not k.startswith(("redetect", "reposition_attempts", "projected"))
    }
    recs = [
        {"variant": "v", "granularity": "scene", "success": False, "diagnostics": {"avv": a}},
        {"variant": "v", "granularity": "scene", "success": False, "diagnostics": {"avv": a}},
        {"variant": "w", "granularity": "scene", "success": False, "diagnostics": {"avv": old}},
    ]
    s = summarize(recs)
    v, w = s["by_variant"]["v"]["all"]["avv"], s["by_variant"]["w"]["all"]["avv"]
    assert v["reposition_attempts_lost_to_missed_detection"] == 2
    assert (v["redetects"], v["redetect_hits"]) == (6, 4)
    assert v["projected_views"] == 2
    assert w["reposition_attempts_lost_to_missed_detection"] is None  # older records
    assert w["projected_views"] is None
    table = render_markdown(s).split("## AVV diagnostics")[1].splitlines()
    assert table[2].endswith(
        "| views from the projected region | attempts lost to missed detection |"
    )
    rows = {line.split(" | ")[0]: line for line in table if line.startswith("| ")}
    assert rows["| v"].endswith("| 2 | 2 |") and rows["| w"].endswith("| – | – |")


# -- (e) missed by both, the projected region is scored (avv.project_missed_candidate) -------


def test_e_missed_by_both_the_projected_region_is_scored_and_no_attempt_is_lost() -> None:
    world, avv, obs1 = _scene(PROJECT)
    p = FakePerception(detections=[[]], sufficiency=[8])
    with _h(world, avv, p, obs1, config=PROJECT) as h:
        assert h.tick() == Status.SUCCESS and h.action is None
        assert avv.attempts(0) == 1
        view = h.get("verify_with")
        assert view.score == 8 and view.observation is obs1
    det = p.requests[1].args[0]
    assert p.calls == ["detect", "sufficiency"] and det.label == "lamp"
    x0, y0, x1, y1 = det.box  # the lamp's pixels, where step 0 detected it
    lx0, ly0, lx1, ly1 = LAMP.box
    # (step 0 eroded its mask by 2 px and sampled 500 points: they fall a few pixels inside)
    iw, ih = min(x1, lx1) - max(x0, lx0), min(y1, ly1) - max(y0, ly0)
    union = (x1 - x0) * (y1 - y0) + (lx1 - lx0) * (ly1 - ly0) - iw * ih
    assert iw > 0 and ih > 0 and iw * ih / union > 0.75
    log = avv.logs[0]
    assert log.scores == [4, 8] and _counts(log) == (1, 0, 1)
    assert (log.projections, log.lost_at_viewpoint) == (1, 0)


def test_e_an_occluded_candidate_has_no_projected_region_and_the_attempt_is_lost() -> None:
    world, avv, _ = _scene(PROJECT)
    obs1 = wall_observation(1.0, step=1)  # something 1 m ahead hides the lamp at 2 m
    p = FakePerception(detections=[[]])
    with _h(world, avv, p, obs1, config=PROJECT) as h:
        assert h.tick() == Status.RUNNING and h.action == Action.MOVE_FORWARD
        assert avv.attempts(0) == 2
    assert p.calls == ["detect"]
    log = avv.logs[0]
    assert (log.projections, log.lost_at_viewpoint) == (0, 1)
