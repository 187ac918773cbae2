"""Named, seeded, versioned synthetic benchmark suites for ``sapnav bench``.

A :class:`Suite` fixes everything that decides its episodes: the generator seeds of its houses,
how many episodes per granularity each house gets, the episode sampler's seed, the step budget
and the camera size.  Bump ``version`` whenever any of them (or the generator) changes, so
cached episode files and result folders of the old version are not mistaken for the new one.

``suite_episodes(suite, cache_dir)`` generates the episodes once and caches them to
``<cache_dir>/episodes.jsonl`` (with ``<cache_dir>/suite.json`` naming the suite and version);
reruns read the cache instead of regenerating. Generated episodes are also kept in a per-user
cache (:func:`user_cache_root`: ``$SAPNAV_CACHE_DIR``, else ``$XDG_CACHE_HOME/sapnav``, else
``~/.cache/sapnav``; ``SAPNAV_CACHE_DIR=none`` turns it off), keyed by the suite definition,
the config sections generation reads (agent, sim, camera) and a fingerprint of the code that
makes episodes (the simulator, the core types and vocabulary, the parser that reads every
instruction back): a second bench into a new folder, or ``sapnav run --suite dev
--episode-id …``, reads them instead of regenerating (dev takes minutes), and any change to
that code makes a new key, so a stale cache can never be read.

Version 2 (2026-12-20, issue 14): the dense generated world (``sim.furnishing: dense``, 227
categories), goals through the category hierarchy and relations, view points from the camera's
ray-cast visible surface. Version 1's episodes come back with ``sim.furnishing: classic`` and
the code of commit ``bcb1921``.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from collections.abc import Sequence
from functools import cache
from pathlib import Path

from pydantic import BaseModel, ConfigDict, Field

from ..core.config import SapNavConfig
from ..core.errors import SapNavError
from ..core.types import Episode, Granularity, HouseRef
from ..sim.episodes import generate_episodes, load_episodes, save_episodes

log = logging.getLogger(__name__)

EPISODES_FILE = "episodes.jsonl"
SUITE_FILE = "suite.json"


class CameraSize(BaseModel):
    """The camera resolution a suite renders at (the field of view stays the config's)."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    width: int = Field(gt=0, le=8192)
    height: int = Field(gt=0, le=8192)


class Suite(BaseModel):
    """A named, versioned, fully seeded set of synthetic episodes."""

    model_config = ConfigDict(frozen=True, extra="forbid")

    name: str = Field(min_length=1)
    version: int = Field(1, ge=1)
    house_seeds: tuple[int, ...] = Field(min_length=1)
    per_level: int = Field(gt=0)
    episode_seed: int = 0
    max_steps: int = Field(500, gt=0)
    camera: CameraSize = CameraSize(width=640, height=480)
    description: str = ""

    @property
    def nominal_episodes(self) -> int:
        """Houses × levels × per-level (a house that cannot fill a level yields fewer)."""
        return len(self.house_seeds) * len(Granularity) * self.per_level

    def config(self, base: SapNavConfig | None = None) -> SapNavConfig:
        """``base`` (default config when ``None``) with this suite's camera size and budget."""
        cfg = base or SapNavConfig()
        camera = cfg.camera.model_copy(
            update={"width": self.camera.width, "height": self.camera.height}
        )
        agent = cfg.agent.model_copy(update={"max_steps": self.max_steps})
        return cfg.model_copy(update={"camera": camera, "agent": agent})

    def house_episode_seed(self, house_seed: int) -> int:
        """The episode sampler's seed for one house (distinct per house, fixed per suite)."""
        return (self.episode_seed * 1_000_003 + house_seed) % (2**31 - 1)


SUITES: dict[str, Suite] = {
    s.name: s
    for s in (
        Suite(
            name="smoke",
            version=2,
            house_seeds=(0, 1),
            per_level=1,
            episode_seed=0,
            max_steps=150,
            camera=CameraSize(width=160, height=120),
            description="CI smoke test: 2 houses x 1 episode per level = 8 episodes, 150 steps, "
            "160x120 camera; checks the pipeline, not the method",
        ),
        Suite(
            name="dev",
            version=2,
            house_seeds=tuple(range(100, 125)),
            per_level=2,
            episode_seed=1,
            max_steps=500,
            camera=CameraSize(width=320, height=240),
            description="development: 25 houses x 2 episodes per level (about 200), the four "
            "levels balanced, the full 500-step budget, 320x240 camera",
        ),
        Suite(
            name="full",
            version=2,
            house_seeds=tuple(range(1000, 1130)),
            per_level=2,
            episode_seed=2,
            max_steps=500,
            camera=CameraSize(width=320, height=240),
            description="full: 130 houses x 2 episodes per level (about 1040), 500 steps, "
            "320x240 camera",
        ),
    )
}


def suite_names() -> list[str]:
    """The names of the built-in suites."""
    return sorted(SUITES)


def get_suite(name: str) -> Suite:
    """The built-in suite called ``name``; unknown names raise ``SapNavError`` listing them."""
    try:
        return SUITES[name]
    except KeyError:
        raise SapNavError(
            f"unknown suite {name!r}; choose from {', '.join(suite_names())}"
        ) from None


def generate_suite_episodes(suite: Suite, base: SapNavConfig | None = None) -> list[Episode]:
    """Generate ``suite``'s episodes (deterministic: same suite, same episodes, same order)."""
    from ..perception.parser import RuleBasedParser
    from ..sim.generator import GeneratorConfig, generate_house

    cfg = suite.config(base)
    gen_cfg = GeneratorConfig(furnishing=cfg.sim.furnishing)
    parse = RuleBasedParser().parse  # every instruction is read back before it is kept
    episodes: list[Episode] = []
    for seed in suite.house_seeds:
        house = generate_house(seed, gen_cfg)
        made = generate_episodes(
            house,
            suite.per_level,
            seed=suite.house_episode_seed(seed),
            house_ref=HouseRef(seed=seed, furnishing=cfg.sim.furnishing),
            config=cfg,
            parser=parse,
        )
        if len(made) < suite.per_level * len(Granularity):
            log.warning(
                "suite %s: house %d yields %d of %d episodes",
                suite.name,
                seed,
                len(made),
                suite.per_level * len(Granularity),
            )
        episodes.extend(made)
    return episodes


CACHE_ENV = "SAPNAV_CACHE_DIR"

#: The code whose change can change a suite's episodes (paths under the package).
_GENERATION_CODE = (
    "sim",
    "core",
    "perception/parser.py",
    "perception/lexicon.py",
    "eval/suites.py",
)


def user_cache_root() -> Path | None:
    """The per-user cache folder: ``$SAPNAV_CACHE_DIR`` (``none``, ``off`` or empty: no
    cache), else ``$XDG_CACHE_HOME/sapnav``, else ``~/.cache/sapnav``."""
    value = os.environ.get(CACHE_ENV)
    if value is not None:
        if value.strip().lower() in ("", "none", "off"):
            return None
        return Path(value).expanduser()
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "sapnav"


@cache
def generation_fingerprint() -> str:
    """SHA-256 (16 hex digits) over the source and data files that make episodes."""
    pkg = Path(__file__).resolve().parents[1]
    digest = hashlib.sha256()
    for rel in _GENERATION_CODE:
        root = pkg / rel
        files = sorted(root.rglob("*")) if root.is_dir() else [root]
        for f in files:
            if f.is_file() and f.suffix in (".py", ".yaml", ".yml", ".json"):
                digest.update(str(f.relative_to(pkg)).encode())
                digest.update(f.read_bytes())
    return digest.hexdigest()[:16]


def suite_cache_key(suite: Suite, base: SapNavConfig | None = None) -> str:
    """What decides a suite's episodes, hashed: the suite, the config sections generation
    reads (agent, sim, camera, after the suite's own camera and budget) and the code."""
    cfg = suite.config(base)
    blob = {
        "suite": suite.model_dump(mode="json"),
        "agent": cfg.agent.model_dump(mode="json"),
        "sim": cfg.sim.model_dump(mode="json"),
        "camera": cfg.camera.model_dump(mode="json"),
        "code": generation_fingerprint(),
    }
    return hashlib.sha256(json.dumps(blob, sort_keys=True).encode()).hexdigest()[:16]


def _read_cached(folder: Path, want: dict[str, object], suite: Suite) -> list[Episode] | None:
    """The episodes cached in ``folder`` when its ``suite.json`` is ``want``, else ``None``."""
    ep_path, meta_path = folder / EPISODES_FILE, folder / SUITE_FILE
    if not (ep_path.is_file() and meta_path.is_file()):
        return None
    try:
        have = json.loads(meta_path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError):
        have = None
    if have != want:
        log.warning("suite %s: %s is for another suite definition; not used", suite.name, ep_path)
        return None
    log.info("suite %s: reading cached episodes from %s", suite.name, ep_path)
    return load_episodes(ep_path)


def _write_cache(folder: Path, want: dict[str, object], episodes: list[Episode]) -> None:
    folder.mkdir(parents=True, exist_ok=True)
    save_episodes(episodes, folder / EPISODES_FILE)
    (folder / SUITE_FILE).write_text(json.dumps(want, indent=1) + "\n", encoding="utf-8")


def suite_episodes(
    suite: Suite, cache_dir: str | Path | None = None, base: SapNavConfig | None = None
) -> list[Episode]:
    """The suite's episodes: from ``<cache_dir>``, else the per-user cache, else generated.

    ``<cache_dir>/episodes.jsonl`` is used only when ``<cache_dir>/suite.json`` names the same
    suite definition (name, version and every field). The per-user cache
    (:func:`user_cache_root`) is used only under the same :func:`suite_cache_key`. Generated
    episodes are written to both (to ``cache_dir`` only when given); a per-user cache that
    cannot be written is reported and skipped.
    """
    want = suite.model_dump(mode="json")
    folder = Path(cache_dir) if cache_dir is not None else None
    if folder is not None:
        found = _read_cached(folder, want, suite)
        if found is not None:
            return found
    root = user_cache_root()
    key = suite_cache_key(suite, base)
    user = root / "suites" / f"{suite.name}-v{suite.version}-{key}" if root else None
    episodes = _read_cached(user, {**want, "key": key}, suite) if user is not None else None
    if episodes is None:
        episodes = generate_suite_episodes(suite, base)
        if user is not None:
            try:
                _write_cache(user, {**want, "key": key}, episodes)
                log.info("suite %s: cached %d episodes in %s", suite.name, len(episodes), user)
            except OSError as exc:
                log.warning("suite %s: the cache %s cannot be written (%s)", suite.name, user, exc)
    if folder is not None:
        _write_cache(folder, want, episodes)
        log.info("suite %s: cached %d episodes to %s", suite.name, len(episodes), folder)
    return episodes


def episodes_from_file(path: str | Path) -> list[Episode]:
    """A user episode file (``.json`` / ``.jsonl``, as ``sapnav episodes gen`` writes)."""
    return load_episodes(path)


def level_counts(episodes: Sequence[Episode]) -> dict[str, int]:
    """How many episodes each granularity has, in the levels' order."""
    counts = {g.value: 0 for g in Granularity}
    for e in episodes:
        counts[e.granularity.value] += 1
    return counts
