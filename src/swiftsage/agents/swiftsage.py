"""SwiftSage: Swift acts; Sage plans and grounds an action buffer when Swift needs help.

Switch rules (paper §3.4 and appendix B.3; thresholds and phrases in ``switch/``):
Swift hands over to Sage when the last ``stuck_window`` rewards sum to 0 (stuck), when
none of its candidates is valid now (invalid), when its choice is a critical action such
as ``focus on`` and Sage has not run yet (critical; with ``critical_confidence`` set, only
when Swift's beam gives that action less than that probability), or when the observation
of Swift's own last action signals an exception. Sage's buffer is then executed action by
action; it is dropped after ``max_buffer_failures`` consecutive invalid or exception-raising
actions, and control returns to Swift when it is empty.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from swiftsage.agents.base import Decision, EpisodeInfo
from swiftsage.agents.config import StopConfig, SwitchConfig
from swiftsage.agents.sage_buffer import SageBuffer
from swiftsage.agents.swift_only import ContextFn, SwiftHistory, best_candidate
from swiftsage.classes import named_class
from swiftsage.env import LOOK_AROUND
from swiftsage.env.grounding import Validity, validity_info, validity_test
from swiftsage.env.view import EnvView
from swiftsage.phrases import PhraseMatcher
from swiftsage.sage.memory import SageState
from swiftsage.swift.candidates import Candidates

if TYPE_CHECKING:
    from swiftsage.baselines.rerank import SentenceReranker
    from swiftsage.sage.sage import Sage
    from swiftsage.swift.context import ContextBuilder


@dataclass(frozen=True)
class SwiftSageParts:
    """What a SwiftSage loop is built from: ``agent.build`` and the run's shared parts."""

    contexts: ContextBuilder
    sage: Sage
    switch: SwitchConfig
    stop: StopConfig  # agent.stop: the released loop's caps
    fallback_ranker: SentenceReranker | None  # built for switch=original only
    validity: Validity  # agent.validity


class SwiftSageLoop:
    """A SwiftSage agent that ``switch.agent_class`` can name: built from its parts."""

    needs_valid_actions = True
    needs_gold_path = False

    @classmethod
    def from_parts(cls, parts: SwiftSageParts) -> SwiftSageLoop:
        raise NotImplementedError


