"""Checks across config groups, made when a run's config is converted, before any work.

A single group's schema checks its own values; what only two groups together can tell
(an agent given a prompt written for another) is checked here.
"""

from __future__ import annotations

from typing import Any

from hydra.utils import get_object

from swiftsage.agents.config import AgentConfig, Part
from swiftsage.errors import ConfigError
from swiftsage.sage.config import PromptConfig


def _build_target(agent: AgentConfig) -> Any:
    """The class or function ``agent.build`` names (``None``: it names none)."""
    build = agent.build
    target = build.get("_target_") if isinstance(build, dict) else getattr(build, "_target_", None)
    if not target:
        return None
    try:
        return get_object(target)
    except (ImportError, ValueError) as err:
        raise ConfigError(f"agent.build._target_: cannot import {target!r} ({err})") from None


def check_prompt(agent: AgentConfig, prompt: Any) -> None:
    """Refuse a ``prompt/`` option that ``agent`` cannot use: Sage needs one of Sage's, the
    baselines' demonstrations a baseline's, and a prompted baseline the schema its class
    names (``prompt_schema``, written as ``prompt_option``)."""
    name = getattr(prompt, "name", type(prompt).__name__)
    if Part.sage in agent.parts and not isinstance(prompt, PromptConfig):
        raise ConfigError(
            f"agent={agent.name} builds Sage, which needs one of Sage's prompt options "
            f"(prompt=sage_paper), got prompt={name}"
        )
    if Part.demos in agent.parts and isinstance(prompt, PromptConfig):
        raise ConfigError(
            f"agent={agent.name}: its demonstrations need a baseline's prompt option, "
            f"got Sage's prompt={name}"
        )
    target = _build_target(agent)
    wanted = getattr(target, "prompt_schema", None)
    if wanted is not None and type(prompt) is not wanted:
        raise ConfigError(
            f"agent={agent.name} needs a prompt of its kind "
            f"(prompt={target.prompt_option}), got prompt={name}"
        )
