"""The project's config as ``run.py`` composes it, for tests and their helpers.

Hydra composes in two passes: it builds the defaults list from the config-group choices
(``agent=react``, ``+experiment=...``), then applies each value override (``a.b=c``) to
the result. A composition costs ~0.35 s of CPU, and most tests differ only in values, so
the first pass is made once per set of choices and the second is Hydra's own, applied to
a copy.
"""

from __future__ import annotations

import copy
from functools import cache

from hydra import compose, initialize_config_dir
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import Override
from omegaconf import DictConfig

from helpers.paths import CONF
from swiftsage.config import register_schemas
from swiftsage.config.run import RunConfig

register_schemas()
_PARSER = OverridesParser.create()


def _is_value(override: Override) -> bool:
    """A plain ``key=value`` on a key that names no config group, which Hydra applies
    after composing the defaults."""
    key = override.key_or_group
    return (
        not (CONF / key.replace(".", "/")).is_dir() and override.package is None
        and not key.startswith("hydra")
        and not (override.is_add() or override.is_force_add() or override.is_delete()
                 or override.is_sweep_override())
    )  # fmt: skip


@cache
def _composed(choices: tuple[str, ...]) -> DictConfig:
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        return compose("config", overrides=list(choices))


def compose_config(*overrides: str) -> DictConfig:
    """The root config of ``python run.py OVERRIDES`` (a fresh copy on every call)."""
    parsed = _PARSER.parse_overrides(list(overrides))
    choices = tuple(o.input_line for o in parsed if not _is_value(o))
    cfg = copy.deepcopy(_composed(choices))
    values = [o for o in parsed if _is_value(o)]
    if values:
        ConfigLoaderImpl._apply_overrides_to_config(values, cfg)
    return cfg


@cache
def shipped(*overrides: str) -> RunConfig:
    """The groups of that config as schema objects (one conversion per set of overrides)."""
    return RunConfig.of(compose_config(*overrides))
