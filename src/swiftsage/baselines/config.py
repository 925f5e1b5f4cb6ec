"""Schemas of the baselines' ``prompt/`` options (``saycan_paper``, ``react_original``, …)
and of their ``agent/rules/`` presets (``saycan_paper``, ``saycan_original``, …).

The prompt schemas are registered beside Sage's in the ``prompt`` group, each under its own
name (``saycan_schema``, ``react_schema``); the rule schemas in ``agent/rules``
(``swift_only_schema``, …). A misspelt key or an unknown value fails at composition.
``original`` values follow the released code (docs/released-code.md#f, quirk ids Q-n).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum

from omegaconf import MISSING

from swiftsage.env.grounding import Validity


class Nearest(StrEnum):
    """How the released grounding (F0) picks an action when no prediction is a candidate."""

    shared_words = "shared_words"  # the most space-separated words shared with prediction 1
    sentence_similarity = "sentence_similarity"  # the most summed SentenceBERT similarity


@dataclass
class OriginalGroundingConfig:
    """The released baselines' grounding, ``findValidActionNew`` (docs/released-code.md#f0).

    The candidates V' are the valid actions plus ``open door to <room>``, less
    ``focus on`` agent/air/rooms, less the last ``exclude_recent`` recorded actions, less
    the door and focus filters; the first of the first ``top_k`` predictions that is a
    candidate wins, else the ``nearest`` candidate (sorted by length, shortest first).
    """

    top_k: int = 5
    exclude_recent: int = 3  # the last N recorded actions are never chosen (0: off)
    open_doors: bool = True  # add ``open door to <room>`` for every room
    unfocusable: list[str] = field(default_factory=lambda: ["agent", "air"])  # and every room
    door_filter: bool = True  # drop actions naming a door without "open"
    focus_filter: bool = True  # keep ``focus on X`` only when each word of X is in look+inventory
    focus_filter_ignored: list[str] = field(default_factory=lambda: ["focus", "on", "in", "to"])
    rewrites: dict[str, str] = field(default_factory=lambda: {"green house": "greenhouse"})
    nearest: Nearest = Nearest.shared_words
    sentence_top5_first: bool = True  # the first of an unordered top 5, not the best
    sanitize: bool = True  # a shared-words pick keeps only letters, digits and spaces


@dataclass
class LoopStopConfig:
    """End the episode when the last ``window`` recorded actions hold ``distinct`` strings."""

    window: int = 5
    distinct: int = 2


@dataclass
class BaselineRulesConfig:
    """An ``agent/rules/`` preset: the loop, caps and stop rules of one baseline.

    ``paper`` presets keep each agent's own rules (``grounding`` and ``loop_stop`` null);
    ``original`` presets are the released code's.
    """

    name: str = MISSING
    step_limit: int | None = None  # overrides eval.step_limit for this agent (null: eval's)
    resolve_ambiguity: bool | None = None  # overrides env.resolve_ambiguity (null: env's)
    grounding: OriginalGroundingConfig | None = None  # null: the agent's paper grounding
    loop_stop: LoopStopConfig | None = None  # null: no loop stop
    placeholder: str = "look around"  # the recorded actions start with it (F1), seen by both
    fallback_action: str = "look around"  # when an answer holds no action
    # what "valid" means for the first pick and the nearest match: the simulator's parser
    # (accepted), or exact membership in the list (listed, the released code's test)
    validity: Validity = Validity.accepted


@dataclass
class SwiftOnlyRulesConfig(BaselineRulesConfig):
    avoid_repeats: bool = True  # paper grounding: never the action just taken


@dataclass
class SayCanRulesConfig(BaselineRulesConfig):
    """SayCan's rules (its call's samples and temperature are ``prompt.call``)."""


@dataclass
class ReActRulesConfig(BaselineRulesConfig):
    """``think_turns_count`` [Q-32]: a thought is a recorded action, so it counts toward
    ``max_turns``, the loop stop and the last-N exclusion of the grounding."""

    max_thoughts: int | None = 2  # thoughts in a row before an action is required (null: any)
    think_turns_count: bool = False
    max_turns: int | None = None  # actions and counted thoughts per episode (null: no cap)


@dataclass
class ReflexionRulesConfig(ReActRulesConfig):
    max_trials: int = 4
    success_score: int = 100  # a trial scoring at least this ends the episode
    memory_size: int | None = None  # the last N reflections shown (null: all)


# the rules' defaults, written once (in the schemas above): what an agent built without
# its preset (a test, a notebook) plays by
BASELINE_DEFAULTS = BaselineRulesConfig()
SWIFT_ONLY_DEFAULTS = SwiftOnlyRulesConfig()
REACT_DEFAULTS = ReActRulesConfig()
REFLEXION_DEFAULTS = ReflexionRulesConfig()


@dataclass
class HistoryConfig:
    """How much of the episode so far a prompt shows.

    ``condense: false`` keeps each observation whole, newlines and tabs as spaces (the
    released ``clean``); ``observation_chars`` then does not apply.
    """

    max_steps: int | None = 20  # the most recent steps (null: all of them)
    observation_chars: int = 200  # each observation condensed to one line of at most this
    condense: bool = True


@dataclass
class CallConfig:
    """The LLM call a prompt is sent with (null in a prompt: the ``llm/`` defaults).

    ``temperatures`` are tried in order until the stripped answer has at least
    ``min_chars`` characters (the released Reflexion retry ladder); then the answer is empty.
    """

    samples: int = 1  # ``n``: answers per call
    temperatures: list[float] = field(default_factory=lambda: [0.0])
    min_chars: int = 0
    max_tokens: int = 50
    stop: list[str] = field(default_factory=lambda: ["\n"])
    top_p: float = 1.0


@dataclass
class LengthConfig:
    """The released length control: while the prompt is over ``context_tokens`` less
    ``reserve_tokens``, cut its first turn: the example's, then the episode's."""

    context_tokens: int | None = None  # the LLM's window (llm.context_tokens); null: the next
    unknown_context_tokens: int = 4097  # the released budget for models other than gpt-4/3.5
    reserve_tokens: int = 60
    reflection_reserve_tokens: int = 266  # the reflection prompt's (Reflexion)
    tokenizer: str = "cl100k_base"  # a tiktoken encoding (litellm ships this one offline)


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
    condense: bool = True  # false: whole observations, newlines and tabs as spaces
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
    call: CallConfig | None = None  # set: the released call, one action per sample
    length: LengthConfig | None = None  # set: the released length control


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
    reflection_chars: int | None = 800  # a reflection is cut to this many characters
    call: CallConfig | None = None  # set: the released call (one stripped line)
    reflection_call: CallConfig | None = None  # set: the released reflection call
    length: LengthConfig | None = None  # set: the released length control
