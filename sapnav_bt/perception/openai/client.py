"""A small, standard-library-only client for OpenAI-compatible ``/chat/completions`` endpoints.

Why not the ``openai`` package: the framework must run against vLLM, SGLang, Ollama or OpenAI
with nothing extra installed, and the few things it needs (JSON-schema structured output,
timeouts, retries with backoff, a hard cap on reply size, never leaking the API key) are easier
to guarantee in ~300 lines we own than through a third-party client's options.

Two kinds of retry, counted separately:

- *transport* faults (HTTP 429, 5xx, 408, timeouts, refused / reset connections) are retried up
  to ``max_retries`` times with exponential backoff and jitter, honouring ``Retry-After``;
- *answer* faults (content that is not a JSON object, or that the caller's validator rejects)
  are re-asked up to ``max_schema_retries`` times, appending the bad reply and a short
  correction to the conversation.

Key handling: the API key is read from ``os.environ[config.api_key_env]`` when a request is
built, put only into that request's ``Authorization`` header, and never stored, logged or
formatted into a message; any text taken from a server reply is additionally scrubbed of it.
"""

from __future__ import annotations

import email.utils
import http.client
import ipaddress
import json
import logging
import os
import random
import re
import time
import urllib.error
import urllib.parse
import urllib.request
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from email.message import Message
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from ...core.errors import ModelServerError, format_pydantic_error
from .breaker import BreakerPool, CircuitBreaker

log = logging.getLogger(__name__)

_ERROR_SNIPPET = 300
"""How many characters of a server's error text go into an exception message."""

_FENCE = re.compile(r"^\s*```(?:json|JSON)?\s*\n?(.*?)\n?\s*```\s*$", re.DOTALL)
_THINK = re.compile(r"<think>.*?</think>", re.DOTALL)


class OpenAIConfig(BaseModel):
    """Settings of the OpenAI-compatible VLM backend (``perception.openai`` in the YAML config).

    The API key itself is deliberately not a field: only the *name* of the environment variable
    holding it is configured, so configs, reprs and logs can never contain it.
    """

    model_config = ConfigDict(frozen=True, extra="forbid", allow_inf_nan=False)

    base_url: str = Field("http://localhost:8000/v1", min_length=1)
    """Endpoint root; requests go to ``{base_url}/chat/completions``."""
    model: str = Field(min_length=1)
    """Model name as the server knows it (e.g. ``Qwen/Qwen2.5-VL-7B-Instruct``)."""
    api_key_env: str = Field("OPENAI_API_KEY", min_length=1)
    """Environment variable read at request time; unset or empty → no Authorization header."""
    timeout_s: float = Field(30.0, gt=0.0)
    """Socket timeout of one HTTP attempt (connect and each read)."""
    deadline_s: float = Field(120.0, gt=0.0)
    """Wall-clock limit of one query, everything included: connect, every read, every retry
    and backoff, every schema re-ask. A server that trickles bytes or hangs cannot hold a
    query longer than this."""
    max_retries: int = Field(4, ge=0)
    """Retries of transport faults (429, 5xx, timeouts, refused / reset connections)."""
    backoff_initial_s: float = Field(0.5, ge=0.0)
    """First backoff delay; doubles per retry, with jitter."""
    backoff_max_s: float = Field(8.0, ge=0.0)
    """Cap of one backoff delay, ``Retry-After`` included."""
    max_schema_retries: int = Field(2, ge=0)
    """Re-asks after a reply that is not valid JSON or does not match the answer schema."""
    temperature: float = Field(0.0, ge=0.0, le=2.0)
    max_tokens: int = Field(512, gt=0)
    image_max_side: int = Field(768, ge=32, le=8192)
    """Images are downscaled so their longer side is at most this (panoramas: twice this)."""
    jpeg_quality: int = Field(85, ge=1, le=100)
    use_json_schema: bool = True
    """True: ``response_format`` carries the strict JSON schema; False: ``json_object`` mode
    with the schema spelled out in the prompt (for servers without guided decoding)."""
    max_response_bytes: int = Field(1_000_000, ge=1024)
    """Replies larger than this are refused (a runaway or hostile server)."""
    allow_insecure_http: bool = False
    """Send the API key over plain ``http://`` to a host that is not this machine. Off by
    default: anyone on the path would read the key. Loopback hosts are always allowed."""

    @field_validator("base_url")
    @classmethod
    def _url(cls, v: str) -> str:
        if not v.startswith(("http://", "https://")):
            raise ValueError(f"base_url must start with http:// or https://, got {v!r}")
        return v.rstrip("/")

    @property
    def chat_url(self) -> str:
        """The full ``/chat/completions`` URL."""
        return f"{self.base_url}/chat/completions"


