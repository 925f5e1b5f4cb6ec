"""One evaluation run: choose episodes, play them, then results, plots and tracking."""

from __future__ import annotations

import logging
import os
from collections.abc import Callable, Mapping
from contextlib import ExitStack
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, NoReturn

from omegaconf import OmegaConf

from swiftsage.agents.base import Agent
from swiftsage.agents.config import AgentConfig
from swiftsage.env import EnvConfig, EnvPool, open_pool, splits_of
from swiftsage.errors import ConfigError
from swiftsage.evaluate.config import EvalConfig, EvalSettings, ExplorerConfig
from swiftsage.evaluate.explorer import oracle_runs, write_explorer
from swiftsage.evaluate.play.records import (
    CONFIG_FILE,
    EpisodeLog,
    EpisodeRecord,
    RunRecords,
    finished_by_key,
    run_records,
    unfinished,
)
from swiftsage.evaluate.play.runner import Evaluator, Proposer, RunSummary
from swiftsage.evaluate.play.shards import Shard, shard_lock
from swiftsage.evaluate.reproduce.provenance import provenance_line, record_provenance
from swiftsage.evaluate.results.plots import plot_trajectories
from swiftsage.evaluate.results.tables import (
    Results,
    results_csv,
    results_markdown,
    summarize,
)
from swiftsage.evaluate.results.tracking import WandbTracker
from swiftsage.tasks import TASK_IDS, resolve_tasks

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class EvalRun:
    """Where a run's records live and what they add up to."""

    folder: Path
    summary: RunSummary
    results: Results
    table: str
    plot: Path | None


@dataclass(frozen=True)
class EvalJob:
    """One evaluation run, as the recipe resolved it: who plays which protocol, where its
    records go (``folder``, named by the run's identity) and how it is tracked."""

    agent: AgentConfig
    protocol: EvalConfig
    env: EnvConfig
    explorer: ExplorerConfig
    folder: Path  # <outputs>/runs/<agent>/<hash>
    runs: Path  # <outputs>/runs: the oracle's runs to compare with
    config: dict[str, Any]  # the run's whole config, resolved, secrets removed
    logger: Mapping[str, Any]  # logger/: a W&B logger tracks the run
    progress: bool

    @property
    def digest(self) -> str:
        return self.folder.name


def select_episodes(protocol: EvalConfig, env: EnvConfig) -> list[tuple[str, int]]:
    """``eval.episodes`` when the protocol lists them, else the first
    ``variations_per_task`` variations of ``eval.split`` for each task (the splits of the
    pinned simulator are known without a JVM; another release's are read with ``env``)."""
    split = protocol.split
    if split not in ("train", "dev", "test"):
        raise ConfigError(f"unknown eval.split {split!r}; choose from train, dev, test")
    listed = protocol.episodes
    if not listed and protocol.variations_per_task == 0:
        _no_episodes(protocol)
    tasks = resolve_tasks(list(listed) if listed else protocol.tasks)
    splits = splits_of([t.task_id for t in tasks], env)
    if listed:
        chosen = [(t.task_id, int(v))
                  for t in sorted(tasks, key=lambda t: TASK_IDS.index(t.task_id))
                  for v in listed[t.task_id]]  # fmt: skip
    else:
        limit = protocol.variations_per_task
        chosen = [(t.task_id, v) for t in tasks for v in splits[t.task_id][split][:limit]]
    if not chosen:
        _no_episodes(protocol)
    outside = [e for e in chosen if e[1] not in splits[e[0]][split]]
    if outside:
        raise ConfigError(
            f"eval={protocol.name}: {len(outside)} listed episode(s) are not in the "
            f"{split} split, e.g. {outside[:5]}"
        )
    return chosen


def _no_episodes(protocol: EvalConfig) -> NoReturn:
    raise ConfigError(
        f"eval={protocol.name} selects no episodes: list them with "
        f"'++eval.episodes={{TASK: [VARIATION, ...]}}' (see conf/eval/{protocol.name}.yaml)"
    )