class SwiftSageAgent(SwiftSageLoop):
    """The paper's SwiftSage (``switch=paper``)."""

    @classmethod
    def from_parts(cls, parts: SwiftSageParts) -> SwiftSageAgent:
        return cls(parts.contexts, parts.sage, parts.switch, parts.validity)

    def __init__(self, contexts: ContextFn, sage: Sage, switch: SwitchConfig,
                 validity: Validity = Validity.accepted) -> None:  # fmt: skip
        self.history = SwiftHistory(contexts)
        self.sage = sage
        self.switch = switch
        self.validity = Validity(validity)
        self.signals_exception = PhraseMatcher(switch.exception_phrases)
        self.buffer = SageBuffer(
            sage, switch.max_buffer_failures, self.signals_exception, self.validity
        )
        self._critical = tuple(switch.critical_prefixes)
        self._confident = switch.critical_confidence
        self.task_id = ""
        self.sage_has_run = False
        self._last_from_buffer = False

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.history.start(episode, view)
        self.task_id = episode.task.task_id
        self.buffer.clear()
        self.sage_has_run = False
        self._last_from_buffer = False

    # -- switch conditions -------------------------------------------------------------

    def stuck(self) -> bool:
        window = self.switch.stuck_window
        steps = self.history.executed[1:]
        return len(steps) >= window and sum(s.reward for s in steps[-window:]) == 0

    def observe(self, view: EnvView) -> str | None:
        self.history.observe(view)
        if self._last_from_buffer and view.step is not None:
            self.buffer.outcome(view.step.observation)
        self.buffer.prune(view)
        return None if self.buffer else self.history.context(view)

    # -- deciding --------------------------------------------------------------------------

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        if self.buffer:
            return self._pop(view)
        ranked = candidates if isinstance(candidates, Candidates) else Candidates(candidates or ())
        candidates = list(ranked)
        test = validity_test(self.validity, view)
        choice = best_candidate(candidates, test, self.history.last_action)
        reason = self._reason_to_switch(view, choice, ranked)
        self._last_from_buffer = False  # from here on, the step is Swift's unless Sage takes it
        valid: dict[str, Any] = {
            "candidates_valid": [test(c) for c in candidates],
            **validity_info(self.validity),
        }
        if self._confident is not None:  # what the decision rested on, for a replay
            valid["candidate_probabilities"] = list(ranked.probabilities)
        if reason is None:
            assert choice is not None  # an invalid choice is a reason to switch
            if self._is_critical(choice):  # taken on Swift's confidence
                valid["confident_critical"] = True
            return Decision(choice, "swift", info=self._with_dropped(valid))
        calls, info = self._call_sage(view, reason)
        info["skipped"] = self.buffer.prune(view)
        if self.buffer:
            popped = self._pop(view)
            return Decision(popped.action, "sage", calls, {**info, **valid, **popped.info})
        # Sage gave nothing usable now: Swift's valid choice, or a free look around
        return Decision(choice or LOOK_AROUND, "swift", calls, self._with_dropped(info | valid))

    def _reason_to_switch(
        self, view: EnvView, choice: str | None, ranked: Candidates
    ) -> str | None:
        last = view.step
        if choice is None:
            return "invalid"
        if self._is_critical(choice) and not self._sure_of(choice, ranked):
            return "critical"
        swift_acted = last is not None and not self._last_from_buffer
        if swift_acted and last is not None and self.signals_exception(last.observation):
            return "exception"
        if self.stuck():
            return "stuck"
        return None

    def _is_critical(self, choice: str) -> bool:
        return choice.startswith(self._critical) and not self.sage_has_run

    def _sure_of(self, choice: str, ranked: Candidates) -> bool:
        """Whether Swift may take the critical ``choice`` itself (``critical_confidence``)."""
        if self._confident is None:
            return False
        probability = ranked.probability(choice)
        if probability is None:
            raise ValueError(
                "switch.critical_confidence needs the probability of each Swift candidate, "
                "and these candidates came without them"
            )
        return probability >= self._confident

    def _call_sage(self, view: EnvView, reason: str) -> tuple[tuple[dict, ...], dict]:
        state = SageState(self.task_id, self.history.task, tuple(self.history.executed[1:]),
                          view.look, view.inventory)  # fmt: skip
        call = self.buffer.refill(state)
        self.sage_has_run = True
        grounding = call.grounding
        info = {"sage_call": True, "reason": reason, "buffer": len(grounding.actions),
                "dropped": len(grounding.dropped), "switch_reason": reason,
                "plan": call.plan.text, "buffer_actions": list(grounding.actions)}  # fmt: skip
        return call.llm_calls, info

    def _pop(self, view: EnvView) -> Decision:
        self._last_from_buffer = True
        action, info = self.buffer.pop(view)
        info = {**info, **validity_info(self.validity)}
        return Decision(action, "sage", info=self._with_dropped(info))

    def _with_dropped(self, info: dict) -> dict:
        """``info`` with the buffered actions removed since the last decision, if any."""
        return {**info, **self.buffer.take_dropped()}


def build_swiftsage(
    contexts: ContextBuilder,
    sage: Sage,
    switch: SwitchConfig,
    stop: StopConfig,
    fallback_ranker: SentenceReranker | None = None,
    *,
    validity: Validity,
) -> SwiftSageLoop:
    """The SwiftSage loop that ``switch.agent_class`` names (the paper's
    :class:`SwiftSageAgent`, or with ``switch=original`` the released code's
    :class:`~swiftsage.agents.original.OriginalSwiftSage`), built from its parts."""
    loop = named_class(switch.agent_class, SwiftSageLoop, "switch.agent_class")
    return loop.from_parts(SwiftSageParts(contexts, sage, switch, stop, fallback_ranker, validity))
