"""The ``data/`` config group's schema: which oracle trajectories become Swift examples.

The values and their meaning are in ``conf/data/paper.yaml`` (the other options start
from it); a misspelt key or a value of the wrong type fails when the config is composed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING

from swiftsage.data.formats import DataFormat
from swiftsage.data.selection import VariationOrder
from swiftsage.tasks import TASK_IDS


@dataclass
class DownsampleConfig:
    """The paper's down-sampling: per-task variation caps and dropped actions."""

    seed: int = MISSING
    variation_caps: dict[str, int] = MISSING
    drop_actions: list[str] = MISSING
    drop_action_prefixes: list[str] = MISSING
    min_steps: int = MISSING


@dataclass
class DataConfig:
    """Which oracle trajectories to collect and how to turn them into Swift examples."""

    name: str = MISSING
    tasks: list[str] = field(default_factory=lambda: list(TASK_IDS))  # every task
    splits: dict[str, int | None] = MISSING
    variation_order: VariationOrder = MISSING
    simplifications: str = MISSING
    collect_step_limit: int = MISSING
    max_attempts: int = MISSING
    k: int = MISSING
    format: DataFormat = MISSING
    downsample: DownsampleConfig = field(default_factory=DownsampleConfig)
