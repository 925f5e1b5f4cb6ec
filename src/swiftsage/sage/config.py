"""The ``prompt/`` config group's schema: versioned Sage templates and their settings."""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING


@dataclass
class ActionTypeConfig:
    """One formal action type of the grounding prompt and how it maps to ScienceWorld.

    ``forms`` are ScienceWorld templates, one per number of arguments (``{0}``, ``{1}``…);
    ``reads`` are further ScienceWorld phrasings recognised as this type (used to write
    oracle actions in formal style, and to accept plain-text actions from the LLM).
    """

    name: str = MISSING
    signature: str = MISSING  # as shown to the LLM, e.g. POUR(object A, object B)
    remark: str = MISSING
    forms: list[str] = MISSING
    aliases: list[str] = field(default_factory=list)
    reads: list[str] = field(default_factory=list)


@dataclass
class MemoryConfig:
    """What of the episode so far goes into the prompts."""

    plan_history: int | None = None  # last N actions in the planning prompt (null: all)
    ground_history: int = 10  # the paper's "past 10 time steps"
    observation_chars: int = 160  # observations are condensed to one line of at most this
    failed_actions: int = 5  # most recent failed actions listed
    failure_phrases: list[str] = field(default_factory=list)  # whole-word, case-insensitive
    ignore_objects: list[str] = field(default_factory=list)  # left out of room listings


@dataclass
class DemoConfig:
    """Few-shot demonstrations: oracle trajectories of the task type (train split only)."""

    count: int = 1  # demonstrations per prompt (0: none)
    max_actions: int = 30  # the shortest train trajectories are used, cut to this many
    skip_prefixes: list[str] = field(default_factory=list)  # oracle actions left out


@dataclass
class PromptConfig:
    """The Sage prompts: Jinja2 templates for the system, planning, grounding, re-prompt."""

    name: str = MISSING
    version: int = MISSING
    system: str = MISSING
    plan: str = MISSING
    ground: str = MISSING
    reprompt: str = MISSING
    action_types: list[ActionTypeConfig] = MISSING
    memory: MemoryConfig = field(default_factory=MemoryConfig)
    demos: DemoConfig = field(default_factory=DemoConfig)
