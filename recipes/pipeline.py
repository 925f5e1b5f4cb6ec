"""``python run.py recipe=pipeline``: prepare → train → evaluate, reusing every artifact."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from recipes.evaluate import evaluate
from swiftsage.data.prepare import prepare_data
from swiftsage.evaluate.report import render_report
from swiftsage.evaluate.session import EvalRun


def pipeline(cfg: DictConfig, output_dir: Path) -> EvalRun:
    """Each stage is skipped when the artifact its config hashes to already exists."""
    trains = cfg.agent.uses_swift and cfg.model.trainable
    if trains or "demos" in cfg.agent.get("parts", []):  # the baselines' demonstrations
        prepare_data(cfg.data, cfg.env, Path(cfg.paths.artifacts), force=cfg.force,
                     progress=cfg.progress)  # fmt: skip
    if trains:
        from swiftsage.swift.training import train_swift

        train_swift(cfg, output_dir / "train")
    run = evaluate(cfg, output_dir)
    report = render_report(Path(cfg.paths.outputs) / "runs", eval_name=cfg.eval.name)
    if report:
        (output_dir / "report.md").write_text(report)
        print("All runs of this evaluation so far:\n")
        print(report)
    return run
