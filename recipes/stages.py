"""The wall time of each stage of a pipeline run, and whether it reused earlier work.

Each stage prints one line when it ends and is added to ``stages.jsonl`` in the job's
output folder; the pipeline prints its stages as a table, and at the end of a multirun
:class:`StageSummary` prints (and saves as ``stages.md``) the table of every job.
"""

from __future__ import annotations

import json
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from enum import StrEnum
from pathlib import Path
from time import perf_counter
from typing import Any

from hydra.experimental.callback import Callback
from omegaconf import DictConfig, OmegaConf

from swiftsage.evaluate.results.sweep import swept_values

STAGES_FILE = "stages.jsonl"


class Outcome(StrEnum):
    ran = "ran"
    reused = "reused"  # the artifact (or every episode) was already there
    resumed = "resumed"  # some episodes were already there, the rest were played


@dataclass
class StageTime:
    stage: str
    seconds: float = 0.0
    outcome: Outcome = Outcome.ran


class StageClock:
    """Times the stages of one job; ``stages.jsonl`` in ``output_dir`` holds this run's."""

    def __init__(self, output_dir: Path) -> None:
        self.path = output_dir / STAGES_FILE
        self.stages: list[StageTime] = []

    @contextmanager
    def stage(self, name: str) -> Iterator[StageTime]:
        """Time the ``with`` block; the block sets the yielded record's ``outcome``."""
        record = StageTime(name)
        start = perf_counter()
        yield record
        record.seconds = perf_counter() - start
        self.stages.append(record)
        print(f"[stage] {name}: {record.seconds:.1f} s, {record.outcome}")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.path.write_text("".join(json.dumps(asdict(s)) + "\n" for s in self.stages))

    def table(self) -> str:
        return stage_table([("", s) for s in self.stages])


def stage_table(rows: list[tuple[str, StageTime]]) -> str:
    """A markdown table of ``(job, stage)`` rows (a job column when any job is named)."""
    jobs = any(job for job, _ in rows)
    head = ["job"] * jobs + ["stage", "wall time", "outcome"]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * (len(head) - 2) + "---:|---|"]
    for job, stage in rows:
        cells = [job] * jobs + [stage.stage, f"{stage.seconds:.1f} s", str(stage.outcome)]
        lines.append("| " + " | ".join(cells) + " |")
    total = sum(stage.seconds for _, stage in rows)
    lines.append("| " + " | ".join([""] * jobs + ["total", f"{total:.1f} s", ""]) + " |")
    return "\n".join(lines) + "\n"


def read_stages(job_dir: Path) -> list[StageTime]:
    lines = (job_dir / STAGES_FILE).read_text().splitlines()
    return [
        StageTime(d["stage"], d["seconds"], Outcome(d["outcome"])) for d in map(json.loads, lines)
    ]


def sweep_stages(sweep_dir: Path) -> list[tuple[str, StageTime]]:
    """Every job's stages under ``sweep_dir``, each labelled by its swept values."""
    jobs = sorted(p.parent for p in sweep_dir.rglob(STAGES_FILE))
    overrides = []
    for job in jobs:
        saved = job / ".hydra" / "overrides.yaml"
        overrides.append(list(OmegaConf.load(saved)) if saved.exists() else [])
    rows = []
    for job, values in zip(jobs, swept_values(overrides), strict=True):
        label = ", ".join(f"{k.rpartition('.')[2]}={v}" for k, v in values.items()) or job.name
        rows.extend((label, stage) for stage in read_stages(job))
    return rows


class StageSummary(Callback):
    """Hydra callback (``hydra.callbacks``): every job's stages once the multirun ends."""

    def on_multirun_end(self, config: DictConfig, **kwargs: Any) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        rows = sweep_stages(sweep_dir)
        if rows:
            table = stage_table(rows)
            (sweep_dir / "stages.md").write_text(table)
            print(f"\nStages of every job (wall time; {sweep_dir / 'stages.md'}):\n")
            print(table)
