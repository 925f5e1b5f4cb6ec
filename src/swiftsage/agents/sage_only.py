"""Sage alone (an ablation): Sage plans and grounds each time its action buffer is empty.

No Swift: the buffer is executed action by action; an invalid buffered action is skipped
and, like one whose observation signals an exception (``switch.exception_phrases``),
counts as a failure; ``switch.max_buffer_failures`` consecutive failures drop the buffer,
and the next step calls Sage again. When Sage gives nothing usable the step is
``fallback_action`` (a free look around).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Sequence
from typing import Any

from swiftsage.agents.base import Decision, EpisodeInfo, NoSwift
from swiftsage.agents.swift_only import ground_buffered
from swiftsage.env.grounding import is_valid
from swiftsage.env.records import StepRecord
from swiftsage.env.view import EnvView
from swiftsage.phrases import PhraseMatcher
from swiftsage.sage.memory import SageState


class SageOnlyAgent(NoSwift):
    needs_valid_actions = True
    needs_gold_path = False

    def __init__(self, sage: Any, switch: Any, fallback_action: str = "look around") -> None:
        self.sage = sage
        self.max_failures = switch.max_buffer_failures
        self.signals_exception = PhraseMatcher(switch.exception_phrases)
        self.fallback_action = fallback_action
        self.task_id = ""
        self.task = ""
        self.steps: list[StepRecord] = []
        self.buffer: deque[str] = deque()
        self.failures = 0

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.task_id, self.task = episode.task.task_id, episode.task_description
        self.steps = []
        self.buffer.clear()
        self.failures = 0

    def observe(self, view: EnvView) -> str | None:
        if view.step is not None:
            self.steps.append(view.step)
            failed = self.signals_exception(view.step.observation)
            self.failures = self.failures + 1 if failed else 0
        return None

    def _prune(self, view: EnvView, dropped: list[str]) -> int:
        """Skip invalid buffered actions (each a failure); drop the buffer at the limit.
        Every entry removed is added to ``dropped``; returns how many were skipped."""
        skipped = 0
        while (
            self.buffer and self.failures < self.max_failures and not is_valid(self.buffer[0], view)
        ):
            dropped.append(self.buffer.popleft())
            skipped += 1
            self.failures += 1
        if self.failures >= self.max_failures:
            dropped += self.buffer
            self.buffer.clear()
        return skipped

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        dropped: list[str] = []
        skipped = self._prune(view, dropped)
        if self.buffer:
            action, event = ground_buffered(self.buffer.popleft(), view)
            return Decision(action, "sage", info=event | _dropped(dropped))
        state = SageState(self.task_id, self.task, tuple(self.steps), view.look, view.inventory)
        plan = self.sage.plan(state)
        grounding = self.sage.ground(state, plan)
        self.buffer = deque(grounding.actions)
        self.failures = 0
        skipped += self._prune(view, dropped)
        calls = (plan.usage.to_dict(), *(u.to_dict() for u in grounding.usage))
        info: dict[str, Any] = {"sage_call": True, "buffer": len(grounding.actions),
                                "dropped": len(grounding.dropped), "skipped": skipped,
                                "plan": plan.text,
                                "buffer_actions": list(grounding.actions),
                                **_dropped(dropped)}  # fmt: skip
        if not self.buffer:
            info["fallback"] = True
            return Decision(self.fallback_action, "sage", calls, info)
        action, event = ground_buffered(self.buffer.popleft(), view)
        return Decision(action, "sage", calls, info | event)


def _dropped(entries: list[str]) -> dict[str, list[str]]:
    """``buffer_dropped`` for a decision's info, when entries were removed."""
    return {"buffer_dropped": entries} if entries else {}
