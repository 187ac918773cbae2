"""``run_bench``: several tree variants over a set of episodes, resumable, with a summary.

Output folder layout (``docs/evaluation.md`` has the schemas):

* ``results.jsonl`` — one record per ``(variant, episode)``, appended as each finishes, flushed
  and fsync'd, so a killed run loses at most the line being written;
* ``summary.json`` / ``summary.md`` — :mod:`sapnav_bt.eval.report`'s summary of the records of
  this run's ``(variant, episode)`` pairs;
* ``sr_by_level.png`` / ``spl_by_level.png`` — grouped bar plots with 95% CIs.

With ``resume=True`` the pairs already in ``results.jsonl`` are skipped; a truncated last line
(the run was killed mid-write) and any other unreadable line are dropped and their pairs rerun.
Without ``resume`` an existing ``results.jsonl`` is replaced.
"""

from __future__ import annotations

import json
import logging
import os
import sys
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from ..core.config import SapNavConfig
from ..core.errors import SapNavError
from ..core.types import Episode
from ..trees import tree_names
from .executors import (
    BenchTask,
    Executor,
    bench_tasks,
    error_record,
    make_executor,
    run_task,
)
from .report import summarize, write_plots, write_summary

log = logging.getLogger(__name__)

RESULTS_FILE = "results.jsonl"


class BenchSummary(BaseModel):
    """What a benchmark run did and wrote."""

    model_config = ConfigDict(frozen=True)

    out_dir: Path
    results_path: Path
    summary_json: Path
    summary_md: Path
    plots: tuple[Path, ...]
    variants: tuple[str, ...]
    episodes: int
    tasks: int
    ran: int
    skipped: int
    errors: int
    wall_time_s: float
    summary: dict[str, Any]

    @property
    def episodes_per_minute(self) -> float:
        """Tasks run in this call per minute of wall time (0 when nothing ran)."""
        return 60.0 * self.ran / self.wall_time_s if self.ran and self.wall_time_s > 0 else 0.0


def check_variants(variants: Sequence[str]) -> list[str]:
    """The variants, validated against :func:`tree_names`; unknown ones raise ``SapNavError``."""
    names = tree_names()
    bad = [v for v in variants if v not in names]
    if bad:
        raise SapNavError(f"unknown variant(s) {', '.join(bad)}; choose from {', '.join(names)}")
    if not variants:
        raise SapNavError(f"give at least one variant; choose from {', '.join(names)}")
    return list(dict.fromkeys(variants))


class BenchRecord(BaseModel):
    """One line of ``results.jsonl``, validated strictly on resume (a hand-edited or foreign
    record — ``"success": "yes"``, an SPL of 7, a missing field — is dropped and rerun)."""

    model_config = ConfigDict(extra="forbid", strict=True)

    schema_: str = Field(alias="schema")
    variant: str = Field(min_length=1)
    profile: str = Field(min_length=1)
    suite: str
    episode_id: str = Field(min_length=1)
    granularity: Literal["scene", "room", "region", "instance"]
    instruction: str
    tree: str
    success: bool
    spl: float = Field(ge=0.0, le=1.0)
    soft_spl: float = Field(ge=0.0, le=1.0)
    distance_to_goal: float | None  # None: unreachable (JSON has no infinity)
    geodesic_distance: float = Field(ge=0.0)
    path_length: float = Field(ge=0.0)
    steps: int = Field(ge=0)
    stop_called: bool
    failure_cause: str | None
    error: str | None
    model_calls: dict[str, int]
    model_errors: dict[str, int] = Field(default_factory=dict)
    diagnostics: dict[str, Any]
    wall_time_s: float = Field(ge=0.0)


def record_problem(rec: Mapping[str, Any]) -> str | None:
    """Why a record does not fit the record schema (``None`` when it does)."""
    from .executors import RECORD_SCHEMA
    from .report import FAILURE_CAUSES

    try:
        BenchRecord.model_validate_json(json.dumps(rec))
    except ValidationError as exc:
        err = exc.errors()[0]
        where = ".".join(str(x) for x in err.get("loc", ())) or "record"
        return f"{where}: {err.get('msg', 'invalid')}"
    if rec.get("schema") != RECORD_SCHEMA:
        return f"schema: {rec.get('schema')!r} is not {RECORD_SCHEMA!r}"
    cause = rec.get("failure_cause")
    if cause is not None and cause not in FAILURE_CAUSES:
        return f"failure_cause: unknown {cause!r}"
    if rec.get("success") and rec.get("failure_cause") not in (None, "success"):
        return "success is true but failure_cause is not 'success'"
    return None


