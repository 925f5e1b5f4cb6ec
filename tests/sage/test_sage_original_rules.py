"""The released code's Sage rules, one by one, as pure functions (docs/released-code.md#c)."""

from __future__ import annotations

from dataclasses import replace

import pytest

from swiftsage.rules.condense import GroundEntry, PlanEntry, ground_history, plan_history
from swiftsage.rules.history import HistoryEntry
from swiftsage.rules.look import clean_look, clean_look_lines
from swiftsage.sage import ActionTable
from swiftsage.sage.answers import parse_released, recover_action
from swiftsage.sage.demos import DemoLine, collapse_pairs
from swiftsage.sage.original import original_table

LOOK = (
    "This room is called the kitchen. In it, you see: \n"
    "\tthe agent\n"
    "\ta substance called air\n"
    "\ta counter. On the counter is: a bowl (containing a red apple), a drawer.\n"
    "\ta glass jar (containing a substance called sodium chloride)\n"
    "\ta substance called soap\n"
    "\n"
    "\ta thermometer, currently reading a temperature of 10 degrees celsius\n"
    "You also see:\n"
    "\tA door to the hallway (that is open)\n"
)


@pytest.fixture(scope="module")
def prompt(compose_run):
    return compose_run("prompt=sage_original").prompt


@pytest.fixture(scope="module")
def rules(prompt):
    return prompt.original


@pytest.fixture(scope="module")
def table(prompt):
    return original_table(prompt)


def entries(*steps: tuple[str, str], location: str = "kitchen") -> list[HistoryEntry]:
    """The seed entry, then ``(action, observation)`` steps with score 0."""
    seed = HistoryEntry("look around", "N/A", 0.0, 0.0, location)
    return [seed, *(HistoryEntry(a, o, 0.0, 0.0, location) for a, o in steps)]


# C5 clean_look
def test_clean_look_full_keeps_the_room_line_and_cuts_the_doors(rules):
    lines = clean_look_lines(LOOK, rules.look)
    assert lines == [
        "This room is called the kitchen. In it, you see: ",  # "In it, you see:": kept as is
        "a counter. On the counter is: a bowl (containing a red apple), a drawer.",
        "a glass jar (containing a  sodium chloride)",
        "a  soap",  # "substance called " → a space, then stripped
        "a thermometer, currently reading a temperature of 10 degrees celsius",
    ]
    assert clean_look(LOOK, rules.look) == "\n \t - ".join(lines)
    assert "door" not in clean_look(LOOK, rules.look)


def test_clean_look_lite_cuts_each_line_at_its_first_non_letter(rules):
    assert clean_look(LOOK, rules.look, lite=True) == (
        "a counter, a glass jar, a  soap, a thermometer"
    )


# C2 planning history
def test_plan_history_full_and_lite_lines(rules):
    history = entries(
        ("teleport to kitchen", "You teleport to the kitchen."),
        ("open door to hallway", "The door is already open."),  # C2.1b: skipped
        ("pick up thermometer", "You move the thermometer to the inventory."),
        ("look at jar", "a glass jar (containing a substance called salt)"),
    )
    full = plan_history(history, rules.plan, lite=False)
    assert full == [
        PlanEntry("move", observation="You move to the kitchen."),  # C2.1a: → move to
        PlanEntry(
            "step", "kitchen", "pick up thermometer", "You move the thermometer to the inventory."
        ),
        PlanEntry("step", "kitchen", "look at jar", "a glass jar (containing there is a salt)"),
    ]


def test_only_the_last_of_a_run_of_moves_stays(rules):
    history = entries(
        ("teleport to hallway", "You teleport to the hallway."),
        ("go to kitchen", "You go to the kitchen."),
        ("pick up pot", "You move the pot to the inventory."),
    )
    kinds = [(e.kind, e.observation) for e in plan_history(history, rules.plan, lite=False)]
    assert kinds == [
        ("move", "You move to the kitchen."),
        ("step", "You move the pot to the inventory."),
    ]


