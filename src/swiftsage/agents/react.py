"""ReAct (paper §2.3, §4.2): one LLM call per step, ``think`` as a virtual action.

The prompt holds one or two whole train-split oracle trajectories of the task type with
derived subgoal thoughts (:mod:`swiftsage.baselines.subgoals`), then the episode so far.
An answer starting with ``prompt.think_prefix`` is a thought: it goes into the history
(answered by ``prompt.think_observation``), never to the simulator, and the LLM is asked
again, up to ``max_thoughts`` thoughts per action. An action the simulator does not accept
is grounded to the nearest listed valid action by edit distance. The calls of the thoughts are
charged to the action that follows them, so tokens per action count every call.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from swiftsage.agents.base import Decision
from swiftsage.agents.prompted import PromptedAgent
from swiftsage.baselines.config import ReActPromptConfig
from swiftsage.baselines.demos import TrajectoryDemos
from swiftsage.baselines.grounding import nearest_valid
from swiftsage.baselines.parsing import Step, parse_step
from swiftsage.evaluate.episode import EnvView
from swiftsage.llm import LLM
from swiftsage.templates import Message


class ReActAgent(PromptedAgent):
    name = "react"
    schema = ReActPromptConfig
    option = "react_paper"

    def __init__(
        self,
        llm: LLM,
        prompt: Any,
        demos: TrajectoryDemos | None = None,
        fallback_action: str = "look around",
        max_thoughts: int = 2,
    ) -> None:
        super().__init__(llm, prompt, demos, fallback_action)
        self.max_thoughts = max_thoughts

    def context(self, view: EnvView) -> dict[str, Any]:
        return {
            **super().context(view),
            "think_prefix": self.prompt.think_prefix,
            "think_observation": self.prompt.think_observation,
            "reflections": [],
        }

    def messages(self, view: EnvView) -> list[Message]:
        """The prompt of the next call (the episode's thoughts so far included)."""
        return self.text.messages("act", **self.context(view))

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        calls: list[dict[str, Any]] = []
        thoughts: list[str] = []
        while True:
            completion = self.llm.complete(
                self.messages(view), max_tokens=self.prompt.answer_tokens
            )
            calls.append(completion.usage.to_dict())
            step = parse_step(completion.text, self.prompt.think_prefix)
            if not step.thought:
                break
            if len(thoughts) == self.max_thoughts:
                step = Step(problem=f"more than {self.max_thoughts} thoughts in a row")
                break
            self.log.think(step.thought)
            thoughts.append(step.thought)
        info: dict[str, Any] = {"thoughts": thoughts} if thoughts else {}
        return Decision(self._ground(step, view, info), self.name, tuple(calls), info)

    def _ground(self, step: Step, view: EnvView, info: dict[str, Any]) -> str:
        """The action to execute; notes in ``info`` what was generated and how it was grounded."""
        if not step.action:
            info["problem"] = step.problem
            return self.fallback_action
        info["generated"] = step.action
        grounded = nearest_valid(step.action, view.valid_actions or (), view.accepts)
        if grounded is None:
            return step.action
        if not grounded.exact:
            info["edit_distance"] = grounded.distance
        return grounded.action
