"""Plot the simulated perception curves and print the realistic profile's headline figures.

Run from the repository root::

    .venv/bin/python docs/scripts/perception_curves.py

Writes ``docs/img/perception-sim/*.png`` and logs the figures quoted in
``docs/perception-sim.md``.  Scenes are the hand-built houses of
``tests/perception/test_sim_perception.py`` rendered at 320×240 (every size threshold of the
noise model is a fraction of the image, so the figures do not depend on the resolution).
Every number is measured over seeded draws; rerunning gives the same figures.
"""

from __future__ import annotations

import importlib.util
import logging
import math
import sys
from pathlib import Path
from types import ModuleType

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from sapnav_bt.core.types import Pose
from sapnav_bt.perception.sim import (
    SimDetector,
    SimPerceptionConfig,
    SimRoomClassifier,
    SimSufficiencyScorer,
    SimTargetVerifier,
)

ROOT = Path(__file__).resolve().parents[2]
OUT = ROOT / "docs" / "img" / "perception-sim"
log = logging.getLogger("perception_curves")
DRAWS = 400


def _scenes() -> ModuleType:
    path = ROOT / "tests" / "perception" / "test_sim_perception.py"
    spec = importlib.util.spec_from_file_location("sim_scenes", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules["sim_scenes"] = mod
    spec.loader.exec_module(mod)
    return mod


def detector_curves(sc: ModuleType, cfg: SimPerceptionConfig) -> dict[str, list[float]]:
    """Recall, wrong-label share and false-positive rate of the armchair vs distance."""
    hall = sc.World(sc.hall_house())
    det = SimDetector(cfg)
    dists = [1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0, 5.5, 6.0]
    recall, wrong, fp = [], [], []
    for d in dists:
        pose = Pose(x=10.0 - d, y=2.0, yaw=0.0)
        r = sc.report_rates(hall, pose, ["armchair", "sofa", "chair"], "arm", det)
        total = sum(r.values())
        wrong.append((total - r.get("armchair", 0.0)) / max(total, 1e-9))
        recall.append(sc.report_rates(hall, pose, ["armchair"], "arm", det).get("armchair", 0.0))
        fp.append(sc.report_rates(hall, pose, ["sofa"], "arm", det).get("sofa", 0.0))
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    xs = np.linspace(0.5, 7.0, 100)

    def px_frac(d: float) -> float:
        """Image fraction of an unoccluded 0.9 m armchair at distance ``d`` (HFOV 79°)."""
        return float((0.9 / (2 * math.tan(math.radians(39.5))) / d) ** 2 * 4 / 3)

    for v in (1.0, 0.6, 0.4, 0.25):
        ax[0].plot(xs, [det.recall(x, v, px_frac(x) * v) for x in xs], label=f"model, vis {v}")
    ax[0].plot(dists, recall, "ko", label="measured, armchair (vis ≈ 1)")
    ax[0].set(xlabel="distance (m)", ylabel="recall", title="Detector recall (realistic)")
    ax[0].legend(fontsize=8)
    ax[1].plot(dists, wrong, "o-", label="wrong label among reports (armchair|sofa|chair)")
    ax[1].plot(dists, fp, "s-", label="armchair reported for query 'sofa'")
    ax[1].set(xlabel="distance (m)", ylabel="rate", title="Confusion and false positives")
    ax[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(OUT / "detector.png", dpi=110)
    plt.close(fig)
    return {"dist": dists, "recall": recall, "wrong": wrong, "fp": fp}


def room_accuracy(sc: ModuleType, cfg: SimPerceptionConfig) -> dict[str, float]:
    """Room classification accuracy: corner view, random single view, 12-frame panorama."""
    rooms = sc.World(sc.rooms_house())
    rc = SimRoomClassifier(cfg)
    corners = [
        (0.7, 0.7, -3 * math.pi / 4),
        (4.3, 0.7, -math.pi / 4),
        (4.3, 4.3, math.pi / 4),
        (0.7, 4.3, 3 * math.pi / 4),
    ]
    ok = {"corner view": 0, "single view (centre)": 0, "panorama (12 views)": 0}
    n = 0
    for k, t in enumerate(sc.ROOM_TYPES):
        cx = 5.5 * k + 2.5
        for s in range(80):
            views = [
                rooms.observe(Pose(x=cx, y=2.5, yaw=j * math.pi / 6), seed=s, step=j)
                for j in range(12)
            ]
            ok["panorama (12 views)"] += rc.classify_room(views).best == t
            ok["single view (centre)"] += rc.classify_room([views[s % 12]]).best == t
            x, y, yaw = corners[s % 4]
            one = rooms.observe(Pose(x=5.5 * k + x, y=y, yaw=yaw), seed=s)
            ok["corner view"] += rc.classify_room([one]).best == t
            n += 1
    acc = {k: v / n for k, v in ok.items()}
    fig, ax = plt.subplots(figsize=(5.5, 3.5))
    ax.bar(list(acc), list(acc.values()), color=["#c44", "#ca4", "#4a4"])
    ax.axhline(1 / 14, color="k", ls=":", label="chance (14 types)")
    ax.set(ylabel="accuracy", ylim=(0, 1), title="Room classification (realistic)")
    ax.legend()
    fig.tight_layout()
    fig.savefig(OUT / "room.png", dpi=110)
    plt.close(fig)
    return acc


def verification(sc: ModuleType, cfg: SimPerceptionConfig) -> dict[int, float]:
    """Verification accuracy (armchair asked as armchair and as sofa) by sufficiency score."""
    hall = sc.World(sc.hall_house())
    scorer, ver = SimSufficiencyScorer(cfg), SimTargetVerifier(cfg)
    by: dict[int, list[bool]] = {}
    views = sc._candidate_views(hall)
    more = [(hall.observe(o.pose, seed=8, step=k), d) for k in range(3) for o, d in views]
    for o, d in views + more:
        s = scorer.score_view(o, d).score
        by.setdefault(s, []).append(ver.verify(o, d, "armchair").category_match)
        by[s].append(not ver.verify(o, d, "sofa").category_match)
    acc = {s: float(np.mean(v)) for s, v in sorted(by.items()) if len(v) >= 40}
    fig, ax = plt.subplots(1, 2, figsize=(10, 4))
    ax[0].plot(list(acc), list(acc.values()), "o-")
    ax[0].set(
        xlabel="sufficiency score s (noisy)",
        ylabel="verification accuracy",
        title="Verification vs sufficiency (realistic)",
        ylim=(0.4, 1.0),
    )
    # sufficiency (noise-free) on a ring of views around the armchair
    perfect = SimSufficiencyScorer(SimPerceptionConfig.profile("perfect"))
    dists = [1.2, 1.8, 2.5, 3.2, 4.0, 5.0]
    angles = [0.0, 0.4, 0.8, 1.2, 1.6, 2.0, 2.4, 2.8]
    grid = np.full((len(dists), len(angles)), np.nan)
    for i, dd in enumerate(dists):
        for j, a in enumerate(angles):
            x, y = 10.0 - dd * math.cos(a), 2.0 + dd * math.sin(a)
            if not (0.3 < x < 11.7 and 0.3 < y < 7.7):
                continue
            o = hall.observe(sc.facing(x, y, 10.0, 2.0))
            m = o.privileged.instance == hall.iid("arm")
            if m.sum() == 0:
                continue
            grid[i, j] = perfect.score_view(o, sc._mask_detection(o, hall.iid("arm"))).score
    im = ax[1].imshow(
        grid,
        origin="lower",
        aspect="auto",
        vmin=2,
        vmax=10,
        cmap="viridis",
        extent=(angles[0] - 0.2, angles[-1] + 0.2, 0, len(dists)),
    )
    ax[1].set_yticks(np.arange(len(dists)) + 0.5, [f"{d}" for d in dists])
    ax[1].set(
        xlabel="angle from the object's front (rad)",
        ylabel="distance (m)",
        title="Noise-free sufficiency score",
    )
    fig.colorbar(im, ax=ax[1])
    fig.tight_layout()
    fig.savefig(OUT / "verification.png", dpi=110)
    plt.close(fig)
    return acc


def main() -> None:
    """Measure and plot every curve of the realistic profile."""
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    OUT.mkdir(parents=True, exist_ok=True)
    sc = _scenes()
    cfg = SimPerceptionConfig.profile("realistic")
    det = detector_curves(sc, cfg)
    for d in (1.0, 2.0, 3.0, 4.0, 5.0):
        i = det["dist"].index(d)
        log.info(
            "detector recall at %.0f m: %.2f  (wrong label %.2f, FP as sofa %.2f)",
            d,
            det["recall"][i],
            det["wrong"][i],
            det["fp"][i],
        )
    for k, v in room_accuracy(sc, cfg).items():
        log.info("room accuracy, %s: %.2f", k, v)
    for s, v in verification(sc, cfg).items():
        log.info("verification accuracy at s = %d: %.2f", s, v)


if __name__ == "__main__":
    main()