def test_plan_collapse_and_its_note_after_the_next_kept_entry(rules):
    # index 0 is the seed; the waits at 7 and 9 have a wait in the 5 before and 5 after
    steps = [("look at a", "A."), ("look at b", "B."), ("look at c", "C."), ("look at d", "D.")]
    waits = [("wait", "You wait."), ("read x", "R1."), ("wait", "You wait."), ("read y", "R2.")]
    history = entries(
        *steps, *waits, ("wait", "You wait."), ("wait", "You wait."), ("pick up z", "Z.")
    )
    full = plan_history(history, rules.plan, lite=False)
    actions = [(e.kind, e.action, e.count) for e in full]
    assert actions == [
        ("step", "look at a", 0), ("step", "look at b", 0), ("step", "look at c", 0),
        ("step", "look at d", 0), ("step", "wait", 0), ("step", "read x", 0),
        ("step", "read y", 0), ("repeat", "", 1),  # the note follows the next kept entry
        ("step", "wait", 0), ("repeat", "", 1), ("step", "pick up z", 0),
    ]  # fmt: skip


def test_early_entries_never_collapse_because_the_window_wraps(rules):
    """[Q-16]: for j < 5 the previous window starts at a negative index (an empty slice)."""
    history = entries(*[("wait", "You wait.")] * 4, *[("look at a", f"A{i}.") for i in range(9)])
    wrapped = plan_history(history, rules.plan, lite=False)
    assert [e.action for e in wrapped[:4]] == ["wait"] * 4
    clamped = replace(rules.plan, negative_window_wraps=False)
    fixed = plan_history(history, clamped, lite=False)
    assert [e.action for e in fixed[:4]] == ["wait", "wait", "", "look at a"]
    assert fixed[2] == PlanEntry("repeat", count=2)  # the waits at 2 and 3 collapsed


def test_lite_history_drops_actions_dedupes_and_keeps_the_last_15(rules):
    history = entries(*[(f"look at t{i}", f"T{i}.") for i in range(20)], ("look at t0", "T0."))
    lite = plan_history(history, rules.plan, lite=True)
    assert len(lite) == 15 and lite[-1].observation == "T19."  # "T0." again: already listed
    assert len(plan_history(history, rules.plan, lite=False)) == 21  # never in full
    deduped = replace(rules.plan, dedupe_full=True)
    assert len(plan_history(history, deduped, lite=False)) == 20


# C3.8 grounding history
def test_ground_history_cleans_with_scores_minus_one_and_formalizes(rules, table):
    history = entries(
        ("go to kitchen", "You go to the kitchen."),  # shown as Swift's cleaning left it
        ("open door to hallway", "The door is now open."),  # dropped
        ("examine thermometer", "a thermometer"),  # dropped
        ("look around", "This room is called the kitchen."),  # SEE: not in the demo
        ("put down pot", "You drop the pot."),  # no formal form: left out
        ("activate stove", "The stove is now activated."),  # ACTIVATE is in "DEACTIVATE"
    )
    demo = "DEACTIVATE(sink) TELEPORT(x)"
    lines = ground_history(history, table.to_formal, demo, rules.ground, "N/A")
    assert lines == [
        GroundEntry("step", "kitchen", "TELEPORT(kitchen)", "You teleport to the kitchen."),
        GroundEntry("step", "kitchen", "ACTIVATE(stove)", "The stove is now activated."),
    ]
    everything = ground_history(history, table.to_formal, None, rules.ground, "N/A")
    assert [g.formal for g in everything] == ["TELEPORT(kitchen)", "SEE()", "ACTIVATE(stove)"]


def test_ground_collapse_looks_5_back_and_4_ahead_and_keeps_the_last_10(rules, table):
    pattern = [("wait", "w."), ("read a", "r.")]
    history = entries(*(pattern * 4), ("pick up b", "p."))
    lines = ground_history(history, table.to_formal, None, rules.ground, "N/A")
    # index 0 is the seed; entries 3-6 have their action in the 5 before and the 4 after
    assert [(g.kind, g.formal, g.count) for g in lines] == [
        ("step", "WAIT()", 0), ("step", "READ(a)", 0),
        ("step", "WAIT()", 0), ("repeat", "", 4), ("step", "READ(a)", 0), ("step", "PICK(b)", 0),
    ]  # fmt: skip
    long = entries(*[(f"read t{i}", "r.") for i in range(14)])
    assert [g.formal for g in ground_history(long, table.to_formal, None, rules.ground, "N/A")] == [
        f"READ(t{i})" for i in range(4, 14)
    ]


