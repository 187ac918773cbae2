"""The shipped commands end to end: `sapnav sim serve --rosbridge PORT` as the robot,
`sapnav robot` driving it with a (fake) model server, `sapnav replay` over a bag; the
refusals that keep ground truth off a robot; and the package without the ros extra."""

from __future__ import annotations

import json
import signal
import socket
import subprocess
import sys
import threading
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler
from pathlib import Path
from typing import Any

import pytest

from sapnav_bt.cli import main

pytestmark = pytest.mark.timeout(180)


class _FakeVLM(BaseHTTPRequestHandler):
    """An OpenAI-compatible endpoint that answers every query by its schema's name."""

    def do_POST(self) -> None:
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        name = body["response_format"]["json_schema"]["name"]
        answers: dict[str, Any] = {
            "parse_instruction": {
                "granularity": "scene",
                "category": "dishwasher",
                "room_type": None,
                "region_description": None,
                "attributes": [],
            },
        }
        content = answers.get(name, {"holds": False, "confidence": 0.1})
        data = json.dumps(
            {
                "choices": [{"message": {"role": "assistant", "content": json.dumps(content)}}],
                "usage": {"prompt_tokens": 1, "completion_tokens": 1},
            }
        ).encode()
        self.send_response(200)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def log_message(self, *args: Any) -> None:
        return None


class _Blind:
    """Detector, scene encoder and image-text scorer that need no ground truth: they see
    nothing (a stand-in for perception.hf's real models, too heavy for this test)."""

    def detect(self, observation: Any, queries: Any) -> list[Any]:
        return []

    def encode(self, observation: Any) -> Any:
        import numpy as np

        from sapnav_bt.core.vocabulary import load_vocabulary
        from sapnav_bt.perception.answers import SceneLogits

        types = load_vocabulary().room_types
        return SceneLogits(room_types=types, logits=np.zeros((2, 2, len(types)), np.float32))

    def score(self, observation: Any, text: str) -> float:
        return 0.0


def test_the_blind_stand_in_answers_like_a_backend() -> None:
    blind = _Blind()
    assert blind.detect(None, ["tv"]) == [] and blind.score(None, "tv") == 0.0
    assert blind.encode(None).logits.shape[:2] == (2, 2)


