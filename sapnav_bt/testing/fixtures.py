"""pytest fixtures for testing sapnav-bt behaviours and trees (see :mod:`.plugin`).

* ``sapnav_namespace`` — a fresh blackboard namespace, cleared after the test;
* ``leaf_harness`` — a factory ``leaf_harness(behaviour, **keys) -> LeafHarness``; every
  harness it made is closed after the test;
* ``small_config`` — a :class:`SapNavConfig` with a 160×120 camera (fast simulator runs);
* ``sim_episode`` — a factory ``sim_episode(house_seed=0, level="scene", max_steps=None,
  seed=None) -> Episode`` drawing a generated episode of the embedded simulator.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from functools import cache
from typing import Any

import pytest
from py_trees.behaviour import Behaviour

from ..blackboard import clear_namespace, new_namespace
from ..core.config import SapNavConfig
from ..core.errors import SapNavError
from ..core.types import Episode, Granularity
from .harness import LeafHarness

SMALL_CAMERA = {"camera": {"width": 160, "height": 120}}

LeafHarnessFactory = Callable[..., LeafHarness]
SimEpisodeFactory = Callable[..., Episode]


@pytest.fixture
def sapnav_namespace() -> Iterator[str]:
    """A fresh blackboard namespace (``/test_N``), cleared after the test."""
    ns = new_namespace("test")
    try:
        yield ns
    finally:
        clear_namespace(ns)


@pytest.fixture
def leaf_harness() -> Iterator[LeafHarnessFactory]:
    """``leaf_harness(behaviour, **keys)``: a :class:`LeafHarness`, closed after the test."""
    made: list[LeafHarness] = []

    def make(behaviour: Behaviour, **keys: Any) -> LeafHarness:
        h = LeafHarness(behaviour, **keys)
        made.append(h)
        return h

    try:
        yield make
    finally:
        for h in made:
            h.close()


@pytest.fixture
def small_config() -> SapNavConfig:
    """A configuration with a 160×120 camera (renders and perception stay fast)."""
    return SapNavConfig.from_dict(SMALL_CAMERA)


@cache
def _house(seed: int) -> Any:
    from ..sim.generator import generate_house  # type: ignore[import-not-found,unused-ignore]

    return generate_house(seed)


@pytest.fixture
def sim_episode(small_config: SapNavConfig) -> SimEpisodeFactory:
    """``sim_episode(house_seed=0, level="scene", max_steps=None, seed=None) -> Episode``.

    A generated episode of house ``house_seed`` at granularity ``level`` (``seed`` drives
    the episode sampler, by default the house seed); ``max_steps`` caps it (tests: keep it
    low). Raises ``SapNavError`` when the house has no episode at that level.
    """
    from ..sim.episodes import generate_episodes

    def make(
        house_seed: int = 0,
        level: Granularity | str = Granularity.SCENE,
        max_steps: int | None = None,
        seed: int | None = None,
    ) -> Episode:
        g = Granularity(level)
        eps = generate_episodes(
            _house(house_seed),
            1,
            seed=house_seed if seed is None else seed,
            config=small_config,
            levels=(g,),
        )
        if not eps:
            raise SapNavError(f"house {house_seed} has no {g.value}-level episode")
        ep = eps[0]
        return ep.model_copy(update={"max_steps": max_steps}) if max_steps else ep

    return make
