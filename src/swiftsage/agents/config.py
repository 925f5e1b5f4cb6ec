"""Schemas of the ``agent/`` and ``switch/`` options, registered with Hydra's ConfigStore.

Each agent option lists its schema first (``schema`` for agents without further keys,
else ``<agent>_schema``), so a misspelt key or a value of the wrong type fails when the
config is composed. The values live in the YAML options; a schema holds none of them.
``build`` is the agent's constructor, a ``_partial_`` ``_target_`` node; ``parts`` name
the run-wide objects (:class:`Part`) it takes besides its ``build`` arguments.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

from omegaconf import MISSING

from swiftsage.baselines.config import (
    LoopStopConfig,
    OriginalGroundingConfig,
    ReActRulesConfig,
    ReflexionRulesConfig,
    SayCanRulesConfig,
    SwiftOnlyRulesConfig,
)
from swiftsage.env.grounding import Validity
from swiftsage.errors import ConfigError
from swiftsage.rules.valid import FilterRules


class SwitchPolicy(StrEnum):
    """Which SwiftSage runs: the paper's description or the released code's behaviour."""

    paper = "paper"  # paper §3.4 and appendix B.3 (the fields of SwitchConfig)
    original = "original"  # the released code (the fields of OriginalSwitchConfig)


# the agent class each shipped policy's option names (``switch.agent_class``)
SHIPPED_AGENT_CLASSES = {
    SwitchPolicy.paper: "swiftsage.agents.swiftsage.SwiftSageAgent",
    SwitchPolicy.original: "swiftsage.agents.original.OriginalSwiftSage",
}


@dataclass
class OriginalSwitchConfig:
    """The released code's switch, focus and buffer rules (docs/released-code.md#a4, B, C8, D):
    one field per rule, each explained in ``conf/switch/original.yaml``."""

    valid_filter: FilterRules = field(default_factory=FilterRules)
    focus_target_counts: dict[str, int] = MISSING
    double_wait: bool = MISSING
    clean_history_for_swift: bool = MISSING
    rewritten_history: bool = MISSING
    force_after_idle_iterations: int = MISSING
    force_after_failures: int = MISSING
    force_sage_after_swift_focus: bool = MISSING
    max_consecutive_sage: int = MISSING
    drop_repeated_wait_beam: bool = MISSING
    calm_history: int = MISSING
    calm_since_sage: int = MISSING
    calm_reward_window: int = MISSING
    calm_recent_actions: int = MISSING
    fallback_since_sage: int = MISSING
    fallback_beams: int = MISSING
    invalid_swift_becomes_wait: bool = MISSING
    focus_veto_attempts: int = MISSING
    failure_exact: list[str] = MISSING
    failure_substrings: list[str] = MISSING
    pick_up_container_slice: bool = MISSING
    buffer_tries_per_step: int = MISSING
    focus_only_at_head: bool = MISSING
    max_action_failures: int = MISSING
    guessed_observation_as_action: bool = MISSING
    blind_trials: bool = MISSING
    reselect_candidates: int = MISSING
    reselect_single: bool = MISSING
    fallback_model: str | None = MISSING
    fallback_package: str | None = MISSING


@dataclass
class SwitchConfig:
    """When SwiftSage hands control from Swift to Sage (paper §3.4, appendix B.3).

    The fields below ``original`` are the paper's rules (``policy: paper``); with ``policy:
    original`` the agent follows ``original`` instead and ignores them.
    """

    name: str = MISSING
    policy: SwitchPolicy = MISSING
    agent_class: str = MISSING  # the SwiftSage loop that follows these rules (a class path)
    validity: Validity = MISSING  # the test behind every "is this action valid" of the agent
    original: OriginalSwitchConfig | None = None  # the rules when policy is original
    stuck_window: int = MISSING
    max_buffer_failures: int = MISSING
    critical_prefixes: list[str] = MISSING
    # Swift takes a critical action itself, Sage not having run, when its beam gives that
    # action at least this probability; null: never (the paper's rule, in every preset)
    critical_confidence: float | None = MISSING
    exception_phrases: list[str] = MISSING

    def __post_init__(self) -> None:
        threshold = self.critical_confidence
        if not isinstance(threshold, int | float):  # null (or not set yet)
            return
        if not 0 < threshold <= 1:
            raise ConfigError(
                f"switch.critical_confidence={threshold}: a probability in (0, 1], or null to "
                "always hand a critical action to Sage before it has run"
            )
        if self.policy == SwitchPolicy.original:
            raise ConfigError(
                "switch.critical_confidence is a rule of switch=paper's loop; switch=original "
                "hands focus actions to Sage by the released forcing rules "
                "(switch.original.force_sage_after_swift_focus)"
            )


class Part(StrEnum):
    """A run-wide object an agent's constructor takes, built once and shared by every episode."""

    sage = "sage"  # Sage: llm/ + prompt/, demonstrations from the oracle trajectories
    llm = "llm"  # the llm/ backend alone
    prompt = "prompt"  # the prompt/ option
    demos = "demos"  # train-split oracle trajectories as the baselines' in-context examples
    reranker = "reranker"  # agent.reranker instantiated (SayCan's SentenceBERT model)
    fallback_ranker = "fallback_ranker"  # the released SwiftSage's SentenceBERT fallback


