"""Grounding a generated action to a valid one by edit distance (ReAct, Reflexion).

Paper §4.2: "we utilized the best single generation and determined the valid action with
the minimal edit distance, if required". An action the simulator accepts (or accepts as
``teleport to`` for a ``go to``; see :mod:`swiftsage.env.validity`) is kept; otherwise the
listed valid action at the smallest Levenshtein distance is taken (ties: the first in the
simulator's order).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

from rapidfuzz import process
from rapidfuzz.distance import Levenshtein


@dataclass(frozen=True)
class Grounded:
    action: str
    distance: int  # 0: valid as generated

    @property
    def exact(self) -> bool:
        return self.distance == 0


def nearest_valid(
    action: str, valid: Sequence[str], accepts: Callable[[str], bool] | None = None
) -> Grounded | None:
    """``action`` itself when valid, else its nearest listed valid action; ``None``: none
    valid. ``accepts`` is the validity test (default: membership in ``valid``)."""
    if not valid:
        return None
    accepts = accepts or valid.__contains__
    if accepts(action):
        return Grounded(action, 0)
    teleport = "teleport to " + action.removeprefix("go to ")
    if action.startswith("go to ") and accepts(teleport):
        return Grounded(teleport, 0)
    choice, distance, _ = process.extractOne(
        action.lower(), list(valid), scorer=Levenshtein.distance, processor=str.lower
    )
    return Grounded(choice, int(distance))
