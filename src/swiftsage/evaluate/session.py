"""One evaluation run: choose episodes, play them, then results, plots and tracking."""

from __future__ import annotations

import logging
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from swiftsage.agents.base import Agent
from swiftsage.data.collect import describe_task
from swiftsage.env import EnvPool, JvmOptions
from swiftsage.errors import ConfigError
from swiftsage.evaluate.plots import plot_trajectories
from swiftsage.evaluate.records import EpisodeLog, EpisodeRecord, RunRecords
from swiftsage.evaluate.results import Results, results_csv, results_markdown, summarize
from swiftsage.evaluate.runner import EvalSettings, Evaluator, Proposer, RunSummary
from swiftsage.evaluate.shards import Shard, shard_lock
from swiftsage.evaluate.tracking import WandbTracker
from swiftsage.hashing import config_hash
from swiftsage.llm.credentials import redact_secrets
from swiftsage.tasks import resolve_tasks

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class EvalRun:
    """Where a run's records live and what they add up to."""

    folder: Path
    summary: RunSummary
    results: Results
    table: str
    plot: Path | None


def settings_from(cfg: DictConfig, policy: Proposer | None = None) -> EvalSettings:
    """The runner's settings; ``eval.batch_swift: null`` batches only a GPU-resident Swift."""
    e = cfg.eval
    batch = e.batch_swift
    if batch is None:
        batch = str(getattr(policy, "device", "cpu")).startswith("cuda")
    return EvalSettings(e.simplifications, e.step_limit, cfg.env.resolve_ambiguity,
                        e.go_to_as_teleport, batch, e.swift_candidates)  # fmt: skip


def select_episodes(pool: EnvPool, cfg: DictConfig) -> list[tuple[str, int]]:
    """The first ``variations_per_task`` variations of ``eval.split`` for each task."""
    if cfg.eval.split not in ("train", "dev", "test"):
        raise ConfigError(f"unknown eval.split {cfg.eval.split!r}; choose from train, dev, test")
    tasks = resolve_tasks(cfg.eval.tasks)
    jobs = [(t.task_id, t.task_id) for t in tasks]
    splits = {r.key: r.value for r in pool.map_unordered(describe_task, jobs) if r.ok}
    limit = cfg.eval.variations_per_task
    return [(t.task_id, v) for t in tasks for v in splits[t.task_id][cfg.eval.split][:limit]]


def run_folder(cfg: DictConfig, key: dict) -> tuple[Path, str]:
    """``<outputs>/runs/<agent>/<hash>``: the same command always lands in the same folder."""
    digest = config_hash(key)
    return Path(cfg.paths.outputs) / "runs" / cfg.agent.name / digest, digest


def evaluate_agent(
    cfg: DictConfig,
    make_agent: Callable[[], Agent],
    *,
    identity: dict,
    policy: Proposer | None = None,
) -> EvalRun:
    """Play every selected episode of this ``eval.shard`` not yet in the run folder's
    records (any shard's); then results and plots over every shard's records."""
    shard = Shard.parse(cfg.eval.shard)
    if cfg.env.worlds_per_jvm < 1:
        raise ConfigError(f"env.worlds_per_jvm must be ≥ 1, got {cfg.env.worlds_per_jvm}")
    folder, digest = run_folder(cfg, identity)
    folder.mkdir(parents=True, exist_ok=True)
    records_path = folder / shard.log_name
    config = redact_secrets(cfg)
    with shard_lock(records_path, shard):
        (folder / "config.yaml").write_text(OmegaConf.to_yaml(OmegaConf.create(config)))
        name = f"{cfg.agent.name}-{digest}{shard.tag}"
        tracker = WandbTracker.from_config(cfg, name=name, config=config, save_dir=folder)
        summary, episodes = _play(cfg, make_agent, policy, digest, records_path, shard, tracker)
    run = RunRecords(folder)
    wanted = {(*e, cfg.agent.name, digest) for e in episodes}
    outcomes = [r for r in run.outcomes() if r.key in wanted]
    records = [r for r in outcomes if r.status == "finished"]
    results = summarize(outcomes, cfg.agent.name, cfg.agent.paper_row)
    table = results_markdown(results, step_limit=cfg.eval.step_limit, paper_row=cfg.agent.paper_row)
    _write(folder / "results.md", table)
    _write(folder / "results.csv", results_csv(results))
    plot = None
    if cfg.eval.plot and records:
        runs = {cfg.agent.name: records}
        oracle = _oracle_records(cfg, wanted)
        if oracle and cfg.agent.name != "oracle":
            runs["oracle"] = oracle
        plot = plot_trajectories(runs, folder / "trajectories.png")
    if tracker is not None:
        tracker.finish(results, records, plot, records_path)
    return EvalRun(folder, summary, results, table, plot)


def _play(
    cfg: DictConfig,
    make_agent: Callable[[], Agent],
    policy: Proposer | None,
    digest: str,
    records_path: Path,
    shard: Shard,
    tracker: WandbTracker | None,
) -> tuple[RunSummary, list[tuple[str, int]]]:
    """Play the shard's unfinished episodes; return the summary and the whole selection."""
    episode_log = EpisodeLog(records_path)
    options = JvmOptions(tuple(cfg.env.java_opts), cfg.env.quiet, cfg.env.deterministic)
    with EnvPool(cfg.env.num_workers, options, max_attempts=cfg.env.max_attempts,
                 start_timeout_s=cfg.env.start_timeout_s,
                 worlds_per_jvm=cfg.env.worlds_per_jvm) as pool:  # fmt: skip
        episodes = select_episodes(pool, cfg)
        evaluator = Evaluator(
            pool, make_agent, agent_name=cfg.agent.name, config_hash=digest,
            episode_log=episode_log, settings=settings_from(cfg, policy), policy=policy,
            on_episode=tracker.on_episode if tracker else None, progress=cfg.progress,
            done=RunRecords(records_path.parent).finished(),
        )  # fmt: skip
        summary = evaluator.run(shard.select(episodes))
    return summary, episodes


def _write(path: Path, text: str) -> None:
    """Replace ``path`` in one step (shards finishing together each rewrite it whole)."""
    partial = path.with_name(f".{path.name}.{os.getpid()}")
    partial.write_text(text)
    partial.replace(path)


def _oracle_records(cfg: DictConfig, wanted: set) -> list[EpisodeRecord]:
    """Oracle episodes of the same variations from earlier runs, for the plot."""
    episodes = {key[:2] for key in wanted}
    found = []
    for folder in sorted((Path(cfg.paths.outputs) / "runs" / "oracle").glob("*/")):
        found += [
            r
            for r in RunRecords(folder).finished().values()
            if (r.task_id, r.variation) in episodes
        ]
    return found
