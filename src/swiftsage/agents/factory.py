"""Build an agent factory from ``cfg.agent``, wiring in Swift and Sage when it uses them."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from hydra.utils import instantiate
from omegaconf import DictConfig

from swiftsage.agents.base import Agent


def agent_factory(cfg: DictConfig) -> tuple[Callable[[], Agent], Any]:
    """``(make_agent, swift_policy)``; the policy is ``None`` for agents without Swift."""
    build = instantiate(cfg.agent.build)
    parts: dict[str, Any] = {}
    policy = None
    if cfg.agent.uses_swift:
        from swiftsage.swift.policy import load_policy

        policy = load_policy(cfg)
        parts["contexts"] = policy.context
    if cfg.agent.uses_llm:
        from swiftsage.sage.sage import build_sage

        parts["sage"] = build_sage(cfg)  # a missing API key fails here, before any episode
    return (lambda: build(**parts)), policy
