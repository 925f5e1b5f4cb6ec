"""Sage's few-shot demonstrations: train-split oracle trajectories in formal action style.

Per task type the shortest successful train trajectories (:mod:`swiftsage.data.demos`),
their actions written as formal calls (``pick up x`` → ``PICK(x)``); actions no formal type
covers (``look around``) and the configured ``skip_prefixes`` are left out.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swiftsage.data.demos import TaskDemos
from swiftsage.data.trajectories import Trajectory
from swiftsage.sage.actions import ActionTable


@dataclass(frozen=True)
class Demo:
    task_id: str
    variation: int
    task: str
    actions: tuple[str, ...]  # formal calls
    truncated: bool


class DemoBank(TaskDemos[Demo]):
    """Sage's demonstrations per task type, read lazily from a trajectory store."""

    purpose = "the Sage demonstrations"

    def __init__(self, root: Path, table: ActionTable, cfg: Any) -> None:
        super().__init__(root, cfg.count)
        self.table = table
        self.max_actions = cfg.max_actions
        self.skip_prefixes = tuple(p.lower() for p in cfg.skip_prefixes)

    def build(self, trajectories: list[Trajectory]) -> tuple[Demo, ...]:
        return tuple(map(self.render, trajectories))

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
