"""`sapnav run` / `sapnav bench` with a model server: `--perception openai --vlm-url URL
--vlm-model M`, end to end against a loopback OpenAI-compatible fake that answers every query
by its schema name."""

from __future__ import annotations

import json
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler
from pathlib import Path
from typing import Any, ClassVar

import pytest

from sapnav_bt.cli import main

ANSWERS: dict[str, dict[str, Any]] = {
    "parse_instruction": {
        "granularity": "room",
        "category": "bowl",
        "room_type": "living room",
        "region_description": None,
        "attributes": [],
    },
    "classify_room": {"room_types": [{"room_type": "living room", "confidence": 0.9}]},
    "match_region": {"match": True, "confidence": 0.9},
    "sufficiency": {"visibility": 5, "perspective": 5},
}


class _Server(BaseHTTPRequestHandler):
    queries: ClassVar[list[str]] = []

    def do_POST(self) -> None:
        body = json.loads(self.rfile.read(int(self.headers["Content-Length"])))
        name = body["response_format"]["json_schema"]["name"]
        _Server.queries.append(name)
        content = ANSWERS.get(name, {"holds": True, "confidence": 0.9})
        reply = {
            "choices": [{"message": {"role": "assistant", "content": json.dumps(content)}}],
            "usage": {"prompt_tokens": 10, "completion_tokens": 5},
        }
        data = json.dumps(reply).encode()
        self.send_response(200)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def log_message(self, *args: Any) -> None:
        return None


@pytest.fixture
def server(loopback: Callable[[type], str], monkeypatch: pytest.MonkeyPatch) -> str:
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    _Server.queries.clear()
    return loopback(_Server) + "/v1"


def _small(tmp_path: Path) -> str:
    cfg = tmp_path / "small.yaml"
    cfg.write_text("camera: {width: 160, height: 120}\nagent: {max_steps: 40}\n")
    return str(cfg)


def test_run_sends_the_parse_and_vlm_queries_to_the_server(
    server: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    args = ["run", "--tree", "sapnav", "--house", "0", "--granularity", "room"]
    args += ["--config", _small(tmp_path), "--perception", "openai"]
    args += ["--vlm-url", server, "--vlm-model", "fake-vlm"]
    assert main(args) == 0, capsys.readouterr().err
    out = capsys.readouterr().out
    assert "parse_instruction" in _Server.queries and "classify_room" in _Server.queries
    assert "model calls:" in out and "classify_room" in out


def test_a_bad_endpoint_setting_is_one_line_before_anything_runs(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["run", "--perception", "openai", "--vlm-url", "ftp://x", "--vlm-model", "m"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "base_url must start with http" in err
    assert main(["run", "--vlm-url", "http://127.0.0.1:9/v1"]) == 2
    assert "need --perception openai" in capsys.readouterr().err


def test_bench_uses_the_server_too(server: str, tmp_path: Path) -> None:
    out = tmp_path / "bench"
    args = ["bench", "--suite", "smoke", "--variants", "sapnav-no-avv", "--out", str(out)]
    args += ["--quiet", "--perception", "openai", "--vlm-url", server, "--vlm-model", "m"]
    assert main(args) == 0
    records = [json.loads(x) for x in (out / "results.jsonl").read_text().splitlines()]
    assert records and all(r["error"] is None for r in records)
    assert any("parse" in r["model_calls"] for r in records)
