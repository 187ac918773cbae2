"""Shared pytest configuration."""

from __future__ import annotations

import os

os.environ.setdefault("MPLBACKEND", "Agg")

# Property-based tests explore new inputs on every local run (that is how they find bugs); CI
# runs them derandomized so a submission's result does not depend on the draw.
from hypothesis import settings

settings.register_profile("ci", derandomize=True, print_blob=True)
if os.environ.get("CI"):
    settings.load_profile("ci")


# -- loopback HTTP servers for the model-server tests ---------------------------------------
import threading  # noqa: E402
from collections.abc import Callable, Iterator  # noqa: E402
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer  # noqa: E402

import pytest  # noqa: E402

_PROXY_VARS = ("http_proxy", "HTTP_PROXY", "https_proxy", "HTTPS_PROXY", "all_proxy", "ALL_PROXY")


@pytest.fixture
def loopback(monkeypatch: pytest.MonkeyPatch) -> Iterator[Callable[[type], str]]:
    """``loopback(Handler) -> "http://127.0.0.1:PORT"``: serve a handler on this machine for
    the test (proxy variables cleared, every server shut down afterwards)."""
    for var in _PROXY_VARS:
        monkeypatch.delenv(var, raising=False)
    servers: list[ThreadingHTTPServer] = []

    def serve(handler: type[BaseHTTPRequestHandler]) -> str:
        httpd = ThreadingHTTPServer(("127.0.0.1", 0), handler)
        httpd.daemon_threads = True
        threading.Thread(
            target=httpd.serve_forever, kwargs={"poll_interval": 0.01}, daemon=True
        ).start()
        servers.append(httpd)
        return f"http://127.0.0.1:{httpd.server_address[1]}"

    try:
        yield serve
    finally:
        for httpd in servers:
            httpd.shutdown()
            httpd.server_close()
