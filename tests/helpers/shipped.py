"""The project's config as ``run.py`` composes it, for tests and their helpers."""

from __future__ import annotations

from functools import cache

from hydra import compose, initialize_config_dir
from omegaconf import DictConfig

from helpers.paths import CONF
from swiftsage.config import register_schemas
from swiftsage.config.run import RunConfig

register_schemas()


def compose_config(*overrides: str) -> DictConfig:
    """The root config of ``python run.py OVERRIDES``."""
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose("config", overrides=list(overrides))


@cache
def shipped(*overrides: str) -> RunConfig:
    """The groups of that config as schema objects (one conversion per set of overrides)."""
    return RunConfig.of(compose_config(*overrides))
