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
        if result.stop_called and agent is not None:
            cid = agent.blackboard_value("accepted")
            if cid is None:
                cid = agent.blackboard_value("candidate")
            if cid is not None and world is not None:
                cand = world.objects.get(int(cid))  # type: ignore[call-overload]
                truth = candidate_truth(cand) if cand is not None else None
                if truth is not None and truth not in targets:
                    return "accepted_wrong_object"
                if truth in targets:
                    return "stopped_away_from_target"
        if not result.stop_called and result.steps >= self.episode.max_steps:
            return (
                "step_budget"
                if self.saw_target or not self.has_ground_truth
                else ("never_saw_target")
            )
        if self.has_ground_truth and not self.saw_target:
            return "never_saw_target"
        if result.stop_called:
            reason = str(agent.blackboard_value("stop_reason") or "") if agent else ""
            if "budget" in reason:
                return "step_budget"
            if "nothing left" in reason or "stuck" in reason:
                return "stuck"
            return "stopped_away_from_target"
        return "stuck"

    def summary(self, agent: NavAgent | None) -> dict[str, Any]:
        """Per-episode diagnostics for the results file."""
        out: dict[str, Any] = {
            "saw_target": self.saw_target,
            "first_seen_step": self.first_seen_step,
            "max_target_pixels": self.max_target_pixels,
        }
        if agent is not None and agent.world is not None:
            out["candidates"] = len(agent.world.objects.candidates())
            out["blacklisted"] = len(agent.world.blacklist_entries())
            out["stop_reason"] = agent.blackboard_value("stop_reason")
        return out
