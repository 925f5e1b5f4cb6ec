"""The prepare pipeline: select → collect → down-sample → format → save (+ stats)."""

from __future__ import annotations

import json
import logging
import shutil
from dataclasses import dataclass
from pathlib import Path

from datasets import DatasetDict, load_from_disk
from omegaconf import OmegaConf

from swiftsage.data.build import build_dataset, stats_csv, stats_markdown
from swiftsage.data.collect import Collector, CollectReport
from swiftsage.data.config import DataConfig
from swiftsage.data.formats import make_formatter
from swiftsage.data.selection import StepFilter, check_splits
from swiftsage.env import EnvConfig, open_pool, validate_simplifications
from swiftsage.errors import ConfigError
from swiftsage.tasks import resolve_tasks

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class PreparedData:
    """Where a prepared dataset lives and what went into it."""

    path: Path
    dataset: DatasetDict
    stats_table: str
    report: CollectReport | None  # None: an earlier run's dataset was reused


def _validate(data: DataConfig) -> None:
    tasks = resolve_tasks(data.tasks)
    if not tasks:
        raise ConfigError("data.tasks is empty: name at least one task id")
    check_splits(data.splits)
    make_formatter(data.format, data.k)
    for task in tasks:
        validate_simplifications(data.simplifications, task)


def prepare_data(
    data: DataConfig,
    env: EnvConfig,
    out: Path,
    trajectories: Path,
    *,
    force: bool = False,
    progress: bool = True,
) -> PreparedData:
    """Build (or reuse) the dataset ``data`` describes in ``out``, from the gold replays
    collected into (or found in) ``trajectories``; resumable at every stage."""
    _validate(data)
    if (out / "dataset").exists() and not force:
        log.info("reusing the prepared dataset at %s", out)
        return PreparedData(
            out, load_from_disk(str(out / "dataset")), (out / "stats.md").read_text(), None
        )

    tasks = resolve_tasks(data.tasks)
    collector = Collector(trajectories, lambda: open_pool(env, worlds_per_jvm=1), progress=progress)
    try:
        down = data.downsample
        selection = collector.plan(
            tasks, data.splits, down.variation_caps, down.seed, data.variation_order
        )
        report = collector.collect(
            selection,
            simplifications=data.simplifications,
            step_limit=data.collect_step_limit,
            max_attempts=data.max_attempts,
        )
    finally:
        collector.close()
    if report.errors:
        log.warning(
            "%d replays failed (see %s/errors.jsonl); rerun to retry them",
            len(report.errors),
            collector.root,
        )
    if report.incomplete:
        log.warning(
            "%d gold replays ended below 100 and are left out: %s",
            len(report.incomplete),
            report.incomplete[:10],
        )

    step_filter = StepFilter(tuple(down.drop_actions), tuple(down.drop_action_prefixes))
    dataset, stats = build_dataset(
        collector.store, selection, make_formatter(data.format, data.k), step_filter, down.min_steps
    )
    table = stats_markdown(stats)
    _save(out, dataset, data, selection, table, stats_csv(stats))
    return PreparedData(out, dataset, table, report)


def _save(
    out: Path, dataset: DatasetDict, data: DataConfig, selection: dict, table: str, csv: str
) -> None:
    """Write everything to a temporary folder, then move it into place in one rename."""
    tmp = out.with_name(out.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    dataset.save_to_disk(str(tmp / "dataset"))
    (tmp / "stats.md").write_text(table)
    (tmp / "stats.csv").write_text(csv)
    (tmp / "selection.json").write_text(json.dumps(selection, indent=1))
    (tmp / "config.yaml").write_text(OmegaConf.to_yaml(OmegaConf.structured(data)))
    shutil.rmtree(out, ignore_errors=True)
    tmp.rename(out)
