"""The SAP-Nav trees (DESIGN.md §2) and the paper's QSSR and AVV ablations.

::

    SAP-Nav[level] (Sequence, no memory: Perceive runs every tick)
    ├── Perceive                     maps, object candidates, doors, rooms, Φ, value map
    ├── InitialPanorama (once)       12 × 30°; its frames are the start room's snapshot v0
    └── Act (Selector, no memory: priorities re-evaluated every tick)
        ├── StepBudget               STOP when the budget is spent
        ├── RoomSnapshot             (room/region) a due S2 snapshot: rotate, capture, classify
        ├── GoToAccepted             an accepted target: approach its viewpoint, STOP
        ├── CheckCandidate (Sequence, memory: a reposition resumes where it was)
        │   ├── DetectCandidate      best non-blacklisted candidate of the goal category
        │   ├── SpatialQuery         (room/region) QSSR room type / region VQA → blacklist on fail
        │   ├── Sufficient? (Selector, memory)
        │   │   ├── SufficiencyCheck s ≥ τ
        │   │   └── RepositionRetry  go to v*, re-score; after 3, the best-s view
        │   ├── Verify               category (+ attributes) → accept, else blacklist
        │   └── GoToAccepted         first approach step in the tick of acceptance
        ├── GoToCandidateRoom        (room/region) go closer to a candidate of unknown room
        ├── Explore                  one step toward the best frontier
        └── GiveUp                   nothing left: STOP

Pre-emption: a higher branch of ``Act`` interrupts a lower one (py_trees invalidates it):
the step budget pre-empts everything; a due room snapshot pre-empts candidate checking and
exploration (entering a room mid-reposition takes its snapshot first; the reposition's
attempts are kept in the AVV service and resume); an accepted target pre-empts checking
new candidates. Thinking leaves never pre-empt: they finish within their tick.
"""

from __future__ import annotations

from collections.abc import Callable

import py_trees
from py_trees.behaviour import Behaviour

from ..avv.service import AVVVariant
from ..behaviours.act import GiveUp, StepBudget
from ..behaviours.avv_leaves import (
    AcceptCandidate,
    GoToAccepted,
    RepositionRetry,
    SufficiencyCheck,
    Verify,
)
from ..behaviours.candidate import DetectCandidate
from ..behaviours.explore import Explore
from ..behaviours.perceive import Perceive
from ..behaviours.qssr_leaves import GoToCandidateRoom, RoomSnapshot, SpatialQuery
from ..core.config import SapNavConfig
from ..core.types import Granularity
from ..qssr.service import QSSRVariant
from .builders import ServiceSpec, initial_panorama, register_tree

SPATIAL_LEVELS = (Granularity.ROOM, Granularity.REGION)


def _sufficient(avv: AVVVariant) -> Behaviour | None:
    if avv.se and avv.vs:
        return py_trees.composites.Selector(
            name="Sufficient?", memory=True, children=[SufficiencyCheck(), RepositionRetry()]
        )
    if avv.vs:
        return RepositionRetry()
    if avv.se:
        return SufficiencyCheck()
    return None


def build_sapnav_tree(
    granularity: Granularity,
    config: SapNavConfig,
    qssr: QSSRVariant | None,
    avv: AVVVariant,
    name: str = "SAP-Nav",
) -> Behaviour:
    """A SAP-Nav tree for ``granularity`` with the given QSSR and AVV variants."""
    spatial = qssr is not None and granularity in SPATIAL_LEVELS
    check: list[Behaviour] = [DetectCandidate(min_score=config.avv.min_candidate_score)]
    query = SpatialQuery() if spatial else None
    if query is not None:
        check.append(query)
    suff = _sufficient(avv)
    if suff is not None:
        check.append(suff)
    check.append(Verify() if avv.tv else AcceptCandidate())
    check.append(GoToAccepted(name="GoToAccepted (first step)"))
    act: list[Behaviour] = [StepBudget()]
    if spatial and qssr is not None and qssr.snapshots:
        act.append(RoomSnapshot())
    act += [
        GoToAccepted(),
        py_trees.composites.Sequence(name="CheckCandidate", memory=True, children=check),
    ]
    if query is not None:
        act.append(GoToCandidateRoom(query))
    act += [Explore(), GiveUp()]
    return py_trees.composites.Sequence(
        name=f"{name}[{granularity.value}]",
        memory=False,
        children=[
            Perceive(),
            initial_panorama(),
            py_trees.composites.Selector(name="Act", memory=False, children=act),
        ],
    )


def _services(qssr: QSSRVariant | None, avv: AVVVariant) -> Callable[[Granularity], ServiceSpec]:
    def spec(g: Granularity) -> ServiceSpec:
        return ServiceSpec(qssr=qssr if g in SPATIAL_LEVELS else None, avv=avv)

    return spec


FULL_QSSR = QSSRVariant(segmentation=True, snapshots=True, field=True)
FULL_AVV = AVVVariant(se=True, vs=True, tv=True)

VARIANTS: dict[str, tuple[QSSRVariant | None, AVVVariant, str]] = {
    "sapnav": (FULL_QSSR, FULL_AVV, "SAP-Nav: QSSR (S1+S2+S3) and AVV (SE+VS+TV)"),
    # QSSR ablations (the paper's Table 3; AVV complete)
    "sapnav-no-qssr": (None, FULL_AVV, "ablation: no QSSR (no spatial query)"),
    "sapnav-s3": (QSSRVariant(False, False, True), FULL_AVV, "ablation: QSSR S3 only"),
    "sapnav-s1s2": (QSSRVariant(True, True, False), FULL_AVV, "ablation: QSSR S1+S2"),
    # AVV ablations (the paper's Table 4; QSSR complete)
    "sapnav-no-avv": (FULL_QSSR, AVVVariant(False, False, False), "ablation: no AVV"),
    "sapnav-se-vs": (FULL_QSSR, AVVVariant(True, True, False), "ablation: AVV SE+VS"),
    "sapnav-tv": (FULL_QSSR, AVVVariant(False, False, True), "ablation: AVV TV only"),
    "sapnav-vs-tv": (FULL_QSSR, AVVVariant(False, True, True), "ablation: AVV VS+TV"),
}


def _register() -> None:
    for tree_name, (q, a, desc) in VARIANTS.items():

        def builder(
            g: Granularity,
            c: SapNavConfig,
            q: QSSRVariant | None = q,
            a: AVVVariant = a,
            n: str = tree_name,
        ) -> Behaviour:
            return build_sapnav_tree(g, c, q, a, name=n)

        register_tree(tree_name, builder, desc, services=_services(q, a))


_register()
