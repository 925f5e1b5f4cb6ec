"""Typed schemas for the data-only config groups, registered with Hydra's ConfigStore.

Each YAML option of a group lists the group's ``schema`` first in its ``defaults``, so a
misspelt key or a value of the wrong type fails when the config is composed.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

from hydra.core.config_store import ConfigStore

from swiftsage.baselines.config import ReActPromptConfig, SayCanPromptConfig
from swiftsage.env.session import JAVA_OPTS
from swiftsage.llm.config import LLMConfig
from swiftsage.sage.config import PromptConfig
from swiftsage.tasks import TASK_IDS


class DataFormat(StrEnum):
    """How a Swift example's input is written."""

    v4 = "v4"  # the released Swift checkpoint's format, byte for byte
    readable = "readable"  # one field per line, for people and for other models


@dataclass
class EnvConfig:
    """The simulator workers and the episode settings used for evaluation."""

    num_workers: int = 2
    worlds_per_jvm: int = 1  # evaluation: simulated worlds (episodes in flight) per JVM
    java_opts: list[str] = field(default_factory=lambda: list(JAVA_OPTS))
    quiet: bool = True
    deterministic: bool = True
    max_attempts: int = 3
    start_timeout_s: float = 120.0
    simplifications: str = "easy"
    step_limit: int = 300
    resolve_ambiguity: bool = True


@dataclass
class DownsampleConfig:
    """The paper's down-sampling: per-task variation caps and dropped actions."""

    seed: int = 1
    variation_caps: dict[str, int] = field(
        default_factory=lambda: {
            "3-3": 100,
            "9-1": 50,
            "9-2": 50,
            "9-3": 50,
            "10-1": 50,
            "10-2": 50,
        }
    )
    drop_actions: list[str] = field(default_factory=lambda: ["look around"])
    drop_action_prefixes: list[str] = field(default_factory=lambda: ["close door"])
    min_steps: int = 2


@dataclass
class DataConfig:
    """Which oracle trajectories to collect and how to turn them into Swift examples."""

    name: str = "paper"
    tasks: list[str] = field(default_factory=lambda: list(TASK_IDS))
    # split -> at most this many variations per task (null: all of them)
    splits: dict[str, int | None] = field(default_factory=lambda: {"train": None, "dev": 10})
    simplifications: str = ""
    collect_step_limit: int = 10_000
    max_attempts: int = 3
    k: int = 10
    format: DataFormat = DataFormat.v4
    downsample: DownsampleConfig = field(default_factory=DownsampleConfig)


@dataclass
class EvalConfig:
    """Which test variations to play and how (the paper: test split, first 10 per task)."""

    name: str = "test10"
    split: str = "test"
    variations_per_task: int | None = 10
    tasks: list[str] = field(default_factory=lambda: list(TASK_IDS))
    step_limit: int = 300
    simplifications: str = "easy"
    go_to_as_teleport: bool = True
    batch_swift: bool | None = None  # wait to batch all episodes; null: when Swift is on a GPU
    swift_candidates: int = 5
    plot: bool = True
    shard: str | None = None  # "I/N": play every N-th episode from the I-th (0-based); null: all


@dataclass
class SwitchConfig:
    """When SwiftSage hands control from Swift to Sage (paper §3.4, appendix B.3)."""

    name: str = "paper"
    stuck_window: int = 5  # the last N rewards sum to 0: stuck
    max_buffer_failures: int = 2  # consecutive invalid/exception actions stop a buffer
    critical_prefixes: list[str] = field(default_factory=lambda: ["focus on"])
    exception_phrases: list[str] = field(
        default_factory=lambda: [
            "No known action matches that input.",
            "can't",
            "cannot",
            "doesn't",
            "does not",
            "not",
            "Unknown action",
            "not possible",
            "no such",
        ]
    )


def register_schemas() -> None:
    """Make each schema available to its group's YAML options as ``schema``."""
    store = ConfigStore.instance()
    store.store(group="env", name="schema", node=EnvConfig)
    store.store(group="data", name="schema", node=DataConfig)
    store.store(group="eval", name="schema", node=EvalConfig)
    store.store(group="switch", name="schema", node=SwitchConfig)
    store.store(group="llm", name="schema", node=LLMConfig)
    store.store(group="prompt", name="schema", node=PromptConfig)
    store.store(group="prompt", name="saycan_schema", node=SayCanPromptConfig)
    store.store(group="prompt", name="react_schema", node=ReActPromptConfig)  # and Reflexion
