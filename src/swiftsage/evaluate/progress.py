"""The evaluation's progress bar: episodes and ETA, scores, and what the LLM is doing."""

from __future__ import annotations

import statistics
import time

from tqdm.auto import tqdm

from swiftsage.llm.activity import ACTIVITY


class EvalProgress:
    """Episodes done (tqdm's rate and ETA) with score, errors, LLM calls in flight,
    tokens per second and dollars spent by this run's live calls."""

    def __init__(self, *, total: int, done: int, agent: str, enabled: bool,
                 refresh_s: float = 0.5) -> None:  # fmt: skip
        self.bar = tqdm(total=total, initial=done, desc=f"evaluate {agent}", unit="ep",
                        disable=not enabled, dynamic_ncols=True)  # fmt: skip
        self.refresh_s = refresh_s
        self._base = ACTIVITY.snapshot()
        self._start = self._shown = time.perf_counter()

    def episode_done(self) -> None:
        self.bar.update(1)

    def show(self, scores: list[int], errors: int, *, force: bool = False) -> None:
        """Refresh the figures, at most every ``refresh_s`` unless ``force``."""
        now = time.perf_counter()
        if not force and now - self._shown < self.refresh_s:
            return
        self._shown = now
        llm = ACTIVITY.snapshot()
        tokens = llm.tokens - self._base.tokens
        self.bar.set_postfix(
            score=f"{statistics.mean(scores):.1f}" if scores else "-",
            errors=errors,
            in_flight=llm.in_flight,
            tok_s=f"{tokens / max(now - self._start, 1e-9):,.0f}",
            usd=f"{llm.usd - self._base.usd:.2f}",
            refresh=True,
        )

    def close(self) -> None:
        self.bar.close()
