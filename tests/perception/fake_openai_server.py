"""An OpenAI-compatible fake chat server for the openai backend's tests.

A real ``ThreadingHTTPServer`` on 127.0.0.1 (ephemeral port). Each test scripts a queue of
replies; every request's shape is checked (path, model, messages, JPEG data-URL images,
``response_format`` with the expected schema name, the Authorization header) and any
violation is recorded in ``problems`` for the fixture to assert on.
"""

from __future__ import annotations

import base64
import json
import threading
import time
from dataclasses import dataclass, field
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from typing import Any

import _tally  # tests/_tally.py, loaded by the root conftest
import cv2
import numpy as np


@dataclass
class Reply:
    """One scripted reply. ``content`` (a dict is JSON-encoded) goes in choices[0]; ``body``
    replaces the whole response body; ``delay_s`` sleeps before answering."""

    content: Any = None
    status: int = 200
    body: bytes | None = None
    headers: dict[str, str] = field(default_factory=dict)
    delay_s: float = 0.0
    usage: dict[str, int] | None = field(
        default_factory=lambda: {"prompt_tokens": 100, "completion_tokens": 10}
    )
    expect_schema: str | None = None
    expect_images: int | None = None
    echo_auth: bool = False
    """Put the received Authorization header into an error body (a hostile server)."""


def _fault_kind(reply: Reply) -> str | None:
    """What fault a scripted reply is, for the run's tally (``None``: a well-formed answer;
    off-schema JSON answers are not told apart from good ones here, so they are not counted)."""
    if reply.status != 200:
        return f"HTTP {reply.status}"
    if reply.body is not None:
        return "malformed or oversized body"
    if reply.delay_s > 0:
        return "slow reply"
    if isinstance(reply.content, str):
        return "non-JSON or fenced content"
    return None


