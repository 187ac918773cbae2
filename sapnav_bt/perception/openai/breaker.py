"""A per-endpoint circuit breaker for the OpenAI-compatible client.

When a model server is down, every query of every episode would otherwise spend its full
retry budget (``max_retries`` attempts with backoff) before failing, so a benchmark of
thousands of episodes crawls and hammers a dead server.  The breaker stops that:

* **closed** (normal): requests go through; each query that still fails *after* the client's
  transport retries counts as one failure; a success resets the count;
* **open**: after ``failure_threshold`` consecutive failures the endpoint is not contacted for
  ``cooldown_s`` seconds; queries fail at once with ``ModelServerError("circuit open for
  <url>: N consecutive failures; retrying after T s")``.  The opening is logged once, at
  WARNING;
* **half-open**: after the cooldown one trial request is let through (others still fail
  fast); its success closes the breaker, its failure reopens it for another cooldown.

Only *transport* faults count (server down, timeouts, 429/5xx after retries): an off-schema
answer or a 4xx refusal means the server is up.

Sharing: a client has its own breaker unless it is given a :class:`BreakerPool`; clients
given the same pool share one breaker per endpoint URL (several VLM backends of one server,
successive episodes of a worker). A pool is an object passed in, never process-global, and
it refuses a second, different setting for one endpoint. Messages carry only the URL and
counts, never a key or a server's reply text.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Callable
from enum import StrEnum

from ...core.errors import ConfigError, ModelServerError

log = logging.getLogger(__name__)

DEFAULT_FAILURE_THRESHOLD = 5
"""Consecutive failed queries (after retries) that open a breaker."""
DEFAULT_COOLDOWN_S = 30.0
"""Seconds a breaker stays open before it lets one trial request through."""


class BreakerState(StrEnum):
    """The three states of a circuit breaker."""

    CLOSED = "closed"
    OPEN = "open"
    HALF_OPEN = "half_open"


class CircuitOpenError(ModelServerError):
    """A query was not sent because the endpoint's circuit breaker is open."""


class CircuitBreaker:
    """Counts consecutive failures of one endpoint and short-circuits it while open.

    ``clock`` is a monotonic time source (injectable for tests).  Thread-safe.
    """

    def __init__(
        self,
        url: str,
        *,
        failure_threshold: int = DEFAULT_FAILURE_THRESHOLD,
        cooldown_s: float = DEFAULT_COOLDOWN_S,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        if failure_threshold < 1:
            raise ValueError(f"failure_threshold must be >= 1, got {failure_threshold}")
        if not cooldown_s >= 0.0:
            raise ValueError(f"cooldown_s must be >= 0, got {cooldown_s}")
        self.url = url
        self.failure_threshold = int(failure_threshold)
        self.cooldown_s = float(cooldown_s)
        self._clock = clock
        self._lock = threading.Lock()
        self._state = BreakerState.CLOSED
        self._failures = 0
        self._opened_at = 0.0
        self._trial_in_flight = False
        self.openings = 0
        """How many times this breaker has opened (for reports and tests)."""
        self.rejected = 0
        """Queries refused without contacting the endpoint."""

    def __repr__(self) -> str:
        return (
            f"CircuitBreaker(url={self.url!r}, state={self.state.value}, failures={self._failures})"
        )

    @property
    def state(self) -> BreakerState:
        """The current state (an open breaker past its cooldown reads as half-open)."""
        with self._lock:
            return self._current()

    @property
    def consecutive_failures(self) -> int:
        """Failures since the last success."""
        with self._lock:
            return self._failures

    def _current(self) -> BreakerState:
        if self._state is BreakerState.OPEN and self._clock() - self._opened_at >= self.cooldown_s:
            self._state = BreakerState.HALF_OPEN
            self._trial_in_flight = False
        return self._state

    def before_request(self) -> None:
        """Call before contacting the endpoint; raises :class:`CircuitOpenError` when open."""
        with self._lock:
            state = self._current()
            if state is BreakerState.CLOSED:
                return
            if state is BreakerState.HALF_OPEN and not self._trial_in_flight:
                self._trial_in_flight = True
                log.info("%s: circuit half-open: sending one trial request", self.url)
                return
            self.rejected += 1
            left = max(0.0, self.cooldown_s - (self._clock() - self._opened_at))
            raise CircuitOpenError(
                f"circuit open for {self.url}: {self._failures} consecutive failures; "
                f"retrying after {left:.1f} s"
            )

    def record_success(self) -> None:
        """The endpoint answered: close the breaker and reset the count."""
        with self._lock:
            if self._state is not BreakerState.CLOSED:
                log.warning(
                    "%s: circuit closed: the endpoint answered again after %d failure(s)",
                    self.url,
                    self._failures,
                )
            self._state = BreakerState.CLOSED
            self._failures = 0
            self._trial_in_flight = False

    def record_failure(self) -> None:
        """A query failed after its retries: count it; open at the threshold or on a failed
        trial."""
        with self._lock:
            state = self._current()
            self._failures += 1
            reopen = state is BreakerState.HALF_OPEN
            if reopen or (
                state is BreakerState.CLOSED and self._failures >= self.failure_threshold
            ):
                self._state = BreakerState.OPEN
                self._opened_at = self._clock()
                self._trial_in_flight = False
                self.openings += 1
                log.warning(
                    "circuit open for %s: %d consecutive failures; no requests for %.1f s",
                    self.url,
                    self._failures,
                    self.cooldown_s,
                )

    def reset(self) -> None:
        """Back to closed with no failures (tests; an operator who fixed the server)."""
        with self._lock:
            self._state = BreakerState.CLOSED
            self._failures = 0
            self._trial_in_flight = False


class BreakerPool:
    """Circuit breakers by endpoint URL, for clients that should share them.

    Clients that talk to one server (several backends of one VLM endpoint, say) share its
    breaker when they are given the same pool; a client given no pool has a breaker of its
    own. A pool is an ordinary object — nothing is process-global — and asking it for a URL
    it already holds with other settings is an error rather than a silent first-caller-wins.
    """

    def __init__(self) -> None:
        self._breakers: dict[str, CircuitBreaker] = {}
        self._lock = threading.Lock()

    def get(
        self,
        url: str,
        *,
        failure_threshold: int = DEFAULT_FAILURE_THRESHOLD,
        cooldown_s: float = DEFAULT_COOLDOWN_S,
    ) -> CircuitBreaker:
        """The pool's breaker of ``url`` (created on first use with these settings)."""
        with self._lock:
            b = self._breakers.get(url)
            if b is None:
                b = CircuitBreaker(url, failure_threshold=failure_threshold, cooldown_s=cooldown_s)
                self._breakers[url] = b
            elif (b.failure_threshold, b.cooldown_s) != (failure_threshold, cooldown_s):
                raise ConfigError(
                    f"the breaker of {url} already exists with failure_threshold="
                    f"{b.failure_threshold}, cooldown_s={b.cooldown_s}; asked for "
                    f"{failure_threshold}, {cooldown_s} (use one setting per endpoint)"
                )
            return b

    def __len__(self) -> int:
        return len(self._breakers)

    def reset(self) -> None:
        """Close every breaker of the pool."""
        with self._lock:
            for b in self._breakers.values():
                b.reset()
