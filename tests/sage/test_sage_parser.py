"""The grounding parser on the response shapes real LLMs produce, and the action table."""

from __future__ import annotations

import pytest

from swiftsage.errors import ConfigError
from swiftsage.sage import ActionTable, parse_actions
from swiftsage.sage.config import ActionTypeConfig

NONE = "no allowed action found"

# (response, expected action buffer, expected reasons of the dropped lines)
CASES = [
    # the requested format, every formal type
    ("Action 1: TELEPORT(kitchen)", ["teleport to kitchen"], []),
    (
        "Action 1: PICK(thermometer)\nAction 2: FOCUS(thermometer)",
        ["pick up thermometer", "focus on thermometer"],
        [],
    ),
    ("Action 1: POUR(red paint, wood cup)", ["pour red paint into wood cup"], []),
    ("Action 1: MOVE(metal pot, stove)", ["move metal pot to stove"], []),
    ("Action 1: USE(thermometer, water)", ["use thermometer on water"], []),
    ("Action 1: USE(lighter)", ["use lighter"], []),
    ("Action 1: OPEN(freezer)", ["open freezer"], []),
    ("Action 1: ACTIVATE(stove)", ["activate stove"], []),
    ("Action 1: DEACTIVATE(sink)", ["deactivate sink"], []),
    ("Action 1: EXAMINE(light bulb)", ["examine light bulb"], []),
    ("Action 1: LOOK(fridge)", ["look at fridge"], []),
    ("Action 1: READ(recipe)", ["read recipe"], []),
    ("Action 1: MIX(jug)", ["mix jug"], []),
    ("Action 1: DUNK(thermometer, water)", ["dunk thermometer into water"], []),
    ("Action 1: DROP(seed, flower pot)", ["move seed to flower pot"], []),
    ("Action 1: DROP(seed)", ["drop seed"], []),
    (
        "Action 1: CONNECT(battery anode, orange wire)",
        ["connect battery anode to orange wire"],
        [],
    ),
    ("Action 1: WAIT()", ["wait"], []),
    ("Action 1: WAIT(10)", ["wait"], []),
    # numbering, bullets, prefixes
    ("1. TELEPORT(kitchen)\n2. PICK(metal pot)", ["teleport to kitchen", "pick up metal pot"], []),
    ("1) OPEN(freezer)", ["open freezer"], []),
    ("(1) OPEN(freezer)", ["open freezer"], []),
    ("- ACTIVATE(stove)\n* DEACTIVATE(sink)", ["activate stove", "deactivate sink"], []),
    ("Action1: PICK(thermometer)", ["pick up thermometer"], []),
    ("Step 1: PICK(thermometer)", ["pick up thermometer"], []),
    ("Action 1 - PICK(thermometer)", ["pick up thermometer"], []),
    ("#1: PICK(thermometer)", ["pick up thermometer"], []),
    ("> Action 1: PICK(thermometer)", ["pick up thermometer"], []),
    ("    Action 1: PICK(thermometer)", ["pick up thermometer"], []),
    # case, brackets, quotes, markdown
    ("action 2: Pour(red paint, wood cup)", ["pour red paint into wood cup"], []),
    ("Action 1: pick(metal pot)", ["pick up metal pot"], []),
    ("Action 1: teleport(living room)", ["teleport to living room"], []),
    ("Action 1: TELEPORT(Kitchen)", ["teleport to Kitchen"], []),  # the simulator reads any case
    ("Action 1: TELEPORT('kitchen')", ["teleport to kitchen"], []),
    ('Action 1: TELEPORT("art studio")', ["teleport to art studio"], []),
    ("Action 1: [TELEPORT(kitchen)]", ["teleport to kitchen"], []),
    ("Action 1: PICK[thermometer]", ["pick up thermometer"], []),
    ("Action 1: PICK(<thermometer>)", ["pick up thermometer"], []),
    ("Action 1: PICK (thermometer)", ["pick up thermometer"], []),
    ("**Action 1:** `PICK(thermometer)`", ["pick up thermometer"], []),
    ("Action 1: TELEPORT(kitchen).", ["teleport to kitchen"], []),
    ("Action 1: MOVE(metal pot , stove )", ["move metal pot to stove"], []),
    ("Action 1: MOVE(object=metal pot, place=stove)", ["move metal pot to stove"], []),
    (
        "Action 1: USE(thermometer in inventory, unknown substance B)",
        ["use thermometer in inventory on unknown substance B"],
        [],
    ),
    ("Action 1: MIX(bowl (containing sugar, water))", ["mix bowl (containing sugar, water)"], []),
    # aliases
    ("Action 1: PICK_UP(thermometer)", ["pick up thermometer"], []),
    ("Action 1: PICK UP(thermometer)", ["pick up thermometer"], []),
    ("Action 1: FOCUS_ON(green paint)", ["focus on green paint"], []),
    ("Action 1: TELEPORT TO(kitchen)", ["teleport to kitchen"], []),
    # code fences
    (
        "```\nAction 1: PICK(thermometer)\nAction 2: FOCUS(thermometer)\n```",
        ["pick up thermometer", "focus on thermometer"],
        [],
    ),
    (
        "```text\npick up thermometer\nteleport to kitchen\n```",
        ["pick up thermometer", "teleport to kitchen"],
        [],
    ),
    # prose around and between actions
    (
        "Action 1: TELEPORT(kitchen) - go to the kitchen to find the thermometer",
        ["teleport to kitchen"],
        [],
    ),
    ("To find the thermometer, I will first TELEPORT(kitchen).", ["teleport to kitchen"], []),
    ("Here is the plan:\nAction 1: TELEPORT(kitchen)", ["teleport to kitchen"], [NONE]),
    (
        "Sure! Based on A4, the next subgoal is to get the thermometer.\n\n"
        "Action 1: TELEPORT(kitchen)\nAction 2: PICK(thermometer)\n\n"
        "These actions should complete the subgoal.",
        ["teleport to kitchen", "pick up thermometer"],
        [NONE, NONE],
    ),
    (
        "Action 1: TELEPORT(kitchen) → teleport to kitchen",
        ["teleport to kitchen"],
        [],
    ),
    # several actions on a line
    (
        "Action 1: TELEPORT(kitchen), Action 2: PICK(thermometer)",
        ["teleport to kitchen", "pick up thermometer"],
        [],
    ),
    (
        "TELEPORT(kitchen); PICK(thermometer); FOCUS(thermometer)",
        ["teleport to kitchen", "pick up thermometer", "focus on thermometer"],
        [],
    ),
    # repeats
    ("Action 2: WAIT() x3", ["wait"] * 3, []),
    ("Action 2: WAIT() (repeat 2 times)", ["wait"] * 2, []),
    ("Action 2: DEACTIVATE(stove) (x2)", ["deactivate stove"] * 2, []),
    ("Repeat WAIT() 3 times", ["wait"] * 3, []),
    ("Action 5: WAIT() x50", ["wait"] * 10, []),  # capped
    (
        "Action 3: ACTIVATE(stove)\nAction 4: Repeat steps 2-3 until the water boils",
        ["activate stove"],
        ["repeat instruction that refers to other steps"],
    ),
    (
        "Repeat the above actions until the substance melts.",
        [],
        ["repeat instruction that refers to other steps"],
    ),
    # plain ScienceWorld text on an action line
    ("Action 1: pick up thermometer", ["pick up thermometer"], []),
    ("2. pour red paint into wood cup", ["pour red paint into wood cup"], []),
    ("- move metal pot to stove", ["move metal pot to stove"], []),
    ("Action 3: go to kitchen", ["teleport to kitchen"], []),
    ("3. Move Unknown Substance B to Green Box", ["move Unknown Substance B to Green Box"], []),
    # what cannot be used, and why
    ("Action 1: GRAB(thermometer)", [], ["unknown action type 'GRAB'"]),
    ("Action 1: POUR(red paint)", [], ["POUR takes 2 argument(s), got 1"]),
    ("Action 1: MOVE(a, b, c)", [], ["MOVE takes 2 argument(s), got 3"]),
    ("Action 1: PICK()", [], ["PICK takes 1 argument(s), got 0"]),
    ("Action 1: MOVE(metal pot, )", [], ["MOVE has an empty argument"]),
    ("Action 1: look around", [], [NONE]),
    ("I'm not sure what to do next.", [], [NONE]),
    ("A4: I should focus (on the thermometer) first", [], [NONE]),
    (
        "Actions:\n1. TELEPORT(kitchen)\n2. FLY(bathroom)",
        ["teleport to kitchen"],
        [NONE, "unknown action type 'FLY'"],
    ),
    ("", [], []),
]


