"""Which variations to collect (the paper's variation caps) and which steps to keep."""

from __future__ import annotations

import random
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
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


class VariationOrder(StrEnum):
    """Which variations a split's per-task limit keeps (``data.variation_order``)."""

    first = "first"  # the lowest ids (the paper's "first 10 dev variations")
    spread = "spread"  # evenly spaced over the split's ids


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
    order: VariationOrder = VariationOrder.first,
) -> dict[str, list[int]]:
    """The variations of ``task`` to use in each requested split.

    A capped task keeps ``cap`` variations drawn (seeded shuffle) over *all* its
    variations before they are divided into splits, as in the paper, so e.g. 3-3's cap of
    100 out of 900 leaves about 50 in train. Each split then keeps up to its own per-task
    limit (``None``: all) of them: the first ones in id order, or with
    ``VariationOrder.spread`` ones evenly spaced over the split. Variation ids are often
    ordered by the thing they vary (6-2's first 12 train variations all ask for green
    paint, the next 6 for orange), so a small first-N sample can miss whole kinds.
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
        selected[split] = _limited(chosen, limit, order)
    return selected


def _limited(variations: list[int], limit: int | None, order: VariationOrder) -> list[int]:
    if limit is None or limit >= len(variations):
        return variations
    if order is VariationOrder.spread:
        return [variations[i * len(variations) // limit] for i in range(limit)]
    return variations[:limit]
