"""Which variations to collect (the paper's variation caps) and which steps to keep."""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol, TypeVar

from swiftsage.env.session import SPLITS
from swiftsage.errors import ConfigError
from swiftsage.tasks import TaskSpec


class HasAction(Protocol):
    @property
    def action(self) -> str: ...


StepT = TypeVar("StepT", bound=HasAction)


@dataclass(frozen=True)
class StepFilter:
    """Drops uninformative actions (paper: ``look around`` and ``close door …``)."""

    drop_actions: tuple[str, ...]  # data.downsample.drop_actions
    drop_action_prefixes: tuple[str, ...]  # data.downsample.drop_action_prefixes

    def keeps(self, action: str) -> bool:
        return action not in self.drop_actions and not action.startswith(self.drop_action_prefixes)

    def __call__(self, steps: Sequence[StepT]) -> list[StepT]:
        return [step for step in steps if self.keeps(step.action)]


def check_splits(splits: Mapping[str, int | None]) -> None:
    unknown = [split for split in splits if split not in SPLITS]
    if unknown:
        raise ConfigError(f"unknown split(s) {unknown}; choose from {', '.join(SPLITS)}")
    for split, cap in splits.items():
        if cap is not None and cap < 1:
            raise ConfigError(f"splits.{split} must be >= 1 or null (all), got {cap}")


def select_variations(
    task: TaskSpec,
    split_variations: Mapping[str, Sequence[int]],
    splits: Mapping[str, int | None],
    variation_caps: Mapping[str, int],
    seed: int,
) -> dict[str, list[int]]:
    """The variations of ``task`` to use in each requested split.

    A capped task keeps ``cap`` variations drawn (seeded shuffle) over *all* its
    variations before they are divided into splits, as in the paper, so e.g. 3-3's cap of
    100 out of 900 leaves about 50 in train. Each split then takes its variations in
    order, up to the split's own per-task limit (``None``: all).
    """
    every = sorted(v for split in SPLITS for v in split_variations.get(split, ()))
    cap = variation_caps.get(task.task_id)
    kept = set(every)
    if cap is not None:
        shuffled = list(every)
        random.Random(seed).shuffle(shuffled)
        kept = set(shuffled[:cap])
    selected = {}
    for split, limit in splits.items():
        chosen = [v for v in sorted(split_variations[split]) if v in kept]
        selected[split] = chosen if limit is None else chosen[:limit]
    return selected