@dataclass
class AgentConfig:
    """What every agent sets; the schema of agents without further keys (oracle, random)."""

    name: str = MISSING
    paper_row: str | None = MISSING  # the paper's row its results are shown beside
    uses_swift: bool = MISSING  # a Swift policy is loaded and proposes candidates
    uses_llm: bool = MISSING  # its run calls an LLM (llm/ and prompt/ name the run)
    build: Any = MISSING  # the constructor: a ``_partial_`` ``_target_`` node

    # what agents whose schema has no such key get
    @property
    def parts(self) -> Sequence[Part]:
        """The run-wide objects the constructor takes (``agent.parts``)."""
        return ()

    @property
    def validity(self) -> Validity | None:
        """The agent's validity test (``agent.validity``; ``None``: it tests none)."""
        return None

    @property
    def step_limit(self) -> int | None:
        """The agent's own step limit over ``eval.step_limit`` (``None``: eval's)."""
        return None

    @property
    def resolve_ambiguity(self) -> bool | None:
        """The agent's own ambiguity answers over ``env.resolve_ambiguity`` (``None``: env's)."""
        return None


@dataclass
class PartialConfig:
    """A ``_partial_`` ``_target_`` node: the constructor and the arguments set here."""

    _target_: str = MISSING
    _partial_: bool = MISSING


@dataclass
class RulesBuildConfig(PartialConfig):
    """The arguments every baseline takes from its ``agent.rules`` preset."""

    grounding: OriginalGroundingConfig | None = MISSING
    loop_stop: LoopStopConfig | None = MISSING
    placeholder: str = MISSING
    fallback_action: str = MISSING
    validity: Validity = MISSING


@dataclass
class SwiftOnlyBuildConfig(RulesBuildConfig):
    avoid_repeats: bool = MISSING


@dataclass
class ReActBuildConfig(RulesBuildConfig):
    max_thoughts: int | None = MISSING
    think_turns_count: bool = MISSING
    max_turns: int | None = MISSING


@dataclass
class ReflexionBuildConfig(ReActBuildConfig):
    max_trials: int = MISSING
    success_score: int = MISSING
    memory_size: int | None = MISSING


@dataclass
class SageOnlyBuildConfig(PartialConfig):
    switch: SwitchConfig = MISSING
    fallback_action: str = MISSING
    validity: Validity = MISSING


@dataclass
class StopConfig:
    """The released SwiftSage loop's caps (``switch=original``; docs/released-code.md#b14, A2.4)."""

    min_entries: int | None = MISSING  # stop when this many rewards (placeholder included) …
    zero_reward_window: int = MISSING  # … end with this many zero rewards; null: off
    max_steps: int | None = MISSING  # recorded steps
    max_idle_iterations: int = MISSING  # ours: iterations in a row that reach no simulator

    def __post_init__(self) -> None:
        for name in ("min_entries", "max_steps"):
            value = getattr(self, name)
            if isinstance(value, int) and value < 1:
                raise ConfigError(f"agent.stop.{name} must be >= 1 or null, got {value}")
        for name in ("zero_reward_window", "max_idle_iterations"):
            value = getattr(self, name)
            if isinstance(value, int) and value < 1:
                raise ConfigError(f"agent.stop.{name} must be >= 1, got {value}")


@dataclass
class SwiftSageBuildConfig(PartialConfig):
    switch: SwitchConfig = MISSING
    stop: StopConfig = MISSING
    validity: Validity = MISSING


@dataclass
class BaselineAgentConfig(AgentConfig):
    """A baseline: its rules are an ``agent/rules`` preset, which may set its own step
    limit and ambiguity answers."""

    step_limit: int | None = MISSING
    resolve_ambiguity: bool | None = MISSING
    validity: Validity = MISSING  # set: overrides the preset's (agent.rules.validity)


@dataclass
class SwiftOnlyAgentConfig(BaselineAgentConfig):
    rules: SwiftOnlyRulesConfig = MISSING
    build: SwiftOnlyBuildConfig = MISSING


@dataclass
class SayCanAgentConfig(BaselineAgentConfig):
    parts: list[Part] = MISSING
    reranker: Any = MISSING  # a ``_target_`` node: SentenceBERT over the valid actions
    rules: SayCanRulesConfig = MISSING
    build: RulesBuildConfig = MISSING


@dataclass
class ReActAgentConfig(BaselineAgentConfig):
    parts: list[Part] = MISSING
    rules: ReActRulesConfig = MISSING
    build: ReActBuildConfig = MISSING


@dataclass
class ReflexionAgentConfig(ReActAgentConfig):
    rules: ReflexionRulesConfig = MISSING
    build: ReflexionBuildConfig = MISSING


@dataclass
class SageOnlyAgentConfig(AgentConfig):
    parts: list[Part] = MISSING
    validity: Validity = MISSING  # set: overrides the switch's (switch.validity)
    build: SageOnlyBuildConfig = MISSING


@dataclass
class SwiftSageAgentConfig(AgentConfig):
    parts: list[Part] = MISSING
    validity: Validity = MISSING  # set: overrides the switch's (switch.validity)
    stop: StopConfig = MISSING  # read by switch=original's loop
    build: SwiftSageBuildConfig = MISSING


# the schema each option names in its defaults: ``schema`` or ``<name>_schema``
AGENT_SCHEMAS: dict[str, type[AgentConfig]] = {
    "schema": AgentConfig,
    "swift_only_schema": SwiftOnlyAgentConfig,
    "saycan_schema": SayCanAgentConfig,
    "react_schema": ReActAgentConfig,
    "reflexion_schema": ReflexionAgentConfig,
    "sage_only_schema": SageOnlyAgentConfig,
    "swiftsage_schema": SwiftSageAgentConfig,
}
