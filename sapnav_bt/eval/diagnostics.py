"""Ground-truth diagnostics of an episode, computed by evaluation code only.

The agent never sees any of this: the runner hands each observation's ``privileged`` ground
truth (when the environment provides it) to :class:`EpisodeDiagnostics`, which tracks when
a true target was in view and, at the end, classifies why a failed episode failed.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..core.types import Episode, EpisodeResult, Observation

if TYPE_CHECKING:
    from ..trees.agent import NavAgent

SEEN_MIN_PIXELS = 200  # a target "was seen" when this many of its pixels were in view


def candidate_truth(candidate: Any) -> str | None:
    """The ground-truth object id a candidate's best view shows (majority under its mask)."""
    for view in sorted(getattr(candidate, "views", []), key=lambda v: -v.score):
        obs = view.observation
        priv = getattr(obs, "privileged", None) if obs is not None else None
        det = view.detection
        if priv is None or det.mask is None:
            continue
        ids = priv.instance[det.mask]
        if ids.size == 0:
            continue
        vals, counts = np.unique(ids, return_counts=True)
        iid = int(vals[np.argmax(counts)])
        info = priv.raster.instances.get(iid)
        if info is not None and info.kind == "object":
            return str(info.name)
        return None
    return None


class EpisodeDiagnostics:
    """Collects ground-truth facts of one episode for its failure cause and diagnostics."""

    def __init__(self, episode: Episode) -> None:
        self.episode = episode
        self.first_seen_step: int | None = None
        self.max_target_pixels = 0
        self._target_iids: list[int] | None = None
        self.has_ground_truth = False

    def observe(self, obs: Observation) -> None:
        """Record what the agent's camera showed this step."""
        priv = obs.privileged
        if priv is None or not hasattr(priv, "instance") or not hasattr(priv, "raster"):
            return
        self.has_ground_truth = True
        if self._target_iids is None:
            self._target_iids = [
                priv.raster.object_iid[t]
                for t in self.episode.target_ids
                if t in priv.raster.object_iid
            ]
        if not self._target_iids:
            return
        counts = np.bincount(priv.instance.ravel(), minlength=max(self._target_iids) + 1)
        px = int(counts[self._target_iids].max())
        self.max_target_pixels = max(self.max_target_pixels, px)
        if px >= SEEN_MIN_PIXELS and self.first_seen_step is None:
            self.first_seen_step = obs.step

    @property
    def saw_target(self) -> bool:
        """Whether a true target was ever clearly in view."""
        return self.first_seen_step is not None

    def failure_cause(self, result: EpisodeResult, agent: NavAgent | None) -> str:
        """Why the episode ended as it did (``success`` for successes)."""
        if result.success:
            return "success"
        if result.error:
            return "error"
        targets = set(self.episode.target_ids)
        world = agent.world if agent is not None else None
        if world is not None:
            for entry in world.blacklist_entries():
                cand = world.objects.get(entry.candidate_id)
                if cand is not None and candidate_truth(cand) in targets:
                    if entry.reason.startswith("spatial"):
                        return "spatial_query_rejected_target"
                    if entry.reason.startswith("verif"):
                        return "rejected_true_target"
        budget_stop = agent is not None and agent.stopped_for_budget()
        if result.stop_called and agent is not None:
            cid = agent.blackboard_value("accepted")
            if cid is None:
                cid = agent.blackboard_value("candidate")
            if cid is not None and world is not None:
                cand = world.objects.get(int(cid))  # type: ignore[call-overload]
                truth = candidate_truth(cand) if cand is not None else None
                if truth is not None and truth not in targets:
                    return "accepted_wrong_object"
                if truth in targets and not budget_stop:
                    return "stopped_away_from_target"
        if budget_stop or (not result.stop_called and result.steps >= self.episode.max_steps):
            return (
                "step_budget"
                if self.saw_target or not self.has_ground_truth
                else ("never_saw_target")
            )
        if self.has_ground_truth and not self.saw_target:
            return "never_saw_target"
        if result.stop_called:
            reason = str(agent.blackboard_value("stop_reason") or "") if agent else ""
            if "nothing left" in reason or "stuck" in reason:
                return "stuck"
            return "stopped_away_from_target"
        return "stuck"

    def summary(self, agent: NavAgent | None, raster: Any = None) -> dict[str, Any]:
        """Per-episode diagnostics for the results file (QSSR and AVV ones when they ran)."""
        out: dict[str, Any] = {
            "saw_target": self.saw_target,
            "first_seen_step": self.first_seen_step,
            "max_target_pixels": self.max_target_pixels,
        }
        if agent is None or agent.world is None:
            return out
        world = agent.world
        out["candidates"] = len(world.objects.candidates())
        out["blacklisted"] = len(world.blacklist_entries())
        out["stop_reason"] = agent.blackboard_value("stop_reason")
        targets = set(self.episode.target_ids)
        if agent.avv is not None and agent.avv.logs:
            logs = agent.avv.logs
            verdicts = []
            for cid, lg in logs.items():
                cand = world.objects.get(cid)
                truth = candidate_truth(cand) if cand is not None else None
                if lg.verdict is not None and truth is not None:
                    verdicts.append((lg.verdict, truth in targets))
            out["avv"] = {
                "candidates": len(logs),
                "repositions_per_candidate": float(
                    np.mean([lg.repositions for lg in logs.values()])
                ),
                "sufficiency_scores": [s for lg in logs.values() for s in lg.scores],
                "verified": len(verdicts),
                "verification_correct": sum(1 for v, t in verdicts if v == t),
                "accepted": sum(1 for v, _ in verdicts if v),
                "false_accepts": sum(1 for v, t in verdicts if v and not t),
                "true_rejects": sum(1 for v, t in verdicts if not v and not t),
                "false_rejects": sum(1 for v, t in verdicts if not v and t),
                "redetects": sum(lg.redetects for lg in logs.values()),
                "redetect_hits": sum(lg.redetect_hits for lg in logs.values()),
                "projected_views": sum(lg.projections for lg in logs.values()),
                "reposition_attempts_lost_to_missed_detection": sum(
                    lg.lost_at_viewpoint for lg in logs.values()
                ),
            }
        if agent.qssr is not None and raster is not None:
            out["qssr"] = qssr_diagnostics(agent, raster, self.episode)
        return out


