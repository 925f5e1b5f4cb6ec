"""Schemas of the baselines' ``prompt/`` options (``saycan_paper``, ``react_paper``, …).

They are registered beside Sage's schema in the same group, each under its own name
(``saycan_schema``, ``react_schema``), so a misspelt key fails at composition.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING


@dataclass
class HistoryConfig:
    """How much of the episode so far a prompt shows."""

    max_steps: int | None = 20  # the most recent steps (null: all of them)
    observation_chars: int = 200  # each observation condensed to one line of at most this


@dataclass
class SubgoalPhraseConfig:
    """A ScienceWorld action form (``move {0} to {1}``) and the subgoal it achieves."""

    form: str = MISSING
    phrase: str = MISSING  # with the same ``{0}``, ``{1}`` placeholders


@dataclass
class SubgoalConfig:
    """How thoughts are derived from an oracle trajectory (see ``baselines/subgoals.py``).

    ``plan`` (the first thought) and ``next`` (one before each later subgoal) are Jinja2
    templates; ``room`` is appended to a phrase when its action is taken in another room.
    """

    movement_prefixes: list[str] = field(default_factory=list)  # rewarded, but not a subgoal
    phrases: list[SubgoalPhraseConfig] = field(default_factory=list)
    argument_suffixes: list[str] = field(default_factory=list)  # cut from arguments
    fallback: str = MISSING  # a rewarded action no phrase matches, with ``{action}``
    room: str = MISSING  # appended when the room changes, with ``{room}``
    plan: str = MISSING
    next: str = MISSING


@dataclass
class BaselineDemoConfig:
    """In-context examples: whole train-split oracle trajectories of the same task type.

    The shortest successful trajectories are used: the first one always (cut to
    ``max_steps`` when longer), further ones up to ``count`` while all fit in ``max_steps``.
    """

    count: int = 2
    max_steps: int | None = 60  # null: no limit
    observation_chars: int = 200
    skip_prefixes: list[str] = field(default_factory=list)  # oracle actions left out


@dataclass
class SayCanPromptConfig:
    """SayCan: the LLM lists the top ``candidates`` next actions (Jinja2 templates)."""

    name: str = MISSING
    version: int = MISSING
    system: str = MISSING
    act: str = MISSING
    candidates: int = 5
    answer_tokens: int = 120  # completion tokens per call
    history: HistoryConfig = field(default_factory=HistoryConfig)
    demos: BaselineDemoConfig = field(default_factory=BaselineDemoConfig)


@dataclass
class ReActPromptConfig:
    """ReAct (and Reflexion, which adds ``reflect``): one action or thought per call.

    ``think_prefix`` marks a thought in the demonstrations and in the LLM's answer;
    ``think_observation`` is what a thought "returns" in the history.
    """

    name: str = MISSING
    version: int = MISSING
    system: str = MISSING
    act: str = MISSING
    think_prefix: str = "think:"
    think_observation: str = "OK."
    answer_tokens: int = 100
    history: HistoryConfig = field(default_factory=HistoryConfig)
    demos: BaselineDemoConfig = field(default_factory=BaselineDemoConfig)
    subgoals: SubgoalConfig = field(default_factory=SubgoalConfig)
    reflect: str = ""  # Reflexion: the reflection prompt after a failed trial
    reflection_answer_tokens: int = 256
    reflection_chars: int = 800  # a reflection is cut to this many characters
