"""Recorded simulator data for the Sage tests (see ``tests/fixtures/record_sage_fixtures.py``)."""

from __future__ import annotations

import json
from dataclasses import replace

from helpers.paths import FIXTURES
from swiftsage.env.records import StepRecord
from swiftsage.sage import SageState

DEMO_STORE = FIXTURES / "trajectories"  # holds train/2-1.jsonl only
PLAN_TEXT = (
    "A1: The thermometer (kitchen, now in the inventory) and unknown substance B "
    "(bathroom).\n"
    "A2: Unknown substance B.\n"
    "A3: 1. focus on the thermometer 2. pick up and focus on substance B 3. measure it "
    "4. place it in the right box.\n"
    "A4: Done: focus on the thermometer. Now: get unknown substance B in the bathroom.\n"
    "A5: 'pick up unknown substance' failed: the substance is in the bathroom, not here."
)


def episode_state() -> SageState:
    """Task 2-1 after 8 actions (three rooms, a focus, two failed actions)."""
    data = json.loads((FIXTURES / "sage_episode.json").read_text())
    return SageState(
        data["task_id"],
        data["task_description"],
        tuple(StepRecord.from_dict(step) for step in data["steps"]),
        data["look"],
        data["inventory"],
    )


def original_state() -> SageState:
    """:func:`episode_state` with what an agent of the released structure tracks."""
    state = episode_state()
    looks: dict[str, str] = {}
    for step in state.steps:
        looks[step.room] = step.look
    looks["living room"] = state.look
    return replace(
        state,
        locations=tuple(step.room for step in state.steps),
        room_looks=tuple(looks.items()),
        failed_messages=(
            "(kitchen) [open thermometer] --> The thermometer is not openable.",
            "(living room) [pick up unknown substance] --> No known action matches that input.",
            "(kitchen) [open thermometer] --> The thermometer is not openable.",
        ),
        swift_hint="teleport to bathroom",
        focused=("focus on thermometer",),
    )
