"""Reflexion (paper §2.3, §4.2): ReAct over up to ``max_trials`` trials of each variation.

When a trial ends below ``success_score`` the LLM reads it (the task, the trial's last
``prompt.history.max_steps`` steps, its score, the earlier reflections) and writes a
reflection (``prompt.reflect``); the evaluator then replays the episode (see
:class:`~swiftsage.agents.base.Retry`) and every ReAct prompt of the next trials shows the
reflections so far. The episode's score is the best trial's (paper Table 1: Reflexion
"can run up to four rounds"); every trial's score is recorded in the episode record.

As released (``agent/rules=reflexion_original``, docs/released-code.md#f4): up to 10 trials,
ReAct's released rules in each, the last ``memory_size`` (3) reflections shown, the
``prompt.call`` retry ladder (temperatures 0, 0.2, … 1.0 until an answer has 5
characters), and a reflection prompt over the trial's episode text, cut to
``prompt.length`` (``reflection_reserve_tokens``), sent with ``prompt.reflection_call``.
"""

from __future__ import annotations

from typing import Any

from swiftsage.agents.base import Retry
from swiftsage.agents.react import ReActAgent
from swiftsage.baselines.config import REFLEXION_DEFAULTS, ReActPromptConfig
from swiftsage.baselines.demos import TrajectoryDemos
from swiftsage.baselines.turns import recent
from swiftsage.env.view import EnvView
from swiftsage.errors import ConfigError
from swiftsage.llm import LLM
from swiftsage.templates import Message


class ReflexionAgent(ReActAgent):
    name = "reflexion"
    prompt_option = "reflexion_paper"
    templates = ("system", "act", "reflect")

    def __init__(
        self,
        llm: LLM,
        prompt: ReActPromptConfig,
        demos: TrajectoryDemos | None = None,
        fallback_action: str = REFLEXION_DEFAULTS.fallback_action,
        max_thoughts: int | None = REFLEXION_DEFAULTS.max_thoughts,
        max_trials: int = REFLEXION_DEFAULTS.max_trials,
        success_score: int = REFLEXION_DEFAULTS.success_score,
        memory_size: int | None = REFLEXION_DEFAULTS.memory_size,
        **react: Any,
    ) -> None:
        if max_trials < 1:
            raise ConfigError(f"agent.build.max_trials must be ≥ 1, got {max_trials}")
        if memory_size is not None and memory_size < 1:
            raise ConfigError(f"agent.build.memory_size must be ≥ 1 or null, got {memory_size}")
        super().__init__(llm, prompt, demos, fallback_action, max_thoughts, **react)
        self.max_trials = max_trials
        self.success_score = success_score
        self.memory_size = memory_size
        self.reflections: list[str] = []
        self.trials_done = 0

    @property
    def memory(self) -> list[str]:
        """The reflections a prompt shows: the last ``memory_size`` (all when null)."""
        if self.memory_size is None:
            return list(self.reflections)
        return self.reflections[-self.memory_size :]

    def context(self, view: EnvView) -> dict[str, Any]:
        return {**super().context(view), "reflections": self.memory}

    def reflect_messages(self, score: int) -> list[Message]:
        """The prompt that asks for a reflection on the trial just ended (with
        ``prompt.length``: the episode's turns from the act prompt's cut on, cut further)."""
        history = recent(self.log.turns, self.prompt.history.max_steps)
        if self.window.length is not None:
            history = history[self.window.episode_cut :]
        context = {
            "task": self.log.task, "start": self.start, "step": self.log.actions,
            "score": score, "trial": self.trials_done, "reflections": self.memory,
            "think_prefix": self.prompt.think_prefix,
            "think_observation": self.prompt.think_observation,
        }  # fmt: skip
        if self.window.length is None:
            return self.chat("reflect", **context, history=history)
        reserve = self.window.length.reflection_reserve_tokens
        text = self.window.render_once(
            lambda cut: self.chat("reflect", **context, history=history[cut:])[-1]["content"],
            len(history), reserve,
        )  # fmt: skip
        return [*self.chat("reflect", **context, history=history)[:-1],
                {"role": "user", "content": text}]  # fmt: skip

    def reflection(self, score: int) -> tuple[str, tuple[dict[str, Any], ...]]:
        """A reflection on the trial just ended and the calls it took."""
        messages = self.reflect_messages(score)
        if self.prompt.reflection_call is not None:
            answers, calls = self.ask(messages, self.prompt.reflection_call)
            text, usage = answers[0], tuple(calls)
        else:
            completion = self.llm.complete(
                messages, max_tokens=self.prompt.reflection_answer_tokens
            )
            text, usage = completion.text, (completion.usage.to_dict(),)
        text = text.strip()
        if self.prompt.reflection_chars is not None:
            text = text[: self.prompt.reflection_chars].strip()
        return text, usage

    def retry(self, score: int) -> Retry | None:
        """After a trial: a reflection and another trial, unless solved or out of trials."""
        self.trials_done += 1
        if score >= self.success_score or self.trials_done >= self.max_trials:
            return None
        reflection, calls = self.reflection(score)
        info: dict[str, Any] = {"trial": self.trials_done, "reflection": reflection}
        if reflection:
            self.reflections.append(reflection)
        else:
            info["problem"] = "empty reflection"
        return Retry(calls, info)
