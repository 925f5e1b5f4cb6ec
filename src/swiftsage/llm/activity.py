"""What this process's LLM calls are doing right now, for progress displays."""

from __future__ import annotations

import threading
from dataclasses import dataclass

from swiftsage.llm.records import CallRecord


@dataclass(frozen=True)
class Activity:
    """Live calls so far (cache hits excluded): in flight now, finished, tokens, dollars."""

    in_flight: int = 0
    calls: int = 0
    tokens: int = 0
    usd: float = 0.0


class CallActivity:
    """Counters shared by every :class:`~swiftsage.llm.LLM` of the process; thread-safe."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._now = Activity()

    def started(self) -> None:
        with self._lock:
            now = self._now
            self._now = Activity(now.in_flight + 1, now.calls, now.tokens, now.usd)

    def finished(self, record: CallRecord | None) -> None:
        """A call ended: with its record, or ``None`` when it failed."""
        tokens = record.total_tokens if record else 0
        usd = (record.cost_usd or 0.0) if record else 0.0
        with self._lock:
            now = self._now
            self._now = Activity(
                now.in_flight - 1, now.calls + int(record is not None), now.tokens + tokens,
                now.usd + usd,
            )  # fmt: skip

    def snapshot(self) -> Activity:
        with self._lock:
            return self._now


ACTIVITY = CallActivity()
