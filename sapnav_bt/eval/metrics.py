"""Episode metrics exactly as LangMap and HM3D-OVON define them (docs/evaluation.md).

* **Success** (LangMap / HM3D-OVON): STOP was called and the geodesic distance from the final
  position to the nearest view point of any valid target is within ``success_distance``
  (0.25 m).  LangMap's code compares with ``<=``, habitat-lab's ``Success`` measure with ``<``;
  this module uses ``<=`` (LangMap), which differs from habitat only on the exact boundary.
* **SPL** (Anderson et al. 2018, habitat-lab ``SPL``): ``S · ℓ / max(p, ℓ)`` where ``ℓ`` is the
  geodesic distance from the start to the nearest view point and ``p`` the summed Euclidean
  length of the agent's moves.  Non-finite results are zeroed, as LangMap does.
* **SoftSPL** (habitat-lab ``SoftSPL``): ``max(0, 1 − d_T / d*) · d* / max(d*, p)``: the
  progress towards the goal replaces the binary success.

The simulator (``sapnav_bt.sim``) may not import this package, so environments expose raw
numbers (stop called, distance to goal, path length, steps) and :func:`episode_result` turns
them into an :class:`EpisodeResult`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from ..core.env import NavEnv
from ..core.types import Episode, EpisodeResult, FailureCause


def _finite(v: float) -> bool:
    return isinstance(v, (int, float)) and math.isfinite(v)


def success(stop_called: bool, distance_to_goal: float, success_distance: float = 0.25) -> bool:
    """Whether the episode succeeded: STOP called and ``distance_to_goal <= success_distance``.

    ``distance_to_goal`` is the geodesic distance to the nearest view point; inf/NaN (goal
    unreachable or unknown) never succeeds.  Uses ``<=`` as LangMap's code does (habitat: ``<``).
    """
    return bool(stop_called) and _finite(distance_to_goal) and distance_to_goal <= success_distance


def spl(success: bool, shortest: float, path_length: float) -> float:
    """Success weighted by path length: ``S · ℓ / max(p, ℓ)``, in ``[0, 1]``.

    ``shortest`` (ℓ) is the geodesic start-to-goal distance, ``path_length`` (p) the summed
    Euclidean length of the moves.  A failure scores 0; a success with ``ℓ = 0`` (the agent
    started on a view point) scores 1; a NaN or infinite input or result scores 0, as LangMap
    zeroes them.
    """
    if not success:
        return 0.0
    if not (_finite(shortest) and _finite(path_length)) or shortest < 0 or path_length < 0:
        return 0.0
    if shortest == 0.0:
        return 1.0
    value = shortest / max(path_length, shortest)
    return value if math.isfinite(value) else 0.0


def soft_spl(distance_to_goal_final: float, shortest: float, path_length: float) -> float:
    """Habitat's SoftSPL: ``max(0, 1 − d_T / d*) · d* / max(d*, p)``, in ``[0, 1]``.

    ``d_T`` is the final geodesic distance to the goal, ``d*`` the one at the start, ``p`` the
    path length.  It does not need STOP: it rewards progress.  With ``d* = 0`` the progress
    term is undefined; it scores 1 if the agent is still on the goal (``d_T = 0``) and 0
    otherwise.  NaN/inf inputs score 0.
    """
    d_t, d_star, p = distance_to_goal_final, shortest, path_length
    if not (_finite(d_t) and _finite(d_star) and _finite(p)) or d_star < 0 or p < 0:
        return 0.0
    if d_star == 0.0:
        return 1.0 if d_t <= 0.0 else 0.0
    progress = max(0.0, 1.0 - d_t / d_star)
    value = progress * d_star / max(d_star, p)
    return min(1.0, max(0.0, value)) if math.isfinite(value) else 0.0


def episode_result(
    episode: Episode,
    *,
    stop_called: bool,
    distance_to_goal: float,
    path_length: float,
    steps: int,
    tree: str = "",
    shortest: float | None = None,
    failure_cause: FailureCause | None = None,
    error: str | None = None,
    model_calls: dict[str, int] | None = None,
    diagnostics: dict[str, Any] | None = None,
    wall_time_s: float = 0.0,
) -> EpisodeResult:
    """Build the :class:`EpisodeResult` of a finished episode from an environment's raw numbers.

    ``shortest`` defaults to ``episode.geodesic_distance`` (ℓ); pass the environment's
    distance-to-goal at reset instead to follow habitat's ``d*`` exactly.  ``failure_cause``
    defaults to ``"success"`` on success; otherwise it stays as given (the runner diagnoses).
    """
    ell = episode.geodesic_distance if shortest is None else shortest
    ok = success(stop_called, distance_to_goal, episode.success_distance)
    if ok and failure_cause is None:
        failure_cause = "success"
    return EpisodeResult(
        episode_id=episode.episode_id,
        granularity=episode.granularity,
        instruction=episode.instruction,
        tree=tree,
        success=ok,
        spl=spl(ok, ell, path_length),
        soft_spl=soft_spl(distance_to_goal, ell, path_length),
        distance_to_goal=float(distance_to_goal),
        geodesic_distance=max(0.0, float(ell)) if _finite(ell) else episode.geodesic_distance,
        path_length=max(0.0, float(path_length)) if _finite(path_length) else 0.0,
        steps=int(steps),
        stop_called=bool(stop_called),
        failure_cause=failure_cause,
        error=error,
        model_calls=dict(model_calls or {}),
        diagnostics=dict(diagnostics or {}),
        wall_time_s=wall_time_s,
    )


def episode_result_from_env(
    env: NavEnv,
    episode: Episode,
    *,
    stop_called: bool | None = None,
    tree: str = "",
    **kwargs: Any,
) -> EpisodeResult:
    """:func:`episode_result` reading the numbers off a :class:`NavEnv`.

    ``stop_called`` defaults to the environment's ``stop_called`` attribute when it has one
    (the embedded simulator does); other keyword arguments go to :func:`episode_result`.
    """
    if stop_called is None:
        stop_called = bool(getattr(env, "stop_called", False))
    return episode_result(
        episode,
        stop_called=stop_called,
        distance_to_goal=env.distance_to_goal(),
        path_length=env.path_length,
        steps=env.steps,
        tree=tree,
        **kwargs,
    )


def aggregate(results: Sequence[EpisodeResult]) -> dict[str, float]:
    """Means over episodes: ``SR`` (success rate), ``SPL``, ``SoftSPL``, and ``count``.

    Non-finite per-episode SPL values count as 0 (LangMap).  With no episodes the means are NaN.
    """
    n = len(results)
    if n == 0:
        return {"count": 0, "SR": math.nan, "SPL": math.nan, "SoftSPL": math.nan}

    def mean(vals: list[float]) -> float:
        return sum(v if math.isfinite(v) else 0.0 for v in vals) / n

    return {
        "count": n,
        "SR": mean([1.0 if r.success else 0.0 for r in results]),
        "SPL": mean([r.spl for r in results]),
        "SoftSPL": mean([r.soft_spl for r in results]),
    }
