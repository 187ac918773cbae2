"""sapnav-bt: hierarchical open-vocabulary object navigation as explicit behaviour trees.

The package implements SAP-Nav (frontier exploration with a vision-language value map, a
Queryable Spatial-Semantic Representation and Active Viewpoint Verification) with a py_trees
navigation loop, and ships an embedded simulator so the whole method runs without Habitat.

What a user needs is importable from here (loaded on first use, so ``import sapnav_bt``
stays light)::

    from sapnav_bt import Leaf, NavAgent, SimEnv, Status, register_leaf, run_episode, uses

* writing leaves: :class:`Leaf` (the base class), :class:`LeafDecorator`, :func:`uses`
  (declare ports and keys), :func:`register_leaf`, :class:`KeySpec`, :data:`Status`;
* trees: :func:`build_tree` (with ``slots=``), :func:`load_tree_file`,
  :func:`register_tree_file`, :func:`register_tree`, :class:`TreeRegistry` / :data:`TREES`,
  :func:`validate_tree`;
* running: :class:`NavAgent`, :func:`run_episode`, :class:`SimEnv`,
  :func:`make_sim_suite`, :func:`generate_house`, :func:`generate_episodes`,
  :class:`SapNavConfig`;
* types: :class:`Action`, :class:`Goal`, :class:`Granularity`, :class:`Episode`,
  :class:`Observation`.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

from ._version import __version__

_EXPORTS: dict[str, str] = {
    "Leaf": "sapnav_bt.behaviours.base:SapNavBehaviour",
    "LeafDecorator": "sapnav_bt.behaviours.base:SapNavDecorator",
    "uses": "sapnav_bt.behaviours.base:uses",
    "register_leaf": "sapnav_bt.trees.registry:register_leaf",
    "KeySpec": "sapnav_bt.blackboard.schema:KeySpec",
    "Status": "py_trees.common:Status",
    "build_tree": "sapnav_bt.trees.builders:build_tree",
    "register_tree": "sapnav_bt.trees.builders:register_tree",
    "TreeRegistry": "sapnav_bt.trees.builders:TreeRegistry",
    "TREES": "sapnav_bt.trees.builders:TREES",
    "load_tree_file": "sapnav_bt.trees.files:load_tree_file",
    "register_tree_file": "sapnav_bt.trees.files:register_tree_file",
    "validate_tree": "sapnav_bt.trees.validate:validate_tree",
    "NavAgent": "sapnav_bt.trees.agent:NavAgent",
    "run_episode": "sapnav_bt.eval.runner:run_episode",
    "SimEnv": "sapnav_bt.sim.env:SimEnv",
    "make_sim_suite": "sapnav_bt.perception.sim.factory:make_sim_suite",
    "generate_house": "sapnav_bt.sim.generator:generate_house",
    "generate_episodes": "sapnav_bt.sim.episodes:generate_episodes",
    "SapNavConfig": "sapnav_bt.core.config:SapNavConfig",
    "Action": "sapnav_bt.core.types:Action",
    "Goal": "sapnav_bt.core.types:Goal",
    "Granularity": "sapnav_bt.core.types:Granularity",
    "Episode": "sapnav_bt.core.types:Episode",
    "Observation": "sapnav_bt.core.types:Observation",
}

__all__ = [
    "TREES",
    "Action",
    "Episode",
    "Goal",
    "Granularity",
    "KeySpec",
    "Leaf",
    "LeafDecorator",
    "NavAgent",
    "Observation",
    "SapNavConfig",
    "SimEnv",
    "Status",
    "TreeRegistry",
    "__version__",
    "build_tree",
    "generate_episodes",
    "generate_house",
    "load_tree_file",
    "make_sim_suite",
    "register_leaf",
    "register_tree",
    "register_tree_file",
    "run_episode",
    "uses",
    "validate_tree",
]


def __getattr__(name: str) -> Any:
    target = _EXPORTS.get(name)
    if target is None:
        raise AttributeError(f"module 'sapnav_bt' has no attribute {name!r}")
    module, attr = target.split(":")
    value = getattr(importlib.import_module(module), attr)
    if module.startswith("sapnav_bt.trees"):
        importlib.import_module("sapnav_bt.trees")  # registers the shipped trees
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)


if TYPE_CHECKING:  # what mypy and editors see
    from py_trees.common import Status as Status

    from .behaviours.base import SapNavBehaviour as Leaf
    from .behaviours.base import SapNavDecorator as LeafDecorator
    from .behaviours.base import uses as uses
    from .blackboard.schema import KeySpec as KeySpec
    from .core.config import SapNavConfig as SapNavConfig
    from .core.types import Action as Action
    from .core.types import Episode as Episode
    from .core.types import Goal as Goal
    from .core.types import Granularity as Granularity
    from .core.types import Observation as Observation
    from .eval.runner import run_episode as run_episode
    from .perception.sim.factory import make_sim_suite as make_sim_suite
    from .sim.env import SimEnv as SimEnv
    from .sim.episodes import generate_episodes as generate_episodes
    from .sim.generator import generate_house as generate_house
    from .trees.agent import NavAgent as NavAgent
    from .trees.builders import TREES as TREES
    from .trees.builders import TreeRegistry as TreeRegistry
    from .trees.builders import build_tree as build_tree
    from .trees.builders import register_tree as register_tree
    from .trees.files import load_tree_file as load_tree_file
    from .trees.files import register_tree_file as register_tree_file
    from .trees.registry import register_leaf as register_leaf
    from .trees.validate import validate_tree as validate_tree
