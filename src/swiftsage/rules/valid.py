"""The released code's filtered valid actions (docs/released-code.md#b1).

The list (``getFilteredValidActions`` there) is what the released agent means by "valid"
everywhere (V): the simulator's action-object combinations with doors to every room and
two waits added, focus on the agent, the air or a room removed, ``focus on X``/``examine X``
kept only when X shares a word with the task (unless the task is exempt) and close-door
actions removed.
"""

from __future__ import annotations

import string
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from omegaconf import MISSING

from swiftsage.rules.world import ROOMS

_NO_PUNCTUATION = str.maketrans("", "", string.punctuation)


@dataclass
class FilterRules:
    """The filter's settings (``switch.original.valid_filter``, each explained in
    ``conf/switch/original.yaml``; a typed config node)."""

    added: list[str] = MISSING
    add_room_doors: bool = MISSING
    never_focus: list[str] = MISSING
    focus_overlap: bool = MISSING
    focus_overlap_exempt: list[str] = MISSING
    examine_overlap: bool = MISSING
    examine_overlap_exempt: list[str] = MISSING
    drop_door_without_open: bool = MISSING
    overlap_ignored_words: list[str] = MISSING


def task_words(task_description: str) -> set[str]:
    """The task's words: punctuation removed, lowercased, stopwords kept [Q-4]."""
    return set(task_description.translate(_NO_PUNCTUATION).lower().split())


def _shares_word(action: str, prefix: str, words: set[str]) -> bool:
    return bool(set(action.replace(prefix, "").split()) & words)


def _overlap_words(task_description: str, rules: FilterRules) -> set[str]:
    return task_words(task_description) - set(rules.overlap_ignored_words)


def filter_valid_actions(
    valid: Iterable[str],
    task_id: str,
    task_description: str,
    rules: FilterRules,
    rooms: Sequence[str] = ROOMS,
) -> list[str]:
    """The released code's V for one state of task ``task_id`` (B1), sorted.

    The released "mix" filter removes nothing [Q-5], so it is not a step here.
    """
    actions = set(valid)
    if rules.add_room_doors:
        actions.update(f"open door to {room}" for room in rooms)
    actions.difference_update(f"focus on {x}" for x in (*rules.never_focus, *rooms))
    actions.update(rules.added)
    words = _overlap_words(task_description, rules)
    overlap = (
        ("focus on", rules.focus_overlap and task_id not in rules.focus_overlap_exempt),
        ("examine", rules.examine_overlap and task_id not in rules.examine_overlap_exempt),
    )
    for prefix, on in overlap:
        if on:
            actions = {
                a for a in actions if not a.startswith(prefix) or _shares_word(a, prefix, words)
            }
    if rules.drop_door_without_open:
        actions = {a for a in actions if "door" not in a or "open" in a}
    return sorted(actions)
