"""A ROS 2 bag written from the simulator episode (rosbags writers, sqlite3 and MCAP) replays
to the same decisions as the live run; broken bags fail with errors that name the file."""

from __future__ import annotations

import logging
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from sapnav_bt.core.errors import FileFormatError
from sapnav_bt.core.types import Action

pytest.importorskip("rosbags")

pytestmark = pytest.mark.timeout(120)


def _write_bag(path: Path, direct: Any, profile: Any, storage: str) -> dict[float, Any]:
    from sapnav_bt.robot.bag import BagWriter

    privileged: dict[float, Any] = {}
    with BagWriter(path, profile, storage=storage) as bag:  # type: ignore[arg-type]
        for i, obs in enumerate(direct.observations):
            stamp = bag.write_frame(
                1000.0 + 0.1 * i, obs.rgb, obs.depth, obs.pose, _intrinsics(obs)
            )
            privileged[stamp] = obs.privileged
    return privileged


def _intrinsics(obs: Any) -> Any:
    from .conftest import CFG

    return CFG.camera.intrinsics


@pytest.mark.parametrize(
    ("storage", "odometry"), [("sqlite3", "/odom"), ("mcap", None)], ids=["sqlite3", "mcap-tf"]
)
def test_a_bag_of_the_episode_replays_to_the_live_decisions(
    tmp_path: Path, direct: Any, profile_for: Any, storage: str, odometry: str | None
) -> None:
    from sapnav_bt.perception.sim.factory import make_sim_suite
    from sapnav_bt.robot.bag import read_frames, replay
    from sapnav_bt.trees.agent import NavAgent

    from .conftest import CFG, easy_episode

    profile = profile_for(topics={"odometry": odometry})
    privileged = _write_bag(tmp_path / "episode", direct, profile, storage)
    bag = read_frames(tmp_path / "episode", profile)
    assert bag.intrinsics == CFG.camera.intrinsics
    assert len(bag.frames) == len(direct.observations)
    for frame, obs in zip(bag.frames, direct.observations, strict=True):
        assert np.array_equal(frame.rgb, obs.rgb) and np.array_equal(frame.depth, obs.depth)
        assert frame.pose.x == obs.pose.x and frame.pose.y == obs.pose.y
    decided: list[Action] = []
    with NavAgent(
        "vlfm",
        make_sim_suite("realistic"),
        bag.intrinsics,
        CFG,
        profile.camera.height_m,
        (profile.camera.min_depth, profile.camera.max_depth),
    ) as agent:
        steps = replay(
            bag.frames,
            bag.intrinsics,
            agent,
            easy_episode(),
            privileged=privileged.get,
            on_step=lambda _s, _o, a, _g: decided.append(a),
        )
    assert [s.action for s in steps] == list(direct.actions)
    assert decided == list(direct.actions)
    assert steps[-1].action == Action.STOP


def test_replay_writes_a_rerun_recording_of_the_decisions(
    tmp_path: Path, direct: Any, profile_for: Any
) -> None:
    from sapnav_bt.perception.sim.factory import make_sim_suite
    from sapnav_bt.robot.bag import read_frames, replay
    from sapnav_bt.trees.agent import NavAgent
    from sapnav_bt.viz.recording import EpisodeRecorder

    from .conftest import CFG, easy_episode

    profile = profile_for()
    privileged = _write_bag(tmp_path / "bag", direct, profile, "sqlite3")
    bag = read_frames(tmp_path / "bag", profile)
    out = tmp_path / "replay.rrd"
    with (
        NavAgent("vlfm", make_sim_suite("realistic"), bag.intrinsics, CFG) as agent,
        EpisodeRecorder(out, tree_name="vlfm") as recorder,
    ):
        recorder.attach(agent)
        steps = replay(
            bag.frames[:5], bag.intrinsics, agent, easy_episode(), privileged=privileged.get
        )
    assert len(steps) == 5
    assert out.exists() and out.stat().st_size > 10_000


def test_a_missing_or_broken_bag_names_the_file(tmp_path: Path, profile_for: Any) -> None:
    from sapnav_bt.robot.bag import read_frames

    with pytest.raises(FileFormatError, match="no such bag"):
        read_frames(tmp_path / "absent", profile_for())
    junk = tmp_path / "junk.mcap"
    junk.write_bytes(b"not a bag at all")
    with pytest.raises(FileFormatError, match=r"junk\.mcap"):
        read_frames(junk, profile_for())


def test_a_bag_without_the_profiles_topics_says_which_it_wanted(
    tmp_path: Path, direct: Any, profile_for: Any
) -> None:
    from sapnav_bt.robot.bag import read_frames

    _write_bag(tmp_path / "bag", direct, profile_for(), "sqlite3")
    other = profile_for(topics={"camera_info": "/other/camera_info"})
    with pytest.raises(FileFormatError, match="/other/camera_info"):
        read_frames(tmp_path / "bag", other)


def test_malformed_bag_messages_are_skipped_with_a_warning(
    tmp_path: Path, direct: Any, profile_for: Any, caplog: pytest.LogCaptureFixture
) -> None:
    from sapnav_bt.robot import codecs
    from sapnav_bt.robot.bag import BagWriter, read_frames

    from .conftest import CFG

    profile = profile_for()
    obs = direct.observations[0]
    with BagWriter(tmp_path / "bag", profile) as bag:
        bag.write_frame(10.0, obs.rgb, obs.depth, obs.pose, CFG.camera.intrinsics)
        bad = codecs.encode_color(obs.rgb, 10.1)
        bad["encoding"] = "yuv422"
        bag._write("color", "sensor_msgs/msg/Image", bad, 10.1)
        bag.write_frame(10.2, obs.rgb, obs.depth, obs.pose, CFG.camera.intrinsics)
    with caplog.at_level(logging.WARNING, logger="sapnav_bt.robot"):
        frames = read_frames(tmp_path / "bag", profile)
    assert [round(f.stamp, 3) for f in frames.frames] == [10.0, 10.2]
    assert "unsupported colour encoding 'yuv422'" in caplog.text
