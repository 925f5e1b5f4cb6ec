"""Side-by-side results of several evaluation runs, recomputed from their records."""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from omegaconf import OmegaConf

from swiftsage.evaluate.records import RunRecords
from swiftsage.evaluate.results import Results, side_by_side, summarize


def load_run(folder: Path) -> tuple[str, Results]:
    """``(label, results)`` of the run in ``folder`` (``agent@hash``)."""
    config = OmegaConf.load(folder / "config.yaml")
    agent = config.agent.name
    records = list(RunRecords(folder).finished().values())
    return f"{agent}@{folder.name[:6]}", summarize(records, agent, config.agent.paper_row)


def find_runs(root: Path, eval_name: str | None = None) -> list[Path]:
    """Run folders under ``root`` (``<agent>/<hash>``), optionally of one ``eval`` option."""
    folders = sorted({p.parent for p in root.glob(f"*/*/{RunRecords.PATTERN}")})
    if eval_name is None:
        return folders
    return [f for f in folders if OmegaConf.load(f / "config.yaml").eval.name == eval_name]


def render_report(root_or_runs: Path | Iterable[Path], eval_name: str | None = None) -> str:
    """A markdown table of every run's scores, one column per run ('' when none)."""
    if isinstance(root_or_runs, Path):
        folders = find_runs(root_or_runs, eval_name)
    else:
        folders = list(root_or_runs)
    runs = dict(load_run(folder) for folder in folders)
    runs = {name: results for name, results in runs.items() if results.tasks}
    return side_by_side(runs) if runs else ""