@dataclass(frozen=True)
class Usage:
    """Token usage a server reported for one or more replies (0 when it reported none)."""

    prompt_tokens: int = 0
    completion_tokens: int = 0

    def __add__(self, other: Usage) -> Usage:
        return Usage(
            self.prompt_tokens + other.prompt_tokens,
            self.completion_tokens + other.completion_tokens,
        )


class AnswerRejectedError(ValueError):
    """Raised by a caller's validator: the reply parsed but is off-schema; ask again."""


UsageCallback = Callable[[str, Usage], None]
Validator = Callable[[dict[str, Any]], object]


class _RetryableError(Exception):
    """A transport fault worth retrying; ``retry_after`` is the server's hint in seconds."""

    def __init__(self, description: str, retry_after: float | None = None) -> None:
        super().__init__(description)
        self.retry_after = retry_after


class _BadAnswerError(Exception):
    """The reply's content is not a usable answer; ``content`` is echoed back when re-asking."""

    def __init__(self, description: str, content: str) -> None:
        super().__init__(description)
        self.content = content


def _retry_after(headers: Message | Mapping[str, str] | None) -> float | None:
    """Seconds from a ``Retry-After`` header (delta-seconds or an HTTP date), if present."""
    if headers is None:
        return None
    raw = headers.get("Retry-After")
    if not raw:
        return None
    raw = raw.strip()
    try:
        return max(0.0, float(raw))
    except ValueError:
        pass
    try:
        when = email.utils.parsedate_to_datetime(raw)
    except (TypeError, ValueError):
        return None
    return max(0.0, when.timestamp() - time.time())


def _strip_fences(text: str) -> str:
    """Drop ``<think>`` blocks and Markdown code fences some servers wrap JSON in."""
    text = _THINK.sub("", text).strip()
    m = _FENCE.match(text)
    return m.group(1).strip() if m else text


def _content_text(content: Any) -> str:
    """The message content as text (a string, or a list of ``{"type": "text"}`` parts)."""
    if isinstance(content, str):
        return content
    if isinstance(content, list):
        return "".join(
            str(p.get("text", "")) for p in content if isinstance(p, dict) and "text" in p
        )
    raise TypeError(f"message content is {type(content).__name__}, not text")


class _RedirectRefusedError(Exception):
    """A server answered with a redirect; the client does not follow redirects."""


class _RefuseRedirects(urllib.request.HTTPRedirectHandler):
    """Refuse every redirect: a chat-completions endpoint has no reason to redirect a POST,
    and following one could hand the request (and its key) to another host."""

    def redirect_request(
        self,
        req: urllib.request.Request,
        fp: Any,
        code: int,
        msg: str,
        headers: Any,
        newurl: str,
    ) -> urllib.request.Request | None:
        target = urllib.parse.urlsplit(newurl)
        raise _RedirectRefusedError(
            f"HTTP {code} redirect to {target.scheme}://{target.netloc} refused (the client "
            "never follows redirects, so the API key is never sent elsewhere); point base_url "
            "at the final address"
        )


def _safe_for_credentials(url: str) -> bool:
    """``https://``, or plain ``http://`` to this machine (loopback)."""
    parts = urllib.parse.urlsplit(url)
    if parts.scheme == "https":
        return True
    host = (parts.hostname or "").lower()
    if host == "localhost" or host.endswith(".localhost") or host == "::1":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


