"""Render the ``prompt/`` group's Jinja2 templates into chat messages.

Python only assembles data (the :class:`~swiftsage.sage.memory.Memory`, the action types,
the demonstrations, the plan); every word the LLM reads comes from the templates.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict
from typing import Any

from swiftsage.sage.demos import Demo
from swiftsage.sage.memory import Memory
from swiftsage.templates import Message, TemplateSet, prompt_name

TEMPLATES = ("system", "plan", "ground", "reprompt")


class SagePrompts:
    """The system, planning, grounding and re-prompt templates of one prompt version."""

    def __init__(self, cfg: Any) -> None:
        self.name = prompt_name(cfg)
        self.has_system = cfg.system is not None  # null: one user message per call (C1.3)
        keys = TEMPLATES if self.has_system else TEMPLATES[1:]
        self.templates = TemplateSet(cfg, keys, self.name)
        self.action_types = [
            {"name": t.name, "signature": t.signature, "remark": t.remark}
            for t in cfg.action_types
            if t.listed
        ]

    def messages(self, key: str, **context: Any) -> list[Message]:
        """The chat messages of template ``key``: after the system message, if any."""
        if self.has_system:
            return self.templates.messages(key, **context)
        return [{"role": "user", "content": self.templates.render(key, **context)}]

    def _context(self, memory: Memory) -> dict[str, Any]:
        return {**asdict(memory), "action_types": self.action_types}

    def plan(self, memory: Memory) -> list[Message]:
        """Messages of the planning call (the five questions)."""
        return self.messages("plan", **self._context(memory))

    def ground(self, memory: Memory, plan: str, demos: Sequence[Demo]) -> list[Message]:
        """Messages of the grounding call (plan → formal action list)."""
        context = {**self._context(memory), "plan": plan.strip(), "demos": list(demos)}
        return self.messages("ground", **context)

    def reprompt(self, reasons: Sequence[str]) -> Message:
        """The follow-up asking again when no line of the answer parsed."""
        return {"role": "user", "content": self.templates.render("reprompt", reasons=list(reasons))}
