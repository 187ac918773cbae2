"""A canary API key never reaches logs, errors, results, summaries or recordings.

The key variable holds a random canary; the VLM queries (room classification, region
matching, sufficiency, verification, parsing) go through :class:`OpenAIVLM` to a hostile
local server that answers every request with HTTP 500 and echoes the Authorization header it
received in its error body.  A full ``sapnav`` episode runs (the leaves' fault policy keeps
it going; the circuit breaker opens), with a rerun recording, a bench-style
``results.jsonl`` and summary.  Every output file, every log record at DEBUG and every
exception string is scanned for the canary (and its Bearer header).
"""

from __future__ import annotations

import json
import logging
import secrets
import threading
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

import _tally  # tests/_tally.py, loaded by the root conftest
import pytest

from sapnav_bt.core.errors import ModelServerError
from sapnav_bt.eval.executors import jsonable
from sapnav_bt.eval.report import summarize, write_summary
from sapnav_bt.eval.runner import run_episode
from sapnav_bt.eval.suites import get_suite, suite_episodes
from sapnav_bt.perception.openai import OpenAIConfig, OpenAIVLM
from sapnav_bt.perception.sim.factory import make_sim_suite
from sapnav_bt.perception.suite import PerceptionSuite
from sapnav_bt.sim.env import SimEnv
from sapnav_bt.trees.agent import NavAgent

KEY_ENV = "SAPNAV_CANARY_KEY"


class _EchoAuth500(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"
    hits = 0

    def log_message(self, format: str, *args: Any) -> None:
        pass

    def do_POST(self) -> None:
        type(self).hits += 1
        _tally.add("server fault", "HTTP 500 echoing the key")
        self.rfile.read(int(self.headers.get("Content-Length", "0")))
        auth = self.headers.get("Authorization", "")
        body = json.dumps({"error": {"message": f"boom; you sent {auth}", "key": auth}}).encode()
        self.send_response(500)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(body)))
        self.send_header("X-Echo", auth)
        self.end_headers()
        self.wfile.write(body)


@pytest.fixture
def hostile(monkeypatch: pytest.MonkeyPatch) -> Iterator[str]:
    for var in ("http_proxy", "HTTP_PROXY", "https_proxy", "HTTPS_PROXY", "all_proxy", "ALL_PROXY"):
        monkeypatch.delenv(var, raising=False)
    httpd = ThreadingHTTPServer(("127.0.0.1", 0), _EchoAuth500)
    httpd.daemon_threads = True
    t = threading.Thread(target=httpd.serve_forever, kwargs={"poll_interval": 0.01}, daemon=True)
    t.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}/v1"
    finally:
        httpd.shutdown()
        httpd.server_close()


def _chain(exc: BaseException | None) -> str:
    out = []
    while exc is not None:
        out.append(f"{type(exc).__name__}: {exc} {exc!r} {exc.args!r}")
        exc = exc.__cause__ or exc.__context__
    return "\n".join(out)


def test_canary_key_never_leaks(
    hostile: str,
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    caplog: pytest.LogCaptureFixture,
) -> None:
    canary = "sk-canary-" + secrets.token_hex(16)
    monkeypatch.setenv(KEY_ENV, canary)
    caplog.set_level(logging.DEBUG)
    _EchoAuth500.hits = 0

    cfg_vlm = OpenAIConfig(
        base_url=hostile,
        model="canary-vlm",
        api_key_env=KEY_ENV,
        timeout_s=1.0,
        max_retries=1,
        backoff_initial_s=0.0,
        backoff_max_s=0.0,
        max_schema_retries=0,
    )
    vlm = OpenAIVLM(cfg_vlm)
    sim = make_sim_suite("realistic")
    suite = PerceptionSuite(
        detector=sim.detector,
        room_classifier=vlm,
        region_matcher=vlm,
        sufficiency_scorer=vlm,
        verifier=vlm,
        scene_encoder=sim.scene_encoder,
        image_text=sim.image_text,
        parser=sim.parser,
    )
    smoke = get_suite("smoke")
    episodes = suite_episodes(smoke, tmp_path / "suite")
    episode = next(e for e in episodes if e.granularity.value == "region")
    episode = episode.model_copy(update={"max_steps": 40})
    config = smoke.config()
    env = SimEnv(config)
    agent = NavAgent("sapnav", suite, env.intrinsics, config, env.camera_height, env.depth_range)

    from sapnav_bt.viz.recording import EpisodeRecorder

    rrd = tmp_path / "out" / "episode.rrd"
    recorder = EpisodeRecorder(rrd, tree_name="sapnav")
    try:
        result = run_episode(env, agent, episode, on_step=recorder.log_step)
    finally:
        recorder.close()
        agent.close()
    assert result.steps > 0
    assert _EchoAuth500.hits > 0, "the VLM queries must have reached the hostile server"
    # a dead server is visible in the record, never a quieter "worse method"
    assert result.model_errors and sum(result.model_errors.values()) >= 1, result.model_errors
    assert result.success or result.failure_cause == "model_unavailable", result.failure_cause

    # the parser too, and the bare exception strings
    errors: list[str] = []
    with pytest.raises(ModelServerError) as ei:
        OpenAIVLM(cfg_vlm.model_copy(update={"base_url": hostile + "/x"})).parse("find the chair")
    errors.append(_chain(ei.value))
    errors.append(repr(vlm) + repr(vlm.client) + repr(cfg_vlm) + str(cfg_vlm.model_dump()))

    record = {"variant": "sapnav", "profile": "realistic", "suite": "canary"}
    record.update(jsonable(result.model_dump(mode="json")))
    out = tmp_path / "out"
    (out / "results.jsonl").write_text(json.dumps(record) + "\n", encoding="utf-8")
    write_summary(summarize([record], variants=["sapnav"]), out)

    files = [p for p in out.rglob("*") if p.is_file()]
    assert {p.name for p in files} >= {"episode.rrd", "results.jsonl", "summary.json", "summary.md"}
    needles = [canary.encode(), f"Bearer {canary}".encode(), canary[-16:].encode()]
    for p in files:
        raw = p.read_bytes()
        for n in needles:
            assert n not in raw, f"canary in {p.name}"
    text = caplog.text + "\n".join(r.getMessage() for r in caplog.records)
    text += "\n".join(str(r.args) for r in caplog.records) + "\n".join(errors)
    text += json.dumps(record) + str(result.error)
    assert caplog.records, "logs were captured"
    assert canary not in text and canary[-16:] not in text
    # the hostile server's echo was scrubbed, not absent: the errors did carry its message
    assert "boom; you sent" in text or "circuit open for" in text
