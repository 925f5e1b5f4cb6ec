"""Prompt options of the baselines: the check that an agent got a prompt of its kind."""

from __future__ import annotations

from typing import Any

from omegaconf import OmegaConf

from swiftsage.errors import ConfigError


def require_prompt(cfg: Any, schema: type, agent: str, option: str) -> None:
    """Refuse a ``prompt/`` option written for another agent (a clear one-line error)."""
    if OmegaConf.get_type(cfg) is schema:  # a schema object, or a node typed by it
        return
    name = getattr(cfg, "name", type(cfg).__name__)
    raise ConfigError(
        f"agent={agent} needs a prompt of its kind (prompt={option}), got prompt={name}"
    )
