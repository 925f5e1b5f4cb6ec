"""``python run.py recipe=report [recipe.runs=[DIR,…]]``: runs side by side."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from swiftsage.config.run import RunConfig
from swiftsage.errors import ConfigError
from swiftsage.evaluate.explorer import write_index
from swiftsage.evaluate.play.records import run_records
from swiftsage.evaluate.results.report import find_runs, render_report


def report(
    cfg: DictConfig,
    output_dir: Path,
    *,
    runs: list[str] | None = None,
    eval_name: str | None = None,
) -> str:
    """Every run under ``<outputs>/runs`` (or the listed ``recipe.runs``), one column each."""
    run = RunConfig.of(cfg)
    source = [Path(r) for r in runs] if runs else run.runs
    missing = [str(r) for r in runs or () if not run_records(Path(r))]
    if missing:
        raise ConfigError(f"not an evaluation run folder with records: {missing}")
    table = render_report(source, eval_name, run.eval.bootstrap())
    if not table:
        raise ConfigError(f"no finished episodes found under {source}")
    output_dir.mkdir(parents=True, exist_ok=True)
    (output_dir / "report.md").write_text(table)
    if run.explorer.enabled:
        folders = [Path(r) for r in runs] if runs else find_runs(source, eval_name)
        title = f"Evaluation {eval_name or 'runs'}: trajectory explorer"
        page = write_index(output_dir / "explorer.html", folders, run.explorer, title)
        print(f"explorer: {page}")
    print(table)
    return table
