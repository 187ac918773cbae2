"""A recording checked in a real browser: rerun's web viewer in headless Chromium.

``docs/scripts/check_web_viewer.py`` serves a recording with ``rerun --serve-web``, opens it
in headless Chromium (software GPU), moves the time cursor over the recording, brings every
tab to the front and fails on a viewer error in the browser console or the viewer's own log,
on a view's warning or error report, and on blank screenshots (docs/watching.md, "Checking a
recording in a real browser").

The browser tests run the script on a short real recording (the sapnav tree, house 1, 60 steps:
it must pass) and on a recording made to break the viewer the way the issue saw it (a map
logged as PNGs whose size changes: it must fail, naming the viewer's warning). They take a
minute or more each, so they are marked ``slow`` (``python -m pytest -m slow
tests/viz/test_web_viewer.py``) and are skipped, saying why, where no Chromium is installed
(Debian: ``apt-get install chromium``; or set ``SAPNAV_CHROMIUM`` to the binary).

The script's own logic (its hand-written protobuf, the console filter, the spread of steps)
is tested without a browser, in the default run.
"""

from __future__ import annotations

import importlib.util
import logging
import os
import shutil
import socket
import sys
from pathlib import Path
from types import ModuleType

import cv2
import numpy as np
import pytest
import rerun as rr

from sapnav_bt.core.config import SapNavConfig
from sapnav_bt.core.types import Granularity
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.sim.episodes import generate_episodes
from sapnav_bt.sim.generator import generate_house
from sapnav_bt.trees.agent import NavAgent
from sapnav_bt.viz import EpisodeRecorder

SCRIPT = Path(__file__).resolve().parents[2] / "docs" / "scripts" / "check_web_viewer.py"
STEPS = 60


def _load_script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("check_web_viewer", SCRIPT)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["check_web_viewer"] = module  # dataclasses look their module up there
    spec.loader.exec_module(module)
    return module


cwv = _load_script()


def _chromium() -> str | None:
    given = os.environ.get("SAPNAV_CHROMIUM")
    if given:
        return shutil.which(given)
    return next((p for p in map(shutil.which, cwv.BROWSERS) if p), None)


CHROMIUM = _chromium()
RERUN = Path(sys.executable).with_name("rerun")
needs_browser = pytest.mark.skipif(
    CHROMIUM is None or not RERUN.exists(),
    reason=(
        "no Chromium found (apt-get install chromium, or SAPNAV_CHROMIUM=/path/to/chrome)"
        if CHROMIUM is None
        else f"no rerun binary next to {sys.executable}"
    ),
)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _check(rrd: Path, out: Path) -> int:
    """Run the script on ``rrd`` (3 steps, every tab, a 1280×800 window) on free ports."""
    assert CHROMIUM is not None
    argv = [str(rrd), "--out", str(out), "--browser", CHROMIUM, "--rerun", str(RERUN)]
    argv += ["--shots", "3", "--size", "1280,800", "--load-timeout-s", "300"]
    argv += ["--web-port", str(_free_port()), "--grpc-port", str(_free_port())]
    code: int = cwv.main(argv)
    return code


def _record_episode(path: Path) -> None:
    """A short real episode: the sapnav tree on house 1 (region), 60 steps at 160×120."""
    cfg = SapNavConfig.from_dict({"camera": {"width": 160, "height": 120}})
    house = generate_house(1)
    ep = generate_episodes(house, 1, config=cfg, levels=(Granularity.REGION,))[0]
    ep = ep.model_copy(update={"max_steps": STEPS})
    env = SimEnv(cfg, house_loader=lambda _ref: house)
    agent = NavAgent(
        "sapnav", make_sim_suite("realistic"), env.intrinsics, cfg, env.camera_height,
        env.depth_range,
    )  # fmt: skip
    with EpisodeRecorder(path, tree_name="sapnav") as recorder:
        recorder.attach(agent)
        result = run_episode(env, agent, ep)
    agent.close()
    assert result.error is None, result.error


def _record_png_maps(path: Path) -> None:
    """What the recorder must not do: a map as PNG ``EncodedImage``s that grow, 20 steps."""
    rec = rr.RecordingStream("sapnav-bt-bad-maps")
    rec.save(str(path))
    for step in range(20):
        img = np.full((80, 100 + 10 * step, 3), 60, np.uint8)
        ok, png = cv2.imencode(".png", img)
        assert ok
        rec.set_time("step", sequence=step)
        rec.log("map/occupancy", rr.EncodedImage(contents=png.tobytes(), media_type="image/png"))
    rec.flush()
    rec.disconnect()


@pytest.mark.slow
@pytest.mark.timeout(900)
@needs_browser
def test_web_viewer_shows_a_recording_without_errors(tmp_path: Path) -> None:
    """The sapnav recording loads, scrubs and shows every view with no error or report."""
    rrd = tmp_path / "run.rrd"
    _record_episode(rrd)
    out = tmp_path / "web"
    assert _check(rrd, out) == 0
    shots = {p.name for p in out.glob("step_*.png")}
    assert shots == {"step_0.png", f"step_{round((STEPS - 1) / 2)}.png", f"step_{STEPS - 1}.png"}
    assert len(list(out.glob("tabs_*.png"))) >= 4  # the value map's tabs: five views


