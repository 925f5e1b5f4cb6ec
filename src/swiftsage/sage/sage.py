"""Sage, the slow module: plan (answers to Q1–Q5), then ground the plan into an action buffer."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from swiftsage.llm import LLM, CallRecord
from swiftsage.sage.actions import ActionTable
from swiftsage.sage.demos import DemoBank
from swiftsage.sage.memory import SageState, build_memory
from swiftsage.sage.parser import Dropped, ParsedAction, parse_actions
from swiftsage.sage.prompts import SagePrompts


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


class Sage:
    """``plan(state)`` and ``ground(state, plan)`` over one LLM and one prompt version."""

    def __init__(
        self,
        llm: LLM,
        prompts: SagePrompts,
        table: ActionTable,
        memory_cfg: Any,
        demos: DemoBank | None = None,
    ) -> None:
        self.llm = llm
        self.prompts = prompts
        self.table = table
        self.memory_cfg = memory_cfg
        self.demos = demos

    @classmethod
    def from_config(cls, llm: LLM, prompt: Any, trajectories: Path | None) -> Sage:
        """Build from a ``prompt/`` config; ``trajectories``: the oracle store for demos."""
        table = ActionTable(prompt.action_types)
        demos = None
        if prompt.demos.count > 0:
            demos = DemoBank(trajectories, table, prompt.demos) if trajectories else None
        return cls(llm, SagePrompts(prompt), table, prompt.memory, demos)

    def plan(self, state: SageState) -> Plan:
        memory = build_memory(state, self.memory_cfg)
        completion = self.llm.complete(self.prompts.plan(memory))
        return Plan(completion.text.strip(), completion.usage)

    def ground(self, state: SageState, plan: Plan) -> Grounding:
        """Ask for the actions of the current subgoal; re-prompt once if none parses."""
        memory = build_memory(state, self.memory_cfg)
        demos = self.demos.for_task(state.task_id) if self.demos else ()
        messages = self.prompts.ground(memory, plan.text, demos)
        completion = self.llm.complete(messages)
        result = parse_actions(completion.text, self.table)
        responses, usage = [completion.text], [completion.usage]
        dropped = list(result.dropped)
        if not result.parsed:
            reasons = list(dict.fromkeys(d.reason for d in result.dropped)) or ["empty answer"]
            retry = [
                *messages,
                {"role": "assistant", "content": completion.text},
                self.prompts.reprompt(reasons),
            ]
            completion = self.llm.complete(retry)
            result = parse_actions(completion.text, self.table)
            responses.append(completion.text)
            usage.append(completion.usage)
            dropped.extend(result.dropped)
        return Grounding(result.parsed, tuple(dropped), tuple(responses), tuple(usage))


def build_sage(cfg: Any, *, budget_ledger: Path | None = None) -> Sage:
    """Sage from the root config (``llm``, ``prompt``, ``data``, ``env``, ``paths``).

    Demonstrations come from the oracle trajectories that ``prepare`` collected for
    ``cfg.data``. A missing API key fails here, before any episode starts.
    """
    from swiftsage.data.prepare import trajectory_store_dir

    llm = LLM.from_config(cfg.llm, budget_ledger=budget_ledger)
    trajectories = trajectory_store_dir(Path(cfg.paths.artifacts), cfg.data, cfg.env)
    return Sage.from_config(llm, cfg.prompt, trajectories)