class ChatClient:
    """POSTs chat completions and returns validated JSON answers (see the module docstring)."""

    def __init__(
        self,
        config: OpenAIConfig,
        *,
        on_usage: UsageCallback | None = None,
        rng: random.Random | None = None,
        sleep: Callable[[float], None] = time.sleep,
        breaker: CircuitBreaker | None = None,
        breakers: BreakerPool | None = None,
    ) -> None:
        self.config = config
        # The client's own breaker, or the endpoint's breaker of a pool shared with other
        # clients (breaker.py); nothing process-global.
        if breaker is not None:
            self.breaker = breaker
        elif breakers is not None:
            self.breaker = breakers.get(config.chat_url)
        else:
            self.breaker = CircuitBreaker(config.chat_url)
        self.on_usage = on_usage
        self._rng = rng if rng is not None else random.Random()
        self._deadline: float | None = None
        self._sleep = sleep
        # The default handlers stay (environment proxies included): a remote API may need one.
        # Redirects are refused: the key must never follow one to another host.
        self._opener = urllib.request.build_opener(_RefuseRedirects())

    def __repr__(self) -> str:
        return f"ChatClient(url={self.config.chat_url!r}, model={self.config.model!r})"

    # -- secrets --------------------------------------------------------------------------
    def _api_key(self) -> str | None:
        key = os.environ.get(self.config.api_key_env, "")
        return key or None

    def _scrub(self, text: str) -> str:
        """Remove the API key from text that came from outside (a server may echo it)."""
        key = self._api_key()
        if key and key in text:
            text = text.replace(key, "***")
        return text

    def _remaining(self) -> float:
        """Seconds left of this query's deadline (``deadline_s`` when no query is running)."""
        if self._deadline is None:
            return self.config.deadline_s
        return self._deadline - time.monotonic()

    def _check_deadline(self, query: str = "") -> None:
        if self._remaining() <= 0.0:
            raise ModelServerError(
                f"{self.config.chat_url}: query {query!r} gave up after its deadline_s="
                f"{self.config.deadline_s:g} s (connect, reads, retries and re-asks together)"
            )

    # -- one HTTP attempt -----------------------------------------------------------------
    def _post(self, body: bytes) -> dict[str, Any]:
        """One POST: the decoded envelope, or ``_RetryableError`` / ``ModelServerError``."""
        url = self.config.chat_url
        req = urllib.request.Request(url, data=body, method="POST")
        req.add_header("Content-Type", "application/json")
        req.add_header("Accept", "application/json")
        key = self._api_key()
        if key:
            if not self.config.allow_insecure_http and not _safe_for_credentials(url):
                raise ModelServerError(
                    f"{url}: refusing to send the API key over plain http:// to a host that is "
                    "not this machine (use https://, or set allow_insecure_http: true)"
                )
            # never forwarded to a redirect target, should a redirect ever be followed
            req.add_unredirected_header("Authorization", f"Bearer {key}")
        del key
        limit = self.config.max_response_bytes
        timeout = max(0.05, min(self.config.timeout_s, self._remaining()))
        try:
            with self._opener.open(req, timeout=timeout) as resp:
                chunks: list[bytes] = []
                got = 0
                while got <= limit:  # chunk by chunk, so a trickle cannot outlast the deadline
                    chunk = resp.read1(65536)
                    if not chunk:
                        break
                    chunks.append(chunk)
                    got += len(chunk)
                    if self._remaining() <= 0.0:
                        raise TimeoutError(f"deadline_s={self.config.deadline_s:g} s reached")
                raw = b"".join(chunks)
        except _RedirectRefusedError as exc:
            raise ModelServerError(f"{url}: {exc}") from None
        except urllib.error.HTTPError as exc:
            detail = self._error_detail(exc)
            status = exc.code
            exc.close()
            if status == 429 or status == 408 or status >= 500:
                raise _RetryableError(
                    f"HTTP {status}: {detail}", _retry_after(exc.headers)
                ) from None
            raise ModelServerError(
                f"{url}: HTTP {status} (not retried): {detail}"
                + (" — check the API key variable" if status in (401, 403) else "")
            ) from None
        except TimeoutError as exc:
            raise _RetryableError(
                f"timed out after {self.config.timeout_s:g} s ({exc!r})"
            ) from None
        except urllib.error.URLError as exc:
            reason = exc.reason
            if isinstance(reason, TimeoutError):
                raise _RetryableError(f"timed out after {self.config.timeout_s:g} s") from None
            if isinstance(reason, OSError):
                raise _RetryableError(f"connection failed: {reason!r}") from None
            raise ModelServerError(f"{url}: request failed: {self._scrub(str(reason))}") from None
        except (http.client.HTTPException, ConnectionError, OSError) as exc:
            raise _RetryableError(f"connection failed: {exc!r}") from None
        if len(raw) > limit:
            raise ModelServerError(
                f"{url}: reply larger than max_response_bytes={limit} bytes; refused"
            )
        try:
            envelope = json.loads(raw.decode("utf-8"))
        except (UnicodeDecodeError, json.JSONDecodeError) as exc:
            raise _RetryableError(f"reply body is not JSON ({exc.__class__.__name__})") from None
        if not isinstance(envelope, dict):
            raise _RetryableError("reply body is not a JSON object")
        return envelope

    def _error_detail(self, exc: urllib.error.HTTPError) -> str:
        """The server's error message, truncated and scrubbed."""
        try:
            raw = exc.read(16_384).decode("utf-8", "replace")
        except Exception:  # the body is a courtesy; never let reading it mask the status
            raw = ""
        text = raw
        try:
            data = json.loads(raw)
            err = data.get("error", data) if isinstance(data, dict) else data
            if isinstance(err, dict):
                text = str(err.get("message", err))
            elif isinstance(err, str):
                text = err
        except (json.JSONDecodeError, AttributeError):
            pass
        text = self._scrub(" ".join(text.split()) or str(exc.reason))
        if len(text) > _ERROR_SNIPPET:
            text = text[:_ERROR_SNIPPET] + "…"
        return text

    def _backoff(self, attempt: int, retry_after: float | None) -> float:
        cap = self.config.backoff_max_s
        if retry_after is not None:
            return min(retry_after, cap)
        base = min(cap, self.config.backoff_initial_s * (2.0**attempt))
        return base * (0.5 + 0.5 * self._rng.random())

    def _post_with_retries(self, query: str, body: bytes) -> dict[str, Any]:
        """POST with transport retries; ``ModelServerError`` once they are spent."""
        attempts = self.config.max_retries + 1
        last = ""
        self.breaker.before_request()  # CircuitOpenError: the endpoint is not contacted
        for attempt in range(attempts):
            if self._remaining() <= 0.0:
                last = last or "no time left"
                break
            try:
                envelope = self._post(body)
                self.breaker.record_success()
                return envelope
            except ModelServerError:
                self.breaker.record_success()  # refused or oversized: the server is up
                raise
            except _RetryableError as fault:
                last = str(fault)
                if attempt + 1 >= attempts:
                    break
                delay = self._backoff(attempt, fault.retry_after)
                if delay >= self._remaining():
                    last += f" (no retry: the {self.config.deadline_s:g} s deadline is near)"
                    break
                log.warning(
                    "%s: query %r attempt %d/%d failed (%s); retrying in %.2f s",
                    self.config.chat_url,
                    query,
                    attempt + 1,
                    attempts,
                    last,
                    delay,
                )
                self._sleep(delay)
            except Exception:
                self.breaker.record_failure()  # never leave a half-open trial dangling
                raise
        self.breaker.record_failure()
        raise ModelServerError(
            f"{self.config.chat_url}: query {query!r} failed within its deadline_s="
            f"{self.config.deadline_s:g} s ({attempts} attempt(s) allowed); last failure: {last}"
        )

    # -- reply parsing --------------------------------------------------------------------
    def _answer(self, envelope: dict[str, Any]) -> tuple[str, dict[str, Any]]:
        """The first choice's content and its JSON object; ``_BadAnswerError`` when unusable."""
        try:
            message = envelope["choices"][0]["message"]
            text = _content_text(message.get("content"))
        except (KeyError, IndexError, TypeError, AttributeError) as exc:
            raise _BadAnswerError(
                f"reply has no choices[0].message.content ({exc!r})", ""
            ) from None
        cleaned = _strip_fences(text)
        try:
            data = json.loads(cleaned)
        except json.JSONDecodeError as exc:
            raise _BadAnswerError(
                f"content is not valid JSON: {exc.msg} at {exc.pos}", text
            ) from None
        if not isinstance(data, dict):
            raise _BadAnswerError(f"content is a JSON {type(data).__name__}, not an object", text)
        return text, data

    @staticmethod
    def _usage(envelope: dict[str, Any]) -> Usage:
        u = envelope.get("usage")
        if not isinstance(u, dict):
            return Usage()
        try:
            return Usage(int(u.get("prompt_tokens") or 0), int(u.get("completion_tokens") or 0))
        except (TypeError, ValueError):
            return Usage()

    # -- public ---------------------------------------------------------------------------
    def response_format(self, schema: dict[str, Any], schema_name: str) -> dict[str, Any]:
        """The ``response_format`` field for this config."""
        if self.config.use_json_schema:
            return {
                "type": "json_schema",
                "json_schema": {"name": schema_name, "schema": schema, "strict": True},
            }
        return {"type": "json_object"}

    def complete_json(
        self,
        query: str,
        messages: list[dict[str, Any]],
        schema: dict[str, Any],
        schema_name: str,
        *,
        validate: Validator | None = None,
    ) -> tuple[dict[str, Any], Usage]:
        """Ask, and return the answer's JSON object with the usage summed over all replies.

        ``query`` names the question in logs, errors and the usage callback. ``validate`` (if
        given) is called with the parsed object; a pydantic ``ValidationError`` or
        :class:`AnswerRejectedError` from it means off-schema: the model is re-asked up to
        ``max_schema_retries`` times. Any other exception propagates unchanged.

        Raises ``ModelServerError`` when the server cannot be reached, refuses the request, or
        keeps answering off-schema.
        """
        self._deadline = time.monotonic() + self.config.deadline_s
        convo = list(messages)
        total = Usage()
        tries = self.config.max_schema_retries + 1
        problem = ""
        for attempt in range(tries):
            if attempt:
                self._check_deadline(query)
            payload = {
                "model": self.config.model,
                "messages": convo,
                "temperature": self.config.temperature,
                "max_tokens": self.config.max_tokens,
                "response_format": self.response_format(schema, schema_name),
            }
            envelope = self._post_with_retries(query, json.dumps(payload).encode("utf-8"))
            usage = self._usage(envelope)
            total = total + usage
            if self.on_usage is not None and (usage.prompt_tokens or usage.completion_tokens):
                self.on_usage(query, usage)
            try:
                text, data = self._answer(envelope)
                if validate is not None:
                    try:
                        validate(data)
                    except ValidationError as exc:
                        raise _BadAnswerError(format_pydantic_error(exc), text) from None
                    except AnswerRejectedError as exc:
                        raise _BadAnswerError(str(exc), text) from None
                return data, total
            except _BadAnswerError as bad:
                problem = self._scrub(str(bad))
                log.warning(
                    "%s: query %r answer %d/%d off-schema: %s",
                    self.config.chat_url,
                    query,
                    attempt + 1,
                    tries,
                    problem,
                )
                if attempt + 1 < tries:
                    convo = [
                        *convo,
                        {"role": "assistant", "content": bad.content[:4000] or "(empty)"},
                        {
                            "role": "user",
                            "content": (
                                f"That reply was invalid: {problem}. Reply again with only a "
                                f"JSON object that matches the '{schema_name}' schema."
                            ),
                        },
                    ]
        raise ModelServerError(
            f"{self.config.chat_url}: query {query!r}: no valid answer after {tries} "
            f"attempt(s); last problem: {problem[:_ERROR_SNIPPET]}"
        )
