"""A Python builder API over the leaf registry, and SAP-Nav's reusable subtrees.

Helpers resolve node types by registered name, so a tree written with them uses exactly the
leaves a tree file would (including leaves from ``sapnav_bt.leaves`` entry points)::

    from sapnav_bt.trees.subtrees import decorator, leaf, selector, sequence

    root = sequence(
        "MyTree",
        leaf("Perceive"),
        decorator("OneShot", leaf("InitialPanorama", turns=12), policy="on_completion"),
        selector("Act", leaf("StepBudget"), leaf("Explore"), leaf("GiveUp")),
    )

The SAP-Nav parts: :func:`check_candidate` (the ``CheckCandidate`` sequence),
:func:`find_object` (the ``Act`` selector: CheckCandidate and acting) and
:func:`sapnav_tree` (the whole tree) build node for node what
:func:`sapnav_bt.trees.sapnav.build_sapnav_tree` builds.
"""

from __future__ import annotations

from typing import Any

import py_trees
from py_trees.behaviour import Behaviour

from ..avv.service import AVVVariant
from ..core.config import SapNavConfig
from ..core.errors import TreeError
from ..core.types import Granularity
from ..qssr.service import QSSRVariant
from .registry import DECORATORS, LEAVES, PARALLEL_POLICIES, REQUIRED

SPATIAL_LEVELS = (Granularity.ROOM, Granularity.REGION)


def leaf(type_name: str, name: str | None = None, **params: Any) -> Behaviour:
    """A registered leaf: ``leaf("DetectCandidate", min_score=0.3)``.

    Unknown types and parameters raise :class:`TreeError` listing the valid ones.
    """
    spec = LEAVES.get(type_name)
    unknown = sorted(set(params) - set(spec.params))
    if unknown:
        valid = ", ".join(spec.params) or "none"
        raise TreeError(f"{type_name}: unknown parameter(s) {', '.join(unknown)}; valid: {valid}")
    kwargs = dict(params)
    if name is not None:
        kwargs["name"] = name
    return spec.cls(**kwargs)


def sequence(name: str, *children: Behaviour, memory: bool = False) -> Behaviour:
    """A py_trees Sequence (``memory`` as in py_trees: resume at the running child)."""
    return py_trees.composites.Sequence(name=name, memory=memory, children=list(children))


def selector(name: str, *children: Behaviour, memory: bool = False) -> Behaviour:
    """A py_trees Selector (priority fallback)."""
    return py_trees.composites.Selector(name=name, memory=memory, children=list(children))


def parallel(
    name: str, *children: Behaviour, policy: str = "success_on_all", synchronise: bool = True
) -> Behaviour:
    """A py_trees Parallel with ``policy`` ``success_on_all`` or ``success_on_one``."""
    if policy not in PARALLEL_POLICIES:
        raise TreeError(
            f"unknown parallel policy {policy!r}; choose from {', '.join(PARALLEL_POLICIES)}"
        )
    pol = (
        py_trees.common.ParallelPolicy.SuccessOnAll(synchronise=synchronise)
        if policy == "success_on_all"
        else PARALLEL_POLICIES[policy]()
    )
    return py_trees.composites.Parallel(name=name, policy=pol, children=list(children))


def decorator(
    type_name: str, child: Behaviour, name: str | None = None, **params: Any
) -> Behaviour:
    """A py_trees decorator by name: ``decorator("Retry", child, num_failures=3)``.

    Enum-like parameters take the tree files' words (``policy="on_completion"``).
    """
    spec = DECORATORS.get(type_name)
    if spec is None:
        raise TreeError(f"unknown decorator {type_name!r}; choose from {', '.join(DECORATORS)}")
    unknown = sorted(set(params) - set(spec.params))
    if unknown:
        valid = ", ".join(spec.params) or "none"
        raise TreeError(f"{type_name}: unknown parameter(s) {', '.join(unknown)}; valid: {valid}")
    kwargs: dict[str, Any] = {}
    for pname, (_, default) in spec.params.items():
        if pname in params:
            kwargs[pname] = spec.convert(pname, params[pname])
        elif default is REQUIRED:
            raise TreeError(f"{type_name} needs parameter {pname!r}")
        else:
            kwargs[pname] = spec.convert(pname, default)
    return spec.cls(name=name or type_name, child=child, **kwargs)


