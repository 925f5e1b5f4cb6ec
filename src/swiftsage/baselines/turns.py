"""The episode as the baselines' prompts show it: a list of turns.

A turn is either an executed action with its observation, or a ``think`` (ReAct's
virtual action), which the simulator never sees. Demonstrations and the live episode use
the same turns, so the templates render both alike.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from swiftsage.baselines.original import flatten
from swiftsage.sage.memory import condense


@dataclass(frozen=True)
class Turn:
    """``thought`` set: a think turn; otherwise ``action`` and its ``observation``."""

    action: str = ""
    observation: str = ""
    thought: str = ""
    score: int = 0  # the score after the turn


def act_turn(action: str, observation: str, score: int, chars: int, shorten: bool = True) -> Turn:
    """An action's turn: its observation condensed to ``chars``, or (``shorten`` false)
    whole, with newlines and tabs as spaces."""
    text = condense(observation, chars) if shorten else flatten(observation)
    return Turn(action=action, observation=text, score=score)


def recent(turns: Sequence[Turn], max_steps: int | None) -> list[Turn]:
    """The turns of the last ``max_steps`` actions, with the thoughts among them."""
    if max_steps is None:
        return list(turns)
    if max_steps <= 0:
        return []
    seen = 0
    for start in range(len(turns) - 1, -1, -1):
        if not turns[start].thought:
            seen += 1
            if seen == max_steps:
                return list(turns[start:])
    return list(turns)


class TurnLog:
    """The current episode's turns, fed by the agent's ``observe`` and its thoughts."""

    def __init__(self, observation_chars: int, shorten: bool = True) -> None:
        self.chars = observation_chars
        self.shorten = shorten
        self.task_id = ""
        self.task = ""
        self.turns: list[Turn] = []
        self.actions = 0

    def start(self, task_id: str, task: str) -> None:
        self.task_id, self.task = task_id, task.strip()
        self.turns = []
        self.actions = 0

    def executed(self, action: str, observation: str, score: int) -> None:
        self.turns.append(act_turn(action, observation, score, self.chars, self.shorten))
        self.actions += 1

    def think(self, thought: str) -> None:
        self.turns.append(Turn(thought=thought, score=self.turns[-1].score if self.turns else 0))
