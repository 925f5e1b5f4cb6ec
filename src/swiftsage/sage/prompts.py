"""Render the ``prompt/`` group's Jinja2 templates into chat messages.

Python only assembles data (the :class:`~swiftsage.sage.memory.Memory`, the action types,
the demonstrations, the plan); every word the LLM reads comes from the templates.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict
from typing import Any

import jinja2

from swiftsage.errors import ConfigError
from swiftsage.sage.demos import Demo
from swiftsage.sage.memory import Memory

TEMPLATES = ("system", "plan", "ground", "reprompt")
Message = dict[str, str]


class SagePrompts:
    """The system, planning, grounding and re-prompt templates of one prompt version."""

    def __init__(self, cfg: Any) -> None:
        env = jinja2.Environment(
            undefined=jinja2.StrictUndefined,
            trim_blocks=True,
            lstrip_blocks=True,
            autoescape=False,
        )
        self.name = f"{cfg.name}@v{cfg.version}"
        self._templates: dict[str, jinja2.Template] = {}
        for key in TEMPLATES:
            try:
                self._templates[key] = env.from_string(getattr(cfg, key))
            except jinja2.TemplateSyntaxError as err:
                raise ConfigError(f"prompt.{key} ({self.name}), line {err.lineno}: {err}") from err
        self.action_types = [
            {"name": t.name, "signature": t.signature, "remark": t.remark} for t in cfg.action_types
        ]

    def _render(self, key: str, **context: Any) -> str:
        try:
            return self._templates[key].render(**context).strip()
        except jinja2.UndefinedError as err:
            raise ConfigError(
                f"prompt.{key} ({self.name}) uses an unknown variable: {err}"
            ) from err

    def _context(self, memory: Memory) -> dict[str, Any]:
        return {**asdict(memory), "action_types": self.action_types}

    def plan(self, memory: Memory) -> list[Message]:
        """Messages of the planning call (the five questions)."""
        return [
            {"role": "system", "content": self._render("system", **self._context(memory))},
            {"role": "user", "content": self._render("plan", **self._context(memory))},
        ]

    def ground(self, memory: Memory, plan: str, demos: Sequence[Demo]) -> list[Message]:
        """Messages of the grounding call (plan → formal action list)."""
        context = {**self._context(memory), "plan": plan.strip(), "demos": list(demos)}
        return [
            {"role": "system", "content": self._render("system", **context)},
            {"role": "user", "content": self._render("ground", **context)},
        ]

    def reprompt(self, reasons: Sequence[str]) -> Message:
        """The follow-up asking again when no line of the answer parsed."""
        return {"role": "user", "content": self._render("reprompt", reasons=list(reasons))}
