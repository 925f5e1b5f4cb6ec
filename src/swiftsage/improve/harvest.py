"""Harvest: a round's played episodes → Swift examples, with the contexts Swift saw.

An episode record keeps each step's action, observation and score, but not the look and
inventory before it, which Swift's context shows. The simulator is deterministic, so the
episode is replayed action by action (``replay_episode``, one pool job per episode) and
each step's state is read back; a replayed observation that differs from the recorded one
ends the episode's harvest there. The context of step ``i`` is then built exactly as the
agent built it (:class:`~swiftsage.swift.context.ContextBuilder` over the start step and
the steps before ``i``), so harvested inputs are byte-identical to those Swift saw.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from swiftsage.env import EnvPool
from swiftsage.env.episode import EpisodeSpec, StepRequest, start_episode, take_step
from swiftsage.env.records import StepRecord
from swiftsage.env.session import ScienceWorldSession
from swiftsage.errors import SwiftsageError
from swiftsage.evaluate.config import EvalSettings
from swiftsage.evaluate.play.records import EpisodeRecord
from swiftsage.improve.config import HarvestConfig
from swiftsage.swift.context import ContextBuilder

log = logging.getLogger(__name__)

# the columns of a harvested example: the oracle dataset's, then where it came from
EXAMPLE_COLUMNS = ("input", "target", "task_id", "variation", "step", "module", "round", "episode")


class EmptyHarvest(SwiftsageError):
    """A round's harvest found no new example, so there is nothing to fine-tune on."""


@dataclass(frozen=True)
class ReplayJob:
    """One played episode's actions, to be replayed under the settings it was played with."""

    task_id: str
    variation: int
    simplifications: str
    move_limit: int
    resolve_ambiguity: bool
    actions: tuple[str, ...]
    observations: tuple[str, ...]


@dataclass(frozen=True)
class Replay:
    """The replayed episode: the start state (as the agent's step 0) and every step."""

    task_description: str
    start: StepRecord
    steps: tuple[StepRecord, ...]  # up to the first step whose observation differed
    diverged_at: int | None  # that step's index, if one did


def replay_episode(session: ScienceWorldSession, job: ReplayJob) -> Replay:
    """(In a pool worker.) Replay ``job``'s actions; stop at the first differing observation."""
    spec = EpisodeSpec(job.task_id, job.variation, job.simplifications, job.move_limit,
                       want_valid=False)  # fmt: skip
    view = start_episode(session, spec)
    start = StepRecord("(start)", "", 0, 0, False, 0, "", view.look, view.inventory)
    steps: list[StepRecord] = []
    for index, (action, observation) in enumerate(zip(job.actions, job.observations, strict=True)):
        step = take_step(session, StepRequest(action, job.resolve_ambiguity, want_valid=False)).step
        assert step is not None  # a step's view carries the step
        if step.observation != observation:
            return Replay(view.task_description, start, tuple(steps), index)
        steps.append(step)
    return Replay(view.task_description, start, tuple(steps), None)


def replay_job(record: EpisodeRecord, settings: EvalSettings) -> ReplayJob:
    steps = record.reported_steps
    return ReplayJob(
        record.task_id, record.variation, settings.simplifications,
        settings.move_limit_for(record.task_id), settings.resolve_ambiguity,
        tuple(s.executed for s in steps), tuple(s.observation for s in steps),
    )  # fmt: skip


def replay_all(pool: EnvPool, records: Sequence[EpisodeRecord],
               settings: EvalSettings) -> dict[tuple[str, int], Replay]:  # fmt: skip
    """Every finished episode of ``records`` replayed; a failed replay is logged and left out."""
    jobs = [((r.task_id, r.variation), replay_job(r, settings)) for r in records]
    replays: dict[tuple[str, int], Replay] = {}
    for result in pool.map_unordered(replay_episode, jobs):
        if result.ok and result.value is not None:
            replays[result.key] = result.value  # type: ignore[index]
        else:
            log.warning("replaying episode %s failed: %s", result.key, result.error)
    return replays


