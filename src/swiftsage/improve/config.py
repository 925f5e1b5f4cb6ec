"""The ``improve`` node's schema (``conf/recipe/improve.yaml`` holds its values and meaning)."""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING


@dataclass
class PlayConfig:
    """Which episodes each round plays to harvest from."""

    split: str = MISSING
    variations_per_task: int | None = MISSING
    allow_test: bool = MISSING


@dataclass
class HarvestConfig:
    """Which played steps become Swift examples."""

    sage_rewarded: bool = MISSING
    min_episode_score: int | None = MISSING
    drop_fatal: bool = MISSING


@dataclass
class MixConfig:
    """How many times each source's examples enter a round's training split."""

    oracle: float = MISSING
    harvested: float = MISSING
    seed: int = MISSING


@dataclass
class ImproveConfig:
    """Rounds of play → harvest → fine-tune → evaluate."""

    rounds: int = MISSING
    play: PlayConfig = field(default_factory=PlayConfig)
    harvest: HarvestConfig = field(default_factory=HarvestConfig)
    mix: MixConfig = field(default_factory=MixConfig)
    max_steps: int | None = MISSING
    dev_variations_per_task: int | None = MISSING
    test: bool = MISSING
    price_model: str | None = MISSING
