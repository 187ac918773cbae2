"""A query has one wall-clock deadline: a server that trickles its reply or hangs cannot hold
it past ``deadline_s`` (connect, reads, retries and re-asks together)."""

from __future__ import annotations

import time
from collections.abc import Callable
from http.server import BaseHTTPRequestHandler
from typing import Any

import _tally  # tests/_tally.py, loaded by the root conftest
import pytest

from sapnav_bt.core.errors import ModelServerError
from sapnav_bt.perception.openai import ChatClient, OpenAIConfig

SCHEMA: dict[str, Any] = {"type": "object", "properties": {"ok": {"type": "boolean"}}}


class _Trickle(BaseHTTPRequestHandler):
    """Answers 200 with a long body sent one byte every 0.2 s (each read returns in time)."""

    def do_POST(self) -> None:
        _tally.add("server fault", "trickling reply")
        self.rfile.read(int(self.headers.get("Content-Length", "0")))
        self.send_response(200)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", "100000")
        self.end_headers()
        try:
            for _ in range(100000):
                self.wfile.write(b" ")
                self.wfile.flush()
                time.sleep(0.2)
        except (BrokenPipeError, ConnectionResetError):
            return

    def log_message(self, *args: Any) -> None:
        return None


@pytest.fixture
def trickle(loopback: Callable[[type], str]) -> str:
    return loopback(_Trickle) + "/v1"


def test_a_trickling_server_cannot_outlast_the_deadline(trickle: str) -> None:
    cfg = OpenAIConfig(
        base_url=trickle, model="m", timeout_s=1.0, deadline_s=1.5, max_retries=3,
        backoff_initial_s=0.1, backoff_max_s=0.2,
    )  # fmt: skip
    client = ChatClient(cfg, sleep=time.sleep)
    t0 = time.monotonic()
    with pytest.raises(ModelServerError, match=r"deadline_s=1\.5"):
        client.complete_json("verify", [{"role": "user", "content": "hi"}], SCHEMA, "ok")
    took = time.monotonic() - t0
    assert took < 1.5 + 1.0 + 0.5, f"the query took {took:.1f} s"  # deadline + one read
