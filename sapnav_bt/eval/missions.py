"""Multi-goal missions: LangMap's sequence protocol in the embedded simulator.

A :class:`Mission` is a house, a start pose and (usually five) subtasks. Subtask ``i + 1``
starts where subtask ``i`` ended (the agent's final *true* pose), each subtask has its own
step cap (500 actions, as LangMap), and by default the agent keeps its memory across the
subtasks of a mission (``keep_world=True``: the maps, object candidates and QSSR's rooms and
``C_k`` persist; the blacklist and the per-candidate verification state are reset per goal).

Metrics (:func:`mission_metrics`): SR and SPL per subtask index, and ``SeqSR@K`` — the share
of missions whose first ``K`` subtasks all succeeded (monotone non-increasing in ``K``).

Mission files are JSON (``{"format": "sapnav-missions", "version": 1, "missions": [...]}``
or a bare list) or JSON Lines (``.jsonl``, one mission a line); every record is validated and
errors name the file and the field.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from ..core.config import SapNavConfig
from ..core.errors import FileFormatError, SapNavError
from ..core.records import (
    confine_house_paths,
    read_records,
    relative_house_paths,
    validate_records,
)
from ..core.types import (
    Episode,
    EpisodeResult,
    Goal,
    Granularity,
    HouseRef,
    Pose,
    adopt_classic_furnishing,
)
from ..trees.agent import NavAgent
from .metrics import aggregate
from .runner import StepCallback, run_episode

log = logging.getLogger(__name__)

MISSION_FORMAT = "sapnav-missions"
MISSION_FORMAT_VERSION = 1
SUBTASK_MAX_STEPS = 500
"""LangMap's cap on the actions of one subtask."""


class MissionFileError(FileFormatError):
    """A mission file is malformed (the message names the file and the field)."""


class Subtask(BaseModel):
    """One goal of a mission.

    ``instruction`` is what the agent reads. ``goal`` is the reference parse (for metrics;
    when missing, the rule-based parser's parse is used). ``target_ids`` and ``view_points``,
    when known (generated missions), fix the subtask's targets; otherwise they are found from
    the house's ground truth for ``goal`` when the subtask starts.
    """

    model_config = ConfigDict(frozen=True, extra="forbid")

    instruction: str = Field(min_length=1)
    goal: Goal | None = None
    target_ids: tuple[str, ...] = ()
    view_points: tuple[tuple[float, float], ...] = ()
    info: dict[str, Any] = Field(default_factory=dict)


class Mission(BaseModel):
    """A multi-goal run: a house, a start pose and subtasks done one after the other."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    mission_id: str = Field(min_length=1)
    house: HouseRef
    start: Pose
    subtasks: tuple[Subtask, ...] = Field(min_length=1)
    max_steps: int = Field(SUBTASK_MAX_STEPS, gt=0)
    success_distance: float = Field(0.25, gt=0.0)
    seed: int = 0

    @property
    def instructions(self) -> list[str]:
        """The subtasks' instructions, in order."""
        return [s.instruction for s in self.subtasks]

    def __len__(self) -> int:
        return len(self.subtasks)


class MissionResult(BaseModel):
    """What a mission did: one :class:`EpisodeResult` per subtask, with its start and end."""

    model_config = ConfigDict(frozen=True)

    mission_id: str
    keep_world: bool
    subtasks: tuple[EpisodeResult, ...]
    starts: tuple[Pose, ...]
    ends: tuple[Pose, ...]
    length: int = Field(description="subtasks in the mission (some may not have run)")

    @property
    def successes(self) -> list[bool]:
        """Success of each subtask that ran."""
        return [r.success for r in self.subtasks]

    def seq_success(self, k: int) -> bool:
        """Whether the first ``k`` subtasks all succeeded (False when fewer than ``k`` ran)."""
        return len(self.subtasks) >= k and all(r.success for r in self.subtasks[:k])

    def rows(self) -> list[dict[str, Any]]:
        """One flat, JSON-friendly dict per subtask (for bench tables)."""
        out: list[dict[str, Any]] = []
        for i, r in enumerate(self.subtasks):
            start, end = self.starts[i], self.ends[i]
            out.append(
                {
                    "mission_id": self.mission_id,
                    "subtask": i,
                    "episode_id": r.episode_id,
                    "granularity": r.granularity.value,
                    "instruction": r.instruction,
                    "success": r.success,
                    "spl": r.spl,
                    "steps": r.steps,
                    "path_length": r.path_length,
                    "distance_to_goal": r.distance_to_goal,
                    "failure_cause": r.failure_cause,
                    "start": [start.x, start.y, start.yaw],
                    "end": [end.x, end.y, end.yaw],
                    "keep_world": self.keep_world,
                }
            )
        return out