@pytest.fixture
def vlm(loopback: Callable[[type], str], monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """--perception openai flags at a fake server; the suite's simulated parts made blind."""
    from dataclasses import replace

    import sapnav_bt.perception.factory as factory

    real = factory.make_perception

    def without_ground_truth(cfg: Any, profile: str = "realistic") -> Any:
        blind = _Blind()
        return replace(real(cfg, profile), detector=blind, scene_encoder=blind, image_text=blind)

    monkeypatch.setattr(factory, "make_perception", without_ground_truth)
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    return ["--perception", "openai", "--vlm-url", loopback(_FakeVLM) + "/v1", "--vlm-model", "m"]


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _files(tmp_path: Path) -> tuple[str, str]:
    cfg = tmp_path / "small.yaml"
    # the classic world, as the other bridge tests (conftest.CFG)
    cfg.write_text(
        "camera: {width: 160, height: 120}\nsim: {furnishing: classic}\n", encoding="utf-8"
    )
    prof = tmp_path / "robot.yaml"
    prof.write_text(
        "camera: {min_depth: 0.5, max_depth: 5.0}\n"
        "motion: {linear_speed: 2.5, angular_speed: 10, max_linear_speed: 5,"
        " max_angular_speed: 20, settle_s: 0}\n"
        "safety: {frame_timeout_s: 5, reconnect_initial_s: 0.2}\n",
        encoding="utf-8",
    )
    return str(cfg), str(prof)


def test_sim_serve_and_robot_commands_run_an_episode_together(
    tmp_path: Path, vlm: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("roslibpy")
    pytest.importorskip("websockets")
    cfg, prof = _files(tmp_path)
    port = _free_port()
    served: list[int] = []
    serve = ["sim", "serve", "--rosbridge", str(port), "--house", "1", "--config", cfg]
    serve += ["--robot-profile", prof]
    t = threading.Thread(target=lambda: served.append(main(serve)), daemon=True)
    t.start()
    record = tmp_path / "robot.rrd"
    args = ["robot", "--rosbridge", f"ws://127.0.0.1:{port}", "--instruction", "find the tv"]
    args += ["--robot-profile", prof, "--config", cfg, "--max-steps", "6", *vlm]
    args += ["--record", str(record)]
    for _ in range(50):  # the server thread may still be starting
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                break
        threading.Event().wait(0.1)
    assert main(args) == 0, capsys.readouterr().err
    t.join(timeout=30)
    assert served == [0]
    out = capsys.readouterr().out
    assert f"serving house-1-scene-000 at ws://127.0.0.1:{port}" in out
    assert "steps: 6" in out and "(discrete mode)" in out
    assert "steps: 6   stop called: False" in out  # the simulator's side of the same run
    assert record.stat().st_size > 10_000


def test_replay_command_writes_a_recording(
    tmp_path: Path, vlm: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("rosbags")
    from sapnav_bt.core.config import SapNavConfig
    from sapnav_bt.core.types import Action
    from sapnav_bt.robot.bag import BagWriter
    from sapnav_bt.robot.profile import load_profile
    from sapnav_bt.sim.env import SimEnv
    from sapnav_bt.sim.episodes import generate_episodes
    from sapnav_bt.sim.generator import GeneratorConfig, generate_house

    cfg_file, prof = _files(tmp_path)
    cfg = SapNavConfig.from_yaml(cfg_file)
    ep = generate_episodes(
        generate_house(1, GeneratorConfig(furnishing="classic")), 1, seed=0, config=cfg
    )[0]
    env = SimEnv(cfg)
    obs = env.reset(ep)
    with BagWriter(tmp_path / "bag", load_profile(prof), storage="mcap") as bag:
        for i in range(4):
            bag.write_frame(5.0 + i, obs.rgb, obs.depth, obs.pose, env.intrinsics)
            obs = env.step(Action.TURN_LEFT)
    out_rrd = tmp_path / "replay.rrd"
    args = ["replay", str(tmp_path / "bag"), "--instruction", "find the dishwasher"]
    args += ["--robot-profile", prof, "--config", cfg_file, "--record", str(out_rrd), *vlm]
    assert main(args) == 0, capsys.readouterr().err
    out = capsys.readouterr().out
    assert "4 frames, 4 decisions" in out and f"wrote {out_rrd}" in out
    assert out_rrd.stat().st_size > 10_000


def test_robot_and_replay_refuse_simulated_perception(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    assert main(["robot", "--rosbridge", "ws://127.0.0.1:9", "--instruction", "find a tv"]) == 2
    assert "simulated perception reads simulator ground truth" in capsys.readouterr().err
    assert main(["replay", str(tmp_path), "--instruction", "find a tv"]) == 2
    assert "--perception hf" in capsys.readouterr().err
    # openai alone leaves detection and scene encoding simulated: refused too, by name
    monkeypatch.setenv("OPENAI_API_KEY", "k")
    flags = ["--perception", "openai", "--vlm-url", "http://127.0.0.1:9/v1", "--vlm-model", "m"]
    assert main(["replay", str(tmp_path), "--instruction", "find a tv", *flags]) == 2
    err = capsys.readouterr().err
    assert "perception: detector" in err and "scene_encoder, image_text would be simulated" in err


def test_no_rosbridge_is_one_clear_line(
    tmp_path: Path, vlm: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("roslibpy")
    prof = tmp_path / "robot.yaml"
    prof.write_text("safety: {frame_timeout_s: 1}\n", encoding="utf-8")
    url = f"ws://127.0.0.1:{_free_port()}"
    args = ["robot", "--rosbridge", url, "--instruction", "find a tv", "--robot-profile"]
    assert main([*args, str(prof), *vlm]) == 2
    err = capsys.readouterr().err
    assert f"cannot connect to rosbridge at {url}" in err and "rosbridge_websocket_launch" in err
    assert main(["robot", "--rosbridge", "http://x", "--instruction", "a tv", *vlm]) == 2
    assert "expected ws://HOST:PORT" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text("motion: {mode: fly}\n", encoding="utf-8")
    assert (
        main(["replay", str(tmp_path), "--instruction", "a tv", "--robot-profile", str(bad), *vlm])
        == 2
    )
    assert "bad.yaml: motion.mode" in capsys.readouterr().err


def test_the_package_imports_and_explains_itself_without_the_ros_extra() -> None:
    code = """
import sys
for name in ("roslibpy", "rosbags", "websockets"):
    sys.modules[name] = None  # as if not installed
import sapnav_bt.robot.env, sapnav_bt.robot.bag, sapnav_bt.eval.rosbridge_server, sapnav_bt.cli
from sapnav_bt.core.errors import RobotError, SapNavError
from sapnav_bt.robot.link import RoslibpyLink, roslibpy_available
from sapnav_bt.robot.bag import read_frames
from sapnav_bt.robot.profile import RobotProfile
assert not roslibpy_available()
for call in (lambda: RoslibpyLink("ws://127.0.0.1:9"),
             lambda: read_frames(".", RobotProfile())):
    try:
        call()
    except RobotError as exc:
        assert "sapnav-bt[ros]" in str(exc), exc
    else:
        raise AssertionError("no error")
print("ok")
"""
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0 and proc.stdout.strip() == "ok", proc.stderr


# This test failed outside isolation (2 of 3 runs of the robot tests: the last twist after
# Ctrl-C was a turn) until RoslibpyLink.close() waited for the closing handshake: the process
# exited with its final zero twists still queued in roslibpy's network thread
# (tests/robot/test_link_close.py isolates that).
# Marked slow and run by .ci/run in a pytest process of its own: on 2026-12-20 it failed in
# three full-suite runs (once "the robot never moved" in 150 s, twice the interrupted run not
# exiting within 60 s) and passed every time alone (7 s) or with tests/perception, qssr,
# reliability and robot before it (443 passed). The in-process loopback server and fake VLM
# share the pytest process with whatever earlier tests left running; not traced yet.
@pytest.mark.slow
def test_ctrl_c_during_a_robot_run_leaves_the_robot_stopped(tmp_path: Path, vlm: list[str]) -> None:
    """A real Ctrl-C (SIGINT) to a running ``sapnav robot`` process: it exits with 130 and
    the last velocity command the robot received is zero."""
    pytest.importorskip("roslibpy")
    pytest.importorskip("websockets")
    import time

    from sapnav_bt.core.config import SapNavConfig
    from sapnav_bt.eval.rosbridge_server import LoopbackRosbridge
    from sapnav_bt.robot.profile import RobotProfile
    from sapnav_bt.sim.env import SimEnv
    from sapnav_bt.sim.episodes import generate_episodes
    from sapnav_bt.sim.generator import GeneratorConfig, generate_house

    cfg_file, _ = _files(tmp_path)
    prof = tmp_path / "slow.yaml"  # timed 1 s moves: the interrupt lands inside one
    prof.write_text(
        "motion: {discrete_control: timed, linear_speed: 0.25, angular_speed: 0.5}\n"
        "safety: {frame_timeout_s: 5, reconnect_initial_s: 0.2}\n",
        encoding="utf-8",
    )
    cfg = SapNavConfig.from_yaml(cfg_file)
    ep = generate_episodes(
        generate_house(1, GeneratorConfig(furnishing="classic")), 1, seed=0, config=cfg
    )[0]
    server = LoopbackRosbridge(SimEnv(cfg), ep, RobotProfile.from_yaml(prof)).start()
    args = ["robot", "--rosbridge", server.url, "--instruction", "find the tv"]
    # the sapnav command in its own process, with the same blind stand-ins as the vlm fixture
    runner = (
        "import sys; from dataclasses import replace\n"
        f"sys.path.insert(0, {str(Path(__file__).parent)!r})\n"
        "import test_robot_cli as t, sapnav_bt.perception.factory as f\n"
        "real = f.make_perception\n"
        "def blind(cfg, profile='realistic'):\n"
        "    b = t._Blind()\n"
        "    return replace(real(cfg, profile), detector=b, scene_encoder=b, image_text=b)\n"
        "f.make_perception = blind\n"
        "sys.exit(t.main(sys.argv[1:]))\n"
    )
    cmd = [sys.executable, "-c", runner, *args, "--robot-profile", str(prof)]
    proc = subprocess.Popen(
        [*cmd, "--config", cfg_file, *vlm],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        # on a loaded machine the start-up (imports, house, first frames) can take a while
        deadline = time.monotonic() + 150
        while time.monotonic() < deadline and proc.poll() is None:
            if any(v or w for _, v, w in server.twists):
                break
            time.sleep(0.02)
        assert proc.poll() is None, (
            f"the robot run ended before it moved: {proc.stderr.read() if proc.stderr else ''}"
        )
        assert any(v or w for _, v, w in server.twists), "the robot never moved"
        time.sleep(0.3)
        proc.send_signal(signal.SIGINT)  # what Ctrl-C does
        _, err = proc.communicate(timeout=60)
        assert proc.returncode == 130, err
        assert "interrupted" in err
        deadline = time.monotonic() + 5
        while time.monotonic() < deadline and server.twists[-1][1:] != (0.0, 0.0):
            time.sleep(0.02)
        t0 = server.twists[0][0]
        tail = [(round(t - t0, 3), v, w) for t, v, w in server.twists[-8:]]
        # stopped, and nothing moved it after
        assert server.twists[-1][1:] == (0.0, 0.0), f"last twists {tail}; stderr: {err[-2000:]}"
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
        server.stop()
