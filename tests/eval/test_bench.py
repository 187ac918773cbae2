"""Tests of ``sapnav bench``: suites, executors, resumable results, error records, Ray."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path
from typing import Any

import pytest

from sapnav_bt.core.errors import SapNavError
from sapnav_bt.core.types import Episode
from sapnav_bt.eval.bench import read_results, run_bench
from sapnav_bt.eval.executors import LocalExecutor
from sapnav_bt.eval.report import FAILURE_CAUSES, LEVELS
from sapnav_bt.eval.suites import get_suite, level_counts, suite_episodes
from sapnav_bt.perception.sim.factory import make_sim_suite

SMOKE = get_suite("smoke")
CFG = SMOKE.config()


@pytest.fixture(scope="module")
def smoke_dir(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("smoke")


@pytest.fixture(scope="module")
def smoke_episodes(smoke_dir: Path) -> list[Episode]:
    return suite_episodes(SMOKE, smoke_dir)


@pytest.fixture(scope="module")
def subset(smoke_episodes: list[Episode]) -> list[Episode]:
    """Four short episodes (one per level) with a 60-step budget."""
    by_level: dict[str, Episode] = {}
    for e in smoke_episodes:
        by_level.setdefault(e.granularity.value, e.model_copy(update={"max_steps": 60}))
    return list(by_level.values())


def _key(rec: dict[str, Any]) -> tuple[str, str]:
    return (rec["variant"], rec["episode_id"])


def _comparable(records: list[dict[str, Any]]) -> dict[tuple[str, str], str]:
    return {
        _key(r): json.dumps({k: v for k, v in r.items() if k != "wall_time_s"}, sort_keys=True)
        for r in records
    }


def test_suites_are_deterministic_and_cached(
    smoke_dir: Path, smoke_episodes: list[Episode]
) -> None:
    assert len(smoke_episodes) == 8
    assert level_counts(smoke_episodes) == {lv: 2 for lv in LEVELS}
    assert all(e.max_steps == 150 for e in smoke_episodes)
    assert (smoke_dir / "episodes.jsonl").is_file() and (smoke_dir / "suite.json").is_file()
    again = suite_episodes(SMOKE, smoke_dir)  # from the cache
    assert [e.model_dump() for e in again] == [e.model_dump() for e in smoke_episodes]
    assert CFG.camera.width == 160 and CFG.camera.height == 120
    assert get_suite("dev").nominal_episodes == 200
    assert get_suite("full").nominal_episodes >= 1000
    with pytest.raises(SapNavError, match="smoke"):
        get_suite("nope")


def test_smoke_bench_writes_outputs(smoke_dir: Path, smoke_episodes: list[Episode]) -> None:
    out = smoke_dir / "bench"
    res = run_bench(
        smoke_episodes, ["vlfm", "sapnav"], "realistic", out, workers=1, config=CFG, quiet=True
    )
    for name in (
        "results.jsonl",
        "summary.json",
        "summary.md",
        "sr_by_level.png",
        "spl_by_level.png",
    ):
        assert (out / name).is_file(), name
    assert (out / "sr_by_level.png").read_bytes()[:4] == b"\x89PNG"
    records, bad = read_results(out / "results.jsonl")
    assert bad == 0 and len(records) == 16 == res.tasks == res.ran
    assert {r["variant"] for r in records} == {"vlfm", "sapnav"}
    for r in records:
        assert r["profile"] == "realistic" and r["failure_cause"] in FAILURE_CAUSES
    summary = json.loads((out / "summary.json").read_text())
    assert summary["schema"] == "sapnav-bench-summary/1"
    assert summary["variants"] == ["vlfm", "sapnav"]
    assert summary["levels"] == [*LEVELS, "all"]
    for v in ("vlfm", "sapnav"):
        for lv in summary["levels"]:
            row = summary["by_variant"][v][lv]
            for key in ("SR", "SR_ci", "SPL", "SPL_ci", "mean_steps", "model_calls_per_episode"):
                assert key in row
            assert row["episodes"] == (8 if lv == "all" else 2)
            assert sum(row["failure_causes"].values()) == row["episodes"]
            assert set(FAILURE_CAUSES) <= set(row["failure_causes"])
            assert row["SR_ci"][0] <= row["SR"] <= row["SR_ci"][1]
    md = (out / "summary.md").read_text()
    assert "## Success rate (SR)" in md and "| sapnav |" in md


def test_results_do_not_depend_on_worker_count(tmp_path: Path, subset: list[Episode]) -> None:
    one = run_bench(
        subset,
        ["sapnav"],
        "realistic",
        tmp_path / "w1",
        workers=1,
        config=CFG,
        quiet=True,
        plots=False,
    )
    two = run_bench(
        subset,
        ["sapnav"],
        "realistic",
        tmp_path / "w2",
        workers=2,
        config=CFG,
        quiet=True,
        plots=False,
    )
    r1, _ = read_results(one.results_path)
    r2, _ = read_results(two.results_path)
    assert len(r1) == len(r2) == 4
    assert _comparable(r1) == _comparable(r2)


def test_resume_after_kill(tmp_path: Path, subset: list[Episode]) -> None:
    variants = ["vlfm", "sapnav-no-avv"]
    full = run_bench(
        subset, variants, "realistic", tmp_path / "full", config=CFG, quiet=True, plots=False
    )
    ref, _ = read_results(full.results_path)
    out = tmp_path / "killed"
    run_bench(subset, variants, "realistic", out, config=CFG, quiet=True, plots=False)
    lines = (out / "results.jsonl").read_text().splitlines(keepends=True)
    assert len(lines) == 8
    # lose two records, then tear the last kept one mid-line (as a kill during a write does)
    kept = lines[:5]
    torn = kept[-1][: len(kept[-1]) // 2]
    (out / "results.jsonl").write_text("".join(kept[:-1]) + torn)
    res = run_bench(
        subset, variants, "realistic", out, config=CFG, quiet=True, plots=False, resume=True
    )
    assert res.skipped == 4 and res.ran == 4
    text = (out / "results.jsonl").read_text()
    assert text.endswith("\n")
    after = [json.loads(line) for line in text.splitlines()]  # every line is valid JSON
    assert len(after) == 8 and len({_key(r) for r in after}) == 8
    assert _comparable(after) == _comparable(ref)
    # resuming a finished run does nothing
    res2 = run_bench(
        subset, variants, "realistic", out, config=CFG, quiet=True, plots=False, resume=True
    )
    assert res2.ran == 0 and res2.skipped == 8
    assert res2.summary["by_variant"]["vlfm"]["all"]["episodes"] == 4


def test_worker_failure_becomes_error_record(
    tmp_path: Path, subset: list[Episode], monkeypatch: pytest.MonkeyPatch
) -> None:
    bad_id = subset[1].episode_id

    def broken(profile: str) -> Any:
        raise RuntimeError("perception backend exploded")

    calls = {"n": 0}

    def flaky(config: Any, profile: str) -> Any:
        calls["n"] += 1
        return broken(profile) if calls["n"] == 2 else make_sim_suite(profile)

    monkeypatch.setattr("sapnav_bt.eval.executors.make_perception", flaky)
    res = run_bench(
        subset[:3], ["vlfm"], "realistic", tmp_path, config=CFG, quiet=True, plots=False
    )
    records, _ = read_results(res.results_path)
    assert len(records) == 3 and res.errors == 1
    err = next(r for r in records if r["failure_cause"] == "error")
    assert err["episode_id"] == bad_id and "exploded" in err["error"]
    assert err["success"] is False and err["spl"] == 0.0
    assert res.summary["by_variant"]["vlfm"]["all"]["failure_causes"]["error"] == 1


def test_executor_level_failure_uses_on_error() -> None:
    def boom(x: int) -> int:
        if x == 2:
            raise ValueError("lost")
        return x * 10

    out = list(LocalExecutor(1).map_unordered(boom, [1, 2, 3], on_error=lambda t, e: -t))
    assert out == [10, -2, 30]
    with pytest.raises(ValueError):
        list(LocalExecutor(1).map_unordered(boom, [2]))


def test_unknown_variant_is_rejected(tmp_path: Path, subset: list[Episode]) -> None:
    with pytest.raises(SapNavError, match="vlfm"):
        run_bench(subset, ["nope"], "realistic", tmp_path, config=CFG, quiet=True)


def test_cli_bench_rejects_unknown_variant(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from sapnav_bt.cli import main

    assert (
        main(["bench", "--suite", "smoke", "--variants", "vlfm,bogus", "--out", str(tmp_path)]) == 2
    )
    err = capsys.readouterr().err
    assert "bogus" in err and "sapnav-no-qssr" in err


@pytest.mark.skipif(importlib.util.find_spec("ray") is None, reason="ray (extra 'dist') missing")
def test_ray_executor_matches_local(tmp_path: Path, subset: list[Episode]) -> None:
    import ray

    from sapnav_bt.eval.executors import RayExecutor

    if ray.is_initialized():
        ray.shutdown()
    exe = RayExecutor(None, num_cpus=1, include_dashboard=False)
    try:
        res = run_bench(
            subset[:2],
            ["vlfm"],
            "realistic",
            tmp_path / "ray",
            executor=exe,
            config=CFG,
            quiet=True,
            plots=False,
        )
    finally:
        exe.close()
    local = run_bench(
        subset[:2], ["vlfm"], "realistic", tmp_path / "local", config=CFG, quiet=True, plots=False
    )
    r_ray, _ = read_results(res.results_path)
    r_loc, _ = read_results(local.results_path)
    assert _comparable(r_ray) == _comparable(r_loc)


def test_resume_drops_off_schema_records_and_reruns_them(
    tmp_path: Path, subset: list[Episode]
) -> None:
    out = tmp_path / "tampered"
    run_bench(subset[:2], ["vlfm"], "realistic", out, config=CFG, quiet=True, plots=False)
    lines = (out / "results.jsonl").read_text().splitlines()
    first, second = json.loads(lines[0]), json.loads(lines[1])
    forged = {"variant": "vlfm", "episode_id": first["episode_id"], "success": "yes", "spl": 7}
    (out / "results.jsonl").write_text(json.dumps(forged) + "\n" + json.dumps(second) + "\n")
    res = run_bench(
        subset[:2], ["vlfm"], "realistic", out, config=CFG, quiet=True, plots=False, resume=True
    )
    assert res.ran == 1 and res.skipped == 1  # the forged record was rerun
    after = [json.loads(x) for x in (out / "results.jsonl").read_text().splitlines()]
    assert {r["episode_id"] for r in after} == {first["episode_id"], second["episode_id"]}
    assert all(isinstance(r["success"], bool) and 0 <= r["spl"] <= 1 for r in after)
    assert _comparable(after) == _comparable([first, second])


def test_resume_into_a_folder_of_another_run_is_refused(
    tmp_path: Path, subset: list[Episode]
) -> None:
    out = tmp_path / "other"
    run_bench(subset[:1], ["vlfm"], "realistic", out, config=CFG, quiet=True, plots=False)
    longer = [e.model_copy(update={"max_steps": 30}) for e in subset[:1]]
    with pytest.raises(SapNavError, match=r"made by another run \(episodes: .* there"):
        run_bench(longer, ["vlfm"], "realistic", out, config=CFG, quiet=True, resume=True)
    with pytest.raises(SapNavError, match=r"variants: \['vlfm'\] there, \['sapnav', 'vlfm'\]"):
        run_bench(
            subset[:1], ["vlfm", "sapnav"], "realistic", out, config=CFG, quiet=True, resume=True
        )
