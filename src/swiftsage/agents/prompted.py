"""What the prompting baselines (SayCan, ReAct, Reflexion) share: one LLM call per step.

The agent keeps the episode's turns (:class:`~swiftsage.baselines.turns.TurnLog`) and
builds the template context every prompt of theirs renders from: the task, the
demonstrations of its task type, the recent history, the current look, inventory, score.

The released code's rules are options: ``prompt.call`` (the call's samples, temperatures,
stop), ``prompt.length`` (its length control), an empty ``prompt.system`` (one user
message), and the agent's ``grounding`` and ``loop_stop`` (:mod:`swiftsage.baselines.original`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from swiftsage.agents.base import EpisodeInfo, NoSwift
from swiftsage.baselines.config import (
    BASELINE_DEFAULTS,
    CallConfig,
    LoopStopConfig,
    OriginalGroundingConfig,
    ReActPromptConfig,
    SayCanPromptConfig,
)
from swiftsage.baselines.demos import TrajectoryDemos
from swiftsage.baselines.original import Embed, Grounded, RecordedActions, flatten
from swiftsage.baselines.transcript import PromptWindow, cut_demos
from swiftsage.baselines.turns import TurnLog, recent
from swiftsage.env.grounding import Validity, validity_info, validity_test
from swiftsage.env.view import EnvView
from swiftsage.llm import LLM
from swiftsage.templates import Message, TemplateSet, prompt_name

BaselinePrompt = SayCanPromptConfig | ReActPromptConfig  # a prompting baseline's prompt/


def tidy(text: str) -> str:
    """Simulator text without trailing spaces or blank edges (its tabs and lines kept)."""
    return "\n".join(line.rstrip() for line in text.strip().splitlines())


class PromptedAgent(NoSwift):
    """Base of the LLM baselines; subclasses define ``act``, ``prompt_schema`` and
    ``prompt_option``."""

    needs_valid_actions = True
    needs_gold_path = False
    name = ""  # the agent/ option, for errors and Decision.module
    prompt_schema: type  # the prompt/ schema it needs (checked with the config)
    prompt_option = ""  # the prompt/ option written for it
    templates: tuple[str, ...] = ("system", "act")

    def __init__(
        self,
        llm: LLM,
        prompt: BaselinePrompt,
        demos: TrajectoryDemos | None = None,
        fallback_action: str = BASELINE_DEFAULTS.fallback_action,
        *,
        grounding: OriginalGroundingConfig | None = None,
        loop_stop: LoopStopConfig | None = None,
        placeholder: str = BASELINE_DEFAULTS.placeholder,
        validity: Validity = BASELINE_DEFAULTS.validity,
    ) -> None:
        self.llm = llm
        self.prompt = prompt
        self.demos = demos
        self.fallback_action = fallback_action
        keys = tuple(k for k in self.templates if k != "system" or prompt.system)
        self.text = TemplateSet(prompt, keys, prompt_name(prompt))
        self.log = TurnLog(prompt.history.observation_chars, prompt.history.condense)
        self.recorded = RecordedActions(grounding, loop_stop, placeholder)
        self.validity = Validity(validity)
        self.window = PromptWindow(prompt.length)
        self.start = ""

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.log.start(episode.task.task_id, episode.task_description)
        self.recorded.start()
        self.window.reset()
        self.start = flatten(view.observation)

    def observe(self, view: EnvView) -> str | None:
        if view.step is not None:
            self.log.executed(view.step.action, view.step.observation, view.score)
            self.recorded.record(view.step.action)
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
            "start": self.start,
        }

    def chat(self, key: str, **context: Any) -> list[Message]:
        """``key`` as chat messages: after the ``system`` one, unless that prompt is empty."""
        if self.prompt.system:
            return self.text.messages(key, **context)
        return [{"role": "user", "content": self.text.render(key, **context)}]

    def fitted(self, key: str, context: dict[str, Any]) -> list[Message]:
        """``key`` rendered whole, or cut to ``prompt.length`` (example, then episode turns)."""
        demos, history = context["demos"], context["history"]

        def render(example_cut: int, episode_cut: int) -> str:
            cut = {"demos": cut_demos(demos, example_cut), "history": history[episode_cut:]}
            return self.chat(key, **{**context, **cut})[-1]["content"]

        example_turns = sum(len(d.turns) for d in demos)
        text = self.window.render(render, (example_turns, len(history)))
        return [*self.chat(key, **context)[:-1], {"role": "user", "content": text}]

    def ask(
        self, messages: list[Message], call: CallConfig
    ) -> tuple[list[str], list[dict[str, Any]]]:
        """The answers of ``call``: its temperatures tried in order until the first answer
        has ``call.min_chars`` characters (else one empty answer), with every call's usage."""
        usage: list[dict[str, Any]] = []
        for temperature in call.temperatures:
            completion = self.llm.complete(
                messages, n=call.samples, temperature=temperature, max_tokens=call.max_tokens,
                stop=list(call.stop) or None, top_p=call.top_p,
            )  # fmt: skip
            usage.append(completion.usage.to_dict())
            answers = list(completion.texts or (completion.text,))
            if len(answers[0].strip()) >= call.min_chars:
                return answers, usage
        return [""], usage

    def ground_released(
        self, predictions: list[str], view: EnvView, embed: Embed | None = None
    ) -> Grounded:
        """F0 on the current view, under the agent's validity test."""
        rules = self.recorded.filter(view.look, view.inventory)
        valid = view.valid_actions or ()
        return rules.ground(predictions, valid, validity_test(self.validity, view), embed)

    def valid(self, view: EnvView) -> Callable[[str], bool]:
        """The agent's validity test in ``view`` (``agent.validity``)."""
        return validity_test(self.validity, view)

    @property
    def validity_info(self) -> dict[str, str]:
        """The step's ``info`` entry naming the validity test (none for ``accepted``)."""
        return validity_info(self.validity)
