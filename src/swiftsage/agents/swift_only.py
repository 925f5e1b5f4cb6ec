"""Swift alone: its best valid candidate each step, avoiding an immediate repeat.

With ``grounding`` set (``agent/rules=swift_only_original``) it plays as the released
Swift-only baseline (docs/released-code.md#f1): the released grounding of its candidates
(:mod:`swiftsage.baselines.original`) and, with ``loop_stop``, the loop stop.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from swiftsage.agents.base import Decision, EpisodeInfo
from swiftsage.baselines.config import SWIFT_ONLY_DEFAULTS, LoopStopConfig, OriginalGroundingConfig
from swiftsage.baselines.original import RecordedActions, rewrite
from swiftsage.env.grounding import Validity, validity_info, validity_test
from swiftsage.env.records import StepRecord
from swiftsage.env.view import EnvView

ContextFn = Callable[[str, Sequence[StepRecord], str, str], str]


def start_step(view: EnvView) -> StepRecord:
    """The episode's start as step 0: v4 never shows step 0, only the steps after it."""
    return StepRecord("(start)", "", 0, 0, False, 0, "", view.look, view.inventory)


class SwiftHistory:
    """The executed steps of the current episode, as Swift's context needs them."""

    def __init__(self, contexts: ContextFn) -> None:
        self.contexts = contexts
        self.task = ""
        self.executed: list[StepRecord] = []

    def start(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.task = episode.task_description
        self.executed = [start_step(view)]

    def observe(self, view: EnvView) -> None:
        """Add the step that led to ``view``."""
        if view.step is not None:
            self.executed.append(view.step)

    def context(self, view: EnvView) -> str:
        return self.contexts(self.task, self.executed, view.look, view.inventory)

    @property
    def last_action(self) -> str | None:
        return self.executed[-1].action if len(self.executed) > 1 else None


def best_candidate(
    candidates: Sequence[str], valid: Callable[[str], bool], avoid: str | None
) -> str | None:
    """The first ``valid`` candidate that is not ``avoid``; ``None`` when none is valid."""
    return next((c for c in candidates if c != avoid and valid(c)), None)


class SwiftOnlyAgent:
    needs_valid_actions = True
    needs_gold_path = False

    def __init__(
        self,
        contexts: ContextFn,
        avoid_repeats: bool = SWIFT_ONLY_DEFAULTS.avoid_repeats,
        grounding: OriginalGroundingConfig | None = None,
        loop_stop: LoopStopConfig | None = None,
        placeholder: str = SWIFT_ONLY_DEFAULTS.placeholder,
        fallback_action: str = SWIFT_ONLY_DEFAULTS.fallback_action,
        validity: Validity = SWIFT_ONLY_DEFAULTS.validity,
    ) -> None:
        self.history = SwiftHistory(contexts)
        self.avoid_repeats = avoid_repeats
        self.recorded = RecordedActions(grounding, loop_stop, placeholder)
        self.fallback_action = fallback_action
        self.validity = Validity(validity)

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.history.start(episode, view)
        self.recorded.start()

    def observe(self, view: EnvView) -> str | None:
        self.history.observe(view)
        if view.step is not None:
            self.recorded.record(view.step.action)
        return self.history.context(view)

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        stop = self.recorded.stop_reason()
        if stop is not None:
            return Decision("", "swift", end_episode=stop)
        candidates = list(candidates or ())
        valid = validity_test(self.validity, view)
        if self.recorded.grounding is not None and candidates:
            return self._released(view, candidates, valid)
        avoid = self.history.last_action if self.avoid_repeats else None
        choice = best_candidate(candidates, valid, avoid)
        fallback = next((c for c in candidates if c != avoid), candidates[0] if candidates else "")
        info = {
            "valid": choice is not None,
            "candidates_valid": [valid(c) for c in candidates],
            **validity_info(self.validity),
        }
        return Decision(choice or fallback or self.fallback_action, "swift", info=info)

    def _released(
        self, view: EnvView, candidates: list[str], valid: Callable[[str], bool]
    ) -> Decision:
        """F1: the released grounding of Swift's candidates (F0, without SentenceBERT)."""
        rules = self.recorded.filter(view.look, view.inventory)
        grounded = rules.ground(candidates, view.valid_actions or (), valid)
        info: dict[str, Any] = {
            "valid": grounded.how.startswith("prediction"),
            "candidates_valid": [rules.accepts(rewrite(c, rules.cfg), valid) for c in candidates],
            "grounding": grounded.how,
            **validity_info(self.validity),
        }
        return Decision(grounded.action or self.fallback_action, "swift", info=info)
