"""``python run.py recipe=pipeline``: prepare → train → evaluate, reusing every artifact."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from recipes.evaluate import evaluate_stage
from recipes.prepare import prepare_run
from recipes.stages import Outcome, StageClock
from recipes.train import train_run
from swiftsage.agents.config import Part
from swiftsage.config.identity import eval_folder
from swiftsage.config.run import RunConfig
from swiftsage.evaluate.play.evaluation import EvalRun
from swiftsage.evaluate.results.report import render_report
from swiftsage.plan import Stage, begin


def pipeline_stages(run: RunConfig) -> list[Stage]:
    """Prepare when Swift trains here or the agent shows demonstrations; train when Swift
    trains here; always evaluate."""
    trains = run.agent.uses_swift and run.model.trainable
    stages = [Stage.prepare] if trains or Part.demos in run.agent.parts else []
    return [*stages, *([Stage.train] if trains else []), Stage.evaluate]


def pipeline(cfg: DictConfig, output_dir: Path, *, dry_run: bool = False) -> EvalRun | None:
    """Each stage is skipped when the artifact its config hashes to already exists; the
    plan and the checks of every stage come before the first (``dry_run``: only they);
    each stage prints its wall time and whether it was reused."""
    run = RunConfig.of(cfg)
    stages = pipeline_stages(run)
    if not begin(run, "pipeline", stages, eval_folder=eval_folder(run), dry_run=dry_run):
        return None
    clock = StageClock(output_dir)
    if Stage.prepare in stages:
        with clock.stage("prepare") as stage:
            if prepare_run(run).report is None:
                stage.outcome = Outcome.reused
    if Stage.train in stages:
        with clock.stage("train") as stage:
            if not train_run(run, output_dir / "train").trained:
                stage.outcome = Outcome.reused
    with clock.stage(f"evaluate {run.agent.name}") as stage:
        result = evaluate_stage(run, output_dir)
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
