"""One evaluation run: choose episodes, play them, then results, plots and tracking."""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from swiftsage.agents.base import Agent
from swiftsage.data.collect import describe_task
from swiftsage.env import EnvPool, JvmOptions
from swiftsage.errors import ConfigError
from swiftsage.evaluate.plots import plot_trajectories
from swiftsage.evaluate.records import EpisodeLog, EpisodeRecord
from swiftsage.evaluate.results import Results, results_csv, results_markdown, summarize
from swiftsage.evaluate.runner import EvalSettings, Evaluator, Proposer, RunSummary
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
    """Play every selected episode not yet in the run's ``episodes.jsonl``; then report."""
    folder, digest = run_folder(cfg, identity)
    folder.mkdir(parents=True, exist_ok=True)
    config = redact_secrets(cfg)
    (folder / "config.yaml").write_text(OmegaConf.to_yaml(OmegaConf.create(config)))
    episode_log = EpisodeLog(folder / "episodes.jsonl")
    tracker = WandbTracker.from_config(cfg, name=f"{cfg.agent.name}-{digest}", config=config,
                                       save_dir=folder)  # fmt: skip
    options = JvmOptions(tuple(cfg.env.java_opts), cfg.env.quiet, cfg.env.deterministic)
    with EnvPool(cfg.env.num_workers, options, max_attempts=cfg.env.max_attempts,
                 start_timeout_s=cfg.env.start_timeout_s,
                 worlds_per_jvm=cfg.env.worlds_per_jvm) as pool:  # fmt: skip
        episodes = select_episodes(pool, cfg)
        evaluator = Evaluator(
            pool, make_agent, agent_name=cfg.agent.name, config_hash=digest,
            episode_log=episode_log, settings=settings_from(cfg, policy), policy=policy,
            on_episode=tracker.on_episode if tracker else None, progress=cfg.progress,
        )  # fmt: skip
        summary = evaluator.run(episodes)
    wanted = {(*e, cfg.agent.name, digest) for e in episodes}
    records = [r for r in episode_log.finished().values() if r.key in wanted]
    failed = [r for r in episode_log if r.status == "error" and r.key in wanted
              and r.key not in {f.key for f in records}]  # fmt: skip
    results = summarize([*records, *failed], cfg.agent.name, cfg.agent.paper_row)
    table = results_markdown(results, step_limit=cfg.eval.step_limit, paper_row=cfg.agent.paper_row)
    (folder / "results.md").write_text(table)
    (folder / "results.csv").write_text(results_csv(results))
    plot = None
    if cfg.eval.plot and records:
        runs = {cfg.agent.name: records}
        oracle = _oracle_records(cfg, wanted)
        if oracle and cfg.agent.name != "oracle":
            runs["oracle"] = oracle
        plot = plot_trajectories(runs, folder / "trajectories.png")
    if tracker is not None:
        tracker.finish(results, records, plot, episode_log.path)
    return EvalRun(folder, summary, results, table, plot)


def _oracle_records(cfg: DictConfig, wanted: set) -> list[EpisodeRecord]:
    """Oracle episodes of the same variations from earlier runs, for the plot."""
    episodes = {key[:2] for key in wanted}
    found = []
    for path in sorted((Path(cfg.paths.outputs) / "runs" / "oracle").glob("*/episodes.jsonl")):
        found += [
            r for r in EpisodeLog(path).finished().values() if (r.task_id, r.variation) in episodes
        ]
    return found
