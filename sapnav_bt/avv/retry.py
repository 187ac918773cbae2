"""RepositionRetry×3: the bookkeeping of AVV's reposition-and-rescore loop, as a plain service.

SAP-Nav (§ "Active Viewpoint Verification"): while the sufficiency score ``s`` of the
candidate's current view is below ``τ`` the agent moves to the selected viewpoint ``v*`` and
scores ``s`` again; "if ``s`` remains below ``τ`` after three repositioning attempts [...] the
agent will perform target verification using the observation with the highest ``s``
collected so far".  The behaviour-tree leaves drive this object; it holds no robot logic, so
every rule is unit-testable:

* :meth:`RepositionState.record` — after each sufficiency evaluation (initial view included);
* :meth:`RepositionState.should_reposition` — last ``s < τ`` and attempts left;
* :meth:`RepositionState.start_reposition` / :meth:`RepositionState.arrived` — one attempt;
* :meth:`RepositionState.exhausted` — attempts used up, scored after the last one, still
  ``< τ``: verify with :meth:`RepositionState.best`.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

from ..core.config import AVVConfig
from ..core.errors import InputError

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class ScoredView:
    """One sufficiency evaluation: the score, the observation it was made on, and the view
    (e.g. the :class:`~sapnav_bt.avv.viewpoints.ViewpointChoice` or pose it was taken from)."""

    score: int
    observation: object
    view: object


class RepositionState:
    """State of the reposition loop for one candidate (call :meth:`reset` for the next one).

    ``max_repositions`` is the paper's 3 (``AVVConfig.max_repositions``); ``tau`` (optional)
    is the default threshold for :meth:`should_reposition`, :meth:`sufficient` and
    :meth:`exhausted` so callers need not pass it every time.  The best observation is the
    first one with the highest ``s`` (a later equal score does not replace it).
    """

    def __init__(self, max_repositions: int, tau: int | None = None) -> None:
        if max_repositions < 0:
            raise InputError(f"must be >= 0, got {max_repositions}", field="max_repositions")
        self.max_repositions = int(max_repositions)
        self.tau = tau
        self._history: list[ScoredView] = []
        self._best: ScoredView | None = None
        self._attempts = 0
        self._moving = False
        self._target: object = None
        self._scored_since_arrival = False

    @classmethod
    def from_config(cls, config: AVVConfig) -> RepositionState:
        """A state with the config's ``max_repositions`` and ``tau``."""
        return cls(config.max_repositions, tau=config.tau)

    # -- queries -------------------------------------------------------------------------
    @property
    def attempts(self) -> int:
        """Repositions started so far."""
        return self._attempts

    @property
    def moving(self) -> bool:
        """Whether a reposition has started and not yet arrived."""
        return self._moving

    @property
    def target(self) -> object:
        """The choice passed to the current/last :meth:`start_reposition` (None before)."""
        return self._target

    @property
    def last_score(self) -> int | None:
        """The most recent ``s`` (None before the first :meth:`record`)."""
        return self._history[-1].score if self._history else None

    @property
    def history(self) -> tuple[ScoredView, ...]:
        """Every recorded evaluation, oldest first."""
        return tuple(self._history)

    def _tau(self, tau: int | None) -> int:
        if tau is not None:
            return int(tau)
        if self.tau is None:
            raise InputError("no τ given and none set at construction", field="tau")
        return int(self.tau)

    def sufficient(self, tau: int | None = None) -> bool:
        """Whether the last recorded ``s`` reaches ``τ`` (verify now with the last view)."""
        last = self.last_score
        return last is not None and last >= self._tau(tau)

    def should_reposition(self, tau: int | None = None) -> bool:
        """Last ``s < τ``, not moving, and fewer than ``max_repositions`` attempts made."""
        last = self.last_score
        return (
            last is not None
            and last < self._tau(tau)
            and not self._moving
            and self._attempts < self.max_repositions
        )

    def exhausted(self, tau: int | None = None) -> bool:
        """All attempts used, the view after the last one scored, and still ``s < τ``.

        True means: stop repositioning and verify with :meth:`best`'s observation.  With
        ``max_repositions = 0`` this is True as soon as one insufficient view is recorded.
        """
        last = self.last_score
        if last is None or self._moving or last >= self._tau(tau):
            return False
        if self._attempts < self.max_repositions:
            return False
        return self._attempts == 0 or self._scored_since_arrival

    def best(self) -> tuple[int, object, object]:
        """``(score, observation, view)`` of the highest ``s`` recorded so far."""
        if self._best is None:
            raise InputError("no sufficiency score recorded yet", field="best")
        return self._best.score, self._best.observation, self._best.view

    # -- transitions ---------------------------------------------------------------------
    def record(self, score: int, observation: object, view: object) -> None:
        """Remember one sufficiency evaluation ``s`` (2..10) of ``observation`` from ``view``."""
        s = int(score)
        if not 2 <= s <= 10:
            raise InputError(f"sufficiency score must be in 2..10, got {score}", field="score")
        if self._moving:
            raise InputError("record() while repositioning: call arrived() first", field="score")
        entry = ScoredView(s, observation, view)
        self._history.append(entry)
        if self._best is None or s > self._best.score:
            self._best = entry
        if self._attempts > 0:
            self._scored_since_arrival = True
        log.debug("AVV s=%d (attempt %d/%d)", s, self._attempts, self.max_repositions)

    def start_reposition(self, choice: object) -> None:
        """Begin one reposition towards ``choice`` (counts as an attempt)."""
        if self._moving:
            raise InputError("a reposition is already in progress", field="choice")
        if self._attempts >= self.max_repositions:
            raise InputError(f"all {self.max_repositions} repositions already used", field="choice")
        self._attempts += 1
        self._moving = True
        self._target = choice
        self._scored_since_arrival = False

    def arrived(self) -> None:
        """The current reposition ended (reached, or given up): score the new view next."""
        if not self._moving:
            raise InputError("arrived() without a reposition in progress", field="choice")
        self._moving = False

    def reset(self) -> None:
        """Forget everything (a new candidate)."""
        self._history.clear()
        self._best = None
        self._attempts = 0
        self._moving = False
        self._target = None
        self._scored_since_arrival = False
