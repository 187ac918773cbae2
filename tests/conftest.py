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


# -- run-time counts of what the reliability tests tried (tests/_tally.py) ------------------
import importlib.util  # noqa: E402
import sys  # noqa: E402
from pathlib import Path  # noqa: E402


def _load_tally() -> object:
    spec = importlib.util.spec_from_file_location("_tally", Path(__file__).with_name("_tally.py"))
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["_tally"] = module  # test modules `import _tally` (importlib import mode)
    spec.loader.exec_module(module)
    return module


_tally = sys.modules.get("_tally") or _load_tally()


def pytest_terminal_summary(terminalreporter: object) -> None:
    """Print what the reliability tests tried, as counted while they ran."""
    lines = _tally.summary_lines()  # type: ignore[attr-defined]
    if lines:
        write = terminalreporter.write_line  # type: ignore[attr-defined]
        write("reliability figures (counted in this run):")
        for line in lines:
            write(f"  {line}")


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
