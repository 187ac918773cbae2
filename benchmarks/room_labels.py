"""How often the simulated room classifier answers each room's functional areas.

For every room of generated houses, the agent stands at the room's most open floor cell (the
free cell farthest from any obstacle) and takes two snapshots: a 5-frame fan (5 × 30°, the
size of a SAP-Nav first-entry snapshot) and a 12-frame panorama.  Each snapshot is classified
by ``SimRoomClassifier`` under a profile, and the answers are compared with the room's area
types from the house file:

* ``best ok``: the most confident answer is one of the room's area types;
* ``|answer| > 1``: share of answers with more than one type;
* ``all areas``: share of open-plan answers that name every area type of the room;
* ``false extra``: share of answers with a type the room does not have, besides the best.

Run: ``.venv/bin/python benchmarks/room_labels.py [--houses 20] [--profile realistic]``.
It measures evidence, not any tree: docs/perception-sim.md quotes its table.
"""

from __future__ import annotations

import argparse
import math
from dataclasses import dataclass

import numpy as np
from scipy import ndimage

from sapnav_bt.core.config import CameraConfig
from sapnav_bt.core.types import Episode, Goal, Granularity, HouseRef, Observation, Pose
from sapnav_bt.perception.sim import SimRoomClassifier
from sapnav_bt.perception.sim.config import SimPerceptionConfig
from sapnav_bt.sim.env import SimPrivileged
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.sim.raster import rasterize
from sapnav_bt.sim.render import Renderer


@dataclass
class Tally:
    """Counts for one (snapshot kind, room kind) cell of the table."""

    n: int = 0
    best_ok: int = 0
    multi: int = 0
    all_areas: int = 0
    false_extra: int = 0

    def row(self, name: str) -> str:
        """A markdown row of shares."""
        if self.n == 0:
            return f"| {name} | 0 | – | – | – | – |"
        f = [self.best_ok, self.multi, self.all_areas, self.false_extra]
        return f"| {name} | {self.n} | " + " | ".join(f"{v / self.n:.2f}" for v in f) + " |"


def _episode(seed: int) -> Episode:
    return Episode(
        episode_id=f"labels-{seed}",
        house=HouseRef(seed=seed),
        start=Pose(x=0.0, y=0.0),
        instruction="Find the sofa",
        granularity=Granularity.SCENE,
        goal=Goal(granularity=Granularity.SCENE, category="sofa"),
        target_ids=("x",),
        view_points=((0.0, 0.0),),
        geodesic_distance=1.0,
        seed=seed,
    )


def measure(houses: int, profile: str) -> dict[tuple[str, str], Tally]:
    """Classify a fan and a panorama in every room of ``houses`` generated houses."""
    cfg = SimPerceptionConfig.profile(profile)
    tallies: dict[tuple[str, str], Tally] = {}
    for seed in range(houses):
        house = generate_house(seed)
        raster = rasterize(house)
        renderer = Renderer(raster, CameraConfig(width=320, height=240))
        rc = SimRoomClassifier(cfg)
        ep = _episode(seed)
        free = raster.top <= 0.05
        clearance = ndimage.distance_transform_edt(free)
        for k, room in enumerate(house.rooms):
            mask = (raster.room_index == k) & free
            if not mask.any():
                continue
            r, c = np.unravel_index(int(np.argmax(np.where(mask, clearance, -1.0))), mask.shape)
            xs, ys = raster.spec.cell_to_world(int(r), int(c))
            x, y = float(xs), float(ys)
            types = {a.type for a in room.areas}
            kind = "open-plan" if len(types) > 1 else "single"

            pano = []
            for j in range(12):
                pose = Pose(x=x, y=y, yaw=j * math.pi / 6)
                out = renderer.render(pose)
                priv = SimPrivileged(house, raster, out.instance, pose, ep)
                pano.append(
                    Observation(rgb=out.rgb, depth=out.depth, pose=pose, step=j, privileged=priv)
                )
            fan = pano[:5]  # 5 × 30° from yaw 0
            for snap_name, frames in (("5-frame fan", fan), ("12-frame panorama", pano)):
                ans = rc.classify_room(frames)
                said = [t.room_type for t in ans.room_types]
                t = tallies.setdefault((snap_name, kind), Tally())
                t.n += 1
                t.best_ok += said[0] in types
                t.multi += len(said) > 1
                t.all_areas += kind == "open-plan" and types <= set(said)
                t.false_extra += any(s not in types for s in said[1:])
    return tallies


def main() -> None:
    """Print the table for one profile."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--houses", type=int, default=20)
    ap.add_argument("--profile", default="realistic")
    args = ap.parse_args()
    tallies = measure(args.houses, args.profile)
    print(f"profile {args.profile}, houses 0..{args.houses - 1}\n")
    print("| snapshot, room | n | best ok | \\|answer\\| > 1 | all areas | false extra |")
    print("|---|---:|---:|---:|---:|---:|")
    for (snap, kind), t in sorted(tallies.items()):
        print(t.row(f"{snap}, {kind}"))


if __name__ == "__main__":
    main()
