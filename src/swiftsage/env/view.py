"""The simulator as an agent sees it, one view per step."""

from __future__ import annotations

from dataclasses import dataclass

from swiftsage.env.records import StepRecord
from swiftsage.env.validity import ParserTable


@dataclass(frozen=True)
class EnvView:
    """What an agent sees: the state after the last step (or after loading).

    ``valid_actions`` is the simulator's list; ``parser`` (computed with it) tells which
    strings the simulator accepts (:mod:`swiftsage.env.validity`); :meth:`accepts` is the
    test that the grounding rules every agent uses (:mod:`swiftsage.env.grounding`) build
    on. A view without a ``parser`` (made by hand, or by older code) falls back to
    membership in the list.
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
