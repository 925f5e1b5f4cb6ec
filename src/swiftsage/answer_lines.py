"""The layout around what an LLM answer line asks for: code fences, list markers, Markdown.

Sage's grounding parser (:mod:`swiftsage.sage.parser`) and the baselines' answer parsers
(:mod:`swiftsage.baselines.parsing`) read answers through this module. The two do not
accept the same layouts, so each call site names the option it reads with:

* fences: Sage skips ```` ``` ```` and ``~~~`` lines (:data:`ANY_FENCE`) and counts a
  line inside a block as marked; the baselines skip ```` ``` ```` lines only
  (:data:`BACKTICK_FENCE`);
* markers: Sage removes :data:`STEP_MARKERS`, a bullet (``-*•>``, repeated, space
  optional) and then a label (``Action 1:``, ``Step 2.``, ``Action:``), a number
  (``1.``, ``2)``, ``(3)``, ``4 -``) or ``#5:``, else the bullet alone; the baselines
  remove :data:`LIST_MARKERS`, a ``>`` prompt, then a number (``1.``, ``(2)``, ``3:``) or
  a bullet and a space, then an ``Action 1:`` label, each optional;
* Markdown: Sage removes ``**``, ``__`` and back-ticks anywhere in the line
  (:func:`remove_markup`); the baselines strip quotes, back-ticks and ``*`` at its ends
  (:func:`strip_quotes`);
* full stops: Sage drops every final one (:func:`drop_final_stops`), the baselines one
  (:func:`drop_final_stop`).
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass

BACKTICK_FENCE = re.compile(r"^\s*```")
ANY_FENCE = re.compile(r"^\s*(```|~~~)")
_MARKUP = re.compile(r"\*\*|__|`")
_QUOTES = "\"'`*"


@dataclass(frozen=True)
class AnswerLine:
    """A line of an answer as written, and whether it is inside a fenced code block."""

    text: str
    in_fence: bool


def answer_lines(text: str, fence: re.Pattern[str]) -> Iterator[AnswerLine]:
    """The lines of ``text`` that are neither blank nor a ``fence`` (a fence line opens or
    closes a code block)."""
    in_fence = False
    for line in text.splitlines():
        if fence.match(line):
            in_fence = not in_fence
            continue
        if line.strip():
            yield AnswerLine(line, in_fence)


@dataclass(frozen=True)
class Markers:
    """A grammar of line markers: ``pattern`` is removed from a line's start, or else
    ``fallback`` (where given)."""

    pattern: re.Pattern[str]
    fallback: re.Pattern[str] | None = None

    def split(self, line: str) -> tuple[bool, str]:
        """Whether ``line`` starts with a marker, and the line without it (a blank match
        is no marker: the line is returned as it is)."""
        for pattern in (self.pattern, self.fallback):
            match = pattern.match(line) if pattern is not None else None
            if match is not None and match.group().strip():
                return True, line[match.end() :]
        return False, line


LIST_MARKERS = Markers(
    re.compile(r"^\s*(?:>\s*)?(?:\(?\d+[.):]\)?\s*|[-*•]\s+)?(?:action\s*\d*\s*:\s*)?", re.I)
)
STEP_MARKERS = Markers(
    re.compile(
        r"""^\s*(?:[-*•>]+\s*)?                       # bullet
        (?:(?:action|step)\s*\#?\s*\d*\s*[:.)\-–=]\s*   # Action 1:  Step 2.  Action:
          |\(?\d+\s*[.):\-–]\s*                       # 1.  2)  (3)  4 -
          |\#\d+\s*[:.)]?\s*)                         # #5:
        """,
        re.IGNORECASE | re.VERBOSE,
    ),
    fallback=re.compile(r"^\s*[-*•>]+\s*"),
)


def remove_markup(text: str) -> str:
    """``text`` without Markdown bold, underline and code marks, wherever they are."""
    return _MARKUP.sub("", text)


def strip_quotes(text: str) -> str:
    """``text`` without quotes, back-ticks and asterisks at its ends (nor spaces after)."""
    return text.strip(_QUOTES).strip()


def drop_final_stop(text: str) -> str:
    """``text`` without one final full stop (and the spaces before it)."""
    return text[:-1].rstrip() if text.endswith(".") else text


def drop_final_stops(text: str) -> str:
    """``text`` without every final full stop."""
    return text.rstrip(".")