def read_results(path: str | Path) -> tuple[list[dict[str, Any]], int]:
    """The valid records of a ``results.jsonl`` and how many lines were dropped.

    A line that is not JSON (typically the truncated last line of a killed run) or not a
    record of the record schema (:class:`BenchRecord`: strict types, metric ranges, known
    failure causes) is dropped with a warning naming the line; a repeated
    ``(variant, episode_id)`` keeps its first record.
    """
    p = Path(path)
    if not p.is_file():
        return [], 0
    records: list[dict[str, Any]] = []
    seen: set[tuple[str, str]] = set()
    bad = 0
    lineno = 0
    with p.open("r", encoding="utf-8", errors="replace") as fh:
        for line in fh:
            if not line.strip():
                continue
            lineno += 1
            try:
                rec = json.loads(line)
            except json.JSONDecodeError:
                bad += 1
                continue
            problem = record_problem(rec) if isinstance(rec, dict) else "not a JSON object"
            if problem is not None:
                log.warning("%s, line %d: off-schema record dropped (%s)", p, lineno, problem)
                bad += 1
                continue
            key = (str(rec["variant"]), str(rec["episode_id"]))
            if key in seen:
                continue
            seen.add(key)
            records.append(rec)
    return records, bad


FINGERPRINT_FILE = "fingerprint.json"


def _digest(data: str) -> str:
    import hashlib

    return hashlib.sha256(data.encode("utf-8")).hexdigest()[:16]


def run_fingerprint(
    episodes: Sequence[Episode],
    variants: Sequence[str],
    profile: str,
    config: SapNavConfig,
    suite: str,
) -> dict[str, Any]:
    """What a results folder's records depend on: the episodes (a hash of every episode), the
    config (a hash), the variants, the perception profile, the suite label and the package
    version. Resuming into a folder with another fingerprint is refused."""
    from .._version import __version__

    eps = json.dumps([e.model_dump(mode="json") for e in episodes], sort_keys=True)
    return {
        "episodes": _digest(eps),
        "n_episodes": len(episodes),
        "config": _digest(config.model_dump_json()),
        "variants": sorted(variants),
        "profile": profile,
        "suite": suite,
        "package_version": __version__,
    }


def _check_fingerprint(out: Path, fingerprint: dict[str, Any], resume: bool) -> None:
    path = out / FINGERPRINT_FILE
    if resume and path.is_file():
        try:
            old = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, json.JSONDecodeError) as exc:
            raise SapNavError(f"{path}: unreadable fingerprint ({exc}); use another --out") from exc
        diff = [
            f"{k}: {old.get(k)!r} there, {v!r} now"
            for k, v in fingerprint.items()
            if old.get(k) != v
        ]
        if diff:
            raise SapNavError(
                f"--resume into {out}: its results were made by another run ("
                + "; ".join(diff)
                + "); use another --out, or the same episodes, config, variants and profile"
            )
    elif resume and (out / RESULTS_FILE).is_file():
        log.warning(
            "%s has no %s (an older run): cannot check what it was made with", out, path.name
        )
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(fingerprint, indent=1) + "\n", encoding="utf-8")
    os.replace(tmp, path)


class _ResultsWriter:
    """Appends records to ``results.jsonl``, one line each, flushed and fsync'd."""

    def __init__(self, path: Path, existing: Sequence[Mapping[str, Any]]) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        # rewrite the kept records so a torn last line cannot glue onto the next record
        tmp = path.with_suffix(".jsonl.tmp")
        with tmp.open("w", encoding="utf-8") as fh:
            for rec in existing:
                fh.write(json.dumps(rec, allow_nan=False) + "\n")
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
        self._fh = path.open("a", encoding="utf-8")

    def write(self, record: Mapping[str, Any]) -> None:
        self._fh.write(json.dumps(record, allow_nan=False) + "\n")
        self._fh.flush()
        os.fsync(self._fh.fileno())

    def close(self) -> None:
        self._fh.close()


def _on_worker_error(task: BenchTask, exc: BaseException) -> dict[str, Any]:
    return error_record(task, f"worker failed: {type(exc).__name__}: {exc}")


