"""Sage's few-shot demonstrations: train-split oracle trajectories in formal action style.

Per task type the shortest successful train trajectories (:mod:`swiftsage.data.demos`),
their actions written as formal calls (``pick up x`` → ``PICK(x)``); actions no formal type
covers (``look around``) and the configured ``skip_prefixes`` are left out.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swiftsage.data.demos import open_demo_store, shortest_successes
from swiftsage.data.trajectories import Trajectory
from swiftsage.sage.actions import ActionTable


@dataclass(frozen=True)
class Demo:
    task_id: str
    variation: int
    task: str
    actions: tuple[str, ...]  # formal calls
    truncated: bool


class DemoBank:
    """Demonstrations per task type, read lazily from a trajectory store."""

    def __init__(self, root: Path, table: ActionTable, cfg: Any) -> None:
        self.store = open_demo_store(root, cfg.count, "the Sage demonstrations")
        self.table = table
        self.count = cfg.count
        self.max_actions = cfg.max_actions
        self.skip_prefixes = tuple(p.lower() for p in cfg.skip_prefixes)
        self._cache: dict[str, tuple[Demo, ...]] = {}

    def for_task(self, task_id: str) -> tuple[Demo, ...]:
        if task_id not in self._cache:
            self._cache[task_id] = self._load(task_id)
        return self._cache[task_id]

    def _load(self, task_id: str) -> tuple[Demo, ...]:
        return tuple(map(self.render, shortest_successes(self.store, task_id, self.count)))

    def render(self, trajectory: Trajectory) -> Demo:
        """``trajectory`` in formal style, cut to ``max_actions``."""
        actions = []
        for step in trajectory.steps:
            if step.action.lower().startswith(self.skip_prefixes):
                continue
            formal = self.table.to_formal(step.action)
            if formal is not None:
                actions.append(formal)
        return Demo(
            trajectory.task_id,
            trajectory.variation,
            trajectory.task_description.strip(),
            tuple(actions[: self.max_actions]),
            truncated=len(actions) > self.max_actions,
        )
