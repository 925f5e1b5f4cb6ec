"""The released code's ``clean_look`` (docs/released-code.md#c5, EU:61-86): a room description
as Sage's prompts show it, in its full or lite version."""

from __future__ import annotations

from typing import Any


def _first_non_letter(text: str) -> int:
    """Index of the first character that is neither a letter nor a space (−1: none)."""
    return next((i for i, char in enumerate(text) if not char.isalpha() and char != " "), -1)


def clean_look_lines(look: str, cfg: Any, *, lite: bool = False) -> list[str]:
    """The look's lines as ``clean_look`` keeps them (``cfg``: ``prompt.original.look``).

    In order: cut at ``cut_at`` (the door list); drop empty lines; a line holding
    ``container_marker`` is kept as it is (full) or dropped (lite); drop lines holding any
    of ``drop_containing``; ``substance_phrase`` becomes a space, then strip; lite only: cut
    each line at its first character that is neither a letter nor a space (if not the 1st).
    """
    if cfg.cut_at in look:
        look = look[: look.index(cfg.cut_at)]
    lines = []
    for line in look.splitlines():
        if not line.strip():
            continue
        if cfg.container_marker in line:
            if not lite:
                lines.append(line)
            continue
        if any(part in line for part in cfg.drop_containing):
            continue
        line = line.replace(cfg.substance_phrase, " ").strip()
        if lite:
            end = _first_non_letter(line)
            if end > 0:
                line = line[:end].strip()
        lines.append(line)
    return lines


def clean_look(look: str, cfg: Any, *, lite: bool = False) -> str:
    """:func:`clean_look_lines` joined by ``lite_separator`` or ``full_separator``."""
    separator = cfg.lite_separator if lite else cfg.full_separator
    return separator.join(clean_look_lines(look, cfg, lite=lite))
