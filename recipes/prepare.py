"""``python run.py recipe=prepare``: the Swift imitation dataset from ScienceWorld's oracle."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from swiftsage.config.run import RunConfig
from swiftsage.data.prepare import PreparedData, prepare_data
from swiftsage.plan import Stage, begin


def prepare_run(run: RunConfig) -> PreparedData:
    """Collect, down-sample and format (or reuse) the dataset ``run.data`` describes."""
    return prepare_data(run.data, run.env, run.dataset, run.trajectories, force=run.force,
                        progress=run.progress)  # fmt: skip


def prepare(cfg: DictConfig, output_dir: Path, *, dry_run: bool = False) -> PreparedData | None:
    """Collect, down-sample and format the data; print and save the statistics table (the
    plan and the checks first; ``dry_run``: only they)."""
    run = RunConfig.of(cfg)
    if not begin(run, "prepare", [Stage.prepare], dry_run=dry_run):
        return None
    prepared = prepare_run(run)
    output_dir.mkdir(parents=True, exist_ok=True)
    (output_dir / "stats.md").write_text(prepared.stats_table)
    sizes = ", ".join(f"{split} {len(rows):,}" for split, rows in prepared.dataset.items())
    print(f"\nSwift dataset ({sizes} examples): {prepared.path}\n")
    print(prepared.stats_table)
    return prepared
