"""A multirun's summary at its sweep folder: score (with CIs) against the swept values.

Each evaluating job leaves ``run.json`` (its run folder) in its output folder, and Hydra
its ``.hydra/overrides.yaml``; at the end of the multirun :class:`SweepSummary` reads them,
writes ``sweep.md`` (a table) and ``sweep.png`` (the plot) into the sweep folder, and with
``logger=wandb`` logs both as one W&B run in the sweep's group.
"""

from __future__ import annotations

import json
import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from swiftsage.evaluate.results.report import load_runs
from swiftsage.evaluate.results.tables import Row

log = logging.getLogger(__name__)

RUN_POINTER = "run.json"  # written by the evaluate recipe into its output folder


@dataclass(frozen=True)
class SweepPoint:
    values: dict[str, str]  # swept key -> value of this job
    label: str
    overall: Row


def swept_values(overrides: list[list[str]]) -> list[dict[str, str]]:
    """Per job, the overrides whose values differ between the jobs."""
    parsed = [dict(o.lstrip("+~").split("=", 1) for o in job if "=" in o) for job in overrides]
    keys = sorted({k for job in parsed for k in job})
    varying = [k for k in keys if len({job.get(k) for job in parsed}) > 1]
    return [{k: job.get(k, "") for k in varying} for job in parsed]


def collect(sweep_dir: Path) -> list[SweepPoint]:
    """The sweep's evaluated jobs, in job order."""
    jobs = sorted(p.parent for p in Path(sweep_dir).rglob(RUN_POINTER))
    overrides = []
    folders = []
    for job in jobs:
        hydra_overrides = job / ".hydra" / "overrides.yaml"
        overrides.append(list(OmegaConf.load(hydra_overrides)) if hydra_overrides.exists() else [])
        folders.append(Path(json.loads((job / RUN_POINTER).read_text())["run"]))
    runs = {run.folder: run for run in load_runs(folders)}
    points = []
    for folder, values in zip(folders, swept_values(overrides), strict=True):
        run = runs.get(folder)
        if run is not None and run.results.groups:
            points.append(SweepPoint(values, run.label, run.results.groups[-1]))
    return sorted(points, key=lambda p: [_order(v) for v in p.values.values()])


def _order(value: str) -> tuple[int, float, str]:
    """Numbers in numeric order, before other values in text order."""
    try:
        return (0, float(value), "")
    except ValueError:
        return (1, 0.0, value)


def _value(row: Row, name: str, digits: int = 1) -> str:
    low, high = getattr(row, f"{name}_low"), getattr(row, f"{name}_high")
    return f"{getattr(row, name):.{digits}f} [{low:.{digits}f}, {high:.{digits}f}]"


def sweep_markdown(points: list[SweepPoint]) -> str:
    keys = list(points[0].values) if points else []
    header = [*keys, "run", "episodes", "score [95% CI]", "success % [95% CI]"]
    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    for p in points:
        cells = [*(p.values[k] for k in keys), p.label, str(p.overall.episodes),
                 _value(p.overall, "score"), _value(p.overall, "success")]  # fmt: skip
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def _score_interval(row: Row) -> tuple[float, float]:
    """``row``'s score interval, which ``summarize`` gives every group row."""
    if row.score_low is None or row.score_high is None:
        raise ValueError(f"the {row.name!r} row has no score interval")
    return row.score_low, row.score_high


def ordered_axis(points: list[SweepPoint]) -> list[float] | None:
    """The swept values as numbers when one key is swept over numbers (an ordered axis);
    ``None`` for categories (agents, LLMs) or several keys."""
    keys = list(points[0].values) if points else []
    if len(keys) != 1:
        return None
    try:
        return [float(p.values[keys[0]]) for p in points]
    except ValueError:
        return None


def sweep_plot(points: list[SweepPoint], path: Path) -> Path:
    """Overall score with its interval against the swept value(s)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [", ".join(f"{k}={v}" for k, v in p.values.items()) or p.label for p in points]
    keys = list(points[0].values)
    xs = ordered_axis(points)
    positions = xs if xs is not None else list(range(len(points)))
    scores = [p.overall.score for p in points]
    intervals = [_score_interval(p.overall) for p in points]
    errors = [
        [s - low for s, (low, _) in zip(scores, intervals, strict=True)],
        [high - s for s, (_, high) in zip(scores, intervals, strict=True)],
    ]
    fig, ax = plt.subplots(figsize=(max(4.0, 1.2 * len(points)), 3.2))
    # a line only joins ordered values (K = 1, 5, 10); categories are separate points
    ax.errorbar(positions, scores, yerr=errors, fmt="o-" if xs is not None else "o", capsize=4)
    if xs is None:
        ax.set_xticks(positions, names, rotation=20, ha="right", fontsize=8)
    else:
        ax.set_xlabel(keys[0])
    ax.set_ylabel("overall score (95% CI)")
    ax.set_ylim(-3, 103)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def write_summary(sweep_dir: Path) -> list[SweepPoint]:
    """Write ``sweep.md`` and ``sweep.png`` for the evaluated jobs under ``sweep_dir``."""
    points = collect(sweep_dir)
    if points:
        (Path(sweep_dir) / "sweep.md").write_text(sweep_markdown(points))
        sweep_plot(points, Path(sweep_dir) / "sweep.png")
    return points


class SweepSummary(Callback):
    """Hydra callback (``hydra.callbacks``): the summary once every job has finished."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        points = write_summary(sweep_dir)
        if not points:
            return
        log.info("sweep summary: %s", sweep_dir / "sweep.md")
        logger = config.get("logger")
        if logger and str(logger.get("_target_", "")).endswith("WandbLogger"):
            self._log_wandb(logger, sweep_dir, points)

    @staticmethod
    def _log_wandb(settings: DictConfig, sweep_dir: Path, points: list[SweepPoint]) -> None:
        import wandb

        keys = list(points[0].values)
        run = wandb.init(
            project=settings.project, group=settings.get("group") or sweep_dir.name,
            name=f"sweep-{sweep_dir.name}", job_type="sweep-summary", mode=settings.mode,
            dir=str(sweep_dir), tags=[*(settings.get("tags") or []), "sweep"],
            reinit="finish_previous",
        )  # fmt: skip
        heads = ("run", "episodes", "score", "score_low", "score_high", "success")
        columns: list[str | int] = [*keys, *heads]  # wandb's annotation: a list of str | int
        data = [
            [*(p.values[k] for k in keys), p.label, p.overall.episodes, p.overall.score,
             p.overall.score_low, p.overall.score_high, p.overall.success]
            for p in points
        ]  # fmt: skip
        run.log({"sweep": wandb.Table(columns=columns, data=data),
                 "sweep_plot": wandb.Image(str(sweep_dir / "sweep.png"))})  # fmt: skip
        run.finish()
