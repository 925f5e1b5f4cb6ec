"""``python run.py recipe=pipeline``: prepare → train → evaluate, reusing every artifact."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from recipes.evaluate import evaluate
from recipes.prepare import prepare_run
from recipes.stages import Outcome, StageClock
from recipes.train import train_run
from swiftsage.agents.config import Part
from swiftsage.config.run import RunConfig
from swiftsage.evaluate.report import render_report
from swiftsage.evaluate.session import EvalRun


def pipeline(cfg: DictConfig, output_dir: Path) -> EvalRun:
    """Each stage is skipped when the artifact its config hashes to already exists; each
    prints its wall time and whether it was reused."""
    run = RunConfig.of(cfg)
    clock = StageClock(output_dir)
    trains = run.agent.uses_swift and run.model.trainable
    if trains or Part.demos in run.agent.parts:  # the baselines' demonstrations
        with clock.stage("prepare") as stage:
            if prepare_run(run).report is None:
                stage.outcome = Outcome.reused
    if trains:
        with clock.stage("train") as stage:
            if not train_run(run, output_dir / "train").trained:
                stage.outcome = Outcome.reused
    with clock.stage(f"evaluate {run.agent.name}") as stage:
        result = evaluate(cfg, output_dir)
        if result.summary.skipped:
            played = result.summary.finished + result.summary.errors
            stage.outcome = Outcome.resumed if played else Outcome.reused
    report = render_report(run.runs, eval_name=run.eval.name)
    if report:
        (output_dir / "report.md").write_text(report)
        print("All runs of this evaluation so far:\n")
        print(report)
    print("This job's stages (wall time):\n")
    print(clock.table())
    return result
