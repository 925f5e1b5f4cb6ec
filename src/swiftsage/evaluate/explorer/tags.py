"""Failure tags: what went wrong in an episode, computed from its record alone.

Each rule reads an :class:`EpisodeRecord` (and the run's step limit) and yields at most
one :class:`Tag`, with the step it points at (1-based, ``None`` for the whole episode):

- ``fatal_focus``: a step's score turned negative (ScienceWorld's −100, which focusing on
  the wrong object causes); the tag points at the first such step.
- ``loop``: a cycle of 1..``loop_max_period`` executed actions played
  ``loop_min_repeats`` times in a row, each repeat earning no reward.
- ``invalid_streak``: ``invalid_streak`` consecutive steps whose observation contains an
  ``invalid_phrases`` entry (the simulator rejected the action).
- ``step_limit``: a trial played the whole step limit without reaching 100.
- ``budget_stop``: the error or the agent's end reason contains a ``budget_phrases`` entry.
- ``ambiguity``: the simulator asked an "Ambiguous request" question that was answered.
- ``error``: the episode ended in an error.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from swiftsage.evaluate.config import ExplorerConfig
from swiftsage.evaluate.play.records import EpisodeRecord, StepLog

TAG_LABELS = {
    "fatal_focus": "fatal focus −100",
    "loop": "loop",
    "invalid_streak": "invalid streak",
    "step_limit": "stuck at step limit",
    "budget_stop": "budget stop",
    "ambiguity": "ambiguity prompt",
    "error": "error",
}


@dataclass(frozen=True)
class TagRules:
    """The thresholds and phrases of the rules (``explorer/`` config group)."""

    step_limit: int
    loop_max_period: int
    loop_min_repeats: int
    invalid_streak: int
    invalid_phrases: tuple[str, ...]
    budget_phrases: tuple[str, ...]

    @classmethod
    def from_config(cls, cfg: ExplorerConfig, step_limit: int) -> TagRules:
        return cls(
            step_limit=step_limit,
            loop_max_period=cfg.loop_max_period,
            loop_min_repeats=cfg.loop_min_repeats,
            invalid_streak=cfg.invalid_streak,
            invalid_phrases=tuple(cfg.invalid_phrases),
            budget_phrases=tuple(cfg.budget_phrases),
        )


@dataclass(frozen=True)
class Tag:
    name: str
    step: int | None  # 1-based step the tag points at, None for the whole episode
    detail: str

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "step": self.step, "detail": self.detail}


def fatal_focus(steps: Sequence[StepLog]) -> Tag | None:
    index = next((i for i, s in enumerate(steps) if s.score < 0), None)
    if index is None:
        return None
    step = steps[index]
    return Tag("fatal_focus", index + 1, f"score {step.score} after {step.executed!r}")


def loop(steps: Sequence[StepLog], max_period: int, min_repeats: int) -> Tag | None:
    """The shortest cycle repeated ``min_repeats`` times with no reward on any repeat."""
    actions = [s.executed for s in steps]
    for period in range(1, max_period + 1):
        repeats = 0  # consecutive steps equal to the step one period earlier, rewardless
        for i in range(period, len(steps)):
            same = actions[i] == actions[i - period] and steps[i].reward == 0
            repeats = repeats + 1 if same else 0
            if repeats >= period * (min_repeats - 1):
                start = i - repeats - period + 1
                cycle = " → ".join(actions[start : start + period])
                return Tag("loop", start + 1, f"{cycle} ×{min_repeats}")
    return None


def invalid_streak(steps: Sequence[StepLog], length: int, phrases: Sequence[str]) -> Tag | None:
    run = 0
    for i, step in enumerate(steps):
        run = run + 1 if any(p in step.observation for p in phrases) else 0
        if run >= length:
            return Tag("invalid_streak", i - run + 2, f"{length} rejected actions in a row")
    return None


def trial_spans(record: EpisodeRecord) -> list[tuple[int, int, int]]:
    """``(start, end, score)`` of each trial in ``record.steps`` (one span without trials)."""
    if not record.trials:
        return [(0, len(record.steps), record.score)]
    spans, start = [], 0
    for trial in record.trials:
        spans.append((start, start + trial.steps, trial.score))
        start += trial.steps
    return spans


def step_limit(record: EpisodeRecord, limit: int) -> Tag | None:
    for number, (start, end, score) in enumerate(trial_spans(record), 1):
        if end - start >= limit and score < 100:
            where = f" (trial {number})" if record.trials else ""
            return Tag("step_limit", end, f"{limit} steps played at score {score}{where}")
    return None


def budget_stop(record: EpisodeRecord, phrases: Sequence[str]) -> Tag | None:
    reasons = [record.error or "", record.end_reason or ""]
    reasons += [str(t.info.get("end_episode", "")) for t in record.trials]
    lowered = [p.lower() for p in phrases]
    found = next((r for r in reasons if any(p in r.lower() for p in lowered)), None)
    if found is None:
        return None
    return Tag("budget_stop", None, found.strip().splitlines()[-1])


def ambiguity(steps: Sequence[StepLog]) -> Tag | None:
    index = next((i for i, s in enumerate(steps) if s.info.get("ambiguity")), None)
    if index is None:
        return None
    count = sum(1 for s in steps if s.info.get("ambiguity"))
    return Tag("ambiguity", index + 1, f"{count} ambiguous request(s) answered")


def error(record: EpisodeRecord) -> Tag | None:
    if record.status != "error":
        return None
    last = (record.error or "").strip().splitlines()
    return Tag("error", None, last[-1] if last else "error")


def episode_tags(record: EpisodeRecord, rules: TagRules) -> list[Tag]:
    """Every tag whose rule fires on ``record``, in the order of :data:`TAG_LABELS`."""
    steps = record.steps
    found = (
        fatal_focus(steps),
        loop(steps, rules.loop_max_period, rules.loop_min_repeats),
        invalid_streak(steps, rules.invalid_streak, rules.invalid_phrases),
        step_limit(record, rules.step_limit),
        budget_stop(record, rules.budget_phrases),
        ambiguity(steps),
        error(record),
    )
    return [tag for tag in found if tag is not None]
