"""Swift's input formats against hand-checked golden strings."""

import pytest

from swiftsage.data.formats import (
    ReadableFormatter,
    V4Formatter,
    history,
    make_formatter,
    visited_rooms,
)
from swiftsage.env.records import StepRecord
from swiftsage.errors import ConfigError

HALLWAY = (
    "This room is called the hallway. In it, you see: \n\tthe agent\nYou also see:\n"
    "\tA door to the kitchen (that is open)\n"
)
KITCHEN = (
    "This room is called the kitchen. In it, you see: \n\ta metal pot (containing nothing)\n"
    "\ta table (that is open)\n\tA door to the green house\n"
)
ORANGE = "In your inventory, you see:\n\tan orange\n"
THERMOMETER = "In your inventory, you see:\n\ta thermometer\n"
TASK = "Your task is to boil water.\nFirst, focus on the substance."


def step(action, observation, score, look, inventory):
    return StepRecord(action, observation, 0, score, False, 0, "", look, inventory)


STEPS = [
    step("open door to kitchen", "The door is now open.", 0, HALLWAY, ORANGE),
    step("go to kitchen", "You move to the kitchen.", 29, HALLWAY, ORANGE),
    step("pick up thermometer", "You move the thermometer to the inventory.", 29, KITCHEN, ORANGE),
    step("focus on water", "You focus on the water.", 10, KITCHEN, THERMOMETER),
]

GOLDEN_STEP_3 = (
    "Your task is to boil water. | First, focus on the substance. </s> Time: 3; Score: 28; </s> "
    "Action history: </s>"
    " <extra_id_10> look around (+0) --> N/A | "
    " <extra_id_9> go to kitchen (+28) --> You move to the kitchen. | "
    " <extra_id_8> pick up thermometer (+0) --> You move the thermometer to the inventory. | "
    " </s> Current environment: This room is called the kitchen. In it, you see:  | a metal pot "
    " | a table  | A door to the greenhouse | "
    " </s> Current inventory: In your inventory, you see: | a thermometer | "
    " </s> Visited rooms: hallway, kitchen </s> "
    " What action should you do next? </s> "
)


def test_v4_matches_the_golden_string():
    context = V4Formatter(k=10).context(TASK, STEPS[:3], KITCHEN, THERMOMETER)
    assert context == GOLDEN_STEP_3


def test_v4_first_example_has_only_the_placeholder():
    context = V4Formatter().context(TASK, STEPS[:1], HALLWAY, ORANGE)
    assert (
        " </s> Time: 1; Score: 0; </s> Action history: </s> <extra_id_10> look around (+0)"
        " --> N/A |  </s> Current environment: This room is called the hallway." in context
    )
    assert context.endswith("Visited rooms: hallway </s>  What action should you do next? </s> ")
    assert "(that is open)" not in context


def test_v4_negative_rewards_and_float_truncation():
    context = V4Formatter().context(TASK, STEPS, KITCHEN, THERMOMETER)
    # 0.10 - 0.29 = -0.18999… → int(-18.99…) = -18; score 0.1 → 10; 0.29 → 28
    assert " <extra_id_7> focus on water (+-18) --> You focus on the water. | " in context
    assert "Time: 4; Score: 10;" in context
    assert " <extra_id_9> go to kitchen (+28)" in context


def test_v4_window_keeps_the_last_k_entries_labelled_from_k():
    context = V4Formatter(k=2).context(TASK, STEPS, KITCHEN, THERMOMETER)
    history_part = context.split("Action history: </s>")[1].split(" </s> Current")[0]
    assert history_part == (
        " <extra_id_2> pick up thermometer (+0) --> You move the thermometer to the inventory. | "
        " <extra_id_1> focus on water (+-18) --> You focus on the water. | "
    )


def test_history_rewards_are_against_the_previous_entry_not_the_first_step():
    scored_first = [
        step("focus on bowl", "You focus on the bowl.", 50, HALLWAY, ORANGE),
        *STEPS[1:],
    ]
    entries = history(scored_first[:2])
    assert [(e.action, round(e.reward, 2)) for e in entries] == [
        ("look around", 0.0),
        ("go to kitchen", 0.29),
    ]


def test_visited_rooms_from_moves_and_looks_without_duplicates():
    assert visited_rooms(STEPS[:1], HALLWAY) == ["hallway"]
    assert visited_rooms(STEPS[:2], KITCHEN) == ["hallway", "kitchen"]
    teleported = [step("teleport to kitchen", "You teleport to the kitchen.", 0, HALLWAY, ORANGE)]
    assert visited_rooms(teleported, KITCHEN) == ["kitchen"]


def test_target_is_sanitised():
    assert V4Formatter().target("move seed to green house\n") == "move seed to greenhouse | "


def test_readable_format_carries_the_same_information():
    text = ReadableFormatter(k=10).context(TASK, STEPS[:3], KITCHEN, THERMOMETER)
    lines = text.splitlines()
    assert lines[0] == "Task: Your task is to boil water. | First, focus on the substance."
    assert lines[1] == "Step: 3  Score: 28"
    assert "- go to kitchen [+28] -> You move to the kitchen." in lines
    assert lines[-2] == "Visited rooms: hallway, kitchen" and lines[-1] == "Next action:"


def test_make_formatter_validates_its_arguments():
    assert isinstance(make_formatter("v4", 10), V4Formatter)
    assert make_formatter("readable", 3).k == 3
    with pytest.raises(ConfigError, match=r"data\.k must be >= 1"):
        make_formatter("v4", 0)
    with pytest.raises(ConfigError, match="choose from v4, readable"):
        make_formatter("v5", 10)
