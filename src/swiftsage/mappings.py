"""OmegaConf containers narrowed to the mappings that config files and nodes are."""

from __future__ import annotations

from pathlib import Path
from typing import Any, cast

from omegaconf import DictConfig, ListConfig, OmegaConf

from swiftsage.errors import ConfigError


def as_mapping(node: DictConfig | ListConfig, source: object) -> DictConfig:
    """``node`` when it is a mapping; a list fails, naming ``source`` (a file, a bundle)."""
    if not isinstance(node, DictConfig):
        raise ConfigError(f"{source} holds a list, not a config mapping")
    return node


def load_mapping(path: Path) -> DictConfig:
    """The config mapping in the YAML file ``path``."""
    return as_mapping(OmegaConf.load(path), path)


def to_dict(
    node: DictConfig, *, resolve: bool = False, enum_to_str: bool = False
) -> dict[str, Any]:
    """``node`` as plain nested dicts and lists (keys are strings in every config here)."""
    plain = OmegaConf.to_container(node, resolve=resolve, enum_to_str=enum_to_str)
    if not isinstance(plain, dict):
        raise ConfigError(f"expected a config mapping, got {plain!r}")
    return cast(dict[str, Any], plain)