def protocol_card(e: EvalConfig, episodes: list[tuple[str, int]]) -> str:
    """One paragraph: where the protocol comes from, what it plays, how it scores."""
    tasks = sorted({t for t, _ in episodes}, key=TASK_IDS.index)
    limits = e.limits_by_task()
    if limits:
        low, high = min(limits.values()), max(limits.values())
        others = "" if set(tasks) <= set(limits) else f" (others {e.step_limit})"
        limit = f"per-task step limits from {low} to {high}{others}"
    else:
        limit = f"a step limit of {e.step_limit} for every task"
    how = "listed (task, variation) pairs" if e.episodes else (
        f"the first {e.variations_per_task} variations per task"
        if e.variations_per_task is not None else "every variation of each task"
    )  # fmt: skip
    overall = "all tasks" if e.scoring.overall == "all" else "tasks scoring > 0"
    counted = "agent actions and simulator moves" if e.limit_moves else "agent actions only"
    notes = f" {e.notes}" if e.notes else ""
    return (
        f"**Protocol `{e.name}`** ({e.source}): {len(episodes)} {e.split} episodes over "
        f"{len(tasks)} tasks ({how}), {limit} (counting {counted}), simplifications "
        f"`{e.simplifications or 'none'}`. Score: the {e.scoring.episode} episode score; "
        f"groups and overall are means over their tasks (overall: {overall}).{notes}"
    )


def evaluate_agent(
    job: EvalJob, make_agent: Callable[[], Agent], *, policy: Proposer | None = None
) -> EvalRun:
    """Play every selected episode of this ``eval.shard`` not yet in the run folder's
    records (any shard's); then results and plots over every shard's records."""
    protocol, agent, folder, digest = job.protocol, job.agent, job.folder, job.digest
    shard = Shard.parse(protocol.shard)
    if job.env.worlds_per_jvm < 1:
        raise ConfigError(f"env.worlds_per_jvm must be ≥ 1, got {job.env.worlds_per_jvm}")
    settings = protocol.settings_for(job.env, agent, policy)
    folder.mkdir(parents=True, exist_ok=True)
    versions = record_provenance(folder, has_records=bool(run_records(folder)))
    records_path = folder / shard.log_name
    with shard_lock(records_path, shard):
        (folder / CONFIG_FILE).write_text(OmegaConf.to_yaml(OmegaConf.create(job.config)))
        name = f"{agent.name}-{digest}{shard.tag}"
        tracker = WandbTracker.from_config(job.logger, name=name, config=job.config,
                                           save_dir=folder)  # fmt: skip
        summary, episodes = _play(job, settings, make_agent, policy, records_path, shard,
                                  tracker)  # fmt: skip
    return conclude_run(job, settings, episodes, summary, versions, tracker)


def conclude_run(
    job: EvalJob,
    settings: EvalSettings,
    episodes: list[tuple[str, int]],
    summary: RunSummary,
    versions: dict[str, str],
    tracker: WandbTracker | None = None,
) -> EvalRun:
    """Results, plots, tracking and the explorer over the run folder's records of
    ``episodes`` (every shard's), once they are played."""
    protocol, agent, folder, digest = job.protocol, job.agent, job.folder, job.digest
    wanted = {(*e, agent.name, digest) for e in episodes}
    outcomes = [r for r in RunRecords(folder).outcomes() if r.key in wanted]
    records = [r for r in outcomes if r.status == "finished"]
    results = summarize(
        outcomes,
        agent.name,
        agent.paper_row,
        scoring=protocol.scoring_rule(),
        bootstrap=protocol.bootstrap(),
    )
    oracle = records if agent.name == "oracle" else _oracle_records(job.runs, settings, wanted)
    notes = [*published_note(protocol), oracle_note(episodes, oracle), provenance_line(versions)]
    limit = "per-task step limits" if protocol.step_limits else settings.step_limit
    table = results_markdown(results, step_limit=limit, paper_row=agent.paper_row,
                             card=protocol_card(protocol, episodes), notes=notes)  # fmt: skip
    _write(folder / "results.md", table)
    _write(folder / "results.csv", results_csv(results))
    plot = None
    if protocol.plot and records:
        runs = {agent.name: records}
        if oracle and agent.name != "oracle":
            runs["oracle"] = oracle
        plot = plot_trajectories(runs, folder / "trajectories.png")
    if tracker is not None:
        tracker.finish(results, records, plot, folder / Shard.parse(protocol.shard).log_name)
    if job.explorer.enabled:
        write_explorer(folder, job.explorer, oracle_runs(job.runs))
    return EvalRun(folder, summary, results, table, plot)


