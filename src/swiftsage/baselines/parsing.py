"""Reading the baselines' LLM answers: a ranked list of actions, or one action or thought.

The parsers accept the shapes chat models write around the asked-for format: numbering,
bullets, a ``> `` prompt marker, an ``Action:`` label, quotes, back-ticks, code fences, a
trailing full stop (the layouts :mod:`swiftsage.answer_lines` names for the baselines).
What cannot be used is returned as ``dropped`` with the reason.
"""

from __future__ import annotations

from dataclasses import dataclass

from swiftsage.answer_lines import (
    BACKTICK_FENCE,
    LIST_MARKERS,
    answer_lines,
    drop_final_stop,
    strip_quotes,
)


def clean_line(line: str) -> str:
    """One answer line without list markers, labels, quotes and a final full stop."""
    text = LIST_MARKERS.split(line)[1].strip()
    return drop_final_stop(strip_quotes(text))


def _lines(text: str) -> list[str]:
    return [line.text for line in answer_lines(text, BACKTICK_FENCE)]


@dataclass(frozen=True)
class Candidates:
    actions: tuple[str, ...]  # distinct, best first
    dropped: tuple[str, ...]  # reasons


def parse_candidates(text: str, k: int) -> Candidates:
    """Up to ``k`` distinct actions, one per line, in the LLM's order."""
    actions: list[str] = []
    dropped: list[str] = []
    for line in _lines(text):
        action = clean_line(line)
        if not action:
            dropped.append(f"no action in line {line.strip()!r}")
        elif action.lower() in (a.lower() for a in actions):
            dropped.append(f"repeated action {action!r}")
        elif len(actions) < k:
            actions.append(action)
        else:
            dropped.append(f"more than {k} actions: {action!r}")
    if not actions and not dropped:
        dropped.append("empty answer")
    return Candidates(tuple(actions), tuple(dropped))


@dataclass(frozen=True)
class Step:
    """One ReAct answer: a ``thought``, an ``action``, or neither (``problem`` says why)."""

    thought: str = ""
    action: str = ""
    problem: str = ""


def parse_step(text: str, think_prefix: str) -> Step:
    """The first line of the answer, as a thought (``think_prefix …``) or an action."""
    lines = _lines(text)
    if not lines:
        return Step(problem="empty answer")
    line = lines[0].strip().lstrip(">").strip()
    if line.lower().startswith(think_prefix.lower()):
        thought = line[len(think_prefix) :].strip()
        return Step(thought=thought) if thought else Step(problem="empty thought")
    action = clean_line(line)
    return Step(action=action) if action else Step(problem=f"no action in {line!r}")
