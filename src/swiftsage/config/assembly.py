"""Assembly: the agents and the evaluation a typed run config describes.

A recipe converts its config once (:meth:`RunConfig.of`) and asks here for the parts it
orchestrates; ``recipe=evaluate`` and ``recipe=verify`` build their agents with the same
function, one with Swift loaded, the other with Swift's candidates taken from records.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, NamedTuple

from swiftsage.agents.base import Agent
from swiftsage.agents.factory import agent_factory
from swiftsage.config.identity import eval_folder
from swiftsage.config.run import RunConfig
from swiftsage.evaluate.play.evaluation import EvalJob

if TYPE_CHECKING:
    from swiftsage.swift.policy import SwiftPolicy


class Agents(NamedTuple):
    """A new agent per episode, and the Swift policy that proposes its candidates
    (``None`` for an agent without Swift, or when the candidates come from records)."""

    make_agent: Callable[[], Agent]
    policy: SwiftPolicy | None


def assemble_agents(run: RunConfig, *, load_swift: bool = True) -> Agents:
    """The agents of ``run.agent``. The run-wide parts are built first, so a missing key
    fails before Swift loads; ``load_swift=False`` builds only Swift's context builder
    (a replay, whose candidates are recorded)."""
    parts = run.parts().build(run.agent.parts)
    if not run.agent.uses_swift:
        return Agents(agent_factory(run.agent, parts), None)
    if not load_swift:
        from swiftsage.swift.context import ContextBuilder

        contexts = ContextBuilder.from_data_config(run.data)
        return Agents(agent_factory(run.agent, parts, contexts), None)
    from swiftsage.swift.policy import load_policy

    policy = load_policy(run.model, run.data, run.swift, force=run.force)
    return Agents(agent_factory(run.agent, parts, policy.contexts), policy)


def eval_job(run: RunConfig) -> EvalJob:
    """The evaluation ``run`` describes, in the folder its identity names."""
    return EvalJob(run.agent, run.eval, run.env, run.explorer, eval_folder(run), run.runs,
                   run.saved, run.logger, run.progress)  # fmt: skip
