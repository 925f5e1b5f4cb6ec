"""Few-shot demonstrations' source: successful oracle trajectories of the train split.

Sage and the baselines render them differently (formal calls; turns with observations),
but pick them the same way, here. Only ``<store>/train/<task_id>.jsonl`` is ever read, so
no dev or test variation can leak into a prompt.
"""

from __future__ import annotations

import logging
from abc import ABC, abstractmethod
from pathlib import Path
from typing import Generic, TypeVar

from swiftsage.data.trajectories import Trajectory, TrajectoryStore
from swiftsage.errors import ConfigError
from swiftsage.jsonl import read_lines

log = logging.getLogger(__name__)

DEMO_SPLIT = "train"
DemoT = TypeVar("DemoT")


def open_demo_store(root: Path, count: int, purpose: str) -> TrajectoryStore:
    """The trajectory store at ``root``; an error naming the fix if ``count`` > 0 needs it."""
    store = TrajectoryStore(Path(root))
    if count > 0 and not store.root.is_dir():
        raise ConfigError(
            f"no oracle trajectories at {store.root} for {purpose}: run "
            "`python run.py recipe=prepare` first, or set prompt.demos.count=0"
        )
    return store


def shortest_successes(store: TrajectoryStore, task_id: str, count: int) -> list[Trajectory]:
    """Up to ``count`` successful train trajectories of ``task_id``, shortest first (ties:
    lowest variation); none, with a warning, when the store has no shard for the task."""
    if count <= 0:
        return []
    shard = store.shard(DEMO_SPLIT, task_id)
    if not shard.is_file():
        log.warning("no train trajectories of task %s in %s: no demonstration", task_id, shard)
        return []
    trajectories = [Trajectory.from_dict(record) for record in read_lines(shard)]
    good = [t for t in trajectories if t.status == "success" and t.split == DEMO_SPLIT]
    good.sort(key=lambda t: (len(t.steps), t.variation))
    return good[:count]


class TaskDemos(ABC, Generic[DemoT]):
    """Demonstrations per task type, picked from the store once per task and kept.

    Subclasses make demonstrations of the chosen trajectories (:meth:`build`); ``purpose``
    names them in the error about a missing store.
    """

    purpose = "the demonstrations"

    def __init__(self, root: Path, count: int) -> None:
        self.store = open_demo_store(root, count, self.purpose)
        self.count = count
        self._cache: dict[str, tuple[DemoT, ...]] = {}

    def count_for(self, task_id: str) -> int:
        """How many demonstrations ``task_id`` gets (``count`` unless a subclass says)."""
        return self.count

    def for_task(self, task_id: str) -> tuple[DemoT, ...]:
        if task_id not in self._cache:
            picked = self.build(shortest_successes(self.store, task_id, self.count_for(task_id)))
            self._cache[task_id] = picked
        return self._cache[task_id]

    @abstractmethod
    def build(self, trajectories: list[Trajectory]) -> tuple[DemoT, ...]:
        """The demonstrations made of ``trajectories`` (shortest first)."""
