"""The per-user suite cache: a new bench folder reads generated episodes instead of
regenerating them, under a key that changes with the suite, the config and the code."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Episode
from sapnav_bt.eval import suites as su

SMOKE = su.get_suite("smoke")
# one house, one episode per level: generation takes seconds, not the smoke suite's minute
TINY = SMOKE.model_copy(
    update={"name": "tiny", "house_seeds": SMOKE.house_seeds[:1], "per_level": 1}
)


@pytest.fixture
def cache(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    root = tmp_path / "user-cache"
    monkeypatch.setenv(su.CACHE_ENV, str(root))
    return root


@pytest.fixture(scope="module")
def tiny_episodes() -> list[Episode]:
    """TINY's episodes, generated once for the module (about 10 s)."""
    return su.generate_suite_episodes(TINY)


@pytest.fixture
def generations(monkeypatch: pytest.MonkeyPatch, tiny_episodes: list[Episode]) -> list[str]:
    """Count generations; each one answers TINY's episodes at once (the content is not what
    these tests are about, where it came from is)."""
    calls: list[str] = []

    def counted(suite: su.Suite, base: SapNavConfig | None = None) -> list[Episode]:
        calls.append(suite.name)
        return [e.model_copy() for e in tiny_episodes]

    monkeypatch.setattr(su, "generate_suite_episodes", counted)
    return calls


def test_a_second_folder_reads_the_user_cache(
    cache: Path, tmp_path: Path, generations: list[str]
) -> None:
    calls = generations
    first = su.suite_episodes(TINY, tmp_path / "a")
    second = su.suite_episodes(TINY, tmp_path / "b")  # a new folder: from the user cache
    third = su.suite_episodes(TINY, None)  # `sapnav run --suite … --episode-id …`
    assert len(calls) == 1
    assert [e.model_dump() for e in second] == [e.model_dump() for e in first]
    assert [e.model_dump() for e in third] == [e.model_dump() for e in first]
    assert (tmp_path / "b" / su.EPISODES_FILE).is_file()  # the bench folder still gets its copy
    (folder,) = (cache / "suites").iterdir()
    key = su.suite_cache_key(TINY)
    assert folder.name == f"tiny-v{TINY.version}-{key}"
    meta = json.loads((folder / su.SUITE_FILE).read_text(encoding="utf-8"))
    assert meta["key"] == key and meta["name"] == "tiny"


def test_the_key_changes_with_suite_config_and_code(
    cache: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    key = su.suite_cache_key(SMOKE)
    assert su.suite_cache_key(SMOKE.model_copy(update={"per_level": 3})) != key
    classic = SapNavConfig.from_dict({"sim": {"furnishing": "classic"}})
    assert su.suite_cache_key(SMOKE, classic) != key
    # a setting generation never reads leaves the key alone
    assert su.suite_cache_key(SMOKE, SapNavConfig.from_dict({"avv": {"tau": 8}})) == key
    monkeypatch.setattr(su, "generation_fingerprint", lambda: "another-code")
    assert su.suite_cache_key(SMOKE) != key


def test_a_cache_entry_of_another_definition_is_not_used(
    cache: Path, tmp_path: Path, generations: list[str]
) -> None:
    su.suite_episodes(TINY, None)
    (folder,) = (cache / "suites").iterdir()
    meta = json.loads((folder / su.SUITE_FILE).read_text(encoding="utf-8"))
    (folder / su.SUITE_FILE).write_text(json.dumps({**meta, "key": "tampered"}), encoding="utf-8")
    su.suite_episodes(TINY, None)
    assert len(generations) == 2  # regenerated, and the entry rewritten
    assert json.loads((folder / su.SUITE_FILE).read_text(encoding="utf-8"))["key"] == meta["key"]


@pytest.mark.parametrize("value", ["none", "off", ""])
def test_the_user_cache_can_be_turned_off(
    value: str, monkeypatch: pytest.MonkeyPatch, generations: list[str]
) -> None:
    monkeypatch.setenv(su.CACHE_ENV, value)
    assert su.user_cache_root() is None
    su.suite_episodes(TINY, None)
    su.suite_episodes(TINY, None)
    assert generations == ["tiny", "tiny"]


def test_default_location_follows_xdg(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv(su.CACHE_ENV, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    assert su.user_cache_root() == tmp_path / "sapnav"
    monkeypatch.delenv("XDG_CACHE_HOME")
    assert su.user_cache_root() == Path.home() / ".cache" / "sapnav"


def test_an_unwritable_user_cache_is_reported_and_skipped(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    caplog: pytest.LogCaptureFixture,
    generations: list[str],
) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder", encoding="utf-8")
    monkeypatch.setenv(su.CACHE_ENV, str(blocker))
    episodes = su.suite_episodes(TINY, tmp_path / "out")
    assert len(episodes) == 4 and (tmp_path / "out" / su.EPISODES_FILE).is_file()
    assert any("cannot be written" in r.getMessage() for r in caplog.records)