# C6.3 recover_action, C6.4 formalize_action
@pytest.mark.parametrize(
    ("formal", "action"),
    [
        ("SEE()", "look around"),
        ("WAIT()", "wait"),
        ("WAIT(5)", "wait 5"),
        ("FOCUS(unknown substance B)", "focus on unknown substance B"),  # case kept
        ("LOOK(fridge)", "look at fridge"),
        ("READ(recipe)", "read recipe"),
        ("PICK(metal pot)", "pick up metal pot"),
        ("PICKUP(metal pot)", "pick up metal pot"),
        ("PICK_UP(metal pot)", "pick up metal pot"),
        ("OPEN_DOOR(kitchen)", "open door to kitchen"),
        ("CLOSE_DOOR(kitchen)", "close door to kitchen"),
        ("OPEN(freezer)", "open freezer"),
        ("CLOSE(freezer)", "close freezer"),
        ("ACTIVATE(stove)", "activate stove"),
        ("TURN_ON(stove)", "activate stove"),
        ("DEACTIVATE(stove)", "deactivate stove"),
        ("TURN_OFF(stove)", "deactivate stove"),
        ("GO(kitchen)", "go to kitchen"),
        ("TELEPORT(kitchen)", "teleport to kitchen"),
        ("EXAMINE(apple)", "examine apple"),
        ("OBSERVE(apple)", "examine apple"),
        ("CONNECT(battery, red wire, terminal)", "connect battery, red wire to terminal"),
        ("MOVE(pot, stove)", "move pot to stove"),
        ("PLACE(pot, stove)", "move pot to stove"),
        ("USE(thermometer, water)", "use thermometer on water"),
        ("POUR(red paint, cup)", "pour red paint into cup"),
        ("DUNK(cup, water)", "dunk cup into water"),
        ("MIX(cup)", "mix cup"),
        ("MIX(a, b)", "mix a, b"),  # one-argument type: the whole text
        ("DROP(seed, pot)", "drop seed in pot"),
        ("DROP(seed)", "drop seed"),
        ("MOVE(pot)", None),  # single-argument MOVE, USE, CONNECT match nothing
        ("USE(lighter)", None),
        ("CONNECT(wire)", None),
        ("pick(pot)", None),  # case-sensitive names
        ("Pick(pot)", None),
        ("GRAB(pot)", None),
        ("SEE(x)", None),
        ("PICK()", None),
        ("", None),
        ("CHOOSE(0)", "0"),  # an ambiguity answer (data_utils.py:479-480)
        ("CHOOSE(1)", "1"),
        ("CHOOSE(2)", None),
    ],
)
def test_recover_action_rules(table, formal, action):
    assert recover_action(formal, table) == action


def test_recover_action_can_ignore_case(prompt):
    loose = ActionTable(prompt.action_types)
    assert recover_action("pick(pot)", loose, case_sensitive=False) == "pick up pot"


@pytest.mark.parametrize(
    ("action", "formal"),
    [
        ("look around", "SEE()"),
        ("wait", "WAIT()"),
        ("wait1", "WAIT()"),
        ("focus on unknown substance B", "FOCUS(unknown substance B)"),
        ("open door to kitchen", "OPEN_DOOR(kitchen)"),
        ("open freezer", "OPEN(freezer)"),
        ("go to kitchen", "GO(kitchen)"),
        ("pour a in b", "POUR(a, b)"),
        ("pour a into b", "POUR(a, b)"),
        ("drop a in b", "DROP(a, b)"),
        ("move a to b to c", "MOVE(a to b, c)"),
        ("deactivate sink", "DEACTIVATE(sink)"),
        ("look in fridge", None),
        ("put down pot", None),
        ("use lighter", None),
        ("wait 5", None),
        ("inventory", None),
        ("Focus on x", None),
        ("0", "CHOOSE(0)"),
        ("1", "CHOOSE(1)"),
        # spaces as written (data_utils.py:523-559 matches the raw string)
        (
            "focus on seed jar (containing a round green  pea seed)",
            "FOCUS(seed jar (containing a round green  pea seed))",
        ),
        ("pick up ball ", "PICK(ball )"),
        ("look around ", "SEE()"),
        (" pick up ball", None),
    ],
)
def test_formalize_action_rules(table, action, formal):
    assert table.to_formal(action) == formal


# C6.1-C6.2 the answer parser
def parse(text, rules, table, **overrides):
    return parse_released(text, table, replace(rules.answer, **overrides))


