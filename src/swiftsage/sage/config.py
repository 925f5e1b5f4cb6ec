"""The ``prompt/`` config group's schema: versioned Sage templates and their settings.

``style`` picks how Sage builds its prompts and reads the answers: ``paper`` (the paper's
prose: :mod:`swiftsage.sage.memory`, :mod:`swiftsage.sage.parser`) or ``original`` (the
released code's structure: :mod:`swiftsage.sage.original`, configured by ``original``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from omegaconf import MISSING


class PromptStyle(Enum):
    paper = "paper"
    original = "original"


# the Sage class each shipped style's options name (``prompt.sage_class``)
SHIPPED_SAGE_CLASSES = {
    PromptStyle.paper: "swiftsage.sage.sage.Sage",
    PromptStyle.original: "swiftsage.sage.original.OriginalSage",
}


@dataclass
class ActionTypeConfig:
    """One formal action type of the grounding prompt and how it maps to ScienceWorld.

    ``forms`` are ScienceWorld templates, one per number of arguments (``{0}``, ``{1}``…);
    ``reads`` are further ScienceWorld phrasings recognised as this type (used to write
    oracle actions in formal style, and to accept plain-text actions from the LLM);
    ``write_only`` are forms the parser writes but that are never read back as this type
    (``WAIT(x)`` → ``wait x``). ``listed: false`` types are parsed but not shown to the LLM.
    """

    name: str = MISSING
    signature: str = MISSING  # as shown to the LLM, e.g. POUR(object A, object B)
    remark: str = MISSING
    forms: list[str] = MISSING
    aliases: list[str] = field(default_factory=list)
    reads: list[str] = field(default_factory=list)
    write_only: list[str] = field(default_factory=list)
    listed: bool = True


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
    """Few-shot demonstrations: oracle trajectories of the task type (train split only).

    ``single``: tasks given one demonstration whatever ``count`` says (``original``: the
    four tasks the released demonstrations cover once, docs/released-code.md#c4).
    """

    count: int = 1  # demonstrations per prompt (0: none)
    max_actions: int = 30  # the shortest train trajectories are used, cut to this many
    skip_prefixes: list[str] = field(default_factory=list)  # oracle actions left out
    single: list[str] = field(default_factory=list)
    go_as_teleport: bool = False  # ``go to X`` written TELEPORT(X) (evaluation teleports)
    collapse_pairs: bool = False  # a pair of actions done again → one "repeat" line (C4)
    observation_chars: int = 200  # a demonstration line's observation, on one line


@dataclass
class Replacement:
    """Replace every ``old`` by ``new``."""

    old: str = MISSING
    new: str = MISSING


@dataclass
class LookConfig:
    """``clean_look`` (docs/released-code.md#c5): a room description for the prompts."""

    cut_at: str = "You also see:"  # C5.1: everything from here on goes (the doors)
    container_marker: str = "In it, you see:"  # C5.3: such lines stay in full mode only
    drop_containing: list[str] = field(default_factory=lambda: ["the agent", " air"])  # C5.4
    substance_phrase: str = "substance called "  # C5.5: becomes a space
    full_separator: str = "\n \t - "  # C5.7 (EU:86)
    lite_separator: str = ", "


@dataclass
class PlanHistoryConfig:
    """The planning prompt's condensed history (C2.1–C2.3) and its room sections (C2.9)."""

    swift_rewrite: bool = True  # it shows the history as Swift's cleaning left it
    move_prefixes: list[str] = field(
        default_factory=lambda: ["You move to the", "You go to the", "You teleport to the"]
    )  # C2.1a: such observations have these phrases turned into ``move_phrase``
    move_phrases: list[str] = field(default_factory=lambda: ["go to", "teleport to"])
    move_phrase: str = "move to"
    move_marker: str = "move to the"  # C2.1e: a move; C2.2: only the last of a run stays
    skip_observations: list[str] = field(default_factory=lambda: ["The door is already open."])
    collapse_window: int = 5  # C2.1d: in the previous and the next N actions: collapsed
    negative_window_wraps: bool = True  # a window before index 0 wraps (≈ empty)
    dedupe_full: bool = False  # the "already listed" test also in full mode
    substance: Replacement = field(
        default_factory=lambda: Replacement("a substance called", "there is a")
    )  # C2.2
    lite_lines: int = 15  # C2.3: the lite prompt keeps the last N entries
    exclude_last_action_room: bool = True  # the last action's room, not the current


@dataclass
class GroundHistoryConfig:
    """The grounding prompt's formal history (C3.8) and action-type list (C3.18)."""

    lines: int = 10  # C3.8: the last N lines (repeat notes included)
    collapse_before: int = 5  # C3.8: in the previous N and the next M entries: collapsed
    collapse_after: int = 4
    demo_types_only: bool = True  # C3.8/C3.18: only types found in demonstration 1's lines


@dataclass
class LiteConfig:
    """C1.2: the planning prompt is rebuilt in its lite version for these models."""

    models: list[str] = field(default_factory=lambda: ["gpt-3.5-turbo"])  # llm.model, exact
    min_tokens: int = 4000  # when the full version has at least this many tokens


@dataclass
class AnswerConfig:
    """Reading the grounding answer (C6.1–C6.2)."""

    max_lines: int | None = 5  # only the first N lines are read (null: all)
    repeat_word: str = "repeat"  # C6.2a, in the lowercased line
    until_word: str = "until"  # …and this word stops the reading
    wait_word: str = "wait"  # the last action holds it: repeat the last 3, else the last 2
    repeat_last: int = 2
    repeat_last_after_wait: int = 3
    repeat_times: int = 5
    misaligned_observations: bool = True  # the last 3 observations are repeated
    required: list[str] = field(default_factory=lambda: [":", "Action", "(", ")"])  # C6.2b
    first_paren_slice: bool = True  # first ":" to first ")"; false: to the last ")"
    observation_marker: str = "-->"  # C6.2d: the guessed observation follows it
    observation_rewrites: list[Replacement] = field(
        default_factory=lambda: [
            Replacement("You ", ""),
            Replacement(" the ", " "),
            Replacement(".", ""),
        ]
    )
    case_sensitive: bool = True  # C6.3: ``pick(x)`` is no action


@dataclass
class SelectConfig:
    """``select_valid`` (C9): the LLM picks a replacement among valid candidates."""

    clean_look_twice: bool = True  # C9.2: the caller cleans the look and so does the prompt
    exact_reply: bool = True  # the raw reply must equal a candidate (false: stripped)


@dataclass
class OriginalConfig:
    """The released code's prompt and parser rules (docs/released-code.md#c1 to #c9)."""

    look: LookConfig = field(default_factory=LookConfig)
    plan: PlanHistoryConfig = field(default_factory=PlanHistoryConfig)
    ground: GroundHistoryConfig = field(default_factory=GroundHistoryConfig)
    lite: LiteConfig = field(default_factory=LiteConfig)
    answer: AnswerConfig = field(default_factory=AnswerConfig)
    select: SelectConfig = field(default_factory=SelectConfig)
    placeholder: Replacement = field(
        default_factory=lambda: Replacement("look around", "N/A")
    )  # the history's seed entry (A4.6): its action and observation; skipped in prompts
    # the next two default to what runs did before the rules were named (their folders
    # stay); prompt=sage_original sets the released values
    # C6.4: formal actions keep an action's spaces as written (data_utils.py:523-559 matches
    # its patterns on the raw string); false: runs of spaces collapse to one
    formal_keeps_spaces: bool = False
    # C6.3/C6.4: whole formal actions and the ScienceWorld input each stands for, tried
    # first both ways (data_utils.py:479-480, 525-526: CHOOSE(0) ↔ 0, CHOOSE(1) ↔ 1)
    formal_literals: dict[str, str] = field(default_factory=dict)


@dataclass
class PromptConfig:
    """The Sage prompts: Jinja2 templates for the system, planning, grounding, re-prompt.

    ``system: null`` sends each prompt as a single user message (``original``, C1.3);
    ``select`` is the template of :meth:`~swiftsage.sage.Sage.select_valid` (C9).
    """

    name: str = MISSING
    version: int = MISSING
    style: PromptStyle = PromptStyle.paper
    sage_class: str = MISSING  # the Sage that builds these prompts (a class path)
    system: str | None = MISSING
    plan: str = MISSING
    ground: str = MISSING
    reprompt: str = MISSING
    select: str | None = None
    action_types: list[ActionTypeConfig] = MISSING
    memory: MemoryConfig = field(default_factory=MemoryConfig)
    demos: DemoConfig = field(default_factory=DemoConfig)
    original: OriginalConfig = field(default_factory=OriginalConfig)
