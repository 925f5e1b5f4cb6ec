"""``python run.py recipe=report [recipe.runs=[DIR,…]]``: runs side by side."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from swiftsage.errors import ConfigError
from swiftsage.evaluate.records import RunRecords
from swiftsage.evaluate.report import render_report


def report(
    cfg: DictConfig,
    output_dir: Path,
    *,
    runs: list[str] | None = None,
    eval_name: str | None = None,
) -> str:
    """Every run under ``<outputs>/runs`` (or the listed ``recipe.runs``), one column each."""
    source = [Path(r) for r in runs] if runs else Path(cfg.paths.outputs) / "runs"
    missing = [str(r) for r in runs or () if not RunRecords.is_run(Path(r))]
    if missing:
        raise ConfigError(f"not an evaluation run folder (no episodes*.jsonl): {missing}")
    table = render_report(source, eval_name)
    if not table:
        raise ConfigError(f"no finished episodes found under {source}")
    output_dir.mkdir(parents=True, exist_ok=True)
    (output_dir / "report.md").write_text(table)
    print(table)
    return table
