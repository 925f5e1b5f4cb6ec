"""The ``serve/`` config group's schema: the AgentGym-compatible env server.

The values and their meaning are in ``conf/serve/default.yaml``; the worlds run on
``env/``'s JVMs (``env.num_workers`` of them, the worlds spread evenly over them).
"""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING


@dataclass
class ServeConfig:
    """Where the server listens, who may call it, and how many worlds it keeps."""

    host: str = MISSING
    port: int = MISSING
    token: str | None = MISSING
    max_worlds: int = MISSING
    idle_timeout_s: float = MISSING
    step_limit: int = MISSING
    simplifications: str = MISSING
    resolve_ambiguity: bool = MISSING
    log_level: str = MISSING