# -- generation ------------------------------------------------------------------------------


def generate_missions(
    house: Any,
    n: int,
    seed: int = 0,
    length: int = 5,
    house_ref: HouseRef | None = None,
    config: SapNavConfig | None = None,
    levels: Sequence[Granularity] = tuple(Granularity),
) -> list[Mission]:
    """``n`` missions of ``length`` subtasks in one house, with mixed granularities.

    Subtask goals are drawn from :func:`sapnav_bt.sim.episodes.generate_episodes`' goals of
    the house (their targets and view points are kept); granularities are interleaved so a
    mission mixes levels where the house allows. A mission starts at the start pose of its
    first drawn episode; later subtasks start where the previous one ends (at run time).
    Raises ``SapNavError`` when the house offers no goal at all.
    """
    from ..perception.parser import RuleBasedParser
    from ..sim.episodes import generate_episodes

    if n < 1 or length < 1:
        raise SapNavError(f"generate_missions: n and length must be >= 1 (got {n}, {length})")
    cfg = config or SapNavConfig()
    pool = generate_episodes(
        house,
        max(2, length),
        seed=seed,
        house_ref=house_ref,
        config=cfg,
        levels=levels,
        parser=RuleBasedParser().parse,
    )
    if not pool:
        raise SapNavError(f"house {getattr(house, 'name', '?')} has no episode to build missions")
    by_level: dict[Granularity, list[Episode]] = {}
    for ep in pool:
        by_level.setdefault(ep.granularity, []).append(ep)
    rng = np.random.default_rng(seed)
    name = str(getattr(house, "name", "house"))
    missions: list[Mission] = []
    for m in range(n):
        order = [lv for lv in levels if lv in by_level]
        order = [order[i] for i in rng.permutation(len(order))]
        picked: list[Episode] = []
        used: set[str] = set()
        i = 0
        while len(picked) < length:
            eps = [e for e in by_level[order[i % len(order)]] if e.episode_id not in used]
            if not eps:
                eps = by_level[order[i % len(order)]]  # the level is exhausted: repeat a goal
            ep = eps[int(rng.integers(len(eps)))]
            # consecutive subtasks with the same target would succeed without moving
            if picked and picked[-1].instruction == ep.instruction and len(pool) > 1:
                i += 1
                continue
            picked.append(ep)
            used.add(ep.episode_id)
            i += 1
        missions.append(
            Mission(
                mission_id=f"{name}-mission-{m:03d}",
                house=picked[0].house,
                start=picked[0].start,
                subtasks=tuple(
                    Subtask(
                        instruction=e.instruction,
                        goal=e.goal,
                        target_ids=e.target_ids,
                        view_points=e.view_points,
                        info=dict(e.info),
                    )
                    for e in picked
                ),
                max_steps=SUBTASK_MAX_STEPS,
                success_distance=cfg.agent.success_distance,
                seed=int(rng.integers(2**31 - 1)),
            )
        )
    return missions


# -- files -----------------------------------------------------------------------------------


