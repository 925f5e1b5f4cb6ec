"""``python run.py recipe=evaluate agent=NAME``: play test episodes, then tables and plots."""

from __future__ import annotations

import json
from pathlib import Path

from omegaconf import DictConfig

from swiftsage.config.assembly import assemble_agents, eval_job
from swiftsage.config.identity import eval_folder
from swiftsage.config.run import RunConfig
from swiftsage.evaluate.play.evaluation import EvalRun, evaluate_agent
from swiftsage.evaluate.play.shards import Shard
from swiftsage.evaluate.results.sweep import RUN_POINTER
from swiftsage.plan import Stage, begin


def evaluate(cfg: DictConfig, output_dir: Path, *, dry_run: bool = False) -> EvalRun | None:
    """Evaluate ``cfg.agent`` on ``cfg.eval``; rerunning the command resumes the run. The
    plan and the preflight checks come first (``dry_run``: only they)."""
    run = RunConfig.of(cfg)
    if not begin(run, "evaluate", [Stage.evaluate], eval_folder=eval_folder(run), dry_run=dry_run):
        return None
    return evaluate_stage(run, output_dir)


def evaluate_stage(run: RunConfig, output_dir: Path) -> EvalRun:
    """Play the episodes, then write and print the results (no plan, no checks)."""
    Shard.parse(run.eval.shard)  # a bad spec fails before any model loads
    make_agent, policy = assemble_agents(run)
    result = evaluate_agent(eval_job(run), make_agent, policy=policy)
    output_dir.mkdir(parents=True, exist_ok=True)
    (output_dir / "results.md").write_text(result.table)
    (output_dir / RUN_POINTER).write_text(json.dumps({"run": str(result.folder)}) + "\n")
    print(
        f"\n{result.summary.finished} episodes played, {result.summary.skipped} already done, "
        f"{result.summary.errors} failed: {result.folder}\n"
    )
    print(result.table)
    return result
