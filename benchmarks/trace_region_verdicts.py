"""Trace every region-VQA "no" on a true target: what the room's snapshot frames showed.

Usage: ``python benchmarks/trace_region_verdicts.py EPISODE_ID... [--episodes FILE]
[--tree sapnav] [--config cam.yaml]``. Runs each episode of an episode file (default: the
``dev`` suite's cached episodes in ``results/dev/episodes.jsonl``) and, for every spatial
verdict that rejects at the region stage, prints one JSON line: the candidate, the verdict's
confidence and ``V_k``'s coverage, how many snapshot frames showed an object matching the
region description and how well (the simulated matcher's evidence ``e`` and pixels), the
matching objects' true rooms, the true room the snapshot was taken in, and the targets.

Evaluation-side diagnosis: it reads the simulator's ground truth (never the agent).
"""

from __future__ import annotations

import argparse
import json
from typing import Any

import numpy as np

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.perception.sim.config import falloff, rise
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.qssr import service as qs
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import load_episodes
from sapnav_bt.trees.agent import NavAgent


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("ids", nargs="*", help="episode ids (default: every region episode)")
    p.add_argument("--episodes", default="results/dev/episodes.jsonl")
    p.add_argument("--tree", default="sapnav")
    p.add_argument("--config", default=None, help="SapNavConfig YAML (dev uses 320x240)")
    args = p.parse_args()
    cfg = (
        SapNavConfig.from_yaml(args.config)
        if args.config
        else SapNavConfig.from_dict({"camera": {"width": 320, "height": 240}})
    )
    eps = {e.episode_id: e for e in load_episodes(args.episodes)}
    ids = args.ids or [i for i, e in eps.items() if e.granularity.value == "region"]
    for eid in ids:
        print(json.dumps(trace_episode(eps[eid], cfg, args.tree)), flush=True)


def trace_episode(ep: Any, cfg: SapNavConfig, tree: str) -> dict[str, Any]:
    """Run one episode; every region "no" it meets, with what its frames showed."""
    env = SimEnv(cfg)
    suite = make_sim_suite("realistic")
    agent = NavAgent(tree, suite, env.intrinsics, cfg)
    matcher: Any = suite.region_matcher
    rows: list[dict[str, Any]] = []
    original = qs.QSSR.check

    def check(self: Any, goal: Any, cid: int, r: Any, c: Any, perception: Any) -> Any:
        v = original(self, goal, cid, r, c, perception)
        if v.stage != "region" or v.ok is not False:
            return v
        views = self.memory.views_of(v.room_id)
        want = ep.info["region_has"]
        best, frames, px = 0.0, 0, 0
        params = matcher.config.region_matcher
        for f in views:
            ev = matcher.cache.get(f)
            w = ev.world
            for i in range(ev.iids.size):
                o = w.objects.get(int(ev.iids[i]))
                if o is None or getattr(o, "category", None) != want["category"]:
                    continue
                if any(o.attributes.get(k) != val for k, val in want["attributes"].items()):
                    continue
                e = falloff(float(ev.distance[i]), params.dist_mid, params.dist_scale) * rise(
                    float(ev.visible_fraction[i]), params.vis_mid, params.vis_scale
                )
                best, frames, px = max(best, e), frames + 1, max(px, int(ev.pixels[i]))
        house = env.house
        snap_room = house.room_at(views[0].pose.x, views[0].pose.y) if views else None
        rows.append(
            {
                "candidate": cid,
                "no_confidence": round(v.confidence, 2),
                "suspended": v.suspended,
                "coverage": round(self.view_coverage(v.room_id), 2),
                "frames": len(views),
                "frames_with_object": frames,
                "object_e": round(best, 2),
                "object_px": px,
                "snapshot_true_room": snap_room.id if snap_room else None,
                "region_room": ep.info.get("region_room_id"),
                "targets": [(o.id, o.room) for o in house.objects if o.id in set(ep.target_ids)],
                "snapshot_poses": [
                    (round(f.pose.x, 1), round(f.pose.y, 1), round(np.degrees(f.pose.yaw)))
                    for f in views[:1]
                ],
            }
        )
        return v

    qs.QSSR.check = check  # type: ignore[method-assign]
    try:
        res = run_episode(env, agent, ep)
    finally:
        qs.QSSR.check = original  # type: ignore[method-assign]
    return {"episode": ep.episode_id, "cause": res.failure_cause, "verdicts": rows}


if __name__ == "__main__":
    main()
