"""ReAct (paper §2.3, §4.2): one LLM call per step, ``think`` as a virtual action.

The prompt holds one or two whole train-split oracle trajectories of the task type with
derived subgoal thoughts (:mod:`swiftsage.baselines.subgoals`), then the episode so far.
An answer starting with ``prompt.think_prefix`` is a thought: it goes into the history
(answered by ``prompt.think_observation``), never to the simulator, and the LLM is asked
again, up to ``max_thoughts`` thoughts per action. An action the simulator does not accept
is grounded to the nearest listed valid action by edit distance. The calls of the thoughts are
charged to the action that follows them, so tokens per action count every call.

As released (``agent/rules=react_original``, docs/released-code.md#f3): ``prompt.call`` is one
stripped line at temperature 0, a thought when it starts with ``think_prefix``; an action
goes through the released grounding (F0, shared words); with ``think_turns_count`` [Q-32]
a thought is a recorded action (toward ``max_turns``, the loop stop and the last-N
exclusion), and ``max_turns`` ends the episode.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from swiftsage.agents.base import Decision
from swiftsage.agents.prompted import PromptedAgent
from swiftsage.baselines.config import REACT_DEFAULTS, ReActPromptConfig
from swiftsage.baselines.demos import TrajectoryDemos
from swiftsage.baselines.parsing import Step, parse_step
from swiftsage.env.grounding import nearest_valid
from swiftsage.env.view import EnvView
from swiftsage.llm import LLM
from swiftsage.templates import Message


class ReActAgent(PromptedAgent):
    name = "react"
    prompt_schema = ReActPromptConfig
    prompt_option = "react_paper"
    prompt: ReActPromptConfig

    def __init__(
        self,
        llm: LLM,
        prompt: ReActPromptConfig,
        demos: TrajectoryDemos | None = None,
        fallback_action: str = REACT_DEFAULTS.fallback_action,
        max_thoughts: int | None = REACT_DEFAULTS.max_thoughts,
        think_turns_count: bool = REACT_DEFAULTS.think_turns_count,
        max_turns: int | None = REACT_DEFAULTS.max_turns,
        **released: Any,
    ) -> None:
        super().__init__(llm, prompt, demos, fallback_action, **released)
        self.max_thoughts = max_thoughts
        self.think_turns_count = think_turns_count
        self.max_turns = max_turns

    def context(self, view: EnvView) -> dict[str, Any]:
        return {
            **super().context(view),
            "think_prefix": self.prompt.think_prefix,
            "think_observation": self.prompt.think_observation,
            "reflections": [],
        }

    def messages(self, view: EnvView) -> list[Message]:
        """The prompt of the next call (the episode's thoughts so far included)."""
        return self.fitted("act", self.context(view))

    def stop_reason(self) -> str | None:
        """Why the episode ends before the next call: the turn cap or the loop stop."""
        if self.max_turns is not None and self.recorded.turns >= self.max_turns:
            return f"turn cap: {self.max_turns} recorded turns"
        return self.recorded.stop_reason()

    def answer(self, view: EnvView, calls: list[dict[str, Any]]) -> Step:
        """The next answer: a thought or an action."""
        if self.prompt.call is None:
            completion = self.llm.complete(
                self.messages(view), max_tokens=self.prompt.answer_tokens
            )
            calls.append(completion.usage.to_dict())
            return parse_step(completion.text, self.prompt.think_prefix)
        answers, usage = self.ask(self.messages(view), self.prompt.call)
        calls.extend(usage)
        line = answers[0].strip()  # F3: the released code read the stripped answer as it is
        if line.startswith(self.prompt.think_prefix):
            return Step(thought=line.removeprefix(self.prompt.think_prefix).strip())
        return Step(action=line) if line else Step(problem="empty answer")

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        calls: list[dict[str, Any]] = []
        thoughts: list[str] = []
        while True:
            stop = self.stop_reason()
            if stop is not None:
                notes = {"thoughts": thoughts} if thoughts else {}
                return Decision("", self.name, tuple(calls), notes, end_episode=stop)
            step = self.answer(view, calls)
            if not step.thought:
                break
            if self.max_thoughts is not None and len(thoughts) == self.max_thoughts:
                step = Step(problem=f"more than {self.max_thoughts} thoughts in a row")
                break
            self.log.think(step.thought)
            thoughts.append(step.thought)
            if self.think_turns_count:
                self.recorded.record(f"{self.prompt.think_prefix} {step.thought}")
        info: dict[str, Any] = {"thoughts": thoughts} if thoughts else {}
        return Decision(self._ground(step, view, info), self.name, tuple(calls), info)

    def _ground(self, step: Step, view: EnvView, info: dict[str, Any]) -> str:
        """The action to execute; notes in ``info`` what was generated and how it was grounded."""
        if not step.action:
            info["problem"] = step.problem
            return self.fallback_action
        info["generated"] = step.action
        info.update(self.validity_info)
        if self.recorded.grounding is not None:
            grounded = self.ground_released([step.action], view)
            info["grounding"] = grounded.how
            return grounded.action or self.fallback_action
        nearest = nearest_valid(step.action, view.valid_actions or (), self.valid(view))
        if nearest is None:
            return step.action
        if not nearest.exact:
            info["edit_distance"] = nearest.distance
        return nearest.action
