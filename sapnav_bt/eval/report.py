"""Benchmark summaries: SR/SPL with bootstrap confidence intervals, failure causes, model
calls, QSSR and AVV diagnostics per variant × granularity; markdown tables and bar plots.

Input is the list of ``results.jsonl`` records (see ``docs/evaluation.md``); output is the
``summary.json`` document, whose ``by_variant[variant][level]`` rows (``level`` one of the
granularities or ``"all"``) are described by :func:`summarize_group`.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, get_args

import numpy as np

from ..core.types import FailureCause, Granularity

log = logging.getLogger(__name__)

SUMMARY_SCHEMA = "sapnav-bench-summary/1"
LEVELS: tuple[str, ...] = tuple(g.value for g in Granularity)
ALL = "all"
FAILURE_CAUSES: tuple[str, ...] = tuple(get_args(FailureCause))
BOOTSTRAP_RESAMPLES = 1000
CI_LEVEL = 0.95


def bootstrap_ci(
    values: Sequence[float],
    *,
    resamples: int = BOOTSTRAP_RESAMPLES,
    level: float = CI_LEVEL,
    seed: int = 0,
) -> tuple[float, float]:
    """Percentile bootstrap confidence interval of the mean of ``values``.

    Seeded (``numpy.random.default_rng(seed)``), so the same values give the same interval.
    No values give ``(nan, nan)``; one value gives ``(v, v)``.
    """
    x = np.asarray(values, dtype=np.float64)
    if x.size == 0:
        return (math.nan, math.nan)
    if x.size == 1:
        return (float(x[0]), float(x[0]))
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, x.size, size=(resamples, x.size))
    means = x[idx].mean(axis=1)
    alpha = (1.0 - level) / 2.0
    lo, hi = np.quantile(means, [alpha, 1.0 - alpha])
    mean = float(x.mean())
    # the percentile interval brackets the sample mean except in degenerate float cases
    return (min(float(lo), mean), max(float(hi), mean))


def _mean(values: Sequence[float]) -> float | None:
    return float(np.mean(values)) if len(values) else None


def _finite_or_zero(v: Any) -> float:
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else 0.0


def _numbers(records: Iterable[Mapping[str, Any]], section: str, key: str) -> list[float]:
    out: list[float] = []
    for r in records:
        sec = (r.get("diagnostics") or {}).get(section)
        if isinstance(sec, Mapping):
            v = sec.get(key)
            if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v):
                out.append(float(v))
    return out


def _qssr(records: Sequence[Mapping[str, Any]]) -> dict[str, Any] | None:
    having = [r for r in records if isinstance((r.get("diagnostics") or {}).get("qssr"), Mapping)]
    if not having:
        return None
    return {
        "episodes": len(having),
        "segmentation_iou": _mean(_numbers(having, "qssr", "segmentation_iou")),
        "room_type_accuracy": _mean(_numbers(having, "qssr", "room_type_accuracy")),
        "query_accuracy": _mean(_numbers(having, "qssr", "query_accuracy")),
    }


def _avv(records: Sequence[Mapping[str, Any]]) -> dict[str, Any] | None:
    having = [r for r in records if isinstance((r.get("diagnostics") or {}).get("avv"), Mapping)]
    if not having:
        return None
    verified = sum(_numbers(having, "avv", "verified"))
    correct = sum(_numbers(having, "avv", "verification_correct"))
    accepted = sum(_numbers(having, "avv", "accepted"))
    false_accepts = sum(_numbers(having, "avv", "false_accepts"))

    def total(key: str) -> int | None:  # None where no record has it (older records)
        values = _numbers(having, "avv", key)
        return int(sum(values)) if values else None

    return {
        "episodes": len(having),
        "candidates": int(sum(_numbers(having, "avv", "candidates"))),
        "verified": int(verified),
        "accepted": int(accepted),
        "verification_accuracy": correct / verified if verified else None,
        "false_accept_rate": false_accepts / accepted if accepted else None,
        "repositions_per_candidate": _mean(_numbers(having, "avv", "repositions_per_candidate")),
        "redetects": total("redetects"),
        "redetect_hits": total("redetect_hits"),
        "projected_views": total("projected_views"),
        "reposition_attempts_lost_to_missed_detection": total(
            "reposition_attempts_lost_to_missed_detection"
        ),
    }


def summarize_group(records: Sequence[Mapping[str, Any]], *, seed: int = 0) -> dict[str, Any]:
    """One summary row over ``records`` (one variant, one level or all levels).

    Keys: ``episodes``; ``SR``, ``SR_ci``, ``SPL``, ``SPL_ci`` (means and 95% bootstrap CIs,
    1000 resamples), ``SoftSPL``; ``mean_steps``; ``model_calls_per_episode`` (mean of each
    episode's summed calls) and ``model_calls_by_kind``; ``errors``; ``failure_causes`` (a count
    for every cause, ``null`` cause counted as ``"unknown"``); ``qssr`` and ``avv`` (``None``
    where no episode has those diagnostics).  Means over no episodes are ``None``.
    """
    n = len(records)
    sr = [1.0 if r.get("success") else 0.0 for r in records]
    spl = [_finite_or_zero(r.get("spl")) for r in records]
    soft = [_finite_or_zero(r.get("soft_spl")) for r in records]
    steps = [float(r.get("steps") or 0) for r in records]
    calls = [float(sum((r.get("model_calls") or {}).values())) for r in records]
    by_kind: dict[str, float] = {}
    for r in records:
        for k, v in (r.get("model_calls") or {}).items():
            by_kind[k] = by_kind.get(k, 0.0) + float(v)
    causes = {c: 0 for c in FAILURE_CAUSES}
    for r in records:
        cause = r.get("failure_cause") or "unknown"
        causes[cause] = causes.get(cause, 0) + 1
    model_errors: dict[str, int] = {}
    for r in records:
        for k, v in (r.get("model_errors") or {}).items():
            model_errors[k] = model_errors.get(k, 0) + int(v)
    return {
        "episodes": n,
        "SR": _mean(sr),
        "SR_ci": list(bootstrap_ci(sr, seed=seed)) if n else None,
        "SPL": _mean(spl),
        "SPL_ci": list(bootstrap_ci(spl, seed=seed)) if n else None,
        "SoftSPL": _mean(soft),
        "mean_steps": _mean(steps),
        "model_calls_per_episode": _mean(calls),
        "model_calls_by_kind": {k: v / n for k, v in sorted(by_kind.items())} if n else {},
        "errors": causes.get("error", 0),
        "model_errors": dict(sorted(model_errors.items())),
        "episodes_with_model_errors": sum(1 for r in records if r.get("model_errors")),
        "failure_causes": causes,
        "qssr": _qssr(records),
        "avv": _avv(records),
    }


def summarize(
    records: Sequence[Mapping[str, Any]],
    *,
    variants: Sequence[str] | None = None,
    meta: Mapping[str, Any] | None = None,
    seed: int = 0,
) -> dict[str, Any]:
    """The ``summary.json`` document of a benchmark's records.

    ``{"schema", "meta", "variants", "levels", "by_variant": {variant: {level: row}}}`` where
    ``levels`` are the granularities present plus ``"all"`` and each row is
    :func:`summarize_group`'s.  ``variants`` fixes the order (default: order of appearance).
    """
    if variants is None:
        variants = list(dict.fromkeys(str(r["variant"]) for r in records))
    present = {str(r.get("granularity")) for r in records}
    levels = [lv for lv in LEVELS if lv in present]
    by_variant: dict[str, dict[str, Any]] = {}
    for v in variants:
        mine = [r for r in records if r.get("variant") == v]
        rows = {
            lv: summarize_group([r for r in mine if r.get("granularity") == lv], seed=seed)
            for lv in levels
        }
        rows[ALL] = summarize_group(mine, seed=seed)
        by_variant[v] = rows
    return {
        "schema": SUMMARY_SCHEMA,
        "meta": dict(meta or {}),
        "variants": list(variants),
        "levels": [*levels, ALL],
        "by_variant": by_variant,
    }


# -- markdown --------------------------------------------------------------------------------


def _pct(v: Any) -> str:
    return "–" if v is None else f"{100.0 * float(v):.1f}"


def _pm(row: Mapping[str, Any], key: str) -> str:
    """``mean ± half-width`` in percent, e.g. ``37.5 ± 12.0``."""
    mean, ci = row.get(key), row.get(f"{key}_ci")
    if mean is None:
        return "–"
    if not ci or ci[0] is None or ci[1] is None:
        return _pct(mean)
    half = (float(ci[1]) - float(ci[0])) / 2.0
    return f"{100.0 * float(mean):.1f} ± {100.0 * half:.1f}"


def _num(v: Any, fmt: str = ".2f") -> str:
    return "–" if v is None else format(float(v), fmt)


def _count(v: Any) -> str:
    return "–" if v is None else str(int(v))


def _table(header: Sequence[str], rows: Iterable[Sequence[str]]) -> list[str]:
    lines = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    lines.extend("| " + " | ".join(r) + " |" for r in rows)
    return lines


def metric_table(summary: Mapping[str, Any], key: str) -> str:
    """A markdown table of ``key`` (``"SR"`` or ``"SPL"``, percent ± half the 95% CI):
    one row per variant, one column per level and ``all``."""
    levels = list(summary["levels"])
    rows = [
        [v, *(_pm(summary["by_variant"][v][lv], key) for lv in levels)] for v in summary["variants"]
    ]
    return "\n".join(_table(["variant", *levels], rows))


def render_markdown(summary: Mapping[str, Any]) -> str:
    """``summary.md``: SR and SPL tables, then costs, failure causes and diagnostics."""
    meta = summary.get("meta") or {}
    variants = list(summary["variants"])
    allrows = {v: summary["by_variant"][v][ALL] for v in variants}
    out = ["# sapnav bench summary", ""]
    if meta:
        out.append(
            ", ".join(
                f"{k}: {meta[k]}" for k in sorted(meta) if not isinstance(meta[k], (dict, list))
            )
        )
        out.append("")
    out += [
        "Values in percent; ± is half the 95% bootstrap confidence interval "
        f"({BOOTSTRAP_RESAMPLES} resamples).",
        "",
    ]
    out += ["## Success rate (SR)", "", metric_table(summary, "SR"), ""]
    out += ["## SPL", "", metric_table(summary, "SPL"), ""]
    out += ["## Cost (all levels)", ""]
    out += _table(
        [
            "variant",
            "episodes",
            "mean steps",
            "model calls / episode",
            "errors",
            "episodes with model errors",
        ],
        [
            [
                v,
                str(r["episodes"]),
                _num(r["mean_steps"], ".1f"),
                _num(r["model_calls_per_episode"], ".1f"),
                str(r["errors"]),
                str(r.get("episodes_with_model_errors", 0))
                + (
                    f" ({', '.join(f'{k} {n}' for k, n in r['model_errors'].items())})"
                    if r.get("model_errors")
                    else ""
                ),
            ]
            for v, r in allrows.items()
        ],
    )
    out += ["", "## Failure causes (all levels, episode counts)", ""]
    causes = [
        c for c in FAILURE_CAUSES if any(r["failure_causes"].get(c) for r in allrows.values())
    ] or ["success"]
    extra = sorted(
        {c for r in allrows.values() for c in r["failure_causes"] if c not in FAILURE_CAUSES}
    )
    causes += extra
    out += _table(
        ["variant", *causes],
        [[v, *(str(r["failure_causes"].get(c, 0)) for c in causes)] for v, r in allrows.items()],
    )
    qrows = [(v, r["qssr"]) for v, r in allrows.items() if r.get("qssr")]
    if qrows:
        out += ["", "## QSSR diagnostics (all levels)", ""]
        out += _table(
            ["variant", "episodes", "segmentation IoU", "room-type accuracy", "query accuracy"],
            [
                [
                    v,
                    str(q["episodes"]),
                    _num(q["segmentation_iou"]),
                    _num(q["room_type_accuracy"]),
                    _num(q["query_accuracy"]),
                ]
                for v, q in qrows
            ],
        )
    arows = [(v, r["avv"]) for v, r in allrows.items() if r.get("avv")]
    if arows:
        out += ["", "## AVV diagnostics (all levels)", ""]
        out += _table(
            [
                "variant",
                "episodes",
                "verified",
                "verification accuracy",
                "false-accept rate",
                "repositions / candidate",
                "views from the projected region",
                "attempts lost to missed detection",
            ],
            [
                [
                    v,
                    str(a["episodes"]),
                    str(a["verified"]),
                    _num(a["verification_accuracy"]),
                    _num(a["false_accept_rate"]),
                    _num(a["repositions_per_candidate"]),
                    _count(a.get("projected_views")),
                    _count(a.get("reposition_attempts_lost_to_missed_detection")),
                ]
                for v, a in arows
            ],
        )
    return "\n".join(out) + "\n"


# -- files -----------------------------------------------------------------------------------


def write_summary(summary: Mapping[str, Any], out_dir: str | Path) -> tuple[Path, Path]:
    """Write ``summary.json`` (strict JSON) and ``summary.md``; return their paths."""
    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    js, md = folder / "summary.json", folder / "summary.md"
    js.write_text(json.dumps(summary, indent=1, allow_nan=False) + "\n", encoding="utf-8")
    md.write_text(render_markdown(summary), encoding="utf-8")
    return js, md


def _bars(
    rows: Sequence[Mapping[str, Any]], key: str
) -> tuple[np.ndarray[Any, Any], np.ndarray[Any, Any], np.ndarray[Any, Any]]:
    """Bar heights and lower/upper error lengths in percent (0 where a row has no episodes)."""
    means, lo, hi = [], [], []
    for r in rows:
        m, ci = r.get(key), r.get(f"{key}_ci")
        if m is None:
            means.append(0.0)
            lo.append(0.0)
            hi.append(0.0)
            continue
        means.append(100.0 * m)
        lo.append(max(0.0, 100.0 * (m - ci[0])) if ci else 0.0)
        hi.append(max(0.0, 100.0 * (ci[1] - m)) if ci else 0.0)
    return np.array(means), np.array(lo), np.array(hi)


def write_plots(summary: Mapping[str, Any], out_dir: str | Path) -> list[Path]:
    """``sr_by_level.png`` and ``spl_by_level.png``: grouped bars (level × variant) with 95%
    CI error bars.  matplotlib is imported here, with the Agg backend."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(out_dir)
    folder.mkdir(parents=True, exist_ok=True)
    levels = list(summary["levels"])
    variants = list(summary["variants"])
    written: list[Path] = []
    x = np.arange(len(levels), dtype=np.float64)
    width = 0.8 / max(1, len(variants))
    for key, name in (("SR", "sr_by_level.png"), ("SPL", "spl_by_level.png")):
        wide = 2.0 + 0.25 * len(levels) * max(1, len(variants))
        fig, ax = plt.subplots(figsize=(min(14.0, max(6.0, wide)), 4.5))
        for i, v in enumerate(variants):
            rows = [summary["by_variant"][v][lv] for lv in levels]
            means, lo, hi = _bars(rows, key)
            ax.bar(
                x + (i - (len(variants) - 1) / 2) * width,
                means,
                width,
                yerr=np.vstack([lo, hi]),
                capsize=3,
                label=v,
            )
        ax.set_xticks(x)
        ax.set_xticklabels(levels)
        ax.set_ylabel(f"{key} (%)")
        ax.set_ylim(0, 105)
        suite = (summary.get("meta") or {}).get("suite", "")
        ax.set_title(f"{key} by level" + (f" — suite {suite}" if suite else "") + " (95% CI)")
        ax.legend(fontsize="small", ncol=min(3, max(1, len(variants))))
        fig.tight_layout()
        path = folder / name
        fig.savefig(path, dpi=100)
        plt.close(fig)
        written.append(path)
    return written
