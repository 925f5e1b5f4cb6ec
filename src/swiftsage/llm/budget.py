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


class Budget:
    """Refuses a live call once ``max_tokens`` or ``max_usd`` has been reached.

    The call that crosses a limit completes (its tokens are already paid for); the next one
    raises :class:`BudgetExceeded`, so each worker overshoots by at most one call. With a
    ``ledger`` file the spending is shared by every process that opens the same file (the
    workers of one run) and survives a restart, so a resumed run keeps counting.
    """

    def __init__(
        self,
        max_tokens: int | None = None,
        max_usd: float | None = None,
        ledger: Path | None = None,
    ) -> None:
        self.max_tokens = max_tokens
        self.max_usd = max_usd
        self._db = SharedSqlite(Path(ledger), _SCHEMA) if ledger is not None else None
        self._spend = Spend()
        self._lock = threading.Lock()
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
        spent = self.spent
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
