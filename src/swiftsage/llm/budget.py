"""The run's spending limit on live LLM calls (tokens and dollars)."""

from __future__ import annotations

import logging
import threading
from dataclasses import dataclass
from pathlib import Path

from swiftsage.llm.errors import BudgetExceeded
from swiftsage.llm.records import CallRecord
from swiftsage.llm.sqlite import SharedSqlite

log = logging.getLogger(__name__)

_SCHEMA = """
CREATE TABLE IF NOT EXISTS spend (
    id INTEGER PRIMARY KEY CHECK (id = 0),
    tokens INTEGER NOT NULL,
    usd REAL NOT NULL,
    calls INTEGER NOT NULL,
    unpriced_calls INTEGER NOT NULL
);
INSERT OR IGNORE INTO spend VALUES (0, 0, 0.0, 0, 0);
"""


@dataclass(frozen=True)
class Spend:
    """What live calls have spent so far (cache hits spend nothing)."""

    tokens: int = 0
    usd: float = 0.0
    calls: int = 0
    unpriced_calls: int = 0  # calls whose model has no price: not counted in ``usd``


@dataclass
class Reservation:
    """An admitted call's upper bound on what it may spend, held until it settles."""

    tokens: int
    usd: float


class Budget:
    """Refuses a live call once ``max_tokens`` or ``max_usd`` has been reached.

    The call that crosses a limit completes (its tokens are already paid for); the next one
    raises :class:`BudgetExceeded`. With many calls in flight, :meth:`admit` lets a call
    start only while what is spent plus the upper bounds of the calls in flight stays under
    the limits (else it waits for one of them), so a process still overshoots by at most
    one call. With a ``ledger`` file the spending is shared by every process that opens the
    same file (the workers of one run) and survives a restart, so a resumed run keeps
    counting; each process then overshoots by at most one call.
    """

    def __init__(
        self,
        max_tokens: int | None = None,
        max_usd: float | None = None,
        ledger: Path | None = None,
    ) -> None:
        self.max_tokens = max_tokens
        self.max_usd = max_usd
        self._db = None
        if ledger is not None:
            self._db = SharedSqlite(Path(ledger), _SCHEMA, moved_by="the Budget's ledger path")
        self._spend = Spend()
        self._lock = threading.Lock()
        self._settled = threading.Condition()
        self._held = Reservation(0, 0.0)  # the reservations of the calls in flight
        self._warned_unpriced = False

    @property
    def spent(self) -> Spend:
        if self._db is None:
            with self._lock:
                return self._spend
        row = self._db.connect().execute(
            "SELECT tokens, usd, calls, unpriced_calls FROM spend WHERE id = 0"
        )
        return Spend(*row.fetchone())

    def check(self) -> None:
        """Raise :class:`BudgetExceeded` when a limit has been reached."""
        self._check(self.spent)

    def admit(self, tokens: int, usd: float) -> Reservation:
        """Let a call that spends at most ``tokens`` and ``usd`` start, or raise
        :class:`BudgetExceeded`; waits while the calls in flight might reach a limit."""
        with self._settled:
            while True:
                spent = self.spent
                self._check(spent)
                if not self._may_reach(spent):
                    break
                self._settled.wait()
            held = self._held
            self._held = Reservation(held.tokens + tokens, held.usd + usd)
            return Reservation(tokens, usd)

    def settle(self, reservation: Reservation, record: CallRecord | None) -> None:
        """An admitted call ended: charge its ``record`` (``None``: it spent nothing)."""
        if record is not None:
            self.charge(record)
        with self._settled:
            held = self._held
            self._held = Reservation(held.tokens - reservation.tokens,
                                     held.usd - reservation.usd)  # fmt: skip
            self._settled.notify_all()

    def _may_reach(self, spent: Spend) -> bool:
        """Whether the calls in flight, at their bounds, might take ``spent`` to a limit."""
        held = self._held
        tokens = self.max_tokens is not None and spent.tokens + held.tokens >= self.max_tokens
        usd = self.max_usd is not None and held.usd > 0 and spent.usd + held.usd >= self.max_usd
        return tokens or usd

    def _check(self, spent: Spend) -> None:
        reached = []
        if self.max_tokens is not None and spent.tokens >= self.max_tokens:
            reached.append(f"{spent.tokens:,} tokens of llm.budget.max_tokens={self.max_tokens:,}")
        if self.max_usd is not None and spent.usd >= self.max_usd:
            reached.append(f"${spent.usd:.4f} of llm.budget.max_usd={self.max_usd}")
        if reached:
            raise BudgetExceeded(
                f"LLM budget reached after {spent.calls} live calls ({'; '.join(reached)}): "
                "stopping; everything recorded so far is kept, and rerunning with a larger "
                "budget resumes (cached calls replay for free)",
                tokens=spent.tokens,
                usd=spent.usd,
            )

    def charge(self, record: CallRecord) -> None:
        """Count a live call's tokens and cost."""
        usd = record.cost_usd or 0.0
        unpriced = int(record.cost_usd is None)
        if unpriced and self.max_usd is not None and not self._warned_unpriced:
            self._warned_unpriced = True
            log.warning(
                "model %s has no price in litellm's map: llm.budget.max_usd cannot count its "
                "calls (llm.budget.max_tokens still applies)",
                record.model,
            )
        if self._db is None:
            with self._lock:
                s = self._spend
                self._spend = Spend(
                    s.tokens + record.total_tokens,
                    s.usd + usd,
                    s.calls + 1,
                    s.unpriced_calls + unpriced,
                )
            return
        self._db.connect().execute(
            "UPDATE spend SET tokens = tokens + ?, usd = usd + ?, calls = calls + 1, "
            "unpriced_calls = unpriced_calls + ? WHERE id = 0",
            (record.total_tokens, usd, unpriced),
        )