@pytest.mark.slow
@pytest.mark.timeout(900)
@needs_browser
def test_web_viewer_check_fails_on_png_maps_that_change_size(
    tmp_path: Path, caplog: pytest.LogCaptureFixture
) -> None:
    """The issue's defect, made on purpose, is caught in the browser: the check fails."""
    rrd = tmp_path / "bad.rrd"
    _record_png_maps(rrd)
    with caplog.at_level(logging.INFO, logger="check_web_viewer"):
        assert _check(rrd, tmp_path / "web") == 1
    fails = [r.getMessage() for r in caplog.records if r.getMessage().startswith("FAIL")]
    assert any("change of video encoding properties" in f for f in fails), fails


# -- the script's logic, without a browser ------------------------------------------------------


def test_protobuf_round_trip() -> None:
    """pb_bytes / pb_int encode what pb_parse reads back (nested, repeated, negative)."""
    msg = cwv.pb_bytes(2, cwv.pb_bytes(1, b"step")) + cwv.pb_int(3, 300) + cwv.pb_int(3, -1)
    parsed = cwv.pb_parse(msg)
    assert cwv.pb_parse(parsed[2][0]) == {1: [b"step"]}
    assert cwv._int({3: parsed[3][:1]}, 3) == 300
    assert cwv._int({3: parsed[3][1:]}, 3) == -1


def test_parse_state_reads_the_cursor_the_ranges_and_the_reports() -> None:
    """A GetStateResponse built by hand, as the viewer's fields number it, decodes."""
    pb, pi = cwv.pb_bytes, cwv.pb_int
    store = b"Recording:app:1"
    timeline = pb(1, pb(1, b"step")) + pi(2, 1) + pb(3, pi(1, 0) + pi(2, 79))
    cursor = pb(1, pb(1, b"step")) + pb(3, pi(1, 40))
    recording = pb(1, store) + pb(2, timeline) + pb(3, cursor)
    other = pb(1, b"Recording:app:2") + pb(3, pb(1, pb(1, b"step")) + pb(3, pi(1, 7)))
    report = pb(1, b"error") + pb(2, b"bad image")
    view = pb(1, b"uuid-1") + pb(2, b"2D") + pb(3, b"map") + pb(4, b"/map") + pi(5, 1)
    view += pb(6, report)
    state = pb(2, store) + pb(3, other) + pb(3, recording) + pb(5, view) + pb(6, b"0.47.0")
    st = cwv.parse_state(state)
    assert st.version == "0.47.0"
    assert st.ranges == {"step": (0, 79)}
    assert st.cursor == ("step", 40)  # the active recording's, not the other one's
    assert [(v.name, v.kind, v.visible, v.reports) for v in st.views] == [
        ("map", "2D", True, ["error: bad image"])
    ]


def test_bad_lines_flags_the_viewer_errors_and_nothing_harmless() -> None:
    """The issue's message and 0.47's warning fail at any level; a closed network does not."""
    lines = [
        ("warning", " WARN re_viewer_context::cache::video_stream_cache: Detected change of "
                    "video encoding properties (like size) over time. This is not supported"),
        ("error", "The video stream codec details of /map/occupancy changed (image/png, coded "
                  "dimensions [258, 234] → [293, 234]) This is not supported"),
        ("error", "panicked at 'index out of bounds'"),
        ("error", "Rerun has crashed"),
        ("error", "Uncaught TypeError: x is undefined"),
        # harmless: rerun says so of a browser feature, and a closed network refuses fonts
        ("info", " INFO eframe: `ViewportCommand::RequestUserAttention` is not supported on web"),
        ("error", "Failed to load resource: net::ERR_NAME_NOT_RESOLVED "
                  "https://fonts.googleapis.com/css2?family=Inter"),
        ("warning", " WARN re_viewer::ui::welcome_screen: Failed to load examples: error"),
        ("warning", " WARN egui_wgpu: Software rasterizer detected"),
    ]  # fmt: skip
    flagged = list(cwv.bad_lines(lines))
    assert len(flagged) == 5
    assert all("RequestUserAttention" not in f and "fonts" not in f for f in flagged)


def test_viewer_warnings_keep_all_but_the_expected_ones() -> None:
    """Every WARN / ERROR of the viewer's own log fails, but the software-GPU ones and such."""
    entries = [
        ("WARN", "re_viewer_context::cache::video_stream_cache: Detected change of video"),
        ("ERROR", "re_renderer: texture upload failed"),
        ("WARN", "re_renderer::context: Software rasterizer detected - expect poor performance"),
        ("WARN", "eframe::web::app_runner: Unhandled egui viewport command: Decorations(true)"),
        ("INFO", "re_viewer: anything at INFO"),
    ]
    assert [w.split(":")[0] for w in cwv.viewer_warnings(entries)] == ["WARN", "ERROR"]


def test_spread_covers_first_to_last() -> None:
    """The visited steps: first and last always, evenly between, no repeats."""
    assert cwv.spread(0, 499, 5) == [0, 125, 250, 374, 499]
    assert cwv.spread(0, 79, 3) == [0, 40, 79]
    assert cwv.spread(3, 4, 5) == [3, 4]
    assert cwv.spread(0, 10, 1) == [0, 10]
