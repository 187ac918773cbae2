"""Check that a code change leaves the ``dev`` results identical, record for record.

A refactor that must not change behaviour is checked against the newest committed
``results/dev-YYYY-MM-DD`` records without the 40-minute full run: a fixed subset of ``dev``
episodes (chosen to cover every variant's failure causes at every level, cheapest first) is
rerun for every variant, and
each new record is compared with the committed one field by field (``wall_time_s`` and the
suite label excepted)::

    python benchmarks/dev_identity.py --per-level 6 --workers 2
    python benchmarks/dev_identity.py --all --workers 2      # the whole dev suite
    python benchmarks/dev_identity.py --config off.yaml     # with a later change switched off

Exit status 0 when every record matches, 1 otherwise (the differing fields are printed).
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import tempfile
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
IGNORED = {"wall_time_s", "suite"}


def _load(path: Path) -> list[dict]:
    return [json.loads(line) for line in path.read_text().splitlines() if line.strip()]


def choose(records: list[dict], episodes: list[dict], per_level: int) -> list[dict]:
    """Per level, greedily pick episodes that add unseen (variant, failure cause) pairs."""
    by_ep: dict[str, list[dict]] = defaultdict(list)
    for r in records:
        by_ep[r["episode_id"]].append(r)
    cost = {e: sum(r["wall_time_s"] for r in rs) for e, rs in by_ep.items()}
    chosen: list[dict] = []
    for level in ("scene", "room", "region", "instance"):
        pool = sorted(
            (e for e in episodes if e["granularity"] == level and e["episode_id"] in by_ep),
            key=lambda e: cost[e["episode_id"]],
        )
        seen: set[tuple[str, str]] = set()
        picked: list[dict] = []
        for e in pool:
            keys = {(r["variant"], r["failure_cause"]) for r in by_ep[e["episode_id"]]}
            if keys - seen:
                picked.append(e)
                seen |= keys
            if len(picked) >= per_level:
                break
        chosen += picked
    return chosen


def _latest_reference() -> Path:
    """The newest dated ``results/dev-YYYY-MM-DD`` run, else ``results/dev``: the records the
    current code is meant to reproduce.  A second full run on one day is ``dev-YYYY-MM-DDb``
    (then ``c``, ...); names sort by date, then by that letter."""
    dated = sorted(
        p
        for p in (ROOT / "results").glob("dev-????-??-??*")
        if re.fullmatch(r"dev-\d{4}-\d{2}-\d{2}[b-z]?", p.name) and (p / "results.jsonl").is_file()
    )
    return dated[-1] if dated else ROOT / "results" / "dev"


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument(
        "--reference",
        default=str(_latest_reference()),
        help="a results folder (default: the newest results/dev-YYYY-MM-DD, else results/dev)",
    )
    p.add_argument("--per-level", type=int, default=6)
    p.add_argument("--all", action="store_true", help="the whole suite")
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--out", default=None, help="bench output folder (default: a temp folder)")
    p.add_argument(
        "--config",
        default=None,
        help="SapNavConfig YAML merged over the suite's camera (e.g. a later default switched "
        "off, to show the old records still come back with it)",
    )
    a = p.parse_args()
    ref = Path(a.reference)
    records = _load(ref / "results.jsonl")
    episodes = _load(ref / "episodes.jsonl")
    subset = episodes if a.all else choose(records, episodes, a.per_level)
    ids = {e["episode_id"] for e in subset}
    variants = sorted({r["variant"] for r in records})
    out = Path(a.out or tempfile.mkdtemp(prefix="sapnav-identity-"))
    out.mkdir(parents=True, exist_ok=True)
    ep_file = out / "subset.jsonl"
    ep_file.write_text("".join(json.dumps(e) + "\n" for e in subset))
    profile = records[0]["profile"]
    suite = json.loads((ref / "suite.json").read_text()) if (ref / "suite.json").is_file() else {}
    extra: list[str] = []
    if "camera" in suite:  # the suite's camera size, as `--suite` would apply it
        cfg = out / "camera.yaml"
        cam = suite["camera"]
        cfg.write_text(f"camera:\n  width: {cam['width']}\n  height: {cam['height']}\n")
        extra = ["--config", str(cfg)]
    if a.config:
        import yaml

        merged = yaml.safe_load(Path(a.config).read_text()) or {}
        if "camera" in suite:
            cam = suite["camera"]
            merged.setdefault("camera", {}).update(width=cam["width"], height=cam["height"])
        cfg = out / "config.yaml"
        cfg.write_text(yaml.safe_dump(merged))
        extra = ["--config", str(cfg)]
    cmd = [
        sys.executable,
        "-m",
        "sapnav_bt.cli",
        "bench",
        "--episodes",
        str(ep_file),
        "--variants",
        ",".join(variants),
        "--workers",
        str(a.workers),
        "--profile",
        profile,
        "--out",
        str(out / "run"),
        "--quiet",
        *extra,
    ]
    print(f"{len(subset)} episodes x {len(variants)} variants -> {out}", flush=True)
    subprocess.run(cmd, check=False)
    want = {(r["variant"], r["episode_id"]): r for r in records if r["episode_id"] in ids}
    got = {(r["variant"], r["episode_id"]): r for r in _load(out / "run" / "results.jsonl")}
    bad = 0
    for key, old in sorted(want.items()):
        new = got.get(key)
        if new is None:
            print(f"MISSING {key}")
            bad += 1
            continue
        diff = [
            f"{k}: {old.get(k)!r} -> {new.get(k)!r}"
            for k in sorted(set(old) | set(new) - IGNORED)
            if k not in IGNORED and old.get(k) != new.get(k)
        ]
        if diff:
            bad += 1
            print(f"DIFF {key}\n    " + "\n    ".join(diff))
    print(f"{len(want) - bad}/{len(want)} records identical")
    return 0 if bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
