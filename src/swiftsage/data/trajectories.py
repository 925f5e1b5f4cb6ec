"""Oracle trajectories and their resumable on-disk store (sharded JSON lines)."""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Literal

from swiftsage import jsonl
from swiftsage.env.records import StepRecord

Status = Literal["success", "incomplete"]


@dataclass(frozen=True)
class Trajectory:
    """One gold replay: every step's action, outcome and the state before it.

    ``status`` is ``"success"`` when the replay reached score 100, else ``"incomplete"``
    (kept on disk and reported, never used as training data).
    """

    task_id: str
    variation: int
    split: str
    simplifications: str
    task_description: str
    steps: tuple[StepRecord, ...]
    final_score: int
    status: Status
    attempts: int

    @property
    def key(self) -> tuple[str, str, int]:
        return (self.split, self.task_id, self.variation)

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        data["steps"] = [step.to_dict() for step in self.steps]
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Trajectory:
        steps = tuple(StepRecord.from_dict(step) for step in data["steps"])
        return cls(**{**data, "steps": steps})


class TrajectoryStore:
    """Trajectories under ``root/<split>/<task_id>.jsonl``, one JSON object per line.

    Appends are flushed and fsynced one trajectory at a time, so a killed run loses at most
    the line it was writing; :meth:`repair` drops such a torn last line. :meth:`canonicalise`
    rewrites each shard sorted by variation (atomically), so the shards do not depend on
    the order in which parallel workers finished.
    """

    def __init__(self, root: Path) -> None:
        self.root = Path(root)

    def shard(self, split: str, task_id: str) -> Path:
        return self.root / split / f"{task_id}.jsonl"

    def shards(self) -> list[Path]:
        return sorted(self.root.glob("*/*.jsonl"))

    def repair(self) -> int:
        """Truncate every shard after its last complete line; return the bytes dropped."""
        return sum(jsonl.repair(path) for path in self.shards())

    def __iter__(self) -> Iterator[Trajectory]:
        for path in self.shards():
            yield from map(Trajectory.from_dict, jsonl.read_lines(path))

    def keys(self) -> set[tuple[str, str, int]]:
        return {
            (record["split"], record["task_id"], record["variation"])
            for path in self.shards()
            for record in jsonl.read_lines(path)
        }

    def append(self, trajectory: Trajectory) -> None:
        jsonl.append_line(self.shard(trajectory.split, trajectory.task_id), trajectory.to_dict())

    def canonicalise(self) -> None:
        for path in self.shards():
            with path.open(encoding="utf-8") as handle:
                lines = [line for line in handle if line.endswith("\n")]
            lines.sort(key=lambda line: json.loads(line)["variation"])
            tmp = path.with_suffix(".jsonl.tmp")
            tmp.write_text("".join(lines), encoding="utf-8")
            os.replace(tmp, path)