def qssr_diagnostics(agent: NavAgent, raster: Any, episode: Episode) -> dict[str, Any]:
    """QSSR quality against ground truth: segmentation IoU, ĉ accuracy, query accuracy.

    * ``segmentation_iou``: mean over segmented rooms of the IoU with the true room they
      overlap most (on explored cells);
    * ``room_type_accuracy``: share of explored room cells whose predicted type (the room's
      single ``C_k``, else the ``Φ`` argmax within ``C_k``) equals the true functional type;
    * ``query_accuracy``: share of decided spatial queries that were right.
    """
    from ..core.vocabulary import load_vocabulary

    qssr = agent.qssr
    world = agent.world
    assert qssr is not None and world is not None
    out: dict[str, Any] = {"rooms": len(qssr.segmenter.rooms())}
    maps = world.maps
    if "room_id" not in maps:
        return out
    ids = maps["room_id"]
    rr, cc = np.nonzero(ids >= 0)
    if rr.size == 0:
        return out
    xs, ys = maps.spec.cell_to_world(rr, cc)
    tr, tc = raster.spec.world_to_cell(xs, ys)
    ok = raster.spec.contains(tr, tc)
    rr, cc, tr, tc = rr[ok], cc[ok], tr[ok], tc[ok]
    pred = ids[rr, cc].astype(np.int64)
    true_room = raster.room_index[tr, tc].astype(np.int64)
    true_type = raster.area_type[tr, tc].astype(np.int64)
    ious = []
    for rid in np.unique(pred):
        mine = pred == rid
        rooms_here = true_room[mine]
        rooms_here = rooms_here[rooms_here >= 0]
        if rooms_here.size == 0:
            continue
        best = int(np.bincount(rooms_here).argmax())
        inter = int(np.sum(mine & (true_room == best)))
        union = int(np.sum(mine | (true_room == best)))
        ious.append(inter / union if union else 0.0)
    out["segmentation_iou"] = float(np.mean(ious)) if ious else None
    types = load_vocabulary().room_types
    t_index = {t: i for i, t in enumerate(types)}
    predicted = np.full(pred.shape, -1, dtype=np.int64)
    for rid in np.unique(pred):
        ck = sorted(qssr.memory.types_of(int(rid)))
        mine = pred == rid
        if len(ck) == 1:
            predicted[mine] = t_index.get(ck[0], -1)
        elif len(ck) > 1 and qssr.field is not None:
            dist = qssr.field.distribution(rr[mine], cc[mine])
            cols = [qssr.field.index_of(t) for t in ck]
            valid = [(c, t) for c, t in zip(cols, ck, strict=True) if c is not None]
            if valid:
                sub = dist[:, [c for c, _ in valid]]
                choice = np.argmax(sub, axis=1)
                predicted[mine] = np.array([t_index[valid[k][1]] for k in choice])
    have = predicted >= 0
    out["room_type_coverage"] = float(have.mean())
    out["room_type_accuracy"] = (
        float(np.mean(predicted[have] == true_type[have])) if have.any() else None
    )
    decided = [(cid, okv) for cid, (okv, _) in qssr.decisions.items() if okv is not None]
    right = 0
    for cid, okv in decided:
        cand = world.objects.get(cid)
        truth = candidate_truth(cand) if cand is not None else None
        if truth is None:
            continue
        obj = raster.house.object(truth)
        sat = raster.house.object_room_type(obj) == episode.goal.room_type
        if episode.goal.granularity.value == "region":
            sat = sat and truth in set(episode.target_ids)
        right += int(sat == okv)
    out["queries"] = len(decided)
    out["query_accuracy"] = right / len(decided) if decided else None
    # the belief updates of the spatial query, and the true targets it rejected anyway
    out.update({f"verdicts_{k}": v for k, v in qssr.stats.items()})
    targets = set(episode.target_ids)
    out["spatial_rejected_true_targets"] = sum(
        1
        for e in world.blacklist_entries()
        if e.reason.startswith("spatial")
        and (c := world.objects.get(e.candidate_id)) is not None
        and candidate_truth(c) in targets
    )
    multi = [len(qssr.memory.types_of(r)) > 1 for r in qssr.memory_room_ids()]
    out["rooms_multi_type"] = int(sum(multi))
    # room-type checks by how they were decided: "field" is S3 consulted (|C_k| > 1)
    methods = getattr(qssr.query, "methods", {})
    out["room_checks"] = int(sum(methods.values()))
    out["room_checks_s3"] = int(methods.get("field", 0))
    return out
