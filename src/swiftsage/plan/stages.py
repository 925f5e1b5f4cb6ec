"""The plan a recipe prints before it starts: its stages, what each finds cached (the
artifact's hash) and what it will compute, with estimates of episodes, steps, LLM calls,
tokens, price and wall time."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from pathlib import Path

from swiftsage.config.run import RunConfig
from swiftsage.data.selection import check_splits, select_variations
from swiftsage.data.trajectories import TrajectoryStore
from swiftsage.env.splits import measured_splits
from swiftsage.errors import SwiftsageError
from swiftsage.evaluate.play.records import RunRecords
from swiftsage.plan.estimates import PerStep, is_paid, per_step, price_usd
from swiftsage.swift.artifact import is_artifact
from swiftsage.tasks import TaskSpec, resolve_tasks


class Stage(StrEnum):
    """The stages a recipe may run, in pipeline order."""

    prepare = "prepare"  # collect gold trajectories, write the Swift dataset
    train = "train"  # fine-tune Swift on it
    evaluate = "evaluate"  # play the episodes


@dataclass(frozen=True)
class StagePlan:
    """One stage: where its result lives, whether it is there, and what it will do."""

    stage: Stage
    artifact: Path
    cached: bool
    work: tuple[str, ...]  # what will be computed (empty when cached)

    def lines(self) -> list[str]:
        state = "cached" if self.cached else "to compute"
        head = f"  {self.stage.value:<9} {state:<11} {self.artifact}"
        return [head, *(f"              {line}" for line in self.work)]


def _splits(task: TaskSpec) -> Mapping[str, Sequence[int]]:
    """The task's split variations: measured for the pinned simulator, else contiguous
    stand-ins of the paper's split sizes (Table 2)."""
    measured = measured_splits(task.task_id)
    if measured is not None:
        return measured
    dev, test = task.paper_train, task.paper_train + task.paper_dev
    return {
        "train": range(dev),
        "dev": range(dev, test),
        "test": range(test, test + task.paper_test),
    }


def prepare_plan(run: RunConfig) -> StagePlan:
    """Gold episodes to replay (the data's selection of the splits) and the dataset to write."""
    cached = (run.dataset / "dataset").exists() and not run.force
    if cached:
        return StagePlan(Stage.prepare, run.dataset, True, ())
    check_splits(run.data.splits)  # prepare's own check (the preflight then names the fix)
    down = run.data.downsample
    wanted = sum(
        len(variations)
        for t in resolve_tasks(run.data.tasks)
        for variations in select_variations(
            t,
            _splits(t),
            run.data.splits,
            down.variation_caps,
            down.seed,
            run.data.variation_order,
        ).values()
    )
    have = len(TrajectoryStore(run.trajectories).keys())
    work = (
        f"collect ≈{max(wanted - have, 0):,} gold episodes with the simulator "
        f"({have:,} already in {run.trajectories.name}), then write the "
        f"data.format={run.data.format} K={run.data.k} examples",
    )
    return StagePlan(Stage.prepare, run.dataset, False, work)


def train_plan(run: RunConfig) -> StagePlan:
    """Optimizer steps, batch, device and precision of the training run."""
    if is_artifact(run.swift) and not run.force:
        return StagePlan(Stage.train, run.swift, True, ())
    trainer = run.trainer
    work = (
        f"train model={run.model.name}: {trainer.get('max_steps')} optimizer steps of "
        f"{run.model.train.effective_batch_size} examples on "
        f"{trainer.get('accelerator', 'auto')} ({trainer.get('precision', '32-true')}), "
        f"validating every {run.model.train.val_every_n_steps} steps",
    )
    return StagePlan(Stage.train, run.swift, False, work)


def episode_count(run: RunConfig) -> int:
    """How many episodes the protocol selects."""
    protocol = run.eval
    if protocol.episodes:
        return sum(len(v) for v in protocol.episodes.values())
    check_splits({protocol.split: None})
    limit = protocol.variations_per_task
    sizes = [len(_splits(t)[protocol.split]) for t in resolve_tasks(protocol.tasks)]
    return sum(size if limit is None else min(size, limit) for size in sizes)


