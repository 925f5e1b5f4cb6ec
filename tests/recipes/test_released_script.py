"""The scripted Swift and Sage of ``benchmarks/released_diff.py``: answers are functions of
the state only, so both sides of the comparison get the same ones."""

import sys

from helpers.paths import ROOT

sys.path.insert(0, str(ROOT / "benchmarks"))

from released_script import (
    first_difference,
    objects_of,
    rooms_of,
    sage_reply,
    swift_beams,
)

LOOK = (
    "This room is called the kitchen. In it, you see: \n\tthe agent\n\ta substance called air"
    "\n\ta counter. On the counter is: a bowl (containing a red apple).\n\ta fridge. The fridge "
    "door is closed. \n\ta substance called soap\nYou also see:\n\tA door to the bathroom (that "
    "is open)\n\tA door to the hallway (that is open)"
)
INVENTORY = "In your inventory, you see:\n\tan orange\n"


def context(history: str, step: int = 3) -> str:
    return (
        f"Your task is to boil water. </s> Time: {step}; Score: 0; </s> Action history: </s> "
        f"{history} </s> Current environment: {LOOK} </s> Current inventory: {INVENTORY} </s> "
        " What action should you do next? </s> "
    )


def test_objects_and_rooms_are_read_from_the_look():
    assert objects_of(LOOK) == ["counter", "fridge", "soap"]
    assert objects_of(INVENTORY) == ["orange"]
    assert rooms_of(LOOK) == ["kitchen", "bathroom", "hallway"]


def test_swift_beams_depend_on_step_look_and_inventory_only():
    beams = swift_beams(context("<extra_id_10> look around (+0) --> N/A |"))
    assert len(beams) == 5 and len(set(beams)) == 5
    assert swift_beams(context("<extra_id_10> wait (+0) --> You wait. |")) == beams
    assert swift_beams(context("", step=4)) != beams


def test_sage_answers_by_kind_of_call():
    plan = sage_reply("Question 1: what do I need?", LOOK, INVENTORY, 0)
    assert plan.startswith("Answer 1: counter, fridge, soap.")
    actions = sage_reply("Action 1: [...] -->", LOOK, INVENTORY, 0).splitlines()
    assert 2 <= len(actions) <= 5
    assert all(a.startswith(f"Action {i + 1}: ") and "(" in a for i, a in enumerate(actions))
    assert actions == sage_reply("another grounding prompt", LOOK, INVENTORY, 0).splitlines()
    select = "- open fridge\n- open door to hallway\nSelected action:"
    assert sage_reply(select, LOOK, INVENTORY, 0) in ("open fridge", "open door to hallway", "none")
    assert sage_reply("nothing listed\nSelected action:", LOOK, INVENTORY, 0) == "none"


def test_first_difference():
    assert first_difference([1, 2, 3], [1, 2, 3]) is None
    assert first_difference([1, 2, 3], [1, 5, 3]) == 1
    assert first_difference([1, 2], [1, 2, 3]) == 2
