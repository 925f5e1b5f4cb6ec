"""The agent protocol: the evaluator owns the episode loop, agents only decide.

Per step the evaluator hands each agent the new view (:meth:`Agent.observe`, which may
return a Swift context), ranks the contexts of all running episodes in one batched
:meth:`SwiftPolicy.rank` call, and then calls :meth:`Agent.act` with the candidates
(:class:`~swiftsage.swift.candidates.Candidates`; ``None`` when the agent asked for none).
``observe`` and ``act`` alternate, once per step.

An agent that plays an episode several times (Reflexion) also has ``retry(score)``: the
evaluator calls it when a trial ends, with the trial's score; a :class:`Retry` asks for
another trial (the episode is loaded afresh and ``reset`` called again on the same agent),
``None`` ends the episode. Agents without ``retry`` play one trial. An agent may also end
its episode (or trial) itself with a :class:`Decision` whose ``end_episode`` gives the
reason, e.g. a stop rule of the released code.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from swiftsage.env.view import EnvView
from swiftsage.tasks import TaskSpec


@dataclass(frozen=True)
class EpisodeInfo:
    """The episode an agent is reset for."""

    task: TaskSpec
    variation: int
    task_description: str
    seed: int


@dataclass(frozen=True)
class Decision:
    """An agent's action, which module chose it, and the LLM calls that went into it.

    ``end_episode`` (a reason) ends the episode (or the trial) instead of stepping:
    ``action`` is not executed, the reason is recorded, and the LLM calls are kept with
    the trial's calls or, for an agent playing one trial, as the episode's ``end_calls``.
    """

    action: str
    module: str
    llm_calls: tuple[dict[str, Any], ...] = ()
    info: dict[str, Any] = field(default_factory=dict)
    end_episode: str | None = None


@dataclass(frozen=True)
class Retry:
    """A request to replay the episode, with the LLM calls made to prepare for it."""

    llm_calls: tuple[dict[str, Any], ...] = ()
    info: dict[str, Any] = field(default_factory=dict)


class Agent(Protocol):
    """A policy for one episode at a time."""

    needs_valid_actions: bool  # the evaluator computes the valid list only if asked
    needs_gold_path: bool

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None: ...

    def observe(self, view: EnvView) -> str | None:
        """Take in the view after a step; return the Swift input to rank, if any."""
        ...

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision: ...


class NoSwift:
    """Mixin for agents that never consult Swift."""

    def observe(self, view: EnvView) -> str | None:
        return None