def run_bench(
    episodes: Sequence[Episode],
    variants: Sequence[str],
    profile: str = "realistic",
    out_dir: str | Path = "bench-out",
    workers: int = 1,
    executor: str | Executor = "local",
    resume: bool = False,
    config: SapNavConfig | None = None,
    *,
    suite: str = "custom",
    address: str | None = None,
    quiet: bool = False,
    plots: bool = True,
    meta: Mapping[str, Any] | None = None,
) -> BenchSummary:
    """Run every ``(variant, episode)`` pair, write results, summary and plots to ``out_dir``.

    ``executor`` is ``"local"`` (a process pool of ``workers``; 1 runs in-process), ``"ray"``
    (``RayExecutor(address)``) or an executor object.  ``config`` is the agent/simulator
    configuration every task uses (a suite's camera and budget: ``Suite.config()``).  ``suite``
    names the episode set in records and the summary.  An episode or worker that fails becomes
    a record with ``failure_cause: "error"``; the run goes on.
    """
    t0 = time.perf_counter()
    variants = check_variants(variants)
    if not episodes:
        raise SapNavError("no episodes to run")
    ids = [e.episode_id for e in episodes]
    if len(set(ids)) != len(ids):
        raise SapNavError("episode ids must be unique")
    cfg = config or SapNavConfig()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results_path = out / RESULTS_FILE

    fingerprint = run_fingerprint(episodes, variants, profile, cfg, suite)
    _check_fingerprint(out, fingerprint, resume)
    existing: list[dict[str, Any]] = []
    if resume:
        existing, bad = read_results(results_path)
        if bad:
            log.warning(
                "%s: dropped %d unreadable line(s); their episodes rerun", results_path, bad
            )
        other = {str(r.get("profile")) for r in existing} - {profile}
        if other:
            raise SapNavError(
                f"{results_path} holds results of profile(s) {', '.join(sorted(other))}, "
                f"not {profile!r}; use another --out or drop --resume"
            )
    done = {(str(r["variant"]), str(r["episode_id"])) for r in existing}
    tasks = bench_tasks(episodes, variants, profile, suite, cfg)
    todo = [t for t in tasks if t.key not in done]
    log.info(
        "bench: %d tasks (%d variants × %d episodes), %d already done, %d to run",
        len(tasks),
        len(variants),
        len(episodes),
        len(tasks) - len(todo),
        len(todo),
    )

    from tqdm import tqdm

    exe = make_executor(executor, workers, address) if isinstance(executor, str) else executor
    writer = _ResultsWriter(results_path, existing)
    new: list[dict[str, Any]] = []
    bar = tqdm(
        total=len(todo),
        desc="bench",
        unit="ep",
        disable=quiet or not sys.stderr.isatty(),
        dynamic_ncols=True,
    )
    try:
        for record in exe.map_unordered(run_task, todo, on_error=_on_worker_error):
            writer.write(record)
            new.append(record)
            bar.update(1)
            if record.get("failure_cause") == "error":
                log.warning(
                    "%s / %s: error: %s",
                    record["variant"],
                    record["episode_id"],
                    record.get("error"),
                )
    finally:
        bar.close()
        writer.close()
        if isinstance(executor, str):
            exe.close()
    ran_s = time.perf_counter() - t0

    wanted = {t.key for t in tasks}
    records = [r for r in (*existing, *new) if (r["variant"], r["episode_id"]) in wanted]
    order = {k: i for i, k in enumerate(t.key for t in tasks)}
    records.sort(key=lambda r: order[(r["variant"], r["episode_id"])])
    info: dict[str, Any] = {
        "suite": suite,
        "profile": profile,
        "episodes": len(episodes),
        "tasks": len(tasks),
        "executor": executor if isinstance(executor, str) else type(executor).__name__,
        "workers": workers,
    }
    info.update(meta or {})
    summary = summarize(records, variants=variants, meta=info)
    js, md = write_summary(summary, out)
    pngs = write_plots(summary, out) if plots else []
    errors = sum(1 for r in records if r.get("failure_cause") == "error")
    return BenchSummary(
        out_dir=out,
        results_path=results_path,
        summary_json=js,
        summary_md=md,
        plots=tuple(pngs),
        variants=tuple(variants),
        episodes=len(episodes),
        tasks=len(tasks),
        ran=len(new),
        skipped=len(tasks) - len(todo),
        errors=errors,
        wall_time_s=ran_s,
        summary=summary,
    )
