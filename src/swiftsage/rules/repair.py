"""The released code's repair of a proposed action (``try_to_replace``, docs/released-code.md#b9).

Every rule in the released order, quirks included [Q-11]: each is a rewrite of strings,
checked for membership with ``valid`` (the caller's V test).
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence

from swiftsage.rules.world import ROOMS, drop_option_letters

Valid = Callable[[str], bool]

_MOVE_OBJECT = re.compile(r"move (.*?) to")
_INVENTORY_SUBSTANCE = "substance in inventory"


def substance_container(action: str, look: str) -> str:
    """``pick up X`` where the look lists "… called X": X replaced by the look's slice from
    one character before the last "(" to one after the last ")" before X (B9.5). The slice
    math of the released code usually yields garbage or nothing [Q-11]."""
    target = " ".join(action.split()[2:])
    if target not in look:
        return action
    at = look.index(target)
    if look[at - 8 : at - 1] != "called ":
        return action
    start = look.rfind("(", 0, at) - 1
    end = look.rfind(")", 0, at) + 1
    return action.replace(target, look[start:end])


def try_to_replace(
    action: str,
    valid: Valid,
    look: str,
    inventory: str,
    rooms: Sequence[str] = ROOMS,
    *,
    container_slice: bool = True,
) -> str:
    """The action the released code would send for ``action`` (B9.1–B9.10).

    The result may still be invalid: the last rule strips ``in <room>`` and returns
    whatever is left. ``container_slice`` off skips the pick-up rewrite of [Q-11].
    """
    if action.startswith("wait"):
        return "wait"
    if valid(action):
        return action
    doubled = action.replace("green house", "greenhouse")
    doubled = doubled.replace("adult", "adult adult").replace("baby", "baby baby")
    if valid(doubled):
        return doubled
    if action.startswith("go to"):
        for verb in ("teleport to", "open door to"):
            if valid(action.replace("go to", verb)):
                return action.replace("go to", verb)
    if action.startswith("pick up"):
        action = substance_container(action, look) if container_slice else action
        if valid(action) or valid(action.replace("substance in ", "")):
            return action  # the unstripped form even when only the stripped one is valid
    if action.startswith("focus on"):
        target = action.replace("focus on", "").strip()
        if target in inventory and valid(f"focus on {_INVENTORY_SUBSTANCE}"):
            return f"focus on {_INVENTORY_SUBSTANCE}"
    if action.startswith("move") and "to" in action:
        found = _MOVE_OBJECT.search(action)
        if found is None:
            return action
        moved = action.replace(found.group(1), _INVENTORY_SUBSTANCE)
        if found.group(1) in inventory and valid(moved):
            return moved
    head = action.rsplit(" in ", 1)[0]
    if valid(head):
        return head
    if " unknown substance " in action:
        action = drop_option_letters(head)
        if valid(action):
            return action
    for room in rooms:
        action = action.replace(f"in {room}", "")
    return action