def test_only_the_first_five_lines_are_read(rules, table):
    answer = "\n".join(f"Action {i}: READ(book {i}) --> You read it." for i in range(1, 8))
    assert len(parse(answer, rules, table).parsed) == 5
    preamble = "Here is the plan:\n" + answer
    assert parse(preamble, rules, table).actions[-1] == "read book 4"
    assert len(parse(answer, rules, table, max_lines=None).parsed) == 7


def test_a_line_needs_colon_action_and_parentheses(rules, table):
    answer = "1: PICK(pot)\nAction 1 PICK(pot)\naction 1: PICK(pot)\nAction 1: PICK(pot)"
    result = parse(answer, rules, table)
    assert result.actions == ["pick up pot"]
    assert [d.reason for d in result.dropped] == ["not an action line"] * 3


def test_the_slice_runs_from_the_first_colon_to_the_first_paren(rules, table):
    """[Q-22]: nested parentheses are cut; a demo-style line has its ")" before the ":"."""
    nested = parse("Action 1: FOCUS(unknown substance (B)) --> ok", rules, table)
    assert nested.actions == ["focus on unknown substance (B"]
    demo_style = parse("- (in kitchen) Action: PICK(pot) --> You move the pot.", rules, table)
    assert demo_style.actions == [] and "no action type reads ''" in demo_style.dropped[0].reason
    fixed = {"first_paren_slice": False}
    assert parse(
        "Action 1: FOCUS(unknown substance (B)) --> ok", rules, table, **fixed
    ).actions == ["focus on unknown substance (B)"]
    demo_fixed = parse(
        "- (in kitchen) Action: PICK(pot) --> You move the pot.", rules, table, **fixed
    )
    assert demo_fixed.actions == ["pick up pot"]


def test_guessed_observations_are_extracted_and_rewritten(rules, table):
    result = parse(
        "Action 1: PICK(pot) --> You move the pot to the inventory.\nAction 2: WAIT()",
        rules,
        table,
    )
    assert [p.observation for p in result.parsed] == ["move pot to inventory", None]


def test_repeat_repeats_the_last_two_five_times_with_three_observations(rules, table):
    answer = (
        "Action 1: READ(a) --> oa\nAction 2: READ(b) --> ob\nAction 3: READ(c) --> oc\n"
        "Repeat the two actions above\nAction 4: PICK(d) --> od"
    )
    result = parse(answer, rules, table)
    assert result.actions == ["read a", "read b", "read c", *["read b", "read c"] * 5, "pick up d"]
    observations = [p.observation for p in result.parsed]
    assert observations[:3] == ["oa", "ob", "oc"]
    assert observations[3:6] == ["oa", "ob", "oc"]  # the last three, misaligned
    assert observations[-1] == "ob"  # PICK(d) gets a repeated observation
    aligned = parse(answer, rules, table, misaligned_observations=False)
    assert [p.observation for p in aligned.parsed][3:5] == ["ob", "oc"]
    assert aligned.parsed[-1].observation == "od"


def test_repeat_after_a_wait_repeats_three_and_until_stops(rules, table):
    answer = (
        "Action 1: READ(a)\nAction 2: USE(t, b)\nAction 3: WAIT()\n"
        "Action 4: repeat until it boils\nAction 5: PICK(d)"
    )
    result = parse(answer, rules, table)
    assert result.actions == ["read a", "use t on b", "wait", *["read a", "use t on b", "wait"] * 5]


def test_a_repeat_before_any_action_gives_nothing(rules, table):
    result = parse("Repeat WAIT() 3 times\nAction 1: WAIT()", rules, table)
    assert result.parsed == () and result.dropped[0].reason == "a repeat line before any action"


# C4 demonstration lines
def test_repeated_pairs_collapse_into_a_repeat_line():
    def step(formal):
        return DemoLine("step", "kitchen", formal, formal.lower(), "obs")

    steps = [step(f) for f in ["A()", "U()", "W()", "U()", "W()", "U()", "W()", "B()", "B()"]]
    lines = collapse_pairs(steps)
    assert [(line.kind, line.formal, line.count) for line in lines] == [
        ("step", "A()", 0), ("step", "U()", 0), ("step", "W()", 0), ("repeat", "", 2),
        ("step", "B()", 0), ("step", "B()", 0),
    ]  # fmt: skip
