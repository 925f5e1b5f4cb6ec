"""Shared fixtures: in-process Hydra composition and real ScienceWorld sessions."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from hydra import compose, initialize_config_dir
from omegaconf import DictConfig

from swiftsage.config import register_schemas
from swiftsage.env import ScienceWorldSession

ROOT = Path(__file__).resolve().parents[1]
CONF = ROOT / "conf"

os.environ.setdefault("WANDB_MODE", "offline")
os.environ.setdefault("HF_HUB_OFFLINE", "1")
register_schemas()


@pytest.fixture(scope="session")
def compose_cfg() -> Callable[..., DictConfig]:
    """Compose the project's config in-process, as ``run.py`` would."""

    def _compose(*overrides: str) -> DictConfig:
        with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
            return compose("config", overrides=list(overrides))

    return _compose


@pytest.fixture(scope="session")
def session() -> Iterator[ScienceWorldSession]:
    """One real simulator shared by the tests that only load and step."""
    with ScienceWorldSession() as sw:
        yield sw