# -- SAP-Nav subtrees ---------------------------------------------------------------------
def initial_panorama(turns: int = 12) -> Behaviour:
    """The start-of-episode panorama, once (OneShot on successful completion)."""
    return decorator(
        "OneShot",
        leaf("InitialPanorama", turns=turns),
        name="InitialPanorama (once)",
        policy="on_successful_completion",
    )


def sufficient(avv: AVVVariant) -> Behaviour | None:
    """The sufficiency branch for an AVV variant (``None`` without SE and VS)."""
    if avv.se and avv.vs:
        return selector(
            "Sufficient?", leaf("SufficiencyCheck"), leaf("RepositionRetry"), memory=True
        )
    if avv.vs:
        return leaf("RepositionRetry")
    if avv.se:
        return leaf("SufficiencyCheck")
    return None


def _spatial(granularity: Granularity, qssr: QSSRVariant | None) -> bool:
    return qssr is not None and Granularity(granularity) in SPATIAL_LEVELS


def check_candidate(
    granularity: Granularity | str,
    config: SapNavConfig,
    qssr: QSSRVariant | None,
    avv: AVVVariant,
    query: Behaviour | None = None,
) -> Behaviour:
    """``CheckCandidate`` (Sequence with memory): detect → spatial query → sufficient? →
    verify (or accept) → first approach step. ``query`` is the SpatialQuery to use (made
    here at room/region when not given)."""
    g = Granularity(granularity)
    children = [leaf("DetectCandidate", min_score=config.avv.min_candidate_score)]
    if _spatial(g, qssr):
        children.append(query if query is not None else leaf("SpatialQuery"))
    suff = sufficient(avv)
    if suff is not None:
        children.append(suff)
    children.append(leaf("Verify") if avv.tv else leaf("AcceptCandidate"))
    children.append(leaf("GoToAccepted", name="GoToAccepted (first step)"))
    return sequence("CheckCandidate", *children, memory=True)


def find_object(
    granularity: Granularity | str,
    config: SapNavConfig,
    qssr: QSSRVariant | None = None,
    avv: AVVVariant | None = None,
) -> Behaviour:
    """The ``Act`` selector: step budget, room snapshot, accepted target, CheckCandidate,
    candidate's room, exploration, give up — the CheckCandidate-and-act part of SAP-Nav."""
    g = Granularity(granularity)
    avv = avv if avv is not None else AVVVariant()
    spatial = _spatial(g, qssr)
    query = leaf("SpatialQuery") if spatial else None
    act = [leaf("StepBudget")]
    if spatial and qssr is not None and qssr.snapshots:
        act.append(leaf("RoomSnapshot"))
    act += [leaf("GoToAccepted"), check_candidate(g, config, qssr, avv, query=query)]
    if query is not None:
        act.append(leaf("GoToCandidateRoom", query=query))
    act += [leaf("Explore"), leaf("GiveUp")]
    return selector("Act", *act)


def sapnav_tree(
    granularity: Granularity | str,
    config: SapNavConfig | None = None,
    qssr: QSSRVariant | None = None,
    avv: AVVVariant | None = None,
    name: str = "SAP-Nav",
) -> Behaviour:
    """A whole SAP-Nav tree: ``Perceive → InitialPanorama (once) → Act``."""
    g = Granularity(granularity)
    cfg = config or SapNavConfig()
    return sequence(
        f"{name}[{g.value}]",
        leaf("Perceive"),
        initial_panorama(),
        find_object(g, cfg, qssr, avv),
    )