@dataclass
class HarvestCounts:
    """What one round's harvest looked at, kept and left out."""

    episodes: int = 0
    steps: int = 0
    sage_steps: int = 0
    chosen: int = 0  # steps the filters chose
    fatal: int = 0  # chosen steps left out because they ended in a negative score
    dropped_actions: int = 0  # chosen steps whose action the step filter drops
    diverged: int = 0  # steps after a replay diverged from its record
    duplicates_oracle: int = 0
    duplicates_earlier: int = 0
    new: int = 0

    def describe(self) -> str:
        return (
            f"{self.episodes} episodes, {self.steps} steps ({self.sage_steps} by Sage); the "
            f"filters chose {self.chosen}, of which {self.fatal} ended in a negative score, "
            f"{self.dropped_actions} are actions the oracle data drops, "
            f"{self.duplicates_oracle} repeat oracle examples and {self.duplicates_earlier} "
            f"repeat earlier rounds' ({self.diverged} steps unreplayable)"
        )


@dataclass
class Harvest:
    """A round's new examples (one dict per example, :data:`EXAMPLE_COLUMNS`) and counts."""

    round: int
    examples: list[dict[str, Any]] = field(default_factory=list)
    counts: HarvestCounts = field(default_factory=HarvestCounts)


def chosen(record: EpisodeRecord, index: int, rules: HarvestConfig) -> bool:
    """Whether the filters take step ``index`` of ``record`` (the fatal rule aside)."""
    step = record.reported_steps[index]
    if rules.sage_rewarded and step.module == "sage" and step.reward > 0:
        return True
    return rules.min_episode_score is not None and record.score >= rules.min_episode_score


def harvest_round(
    round_index: int,
    records: Iterable[EpisodeRecord],
    replays: Mapping[tuple[str, int], Replay],
    contexts: ContextBuilder,
    rules: HarvestConfig,
    seen: set[tuple[str, str]],
    oracle: set[tuple[str, str]],
    episode_of: str,
) -> Harvest:
    """The new examples of one round's episodes; ``seen`` (earlier rounds' and the oracle's
    ``(input, target)`` pairs) grows by the ones kept. ``episode_of`` names the play run."""
    harvest = Harvest(round_index)
    counts = harvest.counts
    for record in records:
        replay = replays.get((record.task_id, record.variation))
        if record.status != "finished" or replay is None:
            continue
        steps = record.reported_steps
        counts.episodes += 1
        counts.steps += len(steps)
        counts.sage_steps += sum(s.module == "sage" for s in steps)
        for index, step in enumerate(steps):
            if not chosen(record, index, rules):
                continue
            counts.chosen += 1
            if rules.drop_fatal and step.score < 0:
                counts.fatal += 1
                continue
            if not contexts.step_filter.keeps(step.executed):
                counts.dropped_actions += 1
                continue
            if index >= len(replay.steps):
                counts.diverged += 1
                continue
            state = replay.steps[index]
            executed = [replay.start, *replay.steps[:index]]
            source = contexts(replay.task_description, executed, state.look, state.inventory)
            pair = (source, contexts.formatter.target(step.executed))
            if pair in seen:
                if pair in oracle:
                    counts.duplicates_oracle += 1
                else:
                    counts.duplicates_earlier += 1
                continue
            seen.add(pair)
            counts.new += 1
            episode = f"{episode_of}/{record.task_id}/{record.variation}"
            harvest.examples.append({
                "input": pair[0], "target": pair[1], "task_id": record.task_id,
                "variation": record.variation, "step": index, "module": step.module,
                "round": round_index, "episode": episode,
            })  # fmt: skip
    return harvest


def require_examples(harvest: Harvest, rules: HarvestConfig) -> None:
    """Stop before training when the round found nothing new, saying why."""
    if harvest.examples:
        return
    hints = []
    if not rules.sage_rewarded:
        hints.append("improve.harvest.sage_rewarded=true")
    if rules.min_episode_score is None:
        hints.append("improve.harvest.min_episode_score=<a score>")
    hints.append("more improve.play.variations_per_task")
    raise EmptyHarvest(
        f"round {harvest.round}'s harvest found no new Swift example in "
        f"{harvest.counts.describe()}; nothing to fine-tune on, so the loop stops here "
        f"(try {', '.join(hints)})"
    )
