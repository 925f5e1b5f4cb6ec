"""The layouts around LLM answer lines, and where Sage's and the baselines' readings differ."""

from __future__ import annotations

import pytest

from swiftsage.answer_lines import (
    ANY_FENCE,
    BACKTICK_FENCE,
    LIST_MARKERS,
    STEP_MARKERS,
    AnswerLine,
    answer_lines,
    drop_final_stop,
    drop_final_stops,
    remove_markup,
    strip_quotes,
)

ANSWER = "Here:\n\n```\n1. look around\n```\n~~~\n  - open door\n~~~\n"


def test_blank_and_fence_lines_are_skipped_and_block_lines_known() -> None:
    assert list(answer_lines(ANSWER, ANY_FENCE)) == [
        AnswerLine("Here:", False),
        AnswerLine("1. look around", True),
        AnswerLine("  - open door", True),
    ]
    assert [line.text for line in answer_lines(ANSWER, BACKTICK_FENCE)] == [
        "Here:",
        "1. look around",
        "~~~",
        "  - open door",
        "~~~",
    ]


@pytest.mark.parametrize(
    "line, step, listed",
    [
        ("1. look around", (True, "look around"), (True, "look around")),
        ("Action 2: look around", (True, "look around"), (True, "look around")),
        ("> 3. Action 3: look around", (True, "Action 3: look around"), (True, "look around")),
        ("Step 4. look around", (True, "look around"), (False, "Step 4. look around")),
        ("#5: look around", (True, "look around"), (False, "#5: look around")),
        (">> look around", (True, "look around"), (True, "> look around")),
        ("-look around", (True, "look around"), (False, "-look around")),
        ("look around", (False, "look around"), (False, "look around")),
    ],
)
def test_the_two_marker_grammars(line: str, step: tuple, listed: tuple) -> None:
    assert STEP_MARKERS.split(line) == step
    assert LIST_MARKERS.split(line) == listed


def test_markdown_and_full_stops() -> None:
    assert remove_markup("**open** `door` __now__") == "open door now"
    assert strip_quotes("`'open door'`") == "open door"
    assert strip_quotes("open **door**") == "open **door"
    assert drop_final_stop("open door. .") == "open door."
    assert drop_final_stops("open door..") == "open door"