@pytest.fixture(scope="module")
def table(compose_run) -> ActionTable:
    return ActionTable(compose_run().prompt.action_types)


def test_the_table_has_enough_realistic_shapes():
    assert len(CASES) >= 40


@pytest.mark.parametrize(("response", "actions", "reasons"), CASES)
def test_parse_response_shapes(table, response, actions, reasons):
    result = parse_actions(response, table)
    assert result.actions == actions
    assert [d.reason for d in result.dropped] == reasons


def test_dropped_lines_keep_the_original_text(table):
    result = parse_actions("Action 1: GRAB(cup)\nAction 2: PICK(cup)", table)
    assert [d.line for d in result.dropped] == ["Action 1: GRAB(cup)"]
    assert result.parsed[0].formal == "PICK(cup)"
    assert result.parsed[0].line == "Action 2: PICK(cup)"


def test_parser_rejects_only_the_bad_call_of_a_line(table):
    result = parse_actions("Action 1: PICK(cup), POUR(cup)", table)
    assert result.actions == ["pick up cup"]
    assert [d.reason for d in result.dropped] == ["POUR takes 2 argument(s), got 1"]


@pytest.mark.parametrize(
    ("scienceworld", "formal"),
    [
        ("pick up thermometer", "PICK(thermometer)"),
        ("pour red paint into wood cup", "POUR(red paint, wood cup)"),
        # the oracle's "X in ROOM" names stay whole: the first argument reads greedily
        (
            "pour cup containing blue paint in art studio in jug",
            "POUR(cup containing blue paint in art studio, jug)",
        ),
        (
            "use thermometer in inventory on unknown substance B",
            "USE(thermometer in inventory, unknown substance B)",
        ),
        ("move painting to red box", "MOVE(painting, red box)"),
        ("focus on green paint", "FOCUS(green paint)"),
        ("go to kitchen", "TELEPORT(kitchen)"),
        ("teleport to kitchen", "TELEPORT(kitchen)"),
        ("wait1", "WAIT()"),
        ("wait", "WAIT()"),
        ("mix jug", "MIX(jug)"),
        ("look at fridge", "LOOK(fridge)"),
        ("look in sink", "LOOK(sink)"),
        ("put down seed", "DROP(seed)"),
        ("connect battery anode to red wire", "CONNECT(battery anode, red wire)"),
        ("dunk thermometer in water", "DUNK(thermometer, water)"),
        ("look around", None),
        ("inventory", None),
    ],
)
def test_scienceworld_actions_in_formal_style(table, scienceworld, formal):
    assert table.to_formal(scienceworld) == formal


def test_every_type_round_trips(table):
    """formal → ScienceWorld → formal gives the same call for every type and arity."""
    for action_type in table.types:
        for arity, template in action_type.forms.items():
            args = ["alpha thing", "beta place"][:arity]
            scienceworld = template.format(*args)
            back = table.read(scienceworld)
            assert back is not None, scienceworld
            assert back[0].render(back[1]) == scienceworld


def test_bad_tables_fail_clearly():
    def spec(name, forms, aliases=()):
        return ActionTypeConfig(name=name, signature=name, remark="", forms=forms, aliases=aliases)

    with pytest.raises(ConfigError, match="used twice"):
        ActionTable([spec("PICK", ["pick up {0}"]), spec("TAKE", ["take {0}"], ["pick"])])
    with pytest.raises(ConfigError, match="without gaps"):
        ActionTable([spec("MOVE", ["move {0} to {2}"])])
    with pytest.raises(ConfigError, match="two forms"):
        ActionTable([spec("USE", ["use {0}", "apply {0}"])])
    with pytest.raises(ConfigError, match="no ScienceWorld form"):
        ActionTable([spec("NOTHING", [])])