def evaluate_plan(run: RunConfig, folder: Path) -> StagePlan:
    """Episodes left to play and what they will cost, from earlier runs or the paper."""
    total = episode_count(run)
    done = len(RunRecords(folder).finished()) if folder.exists() else 0
    left = max(total - done, 0)
    if not left:
        return StagePlan(Stage.evaluate, folder, True, (f"all {total} episodes recorded",))
    agent = run.agent
    figures = per_step(run.runs, agent.name, agent.uses_llm)
    limits = run.eval.limits_by_task()
    limit = max([run.eval.step_limit_for(agent), *limits.values()])
    steps = left * (figures.steps_per_episode or limit)
    bound = "" if figures.steps_per_episode else " (at most: the step limit)"
    work = [f"play {left} of {total} episodes ({done} recorded): ≈{steps:,.0f} steps{bound}"]
    if agent.uses_llm and not run.llm.cache_only:
        work += _llm_lines(run, steps, figures)
    workers = run.env.num_workers * run.env.worlds_per_jvm
    if figures.seconds_per_episode:
        hours = left * figures.seconds_per_episode / workers / 3600
        work.append(f"wall time ≈{_duration(hours)} at {workers} episodes at once "
                    f"(env.num_workers × env.worlds_per_jvm)")  # fmt: skip
    else:
        work.append("wall time: unknown until an earlier run of this agent is measured")
    work.append(f"estimates: {figures.source}")
    return StagePlan(Stage.evaluate, folder, False, tuple(work))


def _llm_lines(run: RunConfig, steps: float, figures: PerStep) -> list[str]:
    llm = run.llm
    if figures.tokens_per_step is None:
        return [f"llm={llm.name}: calls and tokens unknown (no earlier run, no paper figure)"]
    tokens = steps * figures.tokens_per_step
    calls = f"≈{steps * figures.calls_per_step:,.0f} calls, " if figures.calls_per_step else ""
    usd = price_usd(llm.model, tokens, figures.completion_share)
    price = f", ≈${usd:,.2f} at litellm's prices" if usd is not None else " (unpriced model)"
    lines = [f"llm={llm.name} ({llm.model}): {calls}≈{tokens:,.0f} tokens{price}"]
    if is_paid(llm.model, llm.api_key_env) and llm.budget.max_usd is None and usd is not None:
        upto = "" if figures.steps_per_episode else "up to "
        lines.append(
            f"no llm.budget.max_usd: this run may cost {upto}≈${usd:,.2f} (uncached calls); "
            f"cap it with llm.budget.max_usd={max(1, round(usd * 1.2))}"
        )
    return lines


def _duration(hours: float) -> str:
    return f"{hours * 60:.0f} min" if hours < 1 else f"{hours:.1f} h"


def plan_stages(
    run: RunConfig, stages: Sequence[Stage], eval_folder: Path | None
) -> list[StagePlan]:
    """Each stage's plan, in order (``eval_folder``: the evaluation run's folder)."""
    builders = {
        Stage.prepare: (lambda: prepare_plan(run), run.dataset),
        Stage.train: (lambda: train_plan(run), run.swift),
        Stage.evaluate: (lambda: evaluate_plan(run, eval_folder or run.runs), eval_folder),
    }
    plans = []
    for stage in stages:
        build, artifact = builders[stage]
        try:
            plans.append(build())
        except SwiftsageError as err:  # the preflight names the problem and its fix
            why = str(err).splitlines()[0]
            plans.append(
                StagePlan(stage, artifact or run.runs, False, (f"cannot estimate: {why}",))
            )
    return plans


def render_plan(plans: Sequence[StagePlan], recipe: str) -> str:
    """The plan as printed: one block per stage."""
    lines = [f"plan of recipe={recipe}:"]
    for plan in plans:
        lines += plan.lines()
    if not plans:
        lines.append("  nothing to compute")
    return "\n".join(lines)
