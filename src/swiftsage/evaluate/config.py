"""The ``eval/`` and ``explorer/`` config groups' schemas: the protocol and the explorer.

The values and their meaning are in ``conf/eval/test10.yaml`` (the other protocols start
from it) and ``conf/explorer/default.yaml``; a misspelt key or a value of the wrong type
fails when the config is composed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

from omegaconf import MISSING

from swiftsage.tasks import TASK_IDS


class EpisodeScore(StrEnum):
    """Which episode score is reported as *the* score."""

    lenient = "lenient"  # the last non-negative score (the paper's)
    strict = "strict"  # 0 once a fatal −100 happened


class OverallMean(StrEnum):
    """Which tasks the overall mean averages."""

    all = "all"  # every task (ours)
    positive = "positive"  # only tasks scoring > 0: the released reporting


@dataclass
class ScoringConfig:
    """How episodes and the overall row are scored (both choices are always shown)."""

    episode: EpisodeScore = MISSING
    overall: OverallMean = MISSING


@dataclass
class MetricsConfig:
    """The bootstrap behind every confidence interval of the results."""

    samples: int = MISSING
    confidence: float = MISSING
    seed: int = MISSING


@dataclass
class EvalConfig:
    """Which test variations to play and how (the paper: test split, first 10 per task)."""

    name: str = MISSING
    split: str = MISSING
    variations_per_task: int | None = MISSING
    tasks: list[str] = field(default_factory=lambda: list(TASK_IDS))  # every task
    episodes: dict[str, list[int]] = MISSING
    step_limit: int = MISSING
    step_limits: dict[str, int] = MISSING
    limit_moves: bool = MISSING
    simplifications: str = MISSING
    go_to_as_teleport: bool = MISSING
    batch_swift: bool | None = MISSING
    swift_candidates: int = MISSING
    plot: bool = MISSING
    source: str = MISSING
    notes: str = MISSING
    scoring: ScoringConfig = field(default_factory=ScoringConfig)
    metrics: MetricsConfig = field(default_factory=MetricsConfig)
    shard: str | None = MISSING


@dataclass
class ExplorerConfig:
    """The trajectory explorer: its failure-tag rules (docs/explorer.md#failure-tags)."""

    name: str = MISSING
    enabled: bool = MISSING
    loop_max_period: int = MISSING
    loop_min_repeats: int = MISSING
    invalid_streak: int = MISSING
    invalid_phrases: list[str] = MISSING
    budget_phrases: list[str] = MISSING
    module_colours: dict[str, str] = MISSING
