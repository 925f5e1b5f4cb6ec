"""Typed records of simulator steps, serialisable as JSON lines."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any


@dataclass(frozen=True)
class StepRecord:
    """One executed action.

    ``look``, ``inventory`` and ``room`` describe the state *before* the action;
    ``observation``, ``score``, ``reward`` and ``done`` are its outcome. ``score`` is the
    simulator's integer score (0–100, or −100 after a fatal mistake). When the action hit
    an "Ambiguous request" prompt that was answered, ``ambiguity`` holds the prompt and
    ``ambiguity_choice`` the option sent.
    """

    action: str
    observation: str
    reward: int
    score: int
    done: bool
    moves: int
    room: str
    look: str
    inventory: str
    ambiguity: str | None = None
    ambiguity_choice: str | None = None

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> StepRecord:
        return cls(**data)
