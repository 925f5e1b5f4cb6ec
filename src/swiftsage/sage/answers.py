"""The released code's reading of a grounding answer (docs/released-code.md#c6, EU:533-570).

Only the first lines are read [Q-20]; a ``repeat`` line repeats the last actions, and the
observations the LLM guessed are repeated three at a time [Q-21]; an action is the text
between a line's first ":" and its first ")" [Q-22], turned into ScienceWorld's words by
:func:`recover_action` (C6.3): an exact type name or alias, arguments split at the last
", " for types with a two-argument form, the first matching form wins.
"""

from __future__ import annotations

from typing import Any

from swiftsage.sage.actions import ActionTable
from swiftsage.sage.parser import Dropped, ParsedAction, ParseResult


def recover_action(formal: str, table: ActionTable, *, case_sensitive: bool = True) -> str | None:
    """``POUR(a, b)`` → ``pour a into b``; ``None`` when no type and form fit (C6.3).

    The type is the text before the first "(" (spelled as in the table when
    ``case_sensitive``), the arguments everything up to the final ")". A type with a
    two-argument form takes two when the text holds ", " (split at the last one); else one
    argument, or none for ``NAME()``. Arguments keep their case and spacing.
    """
    text = formal.strip()
    literal = table.literal_action(text)
    if literal is not None:
        return literal
    if "(" not in text or not text.endswith(")"):
        return None
    name, inner = text[: text.index("(")], text[text.index("(") + 1 : -1]
    action_type = table.find_exact(name) if case_sensitive else table.find(name)
    if action_type is None:
        return None
    if not inner:
        args: list[str] = []
    elif 2 in action_type.forms and ", " in inner:
        args = list(inner.rsplit(", ", 1))
    else:
        args = [inner]
    template = action_type.forms.get(len(args))
    return template.format(*args) if template is not None else None


def _action_slice(line: str, first_paren: bool) -> str:
    """The line's action text: from after its first ":" to its first ")" [Q-22], or (not
    ``first_paren``) from after the first ":" that follows "Action" to the last ")" before
    the guessed observation."""
    if first_paren:
        return line[line.index(":") + 1 : line.index(")") + 1].strip()
    head = line.split("-->", 1)[0]
    colon = head.find(":", head.find("Action"))
    end = head.rfind(")")
    return head[colon + 1 : end + 1].strip() if colon != -1 and end > colon else ""


def _guessed_observation(line: str, cfg: Any) -> str | None:
    """C6.2d: the text after the marker, stripped and rewritten; ``None`` without one."""
    if cfg.observation_marker not in line:
        return None
    guess = line[line.index(cfg.observation_marker) + len(cfg.observation_marker) :].strip()
    for rewrite in cfg.observation_rewrites:
        guess = guess.replace(rewrite.old, rewrite.new)
    return guess.strip()


def parse_released(text: str, table: ActionTable, cfg: Any) -> ParseResult:
    """Every action the released parser reads in ``text`` (``cfg``: ``original.answer``).

    A ``repeat`` line before any action makes the whole answer unusable (the released code
    raises there and keeps nothing): the result is empty, with the reason recorded.
    """
    lines = text.split("\n")
    if cfg.max_lines is not None:
        lines = lines[: cfg.max_lines]
    actions: list[tuple[str, str, str]] = []  # (action, formal, line)
    guesses: list[str | None] = []
    dropped: list[Dropped] = []
    for line in lines:
        lowered = line.lower()
        if cfg.repeat_word in lowered:
            if not actions:
                return ParseResult((), (Dropped(line, "a repeat line before any action"),))
            last = (
                cfg.repeat_last_after_wait
                if cfg.wait_word in actions[-1][0].lower()
                else cfg.repeat_last
            )
            repeated = actions[-last:]
            guessed = (
                guesses[-cfg.repeat_last_after_wait :]
                if cfg.misaligned_observations
                else guesses[-last:]
            )
            actions += repeated * cfg.repeat_times
            guesses += guessed * cfg.repeat_times
            if cfg.until_word in lowered:
                break
            continue
        if not all(part in line for part in cfg.required):
            if line.strip():
                dropped.append(Dropped(line, "not an action line"))
            continue
        formal = _action_slice(line, cfg.first_paren_slice)
        action = recover_action(formal, table, case_sensitive=cfg.case_sensitive)
        if action is None:
            dropped.append(Dropped(line, f"no action type reads {formal!r}"))
            continue
        actions.append((action, formal, line))
        guesses.append(_guessed_observation(line, cfg))
    parsed = tuple(
        ParsedAction(action, formal, line, guesses[i] if i < len(guesses) else None)
        for i, (action, formal, line) in enumerate(actions)
    )
    return ParseResult(parsed, tuple(dropped))
