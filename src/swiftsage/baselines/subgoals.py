"""Subgoal thoughts derived from an oracle trajectory (ReAct's ``think`` annotations).

The paper annotated subgoals "by translating ScienceWorld's APIs into natural language".
We derive them from the oracle's own reward signal, with no hand annotation:

1. steps after the last rewarded one are dropped (they achieve nothing);
2. the trajectory is cut into segments, each ending at a rewarded action that is not a
   movement (``movement_prefixes``: a rewarded ``teleport to`` only leads to the next
   subgoal); a trailing segment of movements ends at its last rewarded step;
3. each segment's subgoal is its final action in words, by the first matching
   ``phrases`` form (``move {0} to {1}`` → ``put the {0} into the {1}``), with the room it
   is done in appended when that differs from the previous subgoal's;
4. a ``plan`` thought listing every subgoal opens the trajectory, and a ``next`` thought
   precedes each later segment.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from swiftsage.env.records import StepRecord
from swiftsage.templates import TemplateSet

_SLOT = re.compile(r"\{(\d+)\}")


@dataclass(frozen=True)
class Segment:
    steps: tuple[StepRecord, ...]
    subgoal: str


class SubgoalWriter:
    """Segments and thoughts of oracle trajectories, by the ``prompt.subgoals`` config."""

    def __init__(self, cfg: Any, templates: TemplateSet) -> None:
        self.movement = tuple(p.lower() for p in cfg.movement_prefixes)
        self.phrases = [(_reader(p.form), p.phrase) for p in cfg.phrases]
        self.suffixes = tuple(cfg.argument_suffixes)
        self.fallback = cfg.fallback
        self.room = cfg.room
        self.templates = templates

    def phrase(self, action: str) -> str:
        """The subgoal an action achieves, in words."""
        for pattern, phrase in self.phrases:
            match = pattern.match(action.strip())
            if match:
                return phrase.format(*(self._clean(a) for a in match.groups()))
        return self.fallback.format(action=action.strip())

    def _clean(self, argument: str) -> str:
        for suffix in self.suffixes:
            argument = argument.removesuffix(suffix)
        return argument.strip()

    def _is_movement(self, action: str) -> bool:
        return action.strip().lower().startswith(self.movement)

    def segments(self, steps: Sequence[StepRecord]) -> list[Segment]:
        """The subgoal segments; none for a trajectory that earns no reward."""
        rewarded = [i for i, s in enumerate(steps) if s.reward > 0]
        if not rewarded:
            return []
        steps = steps[: rewarded[-1] + 1]
        ends = [i for i in rewarded if not self._is_movement(steps[i].action)]
        if not ends or ends[-1] != len(steps) - 1:
            ends.append(len(steps) - 1)
        segments, start, room = [], 0, steps[0].room
        for end in ends:
            last = steps[end]
            subgoal = self.phrase(last.action)
            if not self._is_movement(last.action) and last.room and last.room != room:
                subgoal += self.room.format(room=last.room)
                room = last.room
            segments.append(Segment(tuple(steps[start : end + 1]), subgoal))
            start = end + 1
        return segments

    def plan_thought(self, segments: Sequence[Segment]) -> str:
        return self.templates.render("plan", subgoals=[s.subgoal for s in segments])

    def next_thought(self, segments: Sequence[Segment], index: int) -> str:
        return self.templates.render(
            "next",
            subgoal=segments[index].subgoal,
            previous=segments[index - 1].subgoal,
            number=index + 1,
            total=len(segments),
        )


def _reader(form: str) -> re.Pattern[str]:
    """An anchored, case-insensitive pattern reading ``form``'s ``{i}`` arguments."""
    parts = _SLOT.split(form)
    regex = "".join(re.escape(p) if i % 2 == 0 else "(.+)" for i, p in enumerate(parts))
    return re.compile(rf"^{regex}$", re.IGNORECASE)
