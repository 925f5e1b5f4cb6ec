"""Oracle trajectories and their resumable on-disk store (sharded JSON lines)."""

from __future__ import annotations

import json
import os
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Literal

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
        dropped = 0
        for path in self.shards():
            data = path.read_bytes()
            end = data.rfind(b"\n") + 1
            if end < len(data):
                dropped += len(data) - end
                with path.open("r+b") as handle:
                    handle.truncate(end)
        return dropped

    def __iter__(self) -> Iterator[Trajectory]:
        for path in self.shards():
            with path.open(encoding="utf-8") as handle:
                for line in handle:
                    if line.endswith("\n"):
                        yield Trajectory.from_dict(json.loads(line))

    def keys(self) -> set[tuple[str, str, int]]:
        keys = set()
        for path in self.shards():
            with path.open(encoding="utf-8") as handle:
                for line in handle:
                    if line.endswith("\n"):
                        record = json.loads(line)
                        keys.add((record["split"], record["task_id"], record["variation"]))
        return keys

    def append(self, trajectory: Trajectory) -> None:
        path = self.shard(trajectory.split, trajectory.task_id)
        path.parent.mkdir(parents=True, exist_ok=True)
        line = json.dumps(trajectory.to_dict(), ensure_ascii=False) + "\n"
        with path.open("a", encoding="utf-8") as handle:
            handle.write(line)
            handle.flush()
            os.fsync(handle.fileno())

    def canonicalise(self) -> None:
        for path in self.shards():
            with path.open(encoding="utf-8") as handle:
                lines = [line for line in handle if line.endswith("\n")]
            lines.sort(key=lambda line: json.loads(line)["variation"])
            tmp = path.with_suffix(".jsonl.tmp")
            tmp.write_text("".join(lines), encoding="utf-8")
            os.replace(tmp, path)
