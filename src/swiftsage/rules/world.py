"""ScienceWorld's own wording, read the way the released SwiftSage code reads it.

Pure functions of simulator text, shared by the ``original`` rules of the agent and of
Sage's prompts. Each follows docs/released-code.md (rule and quirk ids cited), quirks
included: they are what the paper's numbers were measured with.
"""

from __future__ import annotations

import re
import string

# the room names the released code matches against (A4.4), "green house" included
ROOMS: tuple[str, ...] = (
    "hallway", "greenhouse", "green house", "kitchen", "bathroom", "outside", "workshop",
    "art studio", "foundry", "bedroom", "living room",
)  # fmt: skip

# "focus on" followed by a run of words separated by whitespace (A4.2): case-sensitive,
# so "Focus on …" is missed, and any punctuation or hyphen ends the run
_FOCUS_PHRASE = re.compile(r"focus on\s+(\b\w+\b(?:\s+\b\w+\b)*)")


def current_room(look: str) -> str | None:
    """The first known room that the look's first sentence says it is ``called the`` (A4.5)."""
    first_sentence = look.split(".")[0]
    return next((room for room in ROOMS if f"called the {room}" in first_sentence), None)


def focus_targets(task_description: str) -> list[str]:
    """What the task says to focus on (A4.2): each ``the `` becomes a space, then stripped.

    Faithful to [Q-3]: "green-blue paint" gives ``green``, a capitalised "Focus on" gives
    nothing, and double spaces inside a phrase stay.
    """
    return [m.replace("the ", " ").strip() for m in _FOCUS_PHRASE.findall(task_description)]


def drop_option_letters(text: str) -> str:
    """Remove every space + capital letter (``unknown substance B`` → ``unknown substance``),
    only in text naming an unknown substance (B9.9; it also hits words such as " The")."""
    if "unknown substance" not in text:
        return text
    for letter in string.ascii_uppercase:
        text = text.replace(f" {letter}", "")
    return text
