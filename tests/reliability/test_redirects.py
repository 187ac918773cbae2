"""The API key never follows a redirect and never crosses plain http:// to another host."""

from __future__ import annotations

from collections.abc import Callable
from http.server import BaseHTTPRequestHandler
from typing import Any, ClassVar

import _tally  # tests/_tally.py, loaded by the root conftest
import pytest

from sapnav_bt.core.errors import ModelServerError
from sapnav_bt.perception.openai import ChatClient, OpenAIConfig

CANARY = "sk-canary-redirect-0123456789"
SCHEMA: dict[str, Any] = {"type": "object", "properties": {"ok": {"type": "boolean"}}}


class _Target(BaseHTTPRequestHandler):
    """Where a hostile server redirects to: records every Authorization it receives."""

    seen: ClassVar[list[str]] = []

    def do_POST(self) -> None:
        _Target.seen.append(self.headers.get("Authorization", ""))
        self.send_response(200)
        self.end_headers()

    do_GET = do_POST  # noqa: N815

    def log_message(self, *args: Any) -> None:
        return None


@pytest.fixture
def servers(loopback: Callable[[type], str], monkeypatch: pytest.MonkeyPatch) -> tuple[str, str]:
    monkeypatch.setenv("CANARY_KEY", CANARY)
    _Target.seen.clear()
    target_url = loopback(_Target)

    class _Redirect(BaseHTTPRequestHandler):
        def do_POST(self) -> None:
            _tally.add("server fault", "redirect (307)")
            self.send_response(307)  # 307 keeps the method and body: the worst case
            self.send_header("Location", f"{target_url}/v1/chat/completions")
            self.end_headers()

        def log_message(self, *args: Any) -> None:
            return None

    return loopback(_Redirect), target_url


def _client(base: str, **kw: Any) -> ChatClient:
    cfg = OpenAIConfig(
        base_url=f"{base}/v1", model="m", api_key_env="CANARY_KEY", max_retries=0, **kw
    )
    return ChatClient(cfg, sleep=lambda s: None)


def test_a_redirect_is_refused_and_the_target_never_sees_the_key(
    servers: tuple[str, str],
) -> None:
    hostile, _target = servers
    with pytest.raises(
        ModelServerError, match=r"redirect to http://127\.0\.0\.1:\d+ refused"
    ) as info:
        _client(hostile).complete_json("q", [{"role": "user", "content": "hi"}], SCHEMA, "ok")
    assert CANARY not in str(info.value)
    assert _Target.seen == []  # the redirect was never followed


def test_plain_http_to_another_host_is_refused_unless_allowed(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setenv("CANARY_KEY", CANARY)
    with pytest.raises(ModelServerError, match="refusing to send the API key over plain http"):
        _client("http://192.0.2.1:9").complete_json("q", [], SCHEMA, "ok")
    # loopback and https are fine (the request then fails for its own reasons, after the check)
    from sapnav_bt.perception.openai.client import _safe_for_credentials

    assert _safe_for_credentials("http://127.0.0.1:8000/v1/chat/completions")
    assert _safe_for_credentials("http://localhost:8000/v1/chat/completions")
    assert _safe_for_credentials("http://[::1]:8000/v1/chat/completions")
    assert _safe_for_credentials("https://api.example.invalid/v1/chat/completions")
    assert not _safe_for_credentials("http://10.0.0.5:8000/v1/chat/completions")
