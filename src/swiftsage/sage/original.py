"""Sage with the released code's prompt structure and parser (``style: original``).

The planning prompt (docs/released-code.md#c2) shows demonstration 1 in natural text, the
history condensed as the released code condenses it, the rooms seen before, the focus
status, Swift's hint and the failed actions; the grounding prompt (C3) shows the
demonstrations in formal syntax, the last formal history lines, the plan as advice and the
action types found in demonstration 1. Answers are read by :func:`~swiftsage.sage.answers.
parse_released`; one re-prompt (C7) follows an answer that gives no action. The rules'
settings are ``prompt.original``; every word the LLM reads is in the templates.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from swiftsage.llm import LLM
from swiftsage.rules.condense import ground_history, plan_history
from swiftsage.rules.history import HistoryEntry, clean_history
from swiftsage.rules.look import clean_look
from swiftsage.rules.world import current_room, focus_targets
from swiftsage.sage.actions import ActionTable
from swiftsage.sage.answers import parse_released, recover_action
from swiftsage.sage.config import PromptConfig, Replacement
from swiftsage.sage.demos import StructuredDemo, StructuredDemoBank
from swiftsage.sage.memory import SageState
from swiftsage.sage.parser import ParseResult
from swiftsage.sage.prompts import SagePrompts
from swiftsage.sage.sage import Plan, Sage
from swiftsage.templates import Message


def history_entries(state: SageState, placeholder: Replacement) -> list[HistoryEntry]:
    """The released history lists of ``state``: the seed entry (``placeholder``: its action
    and observation, in the first room), then one entry per step with its room (the
    agent's ``locations``, else the room each step was recorded in)."""
    rooms = state.locations or tuple(step.room for step in state.steps)
    if len(rooms) != len(state.steps):
        raise ValueError(f"{len(rooms)} locations for {len(state.steps)} steps")
    first = rooms[0] if rooms else current_room(state.look)
    seed = HistoryEntry(placeholder.old, placeholder.new, 0.0, 0.0, first)
    steps = [
        HistoryEntry(s.action, s.observation, s.score / 100, s.reward / 100, room)
        for s, room in zip(state.steps, rooms, strict=True)
    ]
    return [seed, *steps]


def original_table(prompt: PromptConfig) -> ActionTable:
    """The formal action types of ``prompt`` read as the released parser reads them
    (``prompt.original``: case, spacing, the ``CHOOSE`` literals)."""
    rules = prompt.original
    return ActionTable(
        prompt.action_types,
        case_sensitive=rules.answer.case_sensitive,
        keep_spaces=rules.formal_keeps_spaces,
        literals=rules.formal_literals,
    )


class OriginalSage(Sage):
    """:class:`~swiftsage.sage.Sage` with the released code's prompts and parser."""

    def __init__(
        self,
        llm: LLM,
        prompt: PromptConfig,
        table: ActionTable,
        demos: StructuredDemoBank | None,
    ) -> None:
        super().__init__(llm, SagePrompts(prompt), table, prompt.memory, None, prompt)
        self.rules = prompt.original
        self.structured_demos = demos

    @classmethod
    def from_prompt(cls, llm: LLM, prompt: PromptConfig, trajectories: Path | None) -> OriginalSage:
        """The released code's Sage for ``prompt`` (``prompt=sage_original``)."""
        table = original_table(prompt)
        demos = None
        if prompt.demos.count > 0 and trajectories:
            demos = StructuredDemoBank(
                trajectories, table, prompt.demos, lambda f: recover_action(f, table)
            )
        return cls(llm, prompt, table, demos)

    def formalize(self, action: str) -> str | None:
        """``formalize_action`` (C6.4): ``pick up x`` → ``PICK(x)``; ``None`` without a form.

        The table tries the most specific phrasing first (``open door to`` before ``open``),
        which reads every action as the released list's first match does.
        """
        return self.table.to_formal(action)

    def recover(self, formal: str) -> str | None:
        """``recover_action`` (C6.3): ``PICK(x)`` → ``pick up x``; ``None`` without a form."""
        return recover_action(formal, self.table, case_sensitive=self.rules.answer.case_sensitive)

    def _demos(self, task_id: str) -> tuple[StructuredDemo, ...]:
        return self.structured_demos.for_task(task_id) if self.structured_demos else ()

    def _shown_history(self, state: SageState) -> list[HistoryEntry]:
        """The history lists as Sage finds them: after Swift's cleaning rewrote them [Q-6]."""
        entries = history_entries(state, self.rules.placeholder)
        return list(clean_history(entries).entries) if self.rules.plan.swift_rewrite else entries

    def _common(self, state: SageState) -> dict[str, Any]:
        return {
            "task": state.task_description.strip(),
            "look": clean_look(state.look, self.rules.look),
            "inventory": state.inventory,
            "focused": list(state.focused),
            "failed": list(dict.fromkeys(state.failed_messages)),  # a set, in first-seen order
            "to_focus": focus_targets(state.task_description),
        }

    def plan_context(self, state: SageState, *, lite: bool) -> dict[str, Any]:
        """What the planning template reads (C2), full or ``lite`` (C1.2)."""
        cfg = self.rules.plan
        entries = self._shown_history(state)
        demos = self._demos(state.task_id)
        demo = None
        if demos:
            steps = [line for line in demos[0].lines if line.kind == "step"]
            demo = {"task": demos[0].task, "steps": steps}
        rooms_before = []
        if not lite and len(state.room_looks) >= 2:
            left_out = (
                entries[-1].location if cfg.exclude_last_action_room else current_room(state.look)
            )
            rooms_before = [
                {"room": room, "look": clean_look(look, self.rules.look, lite=True)}
                for room, look in state.room_looks
                if room != left_out
            ]
        return {
            **self._common(state),
            "demo": demo,
            "lite": lite,
            "history": plan_history(entries, cfg, lite=lite),
            "rooms_before": rooms_before,
            "swift_hint": state.swift_hint,
        }

    def plan_messages(self, state: SageState) -> list[Message]:
        messages = self.prompts.messages("plan", **self.plan_context(state, lite=False))
        lite = self.rules.lite
        if self.llm.model in lite.models:
            tokens = self.llm.count_tokens("\n".join(m["content"] for m in messages))
            if tokens >= lite.min_tokens:
                messages = self.prompts.messages("plan", **self.plan_context(state, lite=True))
        return messages

    def ground_context(self, state: SageState, plan: Plan) -> dict[str, Any]:
        """What the grounding template reads (C3)."""
        cfg = self.rules.ground
        demos = self._demos(state.task_id)
        demo_text = demos[0].text if demos and cfg.demo_types_only else None
        types = self.prompts.action_types
        if demo_text is not None:
            types = [t for t in types if t["name"] in demo_text]
        history = ground_history(
            self._shown_history(state),
            self.formalize,
            demo_text,
            cfg,
            self.rules.placeholder.new,
        )
        return {
            **self._common(state),
            "demos": list(demos),
            "history": history,
            "history_size": cfg.lines,
            "plan": plan.text,
            "action_types": types,
        }

    def ground_messages(self, state: SageState, plan: Plan) -> list[Message]:
        return self.prompts.messages("ground", **self.ground_context(state, plan))

    def parse(self, text: str) -> ParseResult:
        return parse_released(text, self.table, self.rules.answer)
