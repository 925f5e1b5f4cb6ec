"""SayCan (paper §2.3, §4.2): the LLM proposes, a value function picks what can be done.

Each step the LLM lists its top ``prompt.candidates`` next actions from the history and
the current state; :class:`~swiftsage.baselines.rerank.SentenceReranker` scores every
currently valid action by its SentenceBERT similarity to them, and the best valid action
is executed. The valid actions ranked are the simulator's list plus every candidate the
simulator accepts that the list spells otherwise (:meth:`EnvView.canonical`). An answer
with no usable line falls back to ``fallback_action``.

As released (``agent/rules=saycan_original``, docs/released-code.md#f2): ``prompt.call`` asks
for 5 one-line samples at temperature 0.5, the released grounding (F0) with SentenceBERT
picks the action, and the loop stop ends an episode that repeats itself.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from swiftsage.agents.base import Decision
from swiftsage.agents.prompted import PromptedAgent
from swiftsage.baselines.config import BASELINE_DEFAULTS, SayCanPromptConfig
from swiftsage.baselines.demos import TrajectoryDemos
from swiftsage.baselines.parsing import parse_candidates
from swiftsage.baselines.rerank import SentenceReranker
from swiftsage.env.grounding import Validity
from swiftsage.env.view import EnvView
from swiftsage.llm import LLM
from swiftsage.templates import Message


def rerank_targets(candidates: Sequence[str], view: EnvView, validity: Validity) -> list[str]:
    """The listed valid actions, then (``accepted``) each accepted candidate the list does
    not spell."""
    listed = list(view.valid_actions or ())
    if validity is Validity.listed:
        return listed
    extra = [c for c in candidates if view.accepts(c) and view.canonical(c) is None]
    return listed + list(dict.fromkeys(extra))


class SayCanAgent(PromptedAgent):
    name = "saycan"
    prompt_schema = SayCanPromptConfig
    prompt_option = "saycan_paper"
    prompt: SayCanPromptConfig

    def __init__(
        self,
        llm: LLM,
        prompt: SayCanPromptConfig,
        reranker: SentenceReranker,
        demos: TrajectoryDemos | None = None,
        fallback_action: str = BASELINE_DEFAULTS.fallback_action,
        **released: Any,
    ) -> None:
        super().__init__(llm, prompt, demos, fallback_action, **released)
        self.reranker = reranker

    def messages(self, view: EnvView) -> list[Message]:
        """The step's prompt (cut to ``prompt.length`` when set)."""
        return self.fitted("act", {**self.context(view), "candidates": self.prompt.candidates})

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        stop = self.recorded.stop_reason()
        if stop is not None:
            return Decision("", self.name, end_episode=stop)
        proposals, calls, info = self._propose(view)
        info.update(self.validity_info)
        if self.recorded.grounding is not None:
            grounded = self.ground_released(proposals or [""], view, self.reranker.embed)
            info["grounding"] = grounded.how
            return Decision(grounded.action or self.fallback_action, self.name, calls, info)
        ranked = self.reranker.rank(proposals, rerank_targets(proposals, view, self.validity))
        if not ranked:
            info["fallback"] = "no candidate" if not proposals else "no valid action"
            return Decision(self.fallback_action, self.name, calls, info)
        best = ranked[0]
        info |= {"closest_candidate": best.candidate, "similarity": round(best.score, 4)}
        return Decision(best.action, self.name, calls, info)

    def _propose(self, view: EnvView) -> tuple[list[str], tuple[dict[str, Any], ...], dict]:
        """The LLM's proposals: ``prompt.call``'s samples, stripped (F2), or the ranked list
        of one answer."""
        if self.prompt.call is not None:
            samples, calls = self.ask(self.messages(view), self.prompt.call)
            samples = [s.strip() for s in samples]
            return samples, tuple(calls), {"samples": samples}
        completion = self.llm.complete(self.messages(view), max_tokens=self.prompt.answer_tokens)
        proposed = parse_candidates(completion.text, self.prompt.candidates)
        info: dict[str, Any] = {"candidates": list(proposed.actions)}
        if proposed.dropped:
            info["dropped"] = list(proposed.dropped)
        return list(proposed.actions), (completion.usage.to_dict(),), info
