"""The per-endpoint circuit breaker, against the loopback fake OpenAI server.

Proves: after ``failure_threshold`` failed queries no request reaches the server while the
breaker is open (requests counted server-side), the error says "circuit open" and names the
URL, the opening is logged once, a half-open trial after the cooldown closes it on success
and reopens it on failure, and off-schema answers or 4xx refusals do not count.
"""

from __future__ import annotations

import importlib.util
import logging
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from sapnav_bt.core.errors import ConfigError, ModelServerError
from sapnav_bt.perception.openai import ChatClient, OpenAIConfig
from sapnav_bt.perception.openai.breaker import (
    BreakerPool,
    BreakerState,
    CircuitBreaker,
    CircuitOpenError,
)


def _load_fake() -> Any:
    name = "fake_openai_server"
    if name in sys.modules:
        return sys.modules[name]
    path = Path(__file__).resolve().parents[1] / "perception" / f"{name}.py"
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


fake = _load_fake()
Reply = fake.Reply
SCHEMA: dict[str, Any] = {"type": "object", "properties": {"ok": {"type": "boolean"}}}
MSGS: list[dict[str, Any]] = [{"role": "user", "content": "hi"}]


@pytest.fixture
def server(monkeypatch: pytest.MonkeyPatch) -> Iterator[Any]:
    for var in ("http_proxy", "HTTP_PROXY", "https_proxy", "HTTPS_PROXY", "all_proxy", "ALL_PROXY"):
        monkeypatch.delenv(var, raising=False)
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    srv = fake.FakeOpenAIServer().start()
    try:
        yield srv
    finally:
        srv.stop()


def _client(
    server: Any, breaker: CircuitBreaker | None = None, pool: BreakerPool | None = None
) -> ChatClient:
    cfg = OpenAIConfig(
        base_url=server.base_url,
        model=server.model,
        timeout_s=0.5,
        max_retries=1,
        backoff_initial_s=0.0,
        backoff_max_s=0.0,
        max_schema_retries=0,
    )
    return ChatClient(cfg, breaker=breaker, breakers=pool, sleep=lambda s: None)


def _ask(client: ChatClient) -> dict[str, Any]:
    data, _ = client.complete_json("q", MSGS, SCHEMA, "ok")
    return data


def _fail_500(n: int) -> list[Any]:
    return [Reply(status=500) for _ in range(n)]


def test_opens_after_threshold_and_stops_sending(
    server: Any, caplog: pytest.LogCaptureFixture
) -> None:
    breaker = CircuitBreaker(server.base_url + "/chat/completions", failure_threshold=3)
    client = _client(server, breaker)
    server.push(*_fail_500(3 * 2))  # 3 queries × (1 + max_retries) attempts
    caplog.set_level(logging.WARNING)
    for _ in range(3):
        with pytest.raises(ModelServerError, match=r"failed within its deadline_s=.*\(2 attempt"):
            _ask(client)
    assert len(server.requests) == 6
    assert breaker.state is BreakerState.OPEN and breaker.openings == 1
    for _ in range(20):
        with pytest.raises(CircuitOpenError, match=r"circuit open for http://127\.0\.0\.1") as ei:
            _ask(client)
        assert "3 consecutive failures; retrying after" in str(ei.value)
    assert len(server.requests) == 6, "requests reached the server while the circuit was open"
    assert breaker.rejected == 20
    opened = [r for r in caplog.records if "circuit open for" in r.getMessage()]
    assert len(opened) == 1, "the opening is logged exactly once"
    assert not server.problems


def test_half_open_trial_success_closes(server: Any) -> None:
    breaker = CircuitBreaker(
        server.base_url + "/chat/completions", failure_threshold=2, cooldown_s=0.05
    )
    client = _client(server, breaker)
    server.push(*_fail_500(4))
    for _ in range(2):
        with pytest.raises(ModelServerError):
            _ask(client)
    with pytest.raises(CircuitOpenError):
        _ask(client)
    time.sleep(0.08)
    assert breaker.state is BreakerState.HALF_OPEN
    server.answer({"ok": True})
    assert _ask(client) == {"ok": True}
    assert breaker.state.value == "closed" and breaker.consecutive_failures == 0
    server.answer({"ok": False})
    assert _ask(client) == {"ok": False}
    assert len(server.requests) == 6
    assert not server.problems


def test_half_open_trial_failure_reopens(server: Any) -> None:
    breaker = CircuitBreaker(
        server.base_url + "/chat/completions", failure_threshold=1, cooldown_s=0.05
    )
    client = _client(server, breaker)
    server.push(*_fail_500(4))
    with pytest.raises(ModelServerError):
        _ask(client)
    assert breaker.state is BreakerState.OPEN
    time.sleep(0.08)
    with pytest.raises(ModelServerError, match="failed within its deadline"):
        _ask(client)  # the trial is sent and fails
    assert breaker.state is BreakerState.OPEN and breaker.openings == 2
    with pytest.raises(CircuitOpenError):
        _ask(client)
    assert len(server.requests) == 4
    assert not server.problems


def test_only_one_trial_while_half_open() -> None:
    now = [0.0]
    b = CircuitBreaker("http://x/v1/chat/completions", failure_threshold=1, cooldown_s=10.0,
                       clock=lambda: now[0])  # fmt: skip
    b.record_failure()
    with pytest.raises(CircuitOpenError, match=r"retrying after 10\.0 s"):
        b.before_request()
    now[0] = 10.0
    b.before_request()  # the trial
    with pytest.raises(CircuitOpenError):
        b.before_request()  # a second caller while the trial is in flight
    b.record_success()
    b.before_request()
    assert b.state is BreakerState.CLOSED


def test_answer_faults_and_refusals_do_not_open(server: Any) -> None:
    breaker = CircuitBreaker(server.base_url + "/chat/completions", failure_threshold=1)
    client = _client(server, breaker)
    server.push(Reply(content="not json"), Reply(status=400), Reply(content={"ok": True}))
    with pytest.raises(ModelServerError, match="no valid answer"):
        _ask(client)
    with pytest.raises(ModelServerError, match="not retried"):
        _ask(client)
    assert breaker.state is BreakerState.CLOSED
    assert _ask(client) == {"ok": True}
    assert not server.problems


def test_a_pool_shares_one_breaker_per_url(server: Any) -> None:
    pool = BreakerPool()
    a = _client(server, pool=pool)
    b = _client(server, pool=pool)
    assert a.breaker is b.breaker is pool.get(a.config.chat_url)
    assert pool.get("http://other/v1/chat/completions") is not a.breaker
    assert _client(server).breaker is not a.breaker  # no pool: a breaker of its own
    with pytest.raises(ConfigError, match="already exists with failure_threshold=5"):
        pool.get(a.config.chat_url, failure_threshold=2)
    # five failures through two different clients open the shared breaker
    server.push(*_fail_500(10))
    for i in range(5):
        with pytest.raises(ModelServerError):
            _ask(a if i % 2 else b)
    with pytest.raises(CircuitOpenError):
        _ask(a)
    with pytest.raises(CircuitOpenError):
        _ask(b)
    assert len(server.requests) == 10


def test_bad_settings_rejected() -> None:
    with pytest.raises(ValueError, match="failure_threshold"):
        CircuitBreaker("u", failure_threshold=0)
    with pytest.raises(ValueError, match="cooldown_s"):
        CircuitBreaker("u", cooldown_s=float("nan"))
