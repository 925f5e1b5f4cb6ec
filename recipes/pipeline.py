"""``python run.py recipe=pipeline``: prepare → train → evaluate, reusing every artifact."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from recipes.evaluate import evaluate
from recipes.prepare import prepare_run
from recipes.train import train_run
from swiftsage.agents.config import Part
from swiftsage.config.run import RunConfig
from swiftsage.evaluate.report import render_report
from swiftsage.evaluate.session import EvalRun


def pipeline(cfg: DictConfig, output_dir: Path) -> EvalRun:
    """Each stage is skipped when the artifact its config hashes to already exists."""
    run = RunConfig.of(cfg)
    trains = run.agent.uses_swift and run.model.trainable
    if trains or Part.demos in run.agent.parts:  # the baselines' demonstrations
        prepare_run(run)
    if trains:
        train_run(run, output_dir / "train")
    result = evaluate(cfg, output_dir)
    report = render_report(run.runs, eval_name=run.eval.name)
    if report:
        (output_dir / "report.md").write_text(report)
        print("All runs of this evaluation so far:\n")
        print(report)
    return result
