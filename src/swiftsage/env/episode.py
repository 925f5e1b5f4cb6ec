"""The step protocol: start an episode in a session and step it; each returns an EnvView."""

from __future__ import annotations

import time
from dataclasses import dataclass

from swiftsage.env.session import ScienceWorldSession
from swiftsage.env.validity import ParserTable
from swiftsage.env.view import EnvView
from swiftsage.tasks import get_task


@dataclass(frozen=True)
class EpisodeSpec:
    """Which episode to start, and with which settings."""

    task_id: str
    variation: int
    simplifications: str
    step_limit: int
    gold_path: bool = False
    want_valid: bool = True


@dataclass(frozen=True)
class StepRequest:
    action: str
    resolve_ambiguity: bool = True
    want_valid: bool = True


def _valid(
    session: ScienceWorldSession, wanted: bool
) -> tuple[tuple[str, ...] | None, ParserTable | None, float]:
    if not wanted:
        return None, None, 0.0
    start = time.perf_counter()
    valid, parser = tuple(session.valid_actions()), session.parser_table()
    return valid, parser, time.perf_counter() - start


def start_episode(session: ScienceWorldSession, spec: EpisodeSpec) -> EnvView:
    """Load the episode; with ``gold_path`` also return the oracle's action sequence."""
    start = time.perf_counter()
    look = session.load(
        get_task(spec.task_id), spec.variation, simplifications=spec.simplifications,
        step_limit=spec.step_limit, gold_path=spec.gold_path,
    )  # fmt: skip
    gold = tuple(session.gold_actions()) if spec.gold_path else None
    valid, parser, valid_s = _valid(session, spec.want_valid)
    return EnvView(
        task_description=session.task_description(),
        observation=look,
        look=look,
        inventory=session.inventory(),
        score=0,
        done=False,
        moves=0,
        valid_actions=valid,
        gold_actions=gold,
        simulator_s=time.perf_counter() - start,
        valid_s=valid_s,
        parser=parser,
    )


def take_step(session: ScienceWorldSession, request: StepRequest) -> EnvView:
    """Execute one action and return the new view."""
    start = time.perf_counter()
    record = session.step(request.action, resolve_ambiguity=request.resolve_ambiguity)
    episode = session.episode
    assert episode is not None  # the step was taken in it
    valid, parser, valid_s = _valid(session, request.want_valid)
    return EnvView(
        task_description=session.task_description(),
        observation=record.observation,
        look=session.look(),
        inventory=session.inventory(),
        score=record.score,
        done=record.done or episode.done,
        moves=record.moves,
        valid_actions=valid,
        step=record,
        simulator_s=time.perf_counter() - start,
        valid_s=valid_s,
        parser=parser,
    )
