"""Reflexion (paper §2.3, §4.2): ReAct over up to ``max_trials`` trials of each variation.

When a trial ends below ``success_score`` the LLM reads it (the task, the trial's last
``prompt.history.max_steps`` steps, its score, the earlier reflections) and writes a
reflection (``prompt.reflect``); the evaluator then replays the episode (see
:class:`~swiftsage.agents.base.Retry`) and every ReAct prompt of the next trials shows the
reflections so far. The episode's score is the best trial's (paper Table 1: Reflexion
"can run up to four rounds"); every trial's score is recorded in the episode record.
"""

from __future__ import annotations

from typing import Any

from swiftsage.agents.base import Retry
from swiftsage.agents.react import ReActAgent
from swiftsage.baselines.demos import TrajectoryDemos
from swiftsage.baselines.turns import recent
from swiftsage.errors import ConfigError
from swiftsage.evaluate.episode import EnvView
from swiftsage.llm import LLM
from swiftsage.templates import Message


class ReflexionAgent(ReActAgent):
    name = "reflexion"
    option = "reflexion_paper"
    templates = ("system", "act", "reflect")

    def __init__(
        self,
        llm: LLM,
        prompt: Any,
        demos: TrajectoryDemos | None = None,
        fallback_action: str = "look around",
        max_thoughts: int = 2,
        max_trials: int = 4,
        success_score: int = 100,
    ) -> None:
        if max_trials < 1:
            raise ConfigError(f"agent.build.max_trials must be ≥ 1, got {max_trials}")
        super().__init__(llm, prompt, demos, fallback_action, max_thoughts)
        self.max_trials = max_trials
        self.success_score = success_score
        self.reflections: list[str] = []
        self.trials_done = 0

    def context(self, view: EnvView) -> dict[str, Any]:
        return {**super().context(view), "reflections": list(self.reflections)}

    def reflect_messages(self, score: int) -> list[Message]:
        """The prompt that asks for a reflection on the trial just ended."""
        return self.text.messages(
            "reflect",
            task=self.log.task,
            history=recent(self.log.turns, self.prompt.history.max_steps),
            step=self.log.actions,
            score=score,
            trial=self.trials_done,
            reflections=list(self.reflections),
            think_prefix=self.prompt.think_prefix,
            think_observation=self.prompt.think_observation,
        )

    def retry(self, score: int) -> Retry | None:
        """After a trial: a reflection and another trial, unless solved or out of trials."""
        self.trials_done += 1
        if score >= self.success_score or self.trials_done >= self.max_trials:
            return None
        completion = self.llm.complete(
            self.reflect_messages(score), max_tokens=self.prompt.reflection_answer_tokens
        )
        reflection = completion.text.strip()[: self.prompt.reflection_chars].strip()
        info: dict[str, Any] = {"trial": self.trials_done, "reflection": reflection}
        if reflection:
            self.reflections.append(reflection)
        else:
            info["problem"] = "empty reflection"
        return Retry((completion.usage.to_dict(),), info)
