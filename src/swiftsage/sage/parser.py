"""Grounding responses → ScienceWorld actions, tolerant of how real LLMs write them.

Accepted per line: formal calls anywhere in the line (``Action 3: POUR(red paint, cup)``,
``3. pick(metal pot)``, ``**MOVE**(a, b)``, ``PICK[x]``, several calls on one line),
repeats (``WAIT() x3``, ``repeat WAIT() 2 times``), and plain ScienceWorld text on a
numbered, bulleted or ``Action`` line or inside a code fence (``2. pick up thermometer``).
Code fences, numbering, bullets, Markdown (the layouts :mod:`swiftsage.answer_lines` names
for Sage) and surrounding prose are ignored. Every other non-blank line is dropped with
the reason, so a trace shows what could not be used.
Object names keep their letter case (the simulator reads any case, and names such as
``unknown substance B`` differ from others only by a capital letter).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from swiftsage.answer_lines import (
    ANY_FENCE,
    STEP_MARKERS,
    answer_lines,
    drop_final_stops,
    remove_markup,
)
from swiftsage.sage.actions import ActionError, ActionTable

MAX_REPEAT = 10
_CALL_START = re.compile(r"\b([A-Za-z]+(?:[ _][A-Za-z]+)?)(\s*)([(\[])")
_CLOSER = {"(": ")", "[": "]"}
_TIMES = re.compile(
    r"""\s*(?:
        [(\[]?\s*(?:repeat(?:ed)?\s*)?(\d+)\s*(?:x|times)\s*[)\]]?   # 3 times, (repeat 2 times), 3x
      | [(\[]?\s*(?:x|×)\s*(\d+)\s*[)\]]?                             # x3, (x3)
    )\s*\.?$""",
    re.IGNORECASE | re.VERBOSE,
)
_REPEAT_WORD = re.compile(r"^\s*repeat(?:ed)?\b[\s:]*", re.IGNORECASE)
_REFERS_BACK = re.compile(r"\b(steps?|actions?)\s*\d|\b(above|previous|preceding)\b", re.IGNORECASE)
_ARG_KEY = re.compile(
    r"^(?:object\s*[ab12]?|obj\s*[ab12]?|place|room|location|container|target|item|x|y)\s*[=:]\s*",
    re.IGNORECASE,
)
_ARG_STRIP = "\"'<>[]{}“”‘’ .;"


@dataclass(frozen=True)
class ParsedAction:
    """One action of the buffer: the ScienceWorld string and where it came from."""

    action: str
    formal: str
    line: str
    observation: str | None = None  # the observation the LLM expects, where it wrote one


@dataclass(frozen=True)
class Dropped:
    """A response line (or part of one) that gave no action, and why."""

    line: str
    reason: str


@dataclass(frozen=True)
class ParseResult:
    parsed: tuple[ParsedAction, ...]
    dropped: tuple[Dropped, ...]

    @property
    def actions(self) -> list[str]:
        return [p.action for p in self.parsed]


def _clean_arg(arg: str) -> str:
    arg = _ARG_KEY.sub("", arg.strip())
    return " ".join(arg.strip(_ARG_STRIP).split())  # case kept: `unknown substance B`


def _split_args(inner: str) -> list[str]:
    """Split on top-level commas (object names may hold parenthesised lists)."""
    args, depth = [], 0
    current: list[str] = []
    for char in inner:
        if char in "([":
            depth += 1
        elif char in ")]":
            depth -= 1
        if char == "," and depth == 0:
            args.append("".join(current))
            current = []
        else:
            current.append(char)
    args.append("".join(current))
    args = [_clean_arg(a) for a in args]
    return [] if args == [""] else args


def _find_calls(text: str, table: ActionTable) -> tuple[list[tuple[str, list[str]]], list[str]]:
    """Known calls ``(NAME, args)`` in order, and upper-case unknown call names seen."""
    calls, unknown, pos = [], [], 0
    while match := _CALL_START.search(text, pos):
        words, space, opener = match.groups()
        candidates = [words, words.split()[-1]] if " " in words else [words]
        # "focus (on it)" in prose is not a call: a space before the bracket needs CAPITALS
        name = next((n for n in candidates if table.find(n) and (not space or n.isupper())), None)
        end = _matching(text, match.end() - 1, opener)
        if name is None or end is None:
            last = words.split()[-1]
            if last.isupper() and len(last) > 1 and end is not None:
                unknown.append(last)
            pos = match.start() + len(match.group(1).split()[0])
            continue
        calls.append((name, _split_args(text[match.end() : end])))
        pos = end + 1
    return calls, unknown


def _matching(text: str, start: int, opener: str) -> int | None:
    """Index of the bracket closing ``text[start]`` (``None`` if unbalanced)."""
    depth = 0
    for i in range(start, len(text)):
        if text[i] in "([":
            depth += 1
        elif text[i] in ")]":
            depth -= 1
            if depth == 0:
                return i if text[i] == _CLOSER[opener] else None
    return None


def _repeat_count(text: str) -> tuple[str, int]:
    """Strip a trailing ``x3`` / ``(repeat 3 times)`` and return the count (default 1)."""
    match = _TIMES.search(text)
    if not match:
        return text, 1
    count = int(match.group(1) or match.group(2))
    return text[: match.start()], max(1, min(count, MAX_REPEAT))


def parse_actions(text: str, table: ActionTable) -> ParseResult:
    """Every action in a grounding response, in order, and every line that gave none."""
    parsed: list[ParsedAction] = []
    dropped: list[Dropped] = []
    for answer_line in answer_lines(text, ANY_FENCE):
        line = answer_line.text.strip()
        marked, body = STEP_MARKERS.split(remove_markup(line))
        prefixed = marked or answer_line.in_fence
        repeat = bool(_REPEAT_WORD.match(body))
        body = _REPEAT_WORD.sub("", body)
        body, count = _repeat_count(body)
        calls, unknown = _find_calls(body, table)
        if repeat and (not calls or _REFERS_BACK.search(body)):
            dropped.append(Dropped(line, "repeat instruction that refers to other steps"))
            continue
        if not calls and prefixed:
            found = table.read(drop_final_stops(body.strip()))
            if found is not None:
                calls = [(found[0].name, found[1])]
        if not calls:
            reason = f"unknown action type {unknown[0]!r}" if unknown else "no allowed action found"
            dropped.append(Dropped(line, reason))
            continue
        for name, args in calls:
            action_type = table.find(name)
            assert action_type is not None  # the calls found name known types only
            if any(not arg for arg in args):
                dropped.append(Dropped(line, f"{action_type.name} has an empty argument"))
                continue
            try:
                action = action_type.render(args)
            except ActionError as err:
                dropped.append(Dropped(line, str(err)))
                continue
            parsed.extend([ParsedAction(action, action_type.formal(args), line)] * count)
    return ParseResult(tuple(parsed), tuple(dropped))
