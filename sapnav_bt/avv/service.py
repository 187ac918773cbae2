"""AVV: Active Viewpoint Verification as one per-episode service.

It holds the reposition state of every candidate, chooses viewpoints ``v*`` on the agent's
maps, and keeps the diagnostics (repositions per candidate, every sufficiency score and
verification answer). The paper's ablations switch its three parts:

========  ==========  ==========  ============
variant   SE          VS          TV
========  ==========  ==========  ============
SE+VS+TV  yes         yes         yes (SAP-Nav)
VS+TV     no          yes (once)  yes
TV        no          no          yes
SE+VS     yes         yes         no (accept after the best view)
none      no          no          no (accept the first consistent candidate)
========  ==========  ==========  ============
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field, replace

import numpy as np

from ..core.config import SapNavConfig
from ..core.types import Observation, Pose
from ..mapping.object_map import ObjectCandidate
from ..mapping.world import WorldModel
from ..perception.answers import Detection
from .retry import RepositionState
from .viewpoints import ViewpointChoice, ViewpointSelector

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class AVVVariant:
    """Which AVV parts run: sufficiency evaluation, viewpoint selection, target verification."""

    se: bool = True
    vs: bool = True
    tv: bool = True

    @property
    def name(self) -> str:
        """The paper's label."""
        parts = [p for p, on in (("SE", self.se), ("VS", self.vs), ("TV", self.tv)) if on]
        return "+".join(parts) if parts else "none"


@dataclass
class VerificationView:
    """The view a candidate is verified with: observation, detection and its score ``s``."""

    observation: Observation
    detection: Detection
    score: int | None = None


@dataclass
class CandidateLog:
    """What AVV did with one candidate (diagnostics)."""

    scores: list[int] = field(default_factory=list)
    repositions: int = 0
    verdict: bool | None = None
    reason: str = ""


class AVV:
    """Sufficiency, viewpoint selection and verification bookkeeping for one episode."""

    def __init__(
        self,
        config: SapNavConfig,
        world: WorldModel,
        camera_height: float,
        vfov: float,
        variant: AVVVariant | None = None,
    ) -> None:
        self.config = config
        self.variant = variant or AVVVariant()
        self.world = world
        ac = config.avv
        self.tau = ac.tau
        self.selector = ViewpointSelector(ac, camera_height, vfov, config.agent.radius)
        self._states: dict[int, RepositionState] = {}
        self.logs: dict[int, CandidateLog] = {}
        self.last_choice: ViewpointChoice | None = None
        self.move_steps: dict[int, int] = {}
        self.tried: dict[int, list[tuple[float, float]]] = {}
        self.facing: dict[int, bool] = {}

    def state(self, candidate_id: int) -> RepositionState:
        """The reposition state of a candidate (created on first use)."""
        if candidate_id not in self._states:
            max_rep = self.config.avv.max_repositions if self.variant.se else 1
            self._states[candidate_id] = RepositionState(max_rep, tau=self.tau)
        return self._states[candidate_id]

    def log(self, candidate_id: int) -> CandidateLog:
        """The diagnostics record of a candidate."""
        return self.logs.setdefault(candidate_id, CandidateLog())

    def current_view(self, candidate_id: int, obs: Observation) -> VerificationView | None:
        """The candidate as detected in this step's observation, if it was."""
        det = self.world.current_detections.get(candidate_id)
        if det is None or self.world.step != obs.step:
            return None
        return VerificationView(obs, det)

    def fallback_view(self, cand: ObjectCandidate) -> VerificationView | None:
        """The candidate's best stored view (when it is not visible now)."""
        best = cand.best_view
        if best is None or best.observation is None:
            return None
        return VerificationView(best.observation, best.detection)

    def choose_viewpoint(
        self, cand: ObjectCandidate, pose: Pose, avoid_radius: float = 0.4
    ) -> ViewpointChoice | None:
        """``v*`` for a candidate on the current maps (``None`` when no viewpoint is valid).

        Viewpoints within ``avoid_radius`` of one already tried for this candidate (and of
        the agent's own position) are skipped: the view from there was already scored.
        """
        choice = self.selector.select(
            self.world.maps, cand.rows, cand.cols, cand.top_height, (pose.x, pose.y)
        )
        if choice is None:
            self.last_choice = None
            return None
        tried = [*self.tried.get(cand.id, []), (pose.x, pose.y)]
        pts = choice.points
        ok = choice.kept & np.isfinite(choice.objective)
        for tx, ty in tried:
            ok &= np.hypot(pts[:, 0] - tx, pts[:, 1] - ty) > avoid_radius
        if not ok.any():
            self.last_choice = None
            return None
        obj = np.where(ok, choice.objective, -np.inf)
        i = int(np.argmax(obj))
        bx, by = float(pts[i, 0]), float(pts[i, 1])
        yaw = math.atan2(choice.centre[1] - by, choice.centre[0] - bx)
        choice = replace(
            choice,
            best=(bx, by),
            best_index=i,
            best_visibility=float(choice.visibility[i]),
            yaw=yaw,
        )
        self.tried.setdefault(cand.id, []).append((bx, by))
        self.last_choice = choice
        return choice

    def repositions(self) -> dict[int, int]:
        """Repositions started per candidate."""
        return {cid: st.attempts for cid, st in self._states.items()}


def vfov_of(width: int, height: int, hfov_deg: float) -> float:
    """Vertical field of view (radians) of a pinhole camera with square pixels."""
    return 2.0 * math.atan(math.tan(math.radians(hfov_deg) / 2.0) * height / width)
