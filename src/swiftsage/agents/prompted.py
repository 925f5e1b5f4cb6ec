"""What the prompting baselines (SayCan, ReAct, Reflexion) share: one LLM call per step.

The agent keeps the episode's turns (:class:`~swiftsage.baselines.turns.TurnLog`) and
builds the template context every prompt of theirs renders from: the task, the
demonstrations of its task type, the recent history, the current look, inventory, score.
"""

from __future__ import annotations

from typing import Any

from swiftsage.agents.base import EpisodeInfo, NoSwift
from swiftsage.baselines.demos import TrajectoryDemos
from swiftsage.baselines.templates import require_prompt
from swiftsage.baselines.turns import TurnLog, recent
from swiftsage.evaluate.episode import EnvView
from swiftsage.llm import LLM
from swiftsage.templates import TemplateSet, prompt_name


def tidy(text: str) -> str:
    """Simulator text without trailing spaces or blank edges (its tabs and lines kept)."""
    return "\n".join(line.rstrip() for line in text.strip().splitlines())


class PromptedAgent(NoSwift):
    """Base of the LLM baselines; subclasses define ``act`` (and ``schema``/``option``)."""

    needs_valid_actions = True
    needs_gold_path = False
    name = ""  # the agent/ option, for errors and Decision.module
    schema: type = object  # the prompt/ schema it needs
    option = ""  # the prompt/ option written for it
    templates: tuple[str, ...] = ("system", "act")

    def __init__(
        self,
        llm: LLM,
        prompt: Any,
        demos: TrajectoryDemos | None = None,
        fallback_action: str = "look around",
    ) -> None:
        require_prompt(prompt, self.schema, self.name, self.option)
        self.llm = llm
        self.prompt = prompt
        self.demos = demos
        self.fallback_action = fallback_action
        self.text = TemplateSet(prompt, self.templates, prompt_name(prompt))
        self.log = TurnLog(prompt.history.observation_chars)

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.log.start(episode.task.task_id, episode.task_description)

    def observe(self, view: EnvView) -> str | None:
        if view.step is not None:
            self.log.executed(view.step.action, view.step.observation, view.score)
        return None

    def context(self, view: EnvView) -> dict[str, Any]:
        """What every template of the agent may use."""
        demos = self.demos.for_task(self.log.task_id) if self.demos else ()
        return {
            "task": self.log.task,
            "demos": list(demos),
            "history": recent(self.log.turns, self.prompt.history.max_steps),
            "step": self.log.actions,
            "look": tidy(view.look),
            "inventory": tidy(view.inventory),
            "score": view.score,
        }
