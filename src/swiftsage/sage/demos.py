"""Few-shot demonstrations: oracle trajectories of the train split, in formal action style.

Only ``<store>/train/<task_id>.jsonl`` is ever read, so no dev or test variation can leak
into a prompt. Per task type the shortest successful trajectories are used (ties: lowest
variation), their actions written as formal calls (``pick up x`` → ``PICK(x)``); actions no
formal type covers (``look around``) and the configured ``skip_prefixes`` are left out.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swiftsage.data.trajectories import Trajectory, TrajectoryStore
from swiftsage.errors import ConfigError
from swiftsage.jsonl import read_lines
from swiftsage.sage.actions import ActionTable

log = logging.getLogger(__name__)

DEMO_SPLIT = "train"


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
        self.store = TrajectoryStore(Path(root))
        if not self.store.root.is_dir():
            raise ConfigError(
                f"no oracle trajectories at {self.store.root} for the Sage demonstrations: "
                "run `python run.py recipe=prepare` first, or set prompt.demos.count=0"
            )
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
        if self.count <= 0:
            return ()
        shard = self.store.shard(DEMO_SPLIT, task_id)
        if not shard.is_file():
            log.warning("no train trajectories of task %s in %s: no demonstration", task_id, shard)
            return ()
        trajectories = [Trajectory.from_dict(record) for record in read_lines(shard)]
        good = [t for t in trajectories if t.status == "success" and t.split == DEMO_SPLIT]
        good.sort(key=lambda t: (len(t.steps), t.variation))
        return tuple(self.render(t) for t in good[: self.count])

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