class FakeOpenAIServer:
    """Scripted OpenAI-compatible server; use ``push`` to queue replies."""

    def __init__(self, model: str = "fake-vlm") -> None:
        self.model = model
        self.expected_key: str | None = None
        self.queue: list[Reply] = []
        self.requests: list[dict[str, Any]] = []
        self.headers: list[dict[str, str]] = []
        self.problems: list[str] = []
        self._lock = threading.Lock()
        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), self._handler_class())
        self.httpd.daemon_threads = True
        self.thread = threading.Thread(
            target=self.httpd.serve_forever, kwargs={"poll_interval": 0.01}, daemon=True
        )

    @property
    def base_url(self) -> str:
        return f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"

    def start(self) -> FakeOpenAIServer:
        self.thread.start()
        return self

    def stop(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()

    def push(self, *replies: Reply) -> None:
        with self._lock:
            self.queue.extend(replies)

    def answer(self, content: Any, **kw: Any) -> None:
        self.push(Reply(content=content, **kw))

    # -- request checks ---------------------------------------------------------------------
    def _check(
        self, path: str, headers: dict[str, str], body: dict[str, Any], reply: Reply | None
    ) -> None:
        p = self.problems
        if path != "/v1/chat/completions":
            p.append(f"path {path}")
        auth = headers.get("authorization")
        if self.expected_key is None:
            if auth is not None:
                p.append("Authorization header sent without a key")
        elif auth != f"Bearer {self.expected_key}":
            p.append("Authorization header wrong")
        if body.get("model") != self.model:
            p.append(f"model {body.get('model')!r}")
        for k in ("temperature", "max_tokens", "response_format"):
            if k not in body:
                p.append(f"missing {k}")
        msgs = body.get("messages")
        if not isinstance(msgs, list) or not msgs:
            p.append("messages missing")
            return
        n_images = 0
        for m in msgs:
            if m.get("role") not in ("system", "user", "assistant"):
                p.append(f"role {m.get('role')!r}")
            content = m.get("content")
            if isinstance(content, list):
                for part in content:
                    if part.get("type") == "image_url":
                        n_images += 1
                        url = part["image_url"]["url"]
                        prefix = "data:image/jpeg;base64,"
                        if not url.startswith(prefix):
                            p.append("image URL is not a JPEG data URL")
                            continue
                        raw = base64.b64decode(url[len(prefix) :], validate=True)
                        img = cv2.imdecode(np.frombuffer(raw, np.uint8), cv2.IMREAD_COLOR)
                        if not raw.startswith(b"\xff\xd8") or img is None:
                            p.append("image does not decode as JPEG")
                    elif part.get("type") != "text":
                        p.append(f"part type {part.get('type')!r}")
            elif not isinstance(content, str):
                p.append("content neither text nor parts")
        rf = body.get("response_format", {})
        if reply is not None and reply.expect_schema is not None:
            if rf.get("type") != "json_schema":
                p.append(f"response_format type {rf.get('type')!r}")
            else:
                js = rf.get("json_schema", {})
                if js.get("name") != reply.expect_schema or js.get("strict") is not True:
                    p.append(f"schema {js.get('name')!r}, expected {reply.expect_schema!r}")
                if not isinstance(js.get("schema"), dict) or js["schema"].get("type") != "object":
                    p.append("schema is not an object schema")
        if reply is not None and reply.expect_images is not None:
            # Count images in the first user message only (retries repeat it).
            first = next(m for m in msgs if m.get("role") == "user")
            n_first = (
                sum(
                    1
                    for part in first["content"]
                    if isinstance(part, dict) and part.get("type") == "image_url"
                )
                if isinstance(first["content"], list)
                else 0
            )
            if n_first != reply.expect_images:
                p.append(f"{n_first} images, expected {reply.expect_images}")

    def _handler_class(self) -> type[BaseHTTPRequestHandler]:
        server = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, format: str, *args: Any) -> None:
                pass

            def do_POST(self) -> None:
                length = int(self.headers.get("Content-Length", "0"))
                raw = self.rfile.read(length)
                headers = {k.lower(): v for k, v in self.headers.items()}
                with server._lock:
                    reply = server.queue.pop(0) if server.queue else None
                try:
                    body = json.loads(raw)
                except json.JSONDecodeError:
                    server.problems.append("request body is not JSON")
                    body = {}
                server.requests.append(body)
                server.headers.append(headers)
                server._check(self.path, headers, body, reply)
                if reply is None:
                    server.problems.append("script exhausted")
                    reply = Reply(status=500, body=b'{"error": {"message": "script exhausted"}}')
                kind = _fault_kind(reply)
                if kind is not None:
                    with server._lock:
                        _tally.add("server fault", kind)
                if reply.delay_s:
                    time.sleep(reply.delay_s)
                if reply.body is not None:
                    out = reply.body
                elif reply.status != 200:
                    msg = f"scripted {reply.status}"
                    if reply.echo_auth:
                        msg += f"; you sent {headers.get('authorization')}"
                    out = json.dumps({"error": {"message": msg}}).encode()
                else:
                    content = (
                        reply.content
                        if isinstance(reply.content, str)
                        else json.dumps(reply.content)
                    )
                    env: dict[str, Any] = {
                        "id": "x",
                        "object": "chat.completion",
                        "model": server.model,
                        "choices": [
                            {
                                "index": 0,
                                "message": {"role": "assistant", "content": content},
                                "finish_reason": "stop",
                            }
                        ],
                    }
                    if reply.usage is not None:
                        env["usage"] = reply.usage
                    out = json.dumps(env).encode()
                try:
                    self.send_response(reply.status)
                    self.send_header("Content-Type", "application/json")
                    self.send_header("Content-Length", str(len(out)))
                    for k, v in reply.headers.items():
                        self.send_header(k, v)
                    self.end_headers()
                    self.wfile.write(out)
                except (BrokenPipeError, ConnectionResetError):
                    pass  # the client gave up (timeout tests)

        return Handler
