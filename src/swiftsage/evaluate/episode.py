"""The simulator side of an evaluation episode: pool jobs that start and step it."""

from __future__ import annotations

import time
from dataclasses import dataclass

from swiftsage.env import ScienceWorldSession, StepRecord
from swiftsage.env.validity import ParserTable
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


@dataclass(frozen=True)
class EnvView:
    """What an agent sees: the state after the last step (or after loading).

    ``valid_actions`` is the simulator's list; ``parser`` (computed with it) tells which
    strings the simulator accepts (:mod:`swiftsage.env.validity`), and
    :meth:`accepts` is the validity test every agent uses. A view without a ``parser``
    (made by hand, or by older code) falls back to membership in the list.
    """

    task_description: str
    observation: str
    look: str
    inventory: str
    score: int
    done: bool
    moves: int
    valid_actions: tuple[str, ...] | None
    step: StepRecord | None = None  # the step that led here (None right after loading)
    gold_actions: tuple[str, ...] | None = None
    simulator_s: float = 0.0  # time in the simulator for this view: load or step
    valid_s: float = 0.0  # of which enumerating the valid actions and reading the parser
    parser: ParserTable | None = None

    def accepts(self, action: str) -> bool:
        """Whether the simulator accepts ``action`` now (any letter case, any referent)."""
        if self.parser is not None:
            return self.parser.accepts(action)
        return action in (self.valid_actions or ())

    def canonical(self, action: str) -> str | None:
        """The valid-list entry that ``action`` is a spelling of (``action`` itself when
        listed); ``None`` when not accepted or when the list spells it otherwise."""
        listed = self.valid_actions or ()
        if self.parser is None:
            return action if action in listed else None
        return self.parser.canonical(action, listed)


def _valid(
    session: ScienceWorldSession, wanted: bool
) -> tuple[tuple[str, ...] | None, ParserTable | None, float]:
    if not wanted:
        return None, None, 0.0
    start = time.perf_counter()
    valid, parser = tuple(session.valid_actions()), session.parser_table()
    return valid, parser, time.perf_counter() - start


def ground_go_to(action: str, view: EnvView) -> str:
    """Swift learnt door-based ``go to X``: send ``teleport to X`` where only that is valid."""
    if not action.startswith("go to ") or view.valid_actions is None:
        return action
    teleport = "teleport to " + action.removeprefix("go to ")
    if view.accepts(teleport) and not view.accepts(action):
        return teleport
    return action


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
