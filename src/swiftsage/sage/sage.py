"""Sage, the slow module: plan (answers to Q1–Q5), then ground the plan into an action buffer."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from swiftsage.classes import named_class
from swiftsage.errors import ConfigError
from swiftsage.llm import LLM, CallRecord
from swiftsage.rules.look import clean_look
from swiftsage.sage.actions import ActionTable
from swiftsage.sage.config import MemoryConfig, PromptConfig
from swiftsage.sage.demos import DemoBank
from swiftsage.sage.memory import SageState, build_memory
from swiftsage.sage.parser import Dropped, ParsedAction, ParseResult, parse_actions
from swiftsage.sage.prompts import SagePrompts
from swiftsage.templates import Message, TemplateSet, prompt_name


@dataclass(frozen=True)
class Plan:
    """The LLM's answers to the five planning questions."""

    text: str
    usage: CallRecord

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready record for the episode trace."""
        return asdict(self)


@dataclass(frozen=True)
class Grounding:
    """The action buffer and how it was obtained.

    ``responses`` holds the LLM's answer (and the re-prompted one when nothing parsed),
    ``dropped`` every response line that gave no action, with the reason.
    """

    parsed: tuple[ParsedAction, ...]
    dropped: tuple[Dropped, ...]
    responses: tuple[str, ...]
    usage: tuple[CallRecord, ...]

    @property
    def actions(self) -> list[str]:
        """The action buffer: ScienceWorld action strings, in order."""
        return [p.action for p in self.parsed]

    @property
    def observations(self) -> list[str | None]:
        """The observation the LLM expects of each buffered action (``None``: not given)."""
        return [p.observation for p in self.parsed]

    @property
    def reprompted(self) -> bool:
        return len(self.usage) > 1

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready record for the episode trace (buffer, drops, responses, usage)."""
        return {"actions": self.actions, **asdict(self)}


@dataclass(frozen=True)
class Selection:
    """The answer of :meth:`Sage.select_valid`: a candidate, or ``None`` when the reply
    names none of them."""

    action: str | None
    reply: str
    usage: CallRecord

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


class Sage:
    """``plan(state)`` and ``ground(state, plan)`` over one LLM and one prompt version.

    This class builds the ``paper`` style's prompts; :class:`~swiftsage.sage.original.
    OriginalSage` overrides the message and parsing hooks with the released code's rules.
    """

    def __init__(
        self,
        llm: LLM,
        prompts: SagePrompts,
        table: ActionTable,
        memory_cfg: MemoryConfig,
        demos: DemoBank | None = None,
        prompt: PromptConfig | None = None,
    ) -> None:
        self.llm = llm
        self.prompts = prompts
        self.table = table
        self.memory_cfg = memory_cfg
        self.demos = demos
        self.prompt = prompt
        self._select = None
        if prompt is not None and prompt.select:
            self._select = TemplateSet(prompt, ("select",), prompt_name(prompt))

    @staticmethod
    def from_config(llm: LLM, prompt: PromptConfig, trajectories: Path | None) -> Sage:
        """The Sage that ``prompt.sage_class`` names, for a ``prompt/`` option;
        ``trajectories``: the oracle store for demos."""
        sage_class = named_class(prompt.sage_class, Sage, "prompt.sage_class")
        return sage_class.from_prompt(llm, prompt, trajectories)

    @classmethod
    def from_prompt(cls, llm: LLM, prompt: PromptConfig, trajectories: Path | None) -> Sage:
        """This class's Sage for ``prompt`` (the paper's prompts)."""
        table = ActionTable(prompt.action_types)
        demos = None
        if prompt.demos.count > 0:
            demos = DemoBank(trajectories, table, prompt.demos) if trajectories else None
        return cls(llm, SagePrompts(prompt), table, prompt.memory, demos, prompt)

    # the hooks a prompt style provides
    def plan_messages(self, state: SageState) -> list[Message]:
        return self.prompts.plan(build_memory(state, self.memory_cfg))

    def ground_messages(self, state: SageState, plan: Plan) -> list[Message]:
        memory = build_memory(state, self.memory_cfg)
        demos = self.demos.for_task(state.task_id) if self.demos else ()
        return self.prompts.ground(memory, plan.text, demos)

    def parse(self, text: str) -> ParseResult:
        return parse_actions(text, self.table)

    def reprompt_message(self, result: ParseResult) -> Message:
        reasons = list(dict.fromkeys(d.reason for d in result.dropped)) or ["empty answer"]
        return self.prompts.reprompt(reasons)

    def plan(self, state: SageState) -> Plan:
        completion = self.llm.complete(self.plan_messages(state))
        return Plan(completion.text.strip(), completion.usage)

    def ground(self, state: SageState, plan: Plan) -> Grounding:
        """Ask for the actions of the current subgoal; re-prompt once if none parses.

        An answer that parses to nothing twice gives an empty buffer (``actions == []``),
        with every response and dropped line recorded; the caller decides what to do then.
        """
        messages = self.ground_messages(state, plan)
        completion = self.llm.complete(messages)
        result = self.parse(completion.text)
        responses, usage = [completion.text], [completion.usage]
        dropped = list(result.dropped)
        if not result.parsed:
            retry = [
                *messages,
                {"role": "assistant", "content": completion.text},
                self.reprompt_message(result),
            ]
            completion = self.llm.complete(retry)
            result = self.parse(completion.text)
            responses.append(completion.text)
            usage.append(completion.usage)
            dropped.extend(result.dropped)
        return Grounding(result.parsed, tuple(dropped), tuple(responses), tuple(usage))

    def select_valid(
        self,
        action: str,
        candidates: Sequence[str],
        goal: str | None,
        look: str,
        inventory: str,
    ) -> Selection:
        """Ask the LLM which of ``candidates`` (valid actions) best replaces ``action``, an
        invalid buffered action whose expected observation is ``goal`` (C9).

        ``look`` is the raw room description; it is cleaned as the released code cleans it
        (twice with ``select.clean_look_twice``). The reply is used only if it equals a
        candidate exactly [Q-23] (``exact_reply: false``: once stripped).
        """
        if self._select is None or self.prompt is None:
            name = prompt_name(self.prompt) if self.prompt is not None else "this prompt"
            raise ConfigError(
                f"prompt.select is not set in {name}: select_valid needs a prompt option "
                "with a select template, e.g. prompt=sage_original"
            )
        cfg = self.prompt.original
        shown = clean_look(look, cfg.look)
        if cfg.select.clean_look_twice:
            shown = clean_look(shown, cfg.look)
        text = self._select.render(
            "select",
            action=action,
            candidates=list(candidates),
            goal=goal,
            look=shown,
            inventory=inventory,
        )
        completion = self.llm.complete(self._messages(text))
        reply = completion.text if cfg.select.exact_reply else completion.text.strip()
        chosen = reply if reply in candidates else None
        return Selection(chosen, completion.text, completion.usage)

    def _messages(self, text: str) -> list[Message]:
        """``text`` as the user message, after the system message if the prompt has one."""
        user = {"role": "user", "content": text}
        if not self.prompts.has_system:
            return [user]
        return [{"role": "system", "content": self.prompts.templates.render("system")}, user]
