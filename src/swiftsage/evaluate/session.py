"""One evaluation run: choose episodes, play them, then results, plots and tracking."""

from __future__ import annotations

import logging
import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from swiftsage.agents.base import Agent
from swiftsage.data.collect import describe_task
from swiftsage.env import EnvPool, JvmOptions
from swiftsage.errors import ConfigError
from swiftsage.evaluate.explorer import oracle_runs, write_explorer
from swiftsage.evaluate.metrics import BootstrapSettings
from swiftsage.evaluate.plots import plot_trajectories
from swiftsage.evaluate.provenance import provenance_line, record_provenance
from swiftsage.evaluate.records import (
    CONFIG_FILE,
    EpisodeLog,
    EpisodeRecord,
    RunRecords,
    finished_by_key,
    run_records,
)
from swiftsage.evaluate.results import (
    Results,
    Scoring,
    results_csv,
    results_markdown,
    summarize,
)
from swiftsage.evaluate.runner import EvalSettings, Evaluator, Proposer, RunSummary
from swiftsage.evaluate.shards import Shard, shard_lock
from swiftsage.evaluate.tracking import WandbTracker
from swiftsage.hashing import config_hash
from swiftsage.llm.credentials import redact_secrets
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


def agent_setting(cfg: DictConfig, key: str, default: Any) -> Any:
    """``agent.<key>`` where the agent sets it (e.g. a baseline's released 100-step limit),
    else ``default`` (``eval.step_limit``, ``env.resolve_ambiguity``)."""
    value = cfg.agent.get(key)
    return default if value is None else value


def step_limit_of(cfg: DictConfig) -> int:
    """The step limit the run's episodes get: ``agent.step_limit`` if set, else ``eval``'s."""
    limit = agent_setting(cfg, "step_limit", cfg.eval.step_limit)
    if not isinstance(limit, int) or limit < 1:
        raise ConfigError(f"agent.step_limit must be an integer ≥ 1 or null, got {limit!r}")
    return limit


def settings_from(cfg: DictConfig, policy: Proposer | None = None) -> EvalSettings:
    """The runner's settings; ``eval.batch_swift: null`` batches only a GPU-resident Swift."""
    e = cfg.eval
    batch = e.batch_swift
    if batch is None:
        batch = str(getattr(policy, "device", "cpu")).startswith("cuda")
    ambiguity = agent_setting(cfg, "resolve_ambiguity", cfg.env.resolve_ambiguity)
    return EvalSettings(e.simplifications, step_limit_of(cfg), ambiguity,
                        e.go_to_as_teleport, batch, e.swift_candidates,
                        step_limits(cfg.eval), e.limit_moves)  # fmt: skip


def step_limits(eval_cfg: DictConfig) -> dict[str, int]:
    """``eval.step_limits`` by task id (an unknown id lists the valid ones)."""
    limits = {str(k): int(v) for k, v in (eval_cfg.get("step_limits") or {}).items()}
    resolve_tasks(list(limits))
    return limits


def select_episodes(pool: EnvPool, cfg: DictConfig) -> list[tuple[str, int]]:
    """``eval.episodes`` when the protocol lists them, else the first
    ``variations_per_task`` variations of ``eval.split`` for each task."""
    if cfg.eval.split not in ("train", "dev", "test"):
        raise ConfigError(f"unknown eval.split {cfg.eval.split!r}; choose from train, dev, test")
    listed = cfg.eval.episodes
    tasks = resolve_tasks(list(listed) if listed else cfg.eval.tasks)
    jobs = [(t.task_id, t.task_id) for t in tasks]
    splits = {r.key: r.value for r in pool.map_unordered(describe_task, jobs) if r.ok}
    if not listed:
        limit = cfg.eval.variations_per_task
        return [(t.task_id, v) for t in tasks for v in splits[t.task_id][cfg.eval.split][:limit]]
    chosen = [(t.task_id, int(v)) for t in sorted(tasks, key=lambda t: TASK_IDS.index(t.task_id))
              for v in listed[t.task_id]]  # fmt: skip
    outside = [e for e in chosen if e[1] not in splits[e[0]][cfg.eval.split]]
    if outside:
        raise ConfigError(
            f"eval={cfg.eval.name}: {len(outside)} listed episode(s) are not in the "
            f"{cfg.eval.split} split, e.g. {outside[:5]}"
        )
    return chosen


def protocol_card(cfg: DictConfig, episodes: list[tuple[str, int]]) -> str:
    """One paragraph: where the protocol comes from, what it plays, how it scores."""
    e = cfg.eval
    tasks = sorted({t for t, _ in episodes}, key=TASK_IDS.index)
    limits = step_limits(e)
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
    versions = record_provenance(folder, has_records=bool(run_records(folder)))
    records_path = folder / shard.log_name
    config = redact_secrets(cfg)
    with shard_lock(records_path, shard):
        (folder / CONFIG_FILE).write_text(OmegaConf.to_yaml(OmegaConf.create(config)))
        name = f"{cfg.agent.name}-{digest}{shard.tag}"
        tracker = WandbTracker.from_config(cfg, name=name, config=config, save_dir=folder)
        summary, episodes = _play(cfg, make_agent, policy, digest, records_path, shard, tracker)
    wanted = {(*e, cfg.agent.name, digest) for e in episodes}
    outcomes = [r for r in RunRecords(folder).outcomes() if r.key in wanted]
    records = [r for r in outcomes if r.status == "finished"]
    results = summarize(
        outcomes,
        cfg.agent.name,
        cfg.agent.paper_row,
        scoring=scoring_from(cfg.eval),
        bootstrap=bootstrap_from(cfg.eval),
    )
    oracle = records if cfg.agent.name == "oracle" else _oracle_records(cfg, wanted)
    notes = [oracle_note(episodes, oracle), provenance_line(versions)]
    limit = "per-task step limits" if cfg.eval.step_limits else step_limit_of(cfg)
    table = results_markdown(results, step_limit=limit, paper_row=cfg.agent.paper_row,
                             card=protocol_card(cfg, episodes), notes=notes)  # fmt: skip
    _write(folder / "results.md", table)
    _write(folder / "results.csv", results_csv(results))
    plot = None
    if cfg.eval.plot and records:
        runs = {cfg.agent.name: records}
        if oracle and cfg.agent.name != "oracle":
            runs["oracle"] = oracle
        plot = plot_trajectories(runs, folder / "trajectories.png")
    if tracker is not None:
        tracker.finish(results, records, plot, records_path)
    if cfg.explorer.enabled:
        write_explorer(folder, cfg.explorer, oracle_runs(Path(cfg.paths.outputs) / "runs"))
    return EvalRun(folder, summary, results, table, plot)


def scoring_from(eval_cfg: DictConfig) -> Scoring:
    return Scoring(str(eval_cfg.scoring.episode), str(eval_cfg.scoring.overall))


def bootstrap_from(eval_cfg: DictConfig) -> BootstrapSettings:
    m = eval_cfg.metrics
    return BootstrapSettings(int(m.samples), float(m.confidence), int(m.seed))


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
    """Oracle episodes of the same variations, simplifications and step limits."""
    episodes = {key[:2] for key in wanted}
    settings = settings_from(cfg)
    found = []
    for path in sorted((Path(cfg.paths.outputs) / "runs" / "oracle").glob(f"*/{CONFIG_FILE}")):
        other = OmegaConf.load(path).eval
        theirs = EvalSettings(other.simplifications, other.step_limit,
                              step_limits=step_limits(other),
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
