"""The ``env/`` config group's schema: the simulator workers and the evaluation episodes.

The values and their meaning are in ``conf/env/scienceworld.yaml``; a misspelt key or a
value of the wrong type fails when the config is composed.
"""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING


@dataclass
class EnvConfig:
    """The simulator workers and the episode settings used for evaluation."""

    num_workers: int = MISSING
    worlds_per_jvm: int = MISSING
    java_opts: list[str] = MISSING
    quiet: bool = MISSING
    deterministic: bool = MISSING
    max_attempts: int = MISSING
    start_timeout_s: float = MISSING
    simplifications: str = MISSING
    step_limit: int = MISSING
    resolve_ambiguity: bool = MISSING