def save_missions(missions: Sequence[Mission], path: str | Path) -> Path:
    """Write missions as JSON (``.json``) or JSON Lines (``.jsonl``)."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in (".json", ".jsonl"):
        raise MissionFileError("unknown extension; use .json or .jsonl", path=str(p))
    missions = relative_house_paths(missions, p, MissionFileError)
    p.parent.mkdir(parents=True, exist_ok=True)
    if suffix == ".jsonl":
        p.write_text("".join(m.model_dump_json() + "\n" for m in missions), encoding="utf-8")
    else:
        data = {
            "format": MISSION_FORMAT,
            "version": MISSION_FORMAT_VERSION,
            "missions": [m.model_dump(mode="json") for m in missions],
        }
        p.write_text(json.dumps(data, indent=1), encoding="utf-8")
    return p


def load_missions(path: str | Path) -> list[Mission]:
    """Read and validate a mission file; ``MissionFileError`` names the file and the field."""
    p = Path(path)

    def header(data: dict[str, Any]) -> None:
        fmt = data.get("format", MISSION_FORMAT)
        if fmt != MISSION_FORMAT:
            raise MissionFileError(
                f"expected format {MISSION_FORMAT!r}, got {fmt!r}", path=str(p), field="format"
            )
        version = data.get("version", MISSION_FORMAT_VERSION)
        if version != MISSION_FORMAT_VERSION:
            raise MissionFileError(
                f"unsupported version {version!r} (this reader knows {MISSION_FORMAT_VERSION})",
                path=str(p),
                field="version",
            )

    records = read_records(p, "missions", MissionFileError, check_header=header)
    if adopt_classic_furnishing(records):
        log.info("%s: seed houses without 'furnishing' read as classic (an older file)", p)
    missions = validate_records(
        records, Mission, lambda m: m.mission_id, MissionFileError, p, "mission_id"
    )
    return confine_house_paths(records, missions, MissionFileError, p)


# -- running ---------------------------------------------------------------------------------

SubtaskHook = Callable[[int, NavAgent], None]
"""``hook(subtask_index, agent)``: after the agent's reset for a subtask (maps visible)."""


def _subtask_start(
    world_dir: str | Path | None, hook: SubtaskHook | None, index: int
) -> Callable[[Any], None]:
    """What runs after the agent started a subtask: load saved maps, then the user's hook."""

    def start(agent: Any) -> None:
        if world_dir is not None:
            from ..trees.persistence import load_world

            load_world(agent, world_dir)
        if hook is not None:
            hook(index, agent)

    return start


def _sim_world(env: Any, ref: HouseRef, house: Any, config: SapNavConfig) -> tuple[Any, Any]:
    """The house and its ground-truth nav grid, as the environment sees them."""
    world = getattr(env, "house_world", None)
    if callable(world):  # SimEnv: its own (cached) house, raster and nav grid
        env_house, _raster, nav = world(ref)
        return (house if house is not None else env_house), nav
    from ..sim.env import default_house_loader
    from ..sim.navgrid import NavGrid
    from ..sim.raster import rasterize_cached

    furnishing = ref.furnishing or config.sim.furnishing
    house = house if house is not None else default_house_loader(ref, furnishing)
    raster = rasterize_cached(house, config.sim.resolution)
    return house, NavGrid.from_raster(raster, agent_radius=config.agent.radius)


def _subtask_episode(
    house: Any,
    nav: Any,
    mission: Mission,
    index: int,
    start: Pose,
    config: SapNavConfig,
    max_steps: int,
) -> Episode:
    from ..perception.parser import RuleBasedParser
    from ..sim.episodes import episode_for_goal

    sub = mission.subtasks[index]
    goal = sub.goal or RuleBasedParser().parse(sub.instruction)
    seed = mission.seed + index
    episode_id = f"{mission.mission_id}-{index}"
    if sub.target_ids and sub.view_points:
        dist = float(nav.distance_field(list(sub.view_points)).value(start.x, start.y))
        if not math.isfinite(dist):
            raise SapNavError(
                f"mission {mission.mission_id} subtask {index}: no view point reachable from "
                f"({start.x:.2f}, {start.y:.2f})"
            )
        return Episode(
            episode_id=episode_id,
            house=mission.house,
            start=start,
            instruction=sub.instruction,
            granularity=goal.granularity,
            goal=goal,
            target_ids=sub.target_ids,
            view_points=sub.view_points,
            geodesic_distance=round(dist, 4),
            max_steps=max_steps,
            success_distance=mission.success_distance,
            seed=seed,
            info={**sub.info, "mission_id": mission.mission_id, "subtask": index},
        )
    try:
        ep = episode_for_goal(
            house, sub.instruction, goal, seed, mission.house, config, start=start
        )
    except ValueError as exc:
        raise SapNavError(f"mission {mission.mission_id} subtask {index}: {exc}") from exc
    return ep.model_copy(
        update={
            "episode_id": episode_id,
            "max_steps": max_steps,
            "success_distance": mission.success_distance,
            "info": {**ep.info, "mission_id": mission.mission_id, "subtask": index},
        }
    )


