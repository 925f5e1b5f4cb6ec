"""Swift's input for a live episode, built by the same code that wrote the training data."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from swiftsage.data.config import DataConfig
from swiftsage.data.formats import ExecutedStep, Formatter, V4Formatter, make_formatter
from swiftsage.data.selection import StepFilter
from swiftsage.errors import ConfigError


@dataclass(frozen=True)
class ContextBuilder:
    """The step filter and formatter of ``prepare``, applied to an episode being played.

    ``prepare`` turns a trajectory into examples by filtering its steps and formatting
    ``steps[:i]`` with the look and inventory before ``steps[i]``; this applies the same two
    functions to the steps executed so far and the current look and inventory, so the
    strings Swift sees at inference are those it was trained on.
    """

    formatter: Formatter
    step_filter: StepFilter

    @classmethod
    def create(
        cls,
        data_format: str,
        k: int,
        drop_actions: Sequence[str],
        drop_action_prefixes: Sequence[str],
    ) -> ContextBuilder:
        return cls(
            make_formatter(data_format, k),
            StepFilter(tuple(drop_actions), tuple(drop_action_prefixes)),
        )

    @classmethod
    def from_data_config(cls, data: DataConfig) -> ContextBuilder:
        """The builder for the dataset that ``data`` describes (its format, K and filter)."""
        down = data.downsample
        return cls.create(data.format, data.k, down.drop_actions, down.drop_action_prefixes)

    def __call__(
        self, task: str, executed: Sequence[ExecutedStep], look: str, inventory: str
    ) -> str:
        """The context for choosing the next action.

        ``executed``: the episode's steps so far (e.g. ``StepRecord``s, oldest first);
        ``look`` and ``inventory``: the state now, before the next action.
        """
        kept = self.step_filter(executed)
        if not kept:
            raise ValueError(
                "Swift's context needs at least one executed step that the step filter keeps "
                f"(it drops {list(self.step_filter.drop_actions)} and actions starting with "
                f"{list(self.step_filter.drop_action_prefixes)}); take a first action before "
                "asking Swift"
            )
        return self.formatter.context(task, kept, look, inventory)

    def render(self, task: str, time: int, entries: Sequence[Any], look: str, inventory: str,
               places: Sequence[str]) -> str:  # fmt: skip
        """The context from a history the caller built (the released code's cleaned one,
        docs/released-code.md#b5): no step filter; only the v4 format can write it."""
        if not isinstance(self.formatter, V4Formatter):
            raise ConfigError(
                f"switch=original writes Swift's input in the v4 format; data.format is "
                f"{type(self.formatter).__name__} (use data.format=v4)"
            )
        return self.formatter.render(task, time, entries, look, inventory, places)
