"""The ``eval/``, ``explorer/`` and ``export/`` config groups' schemas: the protocol, the
explorer and the chat-format export.

The values and their meaning are in ``conf/eval/test10.yaml`` (the other protocols start
from it), ``conf/explorer/default.yaml`` and ``conf/export/default.yaml``; a misspelt key
or a value of the wrong type fails when the config is composed.
"""

from __future__ import annotations

import sys
from collections.abc import Mapping
from dataclasses import dataclass, field
from enum import StrEnum
from typing import TYPE_CHECKING

from omegaconf import MISSING

from swiftsage.agents.config import AgentConfig
from swiftsage.data.chat import ChatFormat
from swiftsage.env.config import EnvConfig
from swiftsage.errors import ConfigError
from swiftsage.evaluate.results.metrics import BootstrapSettings
from swiftsage.evaluate.results.tables import Scoring
from swiftsage.tasks import TASK_IDS, resolve_tasks

if TYPE_CHECKING:
    from swiftsage.evaluate.play.runner import Proposer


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
class PublishedRow:
    """A score another harness published for this protocol, printed beside ours."""

    model: str = MISSING
    score: float = MISSING
    source: str = MISSING  # where it is printed (checked there)


@dataclass(frozen=True)
class EvalSettings:
    """How episodes are run: ``eval/`` with the agent's own limits applied
    (:meth:`EvalConfig.settings_for`)."""

    simplifications: str
    step_limit: int
    resolve_ambiguity: bool
    go_to_as_teleport: bool
    batch_swift: bool
    swift_candidates: int
    step_limits: Mapping[str, int]  # per task, over step_limit
    limit_moves: bool  # the simulator's move counter is held to the limit too

    def limit_for(self, task_id: str) -> int:
        """The step limit of ``task_id``'s episodes: its own, else the protocol's."""
        return self.step_limits.get(task_id, self.step_limit)

    def move_limit_for(self, task_id: str) -> int:
        """The simulator's move limit: the step limit, or none (``sys.maxsize``)."""
        return self.limit_for(task_id) if self.limit_moves else sys.maxsize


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
    published: list[PublishedRow] = MISSING
    scoring: ScoringConfig = field(default_factory=ScoringConfig)
    metrics: MetricsConfig = field(default_factory=MetricsConfig)
    shard: str | None = MISSING

    def step_limit_for(self, agent: AgentConfig) -> int:
        """The step limit the run's episodes get: the agent's own if set, else ``eval``'s."""
        if agent.step_limit is None:
            key, limit, allowed = "eval.step_limit", self.step_limit, "an integer ≥ 1"
        else:
            key, limit, allowed = "agent.step_limit", agent.step_limit, "an integer ≥ 1 or null"
        if limit < 1:
            raise ConfigError(f"{key} must be {allowed}, got {limit!r}")
        return limit

    def limits_by_task(self) -> dict[str, int]:
        """``eval.step_limits`` by task id (an unknown id lists the valid ones)."""
        by_task = {str(k): int(v) for k, v in (self.step_limits or {}).items()}
        resolve_tasks(list(by_task))
        return by_task

    def settings_for(
        self, env: EnvConfig, agent: AgentConfig, policy: Proposer | None = None
    ) -> EvalSettings:
        """The runner's settings; ``eval.batch_swift: null`` batches only a GPU-resident
        Swift; the agent's own step limit and ambiguity answers (baselines) win over eval's
        and env's."""
        batch = self.batch_swift
        if batch is None:
            batch = str(getattr(policy, "device", "cpu")).startswith("cuda")
        ambiguity = agent.resolve_ambiguity
        if ambiguity is None:
            ambiguity = env.resolve_ambiguity
        return EvalSettings(self.simplifications, self.step_limit_for(agent), ambiguity,
                            self.go_to_as_teleport, batch, self.swift_candidates,
                            self.limits_by_task(), self.limit_moves)  # fmt: skip

    def scoring_rule(self) -> Scoring:
        """How episodes and the overall mean are scored (``eval.scoring``)."""
        return Scoring(str(self.scoring.episode), str(self.scoring.overall))

    def bootstrap(self) -> BootstrapSettings:
        """The confidence intervals' bootstrap (``eval.metrics``)."""
        m = self.metrics
        return BootstrapSettings(int(m.samples), float(m.confidence), int(m.seed))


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


@dataclass
class ExportConfig:
    """What ``recipe=export`` writes: which episodes, in which chat formats, which splits."""

    name: str = MISSING
    formats: list[ChatFormat] = MISSING
    oracle: bool = MISSING
    runs: list[str] = MISSING
    splits: list[str] = MISSING
    out: str | None = MISSING
