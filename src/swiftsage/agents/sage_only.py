"""Sage alone (an ablation): Sage plans and grounds each time its action buffer is empty.

No Swift: the buffer is executed action by action, under the same rules as SwiftSage's
(:class:`~swiftsage.agents.sage_buffer.SageBuffer`): an invalid buffered action is skipped
and, like one whose observation signals an exception (``switch.exception_phrases``),
counts as a failure; ``switch.max_buffer_failures`` consecutive failures drop the buffer,
and the next step calls Sage again. When Sage gives nothing usable the step is
``fallback_action`` (a free look around).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from swiftsage.agents.base import Decision, EpisodeInfo, NoSwift
from swiftsage.agents.config import SwitchConfig
from swiftsage.agents.sage_buffer import SageBuffer
from swiftsage.env import LOOK_AROUND
from swiftsage.env.grounding import Validity, validity_info
from swiftsage.env.records import StepRecord
from swiftsage.env.view import EnvView
from swiftsage.phrases import PhraseMatcher
from swiftsage.sage.memory import SageState

if TYPE_CHECKING:
    from swiftsage.sage.sage import Sage


class SageOnlyAgent(NoSwift):
    needs_valid_actions = True
    needs_gold_path = False

    def __init__(self, sage: Sage, switch: SwitchConfig, fallback_action: str = LOOK_AROUND,
                 validity: Validity = Validity.accepted) -> None:  # fmt: skip
        self.sage = sage
        matcher = PhraseMatcher(switch.exception_phrases)
        self.validity = Validity(validity)
        self.buffer = SageBuffer(sage, switch.max_buffer_failures, matcher, self.validity)
        self.fallback_action = fallback_action
        self.task_id = ""
        self.task = ""
        self.steps: list[StepRecord] = []

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.task_id, self.task = episode.task.task_id, episode.task_description
        self.steps = []
        self.buffer.clear()

    def observe(self, view: EnvView) -> str | None:
        if view.step is not None:
            self.steps.append(view.step)
            self.buffer.outcome(view.step.observation)
        return None

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        skipped = self.buffer.prune(view)
        if self.buffer:
            action, event = self.buffer.pop(view)
            popped = event | validity_info(self.validity) | self.buffer.take_dropped()
            return Decision(action, "sage", info=dict(popped))
        state = SageState(self.task_id, self.task, tuple(self.steps), view.look, view.inventory)
        call = self.buffer.refill(state)
        skipped += self.buffer.prune(view)
        grounding = call.grounding
        info: dict[str, Any] = {"sage_call": True, "buffer": len(grounding.actions),
                                "dropped": len(grounding.dropped), "skipped": skipped,
                                "plan": call.plan.text,
                                "buffer_actions": list(grounding.actions),
                                **validity_info(self.validity),
                                **self.buffer.take_dropped()}  # fmt: skip
        if not self.buffer:
            info["fallback"] = True
            return Decision(self.fallback_action, "sage", call.llm_calls, info)
        action, event = self.buffer.pop(view)
        return Decision(action, "sage", call.llm_calls, info | event)