def published_note(protocol: EvalConfig) -> list[str]:
    """The scores other harnesses published for this protocol (none: no line)."""
    rows = protocol.published
    if not rows:
        return []
    listed = "; ".join(f"{r.model} {r.score:g} ({r.source})" for r in rows)
    return [f"Published on this protocol (their harness and agents, not rerun here): {listed}."]


def oracle_note(episodes: list[tuple[str, int]], oracle: list[EpisodeRecord]) -> str:
    """How many of the run's episodes the oracle itself solves under this protocol."""
    scores = {(r.task_id, r.variation): r.score for r in oracle}
    known = [e for e in episodes if e in scores]
    if not known:
        return ("Oracle check: no oracle run of these episodes under this protocol yet "
                "(`agent=oracle` with the same `eval` settings makes one).")  # fmt: skip
    unsolved = [f"{t}/{v} ({scores[t, v]})" for t, v in known if scores[t, v] < 100]
    missing = len(episodes) - len(known)
    return (
        f"Oracle check: the gold path reaches 100 on {len(known) - len(unsolved)} of the "
        f"{len(known)} episodes it was run on under this protocol"
        + (f"; not on {', '.join(unsolved)}" if unsolved else "")
        + (f"; {missing} episode(s) have no oracle record" if missing else "")
        + "."
    )


def _play(
    job: EvalJob,
    settings: EvalSettings,
    make_agent: Callable[[], Agent],
    policy: Proposer | None,
    records_path: Path,
    shard: Shard,
    tracker: WandbTracker | None,
) -> tuple[RunSummary, list[tuple[str, int]]]:
    """Play the shard's unfinished episodes; return the summary and the whole selection."""
    episodes = select_episodes(job.protocol, job.env)
    mine = shard.select(episodes)
    done = RunRecords(records_path.parent).finished()
    with ExitStack() as opened:  # a rerun with every episode recorded starts no simulator
        pool: EnvPool | None = None
        if unfinished(mine, done, job.agent.name, job.digest):
            pool = opened.enter_context(open_pool(job.env))
        evaluator = Evaluator(
            pool, make_agent, agent_name=job.agent.name, config_hash=job.digest,
            episode_log=EpisodeLog(records_path), settings=settings, policy=policy,
            on_episode=tracker.on_episode if tracker else None, progress=job.progress,
            done=done,
        )  # fmt: skip
        summary = evaluator.run(mine)
    return summary, episodes


def _write(path: Path, text: str) -> None:
    """Replace ``path`` in one step (shards finishing together each rewrite it whole)."""
    partial = path.with_name(f".{path.name}.{os.getpid()}")
    partial.write_text(text)
    partial.replace(path)


def _oracle_records(runs: Path, settings: EvalSettings, wanted: set) -> list[EpisodeRecord]:
    """Oracle episodes of the same variations, simplifications and step limits (an oracle
    run's own ``config.yaml`` says which; runs older than a key played at its neutral value)."""
    episodes = {key[:2] for key in wanted}
    found = []
    for path in sorted((runs / "oracle").glob(f"*/{CONFIG_FILE}")):
        other = OmegaConf.load(path).eval
        limits = {str(k): int(v) for k, v in other.get("step_limits", {}).items()}
        theirs = replace(settings, simplifications=other.simplifications,
                         step_limit=other.step_limit, step_limits=limits,
                         limit_moves=other.get("limit_moves", True))  # fmt: skip
        found += [
            r
            for r in finished_by_key(run_records(path.parent)).values()
            if (r.task_id, r.variation) in episodes and _same_limits(theirs, settings, r.task_id)
        ]
    return found


def _same_limits(one: EvalSettings, other: EvalSettings, task_id: str) -> bool:
    """Whether an episode of ``task_id`` plays under the same simplifications and limits."""
    return (one.simplifications, one.limit_for(task_id), one.move_limit_for(task_id)) == (
        other.simplifications, other.limit_for(task_id), other.move_limit_for(task_id)
    )  # fmt: skip
