"""SayCan (paper §2.3, §4.2): the LLM proposes, a value function picks what can be done.

Each step the LLM lists its top ``prompt.candidates`` next actions from the history and
the current state; :class:`~swiftsage.baselines.rerank.SentenceReranker` scores every
currently valid action by its SentenceBERT similarity to them, and the best valid action
is executed. The valid actions ranked are the simulator's list plus every candidate the
simulator accepts that the list spells otherwise (:meth:`EnvView.canonical`). An answer
with no usable line falls back to ``fallback_action``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from swiftsage.agents.base import Decision
from swiftsage.agents.prompted import PromptedAgent
from swiftsage.baselines.config import SayCanPromptConfig
from swiftsage.baselines.demos import TrajectoryDemos
from swiftsage.baselines.parsing import parse_candidates
from swiftsage.baselines.rerank import SentenceReranker
from swiftsage.evaluate.episode import EnvView
from swiftsage.llm import LLM
from swiftsage.templates import Message


def rerank_targets(candidates: Sequence[str], view: EnvView) -> list[str]:
    """The listed valid actions, then each accepted candidate the list does not spell."""
    listed = list(view.valid_actions or ())
    extra = [c for c in candidates if view.accepts(c) and view.canonical(c) is None]
    return listed + list(dict.fromkeys(extra))


class SayCanAgent(PromptedAgent):
    name = "saycan"
    schema = SayCanPromptConfig
    option = "saycan_paper"

    def __init__(
        self,
        llm: LLM,
        prompt: Any,
        reranker: SentenceReranker,
        demos: TrajectoryDemos | None = None,
        fallback_action: str = "look around",
    ) -> None:
        super().__init__(llm, prompt, demos, fallback_action)
        self.reranker = reranker

    def messages(self, view: EnvView) -> list[Message]:
        """The step's prompt."""
        return self.text.messages("act", **self.context(view), candidates=self.prompt.candidates)

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        completion = self.llm.complete(self.messages(view), max_tokens=self.prompt.answer_tokens)
        calls = (completion.usage.to_dict(),)
        proposed = parse_candidates(completion.text, self.prompt.candidates)
        ranked = self.reranker.rank(proposed.actions, rerank_targets(proposed.actions, view))
        info: dict[str, Any] = {"candidates": list(proposed.actions)}
        if proposed.dropped:
            info["dropped"] = list(proposed.dropped)
        if not ranked:
            info["fallback"] = "no candidate" if not proposed.actions else "no valid action"
            return Decision(self.fallback_action, self.name, calls, info)
        best = ranked[0]
        info |= {"closest_candidate": best.candidate, "similarity": round(best.score, 4)}
        return Decision(best.action, self.name, calls, info)
