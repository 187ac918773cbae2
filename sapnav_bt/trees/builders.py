"""Tree builders: every shipped tree, by name, for a granularity.

``build_tree(name, granularity, config)`` returns the root of a fresh py_trees tree. Trees
are assembled from the same leaves; baselines and ablations are other trees, not flags inside
leaves. New trees register with :func:`register_tree`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import py_trees
from py_trees.behaviour import Behaviour
from py_trees.common import OneShotPolicy

from ..avv.service import AVVVariant
from ..behaviours.act import Approach, GiveUp, StepBudget
from ..behaviours.candidate import DetectCandidate
from ..behaviours.explore import Explore, InitialPanorama
from ..behaviours.perceive import Perceive
from ..core.config import SapNavConfig
from ..core.errors import TreeError
from ..core.types import Granularity
from ..qssr.service import QSSRVariant

TreeBuilder = Callable[[Granularity, SapNavConfig], Behaviour]


@dataclass(frozen=True)
class ServiceSpec:
    """Which per-episode services a tree needs besides the maps and perception."""

    qssr: QSSRVariant | None = None
    avv: AVVVariant | None = None


def _no_services(_: Granularity) -> ServiceSpec:
    return ServiceSpec()


_TREES: dict[str, tuple[TreeBuilder, str, Callable[[Granularity], ServiceSpec]]] = {}


def register_tree(
    name: str,
    builder: TreeBuilder,
    description: str = "",
    services: Callable[[Granularity], ServiceSpec] | None = None,
) -> None:
    """Make a tree buildable by name (user packages add their own).

    ``services(granularity)`` says which services (QSSR, AVV variants) the agent must put on
    the blackboard for it; by default none.
    """
    _TREES[name] = (builder, description, services or _no_services)


def tree_services(name: str, granularity: Granularity | str) -> ServiceSpec:
    """The services tree ``name`` needs at ``granularity``."""
    if name not in _TREES:
        raise TreeError(f"unknown tree {name!r}; choose from {', '.join(tree_names())}")
    return _TREES[name][2](Granularity(granularity))


def tree_names() -> list[str]:
    """Names of every registered tree."""
    return sorted(_TREES)


def tree_description(name: str) -> str:
    """One line about a tree."""
    return _TREES[name][1]


def build_tree(
    name: str, granularity: Granularity | str, config: SapNavConfig | None = None
) -> Behaviour:
    """A fresh tree ``name`` for ``granularity``."""
    if name not in _TREES:
        raise TreeError(f"unknown tree {name!r}; choose from {', '.join(tree_names())}")
    g = Granularity(granularity)
    return _TREES[name][0](g, config or SapNavConfig())


def initial_panorama(turns: int = 12) -> Behaviour:
    """The start-of-episode panorama, run once (OneShot on success)."""
    return py_trees.decorators.OneShot(
        name="InitialPanorama (once)",
        child=InitialPanorama(turns=turns),
        policy=OneShotPolicy.ON_SUCCESSFUL_COMPLETION,
    )


def build_vlfm(granularity: Granularity, config: SapNavConfig) -> Behaviour:
    """The VLFM-style passive baseline.

    Detect → approach the first confident detection of the goal category; the granularity's
    goal text only shapes the value map's prompt. Room, region and attribute constraints are
    ignored — that is the point of the baseline.

    ::

        VLFM (Sequence, no memory)
        ├── Perceive
        ├── InitialPanorama (once)
        └── Act (Selector, no memory)
            ├── StepBudget
            ├── GoToCandidate (Sequence, no memory): DetectCandidate → Approach
            ├── Explore
            └── GiveUp
    """
    act = py_trees.composites.Selector(
        name="Act",
        memory=False,
        children=[
            StepBudget(),
            py_trees.composites.Sequence(
                name="GoToCandidate",
                memory=False,
                children=[DetectCandidate(min_score=0.0), Approach(key="candidate")],
            ),
            Explore(),
            GiveUp(),
        ],
    )
    return py_trees.composites.Sequence(
        name=f"VLFM[{granularity.value}]",
        memory=False,
        children=[Perceive(), initial_panorama(), act],
    )


register_tree("vlfm", build_vlfm, "VLFM-style passive baseline: detect, approach, stop")
