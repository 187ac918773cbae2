"""Plug a new leaf into SAP-Nav without copying its tree: refuse candidates in a bathroom.

Run ``python examples/custom_tree.py [--steps 80]``; ``yaml_tree/avoid_room.yaml`` is its twin.
"""

import argparse

import sapnav_bt as sn


@sn.register_leaf
@sn.uses("world", "qssr", reads=("candidate",), writes=("candidate", "events"))
class AvoidRoomType(sn.Leaf):
    """FAILURE (candidate blacklisted) when QSSR places the candidate in ``room``."""

    def __init__(self, room: str = "bathroom", name: str | None = None) -> None:
        super().__init__(name)
        self.room = room

    def update(self) -> sn.Status:
        cid = self.bb.get("candidate")
        cand = self.world.objects.get(cid) if cid is not None else None
        if cand and self.room in self.qssr.room_type_of(cand.rows, cand.cols).candidates:
            self.world.blacklist(cid, f"in a {self.room}")
            self.bb.set("candidate", None)
        return sn.Status.SUCCESS if self.bb.get("candidate") is not None else sn.Status.FAILURE


if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=80)
    args = ap.parse_args()
    cfg = sn.SapNavConfig.from_dict({"camera": {"width": 160, "height": 120}})
    house, level = sn.generate_house(7), [sn.Granularity.ROOM]
    (ep,) = sn.generate_episodes(house, 1, seed=7, config=cfg, levels=level)
    env, slots = sn.SimEnv(cfg), {"candidate_checks": lambda: AvoidRoomType("bathroom")}
    with sn.NavAgent("sapnav", sn.make_sim_suite("perfect"), env.intrinsics, cfg, slots=slots) as a:
        r = sn.run_episode(env, a, ep.model_copy(update={"max_steps": args.steps}))
        print(a.unicode_tree())
    print(f"tree sapnav + AvoidRoomType: {ep.instruction!r}: success {r.success}, {r.steps} steps")
