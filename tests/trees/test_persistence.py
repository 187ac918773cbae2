"""Saving an agent's maps and QSSR room types, and starting a later mission with them."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.errors import SapNavError
from sapnav_bt.core.types import Granularity
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.trees.agent import NavAgent
from sapnav_bt.trees.persistence import WorldFileError, load_world, read_world, save_world

CFG = SapNavConfig.from_dict({"camera": {"width": 160, "height": 120}})


def _agent(env: SimEnv) -> NavAgent:
    return NavAgent(
        "sapnav", make_sim_suite("perfect"), env.intrinsics, CFG, env.camera_height, env.depth_range
    )


@pytest.fixture(scope="module")
def saved(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, NavAgent, SimEnv]:
    house = generate_house(7)
    env = SimEnv(CFG, house_loader=lambda _r: house)
    (ep,) = generate_episodes(house, 1, seed=7, config=CFG, levels=(Granularity.ROOM,))
    agent = _agent(env)
    run_episode(env, agent, ep.model_copy(update={"max_steps": 40}))
    assert agent.qssr is not None
    # C_k of one room, as a snapshot classification would leave it
    rec = agent.qssr.memory.record(0)
    rec.types |= {"kitchen", "dining room"}
    rec.area_at_classification = 12.5
    rec.cells_at_classification = np.array([3, 5, 8], dtype=np.int64)
    d = tmp_path_factory.mktemp("world")
    save_world(agent, d, scene="house-7")
    return d, agent, env


def test_round_trip_layers_and_room_types(saved: tuple[Path, NavAgent, SimEnv]) -> None:
    d, old, env = saved
    assert old.world is not None and old.qssr is not None
    assert {p.name for p in d.iterdir()} == {"manifest.json", "maps.npz", "rooms.npz"}
    new = _agent(env)
    obs = env.reset(env.episode)
    new.reset(env.episode.instruction, obs)
    load_world(new, d, scene="house-7")
    assert new.world is not None and new.qssr is not None
    spec, m = old.world.maps.spec, new.world.maps
    dr, dc = spec.offset_in(m.spec)
    for name in old.world.maps.layer_names:
        a = old.world.maps[name]
        b = m[name][dr : dr + spec.rows, dc : dc + spec.cols]
        assert np.array_equal(a, b), name
    assert new.qssr.memory.types_of(0) == old.qssr.memory.types_of(0)
    assert {"kitchen", "dining room"} <= new.qssr.memory.types_of(0)
    rec = new.qssr.memory.record(0)
    assert rec.area_at_classification == 12.5
    assert np.array_equal(rec.cells_at_classification, [3, 5, 8])  # type: ignore[arg-type]
    for rid in range(len(old.qssr.memory.records())):
        assert new.qssr.memory.types_of(rid) == old.qssr.memory.types_of(rid)
    # the agent runs on from the loaded maps
    for _ in range(3):
        obs = env.step(new.act(obs))
    new.close()


def test_no_pickle_in_saved_files(saved: tuple[Path, NavAgent, SimEnv]) -> None:
    d, _, _ = saved
    manifest, spec, layers, cells = read_world(d)  # np.load(allow_pickle=False) inside
    assert manifest["format"] == "sapnav-world" and manifest["scene"] == "house-7"
    assert set(layers) >= {"obstacle", "explored", "navigable", "room_id"}
    assert all(a.dtype != object for a in layers.values())
    assert cells[0].tolist() == [3, 5, 8]
    assert spec.shape == layers["explored"].shape


def _copy(src: Path, dst: Path) -> Path:
    dst.mkdir()
    for p in src.iterdir():
        (dst / p.name).write_bytes(p.read_bytes())
    return dst


def test_bad_manifest_and_layers_raise_naming_the_file(
    saved: tuple[Path, NavAgent, SimEnv], tmp_path: Path
) -> None:
    d, agent, _ = saved
    bad = _copy(d, tmp_path / "bad")
    (bad / "manifest.json").write_text("{oops")
    with pytest.raises(WorldFileError, match=r"manifest\.json"):
        load_world(agent, bad)
    data = json.loads((d / "manifest.json").read_text())
    for key, value in (("format", "x"), ("version", 99), ("grid", {"rows": -1, "cols": 2})):
        (bad / "manifest.json").write_text(json.dumps({**data, key: value}))
        with pytest.raises(WorldFileError) as err:
            load_world(agent, bad)
        assert "manifest.json" in str(err.value) and err.value.field == key
    wrong = dict(data)
    wrong["layers"] = {
        **data["layers"],
        "explored": {**data["layers"]["explored"], "shape": [1, 1]},
    }
    (bad / "manifest.json").write_text(json.dumps(wrong))
    with pytest.raises(WorldFileError, match=r"maps\.npz"):
        load_world(agent, bad)
    (bad / "manifest.json").write_text(json.dumps(data))
    with pytest.raises(WorldFileError, match="scene"):
        load_world(agent, bad, scene="another")
    (bad / "maps.npz").unlink()
    with pytest.raises(SapNavError, match=r"maps\.npz"):
        load_world(agent, bad)


def test_save_before_reset_is_an_error(tmp_path: Path) -> None:
    env = SimEnv(CFG)
    with pytest.raises(SapNavError, match="reset"):
        save_world(_agent(env), tmp_path)
