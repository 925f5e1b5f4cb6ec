"""The released code's choices while it works through Sage's buffer (docs/released-code.md#d)."""

from __future__ import annotations

from collections.abc import Callable, Sequence

from swiftsage.rules.world import ROOMS


def stops_before(position: int, action: str, tries_per_step: int, focus_only_at_head: bool) -> bool:
    """D1: the buffer is dropped when this entry is the ``tries_per_step``-th looked at this
    step, or a focus not at the head of what is left [Q-24]."""
    return position >= tries_per_step or (
        focus_only_at_head and position >= 1 and action.startswith("focus on")
    )


def examines_a_room(action: str, rooms: Sequence[str] = ROOMS) -> bool:
    """D5: ``examine <room>`` entries are removed unused."""
    return action in {f"examine {room}" for room in rooms}


def guessed_action(
    guess: str | None, action: str, formal: Callable[[str], str | None]
) -> str | None:
    """D9: Sage's guessed observation, lowercased, read as an action when it has a formal
    form and differs from the entry."""
    if not guess:
        return None
    text = guess.lower()
    return text if formal(text) is not None and text != action else None


def blind_trials(action: str, guess: str | None) -> list[str]:
    """D10: the entry and the guessed action, longest first, empty ones left out."""
    trials = [action] + ([guess] if guess else [])
    return [t for t in sorted(trials, key=len, reverse=True) if t]


def same_verb_candidates(action: str, valid: Sequence[str], limit: int) -> list[str]:
    """D11: the valid actions sharing ``action``'s first word, most shared words first; ties
    in reverse alphabetical order (a descending sort on (count, text)); at most ``limit``."""
    words = action.split()
    if not words:
        return []
    same = [v for v in valid if v.split()[:1] == words[:1]]
    ranked = sorted(((len(set(words) & set(v.split())), v) for v in same), reverse=True)
    return [v for _, v in ranked[:limit]]
