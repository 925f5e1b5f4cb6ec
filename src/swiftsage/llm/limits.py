"""Client-side rate limits for one LLM config: calls at once, requests and tokens per minute,
and the pause a server's ``Retry-After`` imposes on every caller.

Tokens are counted when a request is sent, at an upper bound (every prompt character a
token, plus ``max_tokens``), and corrected to the reported usage when it returns, so the
minute's tokens never exceed the limit by more than one request's worth of guessing.
"""

from __future__ import annotations

import threading
import time
from collections import deque
from collections.abc import Callable
from dataclasses import dataclass

from swiftsage.llm.config import RateLimitConfig

WINDOW_S = 60.0


@dataclass
class _Sent:
    at: float
    tokens: int


class RateLimiter:
    """Blocks :meth:`acquire` until a request fits every limit; thread-safe.

    ``clock`` and ``sleep`` are the time source and the way to wait for it (tests pass a
    virtual clock); a wait for a free call slot is woken by :meth:`release` instead.
    """

    def __init__(
        self,
        config: RateLimitConfig,
        *,
        clock: Callable[[], float] = time.monotonic,
        sleep: Callable[[float], None] = time.sleep,
    ) -> None:
        self.config = config
        self._clock = clock
        self._sleep = sleep
        self._cond = threading.Condition()
        self._sent: deque[_Sent] = deque()  # the last minute's requests
        self._in_flight = 0
        self._paused_until = 0.0

    def acquire(self, tokens: int) -> _Sent:
        """Wait for room for one request of (at most) ``tokens`` tokens, and take it."""
        limit = self.config.max_in_flight
        while True:
            with self._cond:
                while limit is not None and self._in_flight >= limit:
                    self._cond.wait()
                now = self._clock()
                delay = self._delay(now, tokens)
                if delay <= 0:
                    sent = _Sent(now, tokens)
                    self._sent.append(sent)
                    self._in_flight += 1
                    return sent
            self._sleep(delay)

    def _delay(self, now: float, tokens: int) -> float:
        """Seconds until a request of ``tokens`` fits (0: now)."""
        while self._sent and self._sent[0].at <= now - WINDOW_S:
            self._sent.popleft()
        waits = [self._paused_until - now]
        rpm, tpm = self.config.requests_per_min, self.config.tokens_per_min
        if rpm is not None and len(self._sent) >= rpm:
            waits.append(self._sent[len(self._sent) - rpm].at + WINDOW_S - now)
        if tpm is not None and self._sent:  # alone in its minute, any request may go
            used = sum(s.tokens for s in self._sent)
            for sent in self._sent:  # wait until enough of the window has expired
                if used + tokens <= tpm:
                    break
                used -= sent.tokens
                waits.append(sent.at + WINDOW_S - now)
        return max(waits)

    def release(self, sent: _Sent, tokens: int | None) -> None:
        """The request is back: count its reported ``tokens`` (``None``: keep the guess)."""
        with self._cond:
            if tokens is not None:
                sent.tokens = tokens
            self._in_flight -= 1
            self._cond.notify()

    def pause(self, seconds: float) -> None:
        """Hold every request for ``seconds`` (a server's ``Retry-After``)."""
        with self._cond:
            self._paused_until = max(self._paused_until, self._clock() + seconds)

    @property
    def in_flight(self) -> int:
        with self._cond:
            return self._in_flight
