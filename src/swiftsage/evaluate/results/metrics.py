"""Episode metrics and seeded bootstrap intervals, always computed from the records.

Per episode (the trial its score comes from): the **lenient** score (the last non-negative
one, the paper's), the **strict** score (0 once a fatal −100 happened), success (the
lenient score reached ``success_score``), the maximum score reached, whether a fatal
mistake happened, and the steps it took to succeed. Tasks average their episodes; groups
(S/M/L, overall) average their tasks, as the paper does. Intervals come from a stratified
percentile bootstrap: each replicate resamples every task's episodes with replacement, so
one replicate gives every task's mean and every group's mean of means.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from swiftsage.evaluate.play.records import EpisodeRecord

Interval = tuple[float, float]


@dataclass(frozen=True)
class EpisodeMetrics:
    lenient: float
    strict: float
    success: float  # 1.0 or 0.0, so that its mean is the success rate
    max_score: float
    fatal: float  # 1.0 when a fatal mistake (a negative score) happened
    steps_to_success: int | None


def episode_metrics(record: EpisodeRecord, success_score: int = 100) -> EpisodeMetrics:
    """The metrics of one finished episode, from the steps of its reported trial."""
    steps = record.reported_steps
    fatal = any(step.score < 0 for step in steps)
    reached = next((i + 1 for i, s in enumerate(steps) if s.score >= success_score), None)
    success = record.score >= success_score
    return EpisodeMetrics(
        lenient=float(record.score),
        strict=0.0 if fatal else float(record.score),
        success=float(success),
        max_score=float(max([0, *(step.score for step in steps)])),
        fatal=float(fatal),
        steps_to_success=reached if success else None,
    )


@dataclass(frozen=True)
class BootstrapSettings:
    """``eval.metrics``: how many replicates, which confidence level, which seed."""

    samples: int = 1000
    confidence: float = 0.95
    seed: int = 0


class Bootstrap:
    """Stratified bootstrap replicates of per-task means (one seeded generator per call)."""

    def __init__(self, settings: BootstrapSettings) -> None:
        if settings.samples < 1 or not 0 < settings.confidence < 1:
            raise ValueError(
                f"eval.metrics: samples ({settings.samples}) must be ≥ 1 and confidence "
                f"({settings.confidence}) between 0 and 1"
            )
        self.settings = settings

    def task_replicates(self, values: Mapping[str, Sequence[float]]) -> dict[str, np.ndarray]:
        """``samples`` bootstrap means per task, drawn task by task in the given order."""
        rng = np.random.default_rng(self.settings.seed)
        replicates = {}
        for task, task_values in values.items():
            data = np.asarray(task_values, dtype=float)
            picks = rng.integers(0, len(data), size=(self.settings.samples, len(data)))
            replicates[task] = data[picks].mean(axis=1)
        return replicates

    def interval(self, replicates: np.ndarray) -> Interval:
        """The percentile interval of some replicates at the configured confidence."""
        tail = (1 - self.settings.confidence) / 2 * 100
        low, high = np.percentile(replicates, [tail, 100 - tail])
        return float(low), float(high)

    def mean_of_means(self, replicates: Mapping[str, np.ndarray], tasks: Sequence[str]) -> Interval:
        """The interval of the mean over ``tasks`` of their means (a group's value)."""
        return self.interval(np.mean([replicates[t] for t in tasks], axis=0))


def paired_differences(
    base: Mapping[tuple[str, int], float], other: Mapping[tuple[str, int], float]
) -> dict[str, list[float]]:
    """``other − base`` per episode both runs played, grouped by task (episode order kept)."""
    by_task: dict[str, list[float]] = {}
    for key in sorted(set(base) & set(other)):
        by_task.setdefault(key[0], []).append(other[key] - base[key])
    return by_task
