"""What the server asks of a world, as pool jobs (they run in the world's worker process).

A job finds its world reopened, with no episode, after that world's JVM died and was
restarted; it then answers ``None`` (the episode is gone) instead of raising, so that the
worker keeps its other worlds.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from swiftsage.env import LOOK_AROUND, ScienceWorldSession, StepRecord
from swiftsage.env.queries import (
    goal_progress,
    object_tree,
    possible_actions,
    possible_objects,
    task_text,
)
from swiftsage.tasks import get_task


@dataclass(frozen=True)
class LoadItem:
    """Load one (task, variation) the way AgentGym's ``/reset`` does."""

    task_id: str
    variation: int
    simplifications: str
    step_limit: int


@dataclass(frozen=True)
class Act:
    """One agent action; ``visual`` adds ScienceWorld's step info, the object tree, the
    inventory and the move count (AgentGym's ``/step_visual``)."""

    action: str
    resolve_ambiguity: bool
    visual: bool = False


def load_item(session: ScienceWorldSession, job: LoadItem) -> dict[str, Any]:
    """Load the item, then ``look around`` (a move, as in AgentGym's reset)."""
    task = get_task(job.task_id)
    session.load(task, job.variation, simplifications=job.simplifications,
                 step_limit=job.step_limit)  # fmt: skip
    record = session.step(LOOK_AROUND, resolve_ambiguity=False)
    return {
        "task_name": task.sw_name,
        "var_num": job.variation,
        "task_description": session.task_description(),
        "observation": record.observation,
        "reward": record.reward,
        "score": record.score,
        "done": record.done,
    }


def act(session: ScienceWorldSession, job: Act) -> dict[str, Any] | None:
    """Take the action; ``None`` when the world lost its episode."""
    if session.episode is None:
        return None
    record = session.step(job.action, resolve_ambiguity=job.resolve_ambiguity)
    step: dict[str, Any] = {"observation": record.observation, "reward": record.reward,
                            "score": record.score, "done": record.done}  # fmt: skip
    if job.visual:
        step["info"] = _step_info(session, record)
        step["object_tree"] = object_tree(session)
        step["inventory"] = session.inventory()
        step["moves"] = record.moves
    return step


def _step_info(session: ScienceWorldSession, record: StepRecord) -> dict[str, Any]:
    """The info dict ``scienceworld.ScienceWorldEnv.step`` returns (AgentGym's
    ``/step_visual`` passes it on as ``info``), after ``record``'s step."""
    episode = session.episode
    assert episode is not None  # the step just ran in it
    return {
        "moves": record.moves,
        "score": record.score,
        "reward": record.reward,
        "look": session.look(),
        "inv": session.inventory(),
        "taskDesc": task_text(session),
        "valid": session.valid_actions(),
        "variationIdx": episode.variation,
        "taskName": episode.task.sw_name,
        "simplificationStr": episode.simplifications,
    }


def _action_hint(s: ScienceWorldSession) -> dict[str, Any]:
    return {"possible_actions": possible_actions(s), "possible_objects": possible_objects(s)}


def _state(s: ScienceWorldSession) -> dict[str, Any]:
    history = s.episode.history if s.episode else []
    return {
        "observation": s.look(),
        "inventory": s.inventory(),
        "task_description": s.task_description(),
        "goal_progress": goal_progress(s),
        "possible_actions": possible_actions(s)[:10],
        "possible_objects": possible_objects(s)[:10],
        "current_moves": history[-1].moves if history else 0,
    }


# the read-only questions a client may ask, by endpoint
QUERIES: dict[str, Callable[[ScienceWorldSession], Any]] = {
    "action_hint": _action_hint,
    "goals": lambda s: {"goals": goal_progress(s)},
    "task_description": lambda s: {"task_description": s.task_description()},
    "object_tree": lambda s: {"object_tree": object_tree(s)},
    "state": _state,
}


def ask(session: ScienceWorldSession, query: str) -> Any:
    """Answer the named query; ``None`` when the world lost its episode."""
    if session.episode is None:
        return None
    return QUERIES[query](session)