def run_mission(
    env: Any,
    agent: NavAgent,
    mission: Mission,
    keep_world: bool = True,
    *,
    house: Any = None,
    config: SapNavConfig | None = None,
    max_steps: int | None = None,
    world_dir: str | Path | None = None,
    on_step: StepCallback | None = None,
    on_subtask_start: SubtaskHook | None = None,
    on_subtask_end: Callable[[int, NavAgent, EpisodeResult], None] | None = None,
) -> MissionResult:
    """Run every subtask of ``mission`` in a :class:`~sapnav_bt.sim.env.SimEnv`.

    Subtask ``i + 1``'s episode starts at ``env.pose`` (the true final pose of subtask ``i``);
    the environment is reset with it, which re-renders the first view there. Each subtask
    has ``max_steps`` actions (default ``mission.max_steps``, 500). With ``keep_world`` the
    agent keeps its maps and QSSR from subtask to subtask (LangMap's protocol); with
    ``keep_world=False`` every subtask starts with fresh maps. ``world_dir`` (opt-in) loads
    maps saved by :func:`sapnav_bt.trees.persistence.save_world` into the first subtask.
    ``house`` is the :class:`~sapnav_bt.sim.house.House` (loaded from ``mission.house`` when
    omitted); it is needed for subtasks whose targets are not given in the file.

    A failing subtask does not end the mission: the next one starts where it stopped.
    """
    cfg = config or getattr(env, "config", None) or SapNavConfig()
    cap = max_steps or mission.max_steps
    house, nav = _sim_world(env, mission.house, house, cfg)
    results: list[EpisodeResult] = []
    starts: list[Pose] = []
    ends: list[Pose] = []
    start = mission.start
    for i in range(len(mission.subtasks)):
        if i > 0:
            start = env.pose
        episode = _subtask_episode(house, nav, mission, i, start, cfg, cap)
        keep = keep_world and i > 0
        result = run_episode(
            env,
            agent,
            episode,
            on_step=on_step,
            on_start=_subtask_start(world_dir if i == 0 else None, on_subtask_start, i),
            keep_world=keep,
        )
        starts.append(episode.start)
        ends.append(env.pose)
        results.append(result)
        log.info(
            "mission %s subtask %d/%d (%s): success=%s spl=%.3f steps=%d",
            mission.mission_id,
            i + 1,
            len(mission.subtasks),
            episode.granularity.value,
            result.success,
            result.spl,
            result.steps,
        )
        if on_subtask_end is not None:
            on_subtask_end(i, agent, result)
    return MissionResult(
        mission_id=mission.mission_id,
        keep_world=keep_world,
        subtasks=tuple(results),
        starts=tuple(starts),
        ends=tuple(ends),
        length=len(mission.subtasks),
    )


# -- metrics ---------------------------------------------------------------------------------


def seq_sr(results: Sequence[MissionResult], k: int) -> float:
    """``SeqSR@K``: the share of missions whose first ``k`` subtasks all succeeded.

    A mission with fewer than ``k`` subtasks counts as not succeeding at ``k`` (so the value
    never increases with ``k``). NaN with no missions.
    """
    if not results:
        return math.nan
    return sum(1 for r in results if r.seq_success(k)) / len(results)


def mission_metrics(results: Sequence[MissionResult]) -> dict[str, Any]:
    """SR / SPL per subtask index, SeqSR@1..L (L the longest mission), overall SR / SPL.

    Returns a JSON-friendly dict::

        {"missions": n, "SeqSR@1": .., ..., "SeqSR@5": ..,
         "per_subtask": [{"subtask": 0, "count": n, "SR": .., "SPL": .., "SoftSPL": ..}, ...],
         "SR": .., "SPL": .., "subtasks": total}
    """
    longest = max((r.length for r in results), default=0)
    out: dict[str, Any] = {"missions": len(results)}
    for k in range(1, longest + 1):
        out[f"SeqSR@{k}"] = seq_sr(results, k)
    per: list[dict[str, Any]] = []
    for i in range(longest):
        at = [r.subtasks[i] for r in results if len(r.subtasks) > i]
        agg = aggregate(at)
        per.append({"subtask": i, **agg})
    out["per_subtask"] = per
    every = [s for r in results for s in r.subtasks]
    agg_all = aggregate(every)
    out["SR"] = agg_all["SR"]
    out["SPL"] = agg_all["SPL"]
    out["subtasks"] = len(every)
    return out
