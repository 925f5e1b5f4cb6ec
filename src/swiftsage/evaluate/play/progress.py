"""The evaluation's progress: steps and episodes with an ETA, scores, and what the LLM is
doing; a bar on a terminal, a single line every ``line_every_s`` seconds elsewhere (logs)."""

from __future__ import annotations

import statistics
import sys
import time
from typing import TextIO

from tqdm.auto import tqdm

from swiftsage.llm.activity import ACTIVITY


class EvalProgress:
    """Steps played out of the run's step budget (each episode's step limit; an episode
    that ends early counts its unplayed steps as done), so tqdm's rate and ETA show from
    the first steps; episodes done, score, errors, LLM calls in flight, tokens per second
    and dollars spent by this run's live calls beside it."""

    def __init__(self, *, total_steps: int, done_steps: int, episodes: int, done: int,
                 agent: str, enabled: bool, refresh_s: float = 0.5, line_every_s: float = 30.0,
                 stream: TextIO | None = None) -> None:  # fmt: skip
        self.stream = stream if stream is not None else sys.stderr
        self.lines = enabled and not self.stream.isatty()  # logs get lines, not \r updates
        self.bar = tqdm(total=total_steps, initial=done_steps, desc=f"evaluate {agent}",
                        unit="step", disable=not enabled or self.lines, dynamic_ncols=True,
                        file=self.stream)  # fmt: skip
        self.agent = agent
        self.episodes, self.done = episodes, done
        self.steps, self.total_steps = done_steps, total_steps
        self.refresh_s, self.line_every_s = refresh_s, line_every_s
        self._base = ACTIVITY.snapshot()
        self._start = self._shown = self._lined = time.perf_counter()
        self._start_steps = done_steps

    def step(self, count: int = 1) -> None:
        self.steps += count
        self.bar.update(count)

    def episode_done(self, unplayed_steps: int = 0) -> None:
        """An episode ended; the steps its limit allowed but it did not play count as done."""
        self.done += 1
        self.step(unplayed_steps)

    def show(self, scores: list[int], errors: int, *, force: bool = False) -> None:
        """Refresh the figures, at most every ``refresh_s`` unless ``force``."""
        now = time.perf_counter()
        if not force and now - self._shown < self.refresh_s:
            return
        self._shown = now
        llm = ACTIVITY.snapshot()
        tokens = llm.tokens - self._base.tokens
        figures = {
            "episodes": f"{self.done}/{self.episodes}",
            "score": f"{statistics.mean(scores):.1f}" if scores else "-",
            "errors": errors,
            "in_flight": llm.in_flight,
            "tok_s": f"{tokens / max(now - self._start, 1e-9):,.0f}",
            "usd": f"{llm.usd - self._base.usd:.2f}",
        }
        self.bar.set_postfix(figures, refresh=True)
        if self.lines and (force or now - self._lined >= self.line_every_s):
            self._lined = now
            print(self.line(figures, now), file=self.stream, flush=True)

    def line(self, figures: dict[str, object], now: float) -> str:
        """One self-contained progress line (for logs)."""
        played = self.steps - self._start_steps
        rate = played / max(now - self._start, 1e-9)
        left = self.total_steps - self.steps
        eta = f"{left / rate / 60:.0f} min" if played and rate > 0 else "?"
        rest = ", ".join(f"{k} {v}" for k, v in figures.items())
        return f"evaluate {self.agent}: {self.steps}/{self.total_steps} steps, ETA ≤{eta}, {rest}"

    def close(self) -> None:
        self.bar.close()
