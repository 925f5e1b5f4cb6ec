"""``python run.py recipe=export``: oracle trajectories and run episodes as chat data."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from swiftsage.config.run import RunConfig, typed
from swiftsage.errors import ConfigError
from swiftsage.evaluate.config import ExportConfig
from swiftsage.evaluate.export import ExportReport, ExportSources, gather, write_export


def run_folder_of(name: str, runs: Path) -> Path:
    """``export.runs`` entry as a folder: a path, or ``<agent>/<hash>`` under ``runs``."""
    path = Path(name)
    if path.is_dir() or not (runs / path).is_dir():
        return path
    return runs / path


def export(cfg: DictConfig, output_dir: Path) -> ExportReport:
    """Write the oracle's trajectories (``export.oracle``) and the ``export.runs``
    episodes in every ``export.formats`` layout, one dataset split per split."""
    run = RunConfig.of(cfg)
    settings = typed(cfg.export, [ExportConfig], "export")
    runs = tuple(run_folder_of(name, run.runs) for name in settings.runs)
    if not settings.oracle and not runs:
        raise ConfigError("nothing to export: export.oracle is false and export.runs is empty")
    trajectories = run.trajectories if settings.oracle else None
    if trajectories is not None and not trajectories.is_dir():
        raise ConfigError(f"export.oracle: no oracle trajectories at {trajectories}; run "
                          "`python run.py recipe=prepare` with the same data/ first")  # fmt: skip
    sources = ExportSources(trajectories, runs, tuple(run.data.tasks))
    episodes = gather(sources, run.env, run.trajectories)
    out = Path(settings.out) if settings.out else output_dir
    report = write_export(episodes, settings.formats, settings.splits, out, progress=run.progress)
    print(f"\nExported {report.summary(settings.formats)}")
    return report
