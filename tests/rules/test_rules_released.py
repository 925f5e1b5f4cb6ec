"""The released code's rules as pure functions, rule by rule (docs/released-code.md#b, D)."""

from dataclasses import replace

import pytest

from helpers.shipped import shipped
from swiftsage.phrases import PhraseMatcher
from swiftsage.rules import buffer as buf
from swiftsage.rules.repair import substance_container, try_to_replace
from swiftsage.rules.switching import (
    Forcing,
    History,
    arbitrate,
    force_flags,
    gate_focus,
    is_failure,
    required_focuses,
    stagnated,
    top_fallback,
    waits_again,
)
from swiftsage.rules.valid import filter_valid_actions

RULES = shipped("switch=original").switch.original  # the released rules, as shipped
FILTER = RULES.valid_filter
NOT_FORCED = Forcing(False, False, None)
FIND_TASK = "Your task is to find a(n) non-living thing. First, focus on the thing."
BOIL_TASK = "Your task is to boil water. First, focus on the substance."


def member(*actions):
    return set(actions).__contains__


# -- B1 the filtered valid list --------------------------------------------------------------


def test_the_filter_adds_doors_and_waits_and_removes_agent_air_rooms_and_closing():
    raw = ["focus on agent", "focus on air", "focus on kitchen", "close door to kitchen",
           "look at door", "open door to kitchen", "look around"]  # fmt: skip
    valid = filter_valid_actions(raw, "1-1", BOIL_TASK, FILTER)
    assert {"wait", "wait1", "open door to living room", "open door to green house"} <= set(valid)
    assert "look around" in valid and "open door to kitchen" in valid
    for gone in ("focus on agent", "focus on air", "focus on kitchen", "close door to kitchen",
                 "look at door"):  # fmt: skip
        assert gone not in valid


def test_focus_and_examine_need_a_word_of_the_task_stopwords_included():
    raw = ["focus on water", "focus on chair", "focus on cup in sink", "examine chair",
           "examine substance"]  # fmt: skip
    valid = filter_valid_actions(raw, "1-1", BOIL_TASK + " It is in the kitchen.", FILTER)
    assert "focus on water" in valid and "focus on chair" not in valid
    assert "focus on cup in sink" in valid  # "in" is a word of the task
    no_stopwords = replace(FILTER, overlap_ignored_words=["in", "the", "on"])
    strict = filter_valid_actions(raw, "1-1", BOIL_TASK + " It is in the kitchen.", no_stopwords)
    assert "focus on cup in sink" not in strict and "focus on water" in strict
    assert "examine substance" in valid and "examine chair" not in valid


def test_the_filters_exemptions_are_per_task():
    raw = ["focus on chair", "examine chair"]
    find = filter_valid_actions(raw, "4-2", FIND_TASK, FILTER)  # find-*: focus exempt
    assert "focus on chair" in find and "examine chair" not in find
    plane = filter_valid_actions(raw, "9-1", FIND_TASK, FILTER)  # inclined plane
    assert "examine chair" in plane and "focus on chair" not in plane
    off = filter_valid_actions(raw, "1-1", FIND_TASK, replace(FILTER, focus_overlap=False))
    assert "focus on chair" in off


# -- B9 try_to_replace, every rule --------------------------------------------------------------

LOOK = "This room is called the kitchen. In it, you see: \n\ta substance called soap\n"


@pytest.mark.parametrize(
    ("action", "valid", "expected"),
    [
        ("wait 5", (), "wait"),  # 1: any wait is one wait
        ("wait1", (), "wait"),
        ("look at cup", ("look at cup",), "look at cup"),  # 2: valid as is
        ("look at green house", ("look at greenhouse",), "look at greenhouse"),  # 3
        ("focus on adult bee", ("focus on adult adult bee",), "focus on adult adult bee"),
        (
            "focus on baby baby bee",
            ("focus on baby baby baby baby bee",),
            "focus on baby baby baby baby bee",
        ),  # naive doubling of doubled text
        ("go to kitchen", ("teleport to kitchen",), "teleport to kitchen"),  # 4
        ("go to kitchen", ("open door to kitchen",), "open door to kitchen"),
        (
            "focus on orange",
            ("focus on substance in inventory",),
            "focus on substance in inventory",
        ),  # 6: the object is in the inventory
        (
            "move orange to box",
            ("move substance in inventory to box",),
            "move substance in inventory to box",
        ),  # 7
        ("move orange into box", (), "move orange into box"),  # 7: no "move X to": as is
        ("pick up cup in kitchen", ("pick up cup",), "pick up cup"),  # 8: head before " in "
        (
            "move unknown substance B in kitchen to box",
            ("move unknown substance to box",),
            "move unknown substance",
        ),  # 8 cuts at " in ", 9 drops " B": the cut form is returned
        (
            "look at unknown substance B in kitchen",
            ("look at unknown substance",),
            "look at unknown substance",
        ),  # 9: option letters dropped
        ("look at cup in kitchen now", (), "look at cup  now"),  # 10: rooms cut, not stripped
    ],
)
def test_try_to_replace(action, valid, expected):
    assert try_to_replace(action, member(*valid), LOOK, "an orange") == expected


def test_focus_on_an_object_not_in_the_inventory_is_not_rewritten():
    valid = member("focus on substance in inventory")
    assert try_to_replace("focus on apple", valid, LOOK, "an orange") == "focus on apple"


def test_pick_up_a_listed_substance_uses_the_released_slice():
    # the test looks at the 7 characters ending one before the target, so a plain
    # "called soap" listing is left alone, and when it fires the slice is broken
    assert substance_container("pick up soap", LOOK) == "pick up soap"
    look = "a jar (containing a substance called  salt)"
    assert substance_container("pick up salt", look) == "pick up "
    assert substance_container("pick up cup", look) == "pick up cup"  # not in the look
    valid = member("pick up salt")
    assert try_to_replace("pick up salt", member(), look, "") == "pick up "
    assert (
        try_to_replace("pick up salt", member(), look, "", container_slice=False) == "pick up salt"
    )
    assert try_to_replace("pick up salt", valid, look, "") == "pick up salt"  # valid: as is
    # the rewritten form is returned as is when only its "substance in "-less form is valid
    valid = member("pick up cup")
    assert try_to_replace("pick up substance in cup", valid, "", "") == "pick up substance in cup"


# -- B3, B7, B8, B11, B12.5, B13, B14 ------------------------------------------------------------


def test_a_single_wait_that_changed_nothing_is_waited_again():
    actions = ["look around", "a", "b", "c", "wait"]
    assert waits_again(4, actions, ["x", "L", "L"])
    assert not waits_again(3, actions, ["L", "L"])  # only after step 3
    assert not waits_again(4, [*actions[:-1], "wait", "wait"], ["L", "L"])  # two waits
    assert not waits_again(4, actions, ["L", "M"])  # the room changed


def test_force_flags_in_order_with_the_cap_on_consecutive_sage_calls():
    assert force_flags(2, 0, False, 0, 0, RULES) == Forcing(True, False, "force_idle")
    assert force_flags(1, 2, False, 0, 0, RULES) == Forcing(True, False, "force_failures")
    assert force_flags(1, 0, False, 1, 0, RULES) == Forcing(True, False, "force_focus")
    assert force_flags(1, 0, True, 1, 0, RULES) == NOT_FORCED  # Sage has focused
    assert force_flags(2, 5, False, 1, 2, RULES) == Forcing(False, True, "force_swift")


def history(step, last_sage=-1, actions=None, rewards=None):
    actions = actions or ["look around"] + [f"look at thing {i}" for i in range(step)]
    rewards = rewards or [0.0] * (step + 1)
    return History(step, last_sage, actions, rewards)


def test_arbitration_takes_only_the_top_beam_and_falls_back_to_top_3_non_focus():
    valid = member("look at cup", "teleport to kitchen")
    beams = ["fly", "focus on cup", "look at sky", "look at cup", "teleport to kitchen"]
    early = arbitrate(beams, history(1), False, valid, LOOK, "", NOT_FORCED, RULES)
    # beams 2–5 without the focus: "look at sky" (invalid) first, then "look at cup"
    assert (early.source, early.action, early.reason) == ("fallback", "look at cup", "top1_invalid")
    later = arbitrate(beams, history(5), False, valid, LOOK, "", NOT_FORCED, RULES)
    assert (later.source, later.action, later.reason) == ("sage", None, "top1_invalid")
    assert top_fallback(["fly", "swim"], valid, LOOK, "", RULES) == "fly"  # first, invalid
    assert top_fallback(["focus on cup"], valid, LOOK, "", RULES) is None


def test_a_valid_top_beam_needs_calm_unless_forced():
    valid = member("look at cup")
    repeat = ["look around", *["look at cup"] * 12]
    calm = arbitrate(["look at cup"], history(4), False, valid, LOOK, "", NOT_FORCED, RULES)
    assert (calm.source, calm.action) == ("swift", "look at cup")
    stuck = history(12, actions=repeat)
    not_calm = arbitrate(["look at cup"], stuck, False, valid, LOOK, "", NOT_FORCED, RULES)
    assert (not_calm.source, not_calm.action, not_calm.reason) == (
        "sage",
        "look at cup",
        "not_calm",
    )
    rewarded = history(12, actions=repeat, rewards=[0.0] * 12 + [0.1])
    assert (
        arbitrate(["look at cup"], rewarded, False, valid, LOOK, "", NOT_FORCED, RULES).source
        == "swift"
    )
    recent_sage = history(12, last_sage=8, actions=repeat)
    assert (
        arbitrate(["look at cup"], recent_sage, False, valid, LOOK, "", NOT_FORCED, RULES).source
        == "swift"
    )
    forced = arbitrate(["look at cup"], history(2), False, valid, LOOK, "",
                       Forcing(True, False, "force_idle"), RULES)  # fmt: skip
    assert (forced.source, forced.action, forced.reason) == ("sage", "look at cup", "force_idle")
    swift = arbitrate(["look at cup"], stuck, False, valid, LOOK, "",
                      Forcing(False, True, "force_swift"), RULES)  # fmt: skip
    assert (swift.source, swift.action) == ("fallback", "look at cup")


def test_after_a_wait_a_top_wait_beam_is_dropped_and_done_focus_is_not_accepted():
    valid = member("wait", "look at cup", "focus on cup")
    waited = history(2, actions=["look around", "look at cup", "wait"])
    choice = arbitrate(["wait", "look at cup"], waited, False, valid, LOOK, "", NOT_FORCED, RULES)
    assert choice.action == "look at cup"
    done = arbitrate(["focus on cup"], history(1), True, valid, LOOK, "", NOT_FORCED, RULES)
    assert not done.top1_ok and done.source == "fallback" and done.action is None


def test_a_swift_focus_naming_no_target_is_vetoed_until_its_third_attempt():
    gate = gate_focus("focus on chair", False, False, False, 0, ["thing"], RULES)
    assert not gate.allowed and gate.swift_attempts == 1 and gate.reason == "focus_vetoed"
    gate = gate_focus("focus on chair", False, False, False, 1, ["thing"], RULES)
    assert not gate.allowed and gate.swift_attempts == 2
    gate = gate_focus("focus on chair", False, False, False, 2, ["thing"], RULES)
    assert gate.allowed and gate.swift_attempts == 3
    assert gate_focus("focus on red thing", False, False, False, 0, ["thing"], RULES).allowed
    sage = gate_focus("focus on chair", False, True, False, 0, ["thing"], RULES)
    assert sage.allowed and sage.sage_focused  # a Sage buffer's focus lifts the veto for good
    assert gate_focus("focus on chair", False, False, True, 0, [], RULES).allowed
    done = gate_focus("focus on thing", True, True, True, 0, ["thing"], RULES)
    assert not done.allowed and done.reason == "focus_done"
    assert gate_focus("look at chair", True, False, False, 0, [], RULES).allowed


def test_nothing_in_an_observation_is_a_failure_under_original_not_under_paper():
    look = "a chair. On the chair is: nothing."
    assert is_failure(look, RULES.failure_exact, RULES.failure_substrings)
    assert is_failure("You cannot do that.", RULES.failure_exact, RULES.failure_substrings)
    assert is_failure("No known action matches that input.", RULES.failure_exact, [])
    assert not is_failure("The door is now open.", RULES.failure_exact, RULES.failure_substrings)
    assert not PhraseMatcher(shipped("switch=paper").switch.exception_phrases)(look)


def test_the_focus_count_is_the_tables_or_the_descriptions():
    counts = RULES.focus_target_counts
    assert required_focuses(counts, "8-1", "focus on egg") == 4
    assert required_focuses(counts, "1-1", BOIL_TASK) == 1
    assert required_focuses(counts, "1-1", "focus on a, then focus on b, focus on c") == 3


def test_stagnation_after_100_entries_with_30_zero_rewards():
    assert stagnated([0.0] * 100, 100, 30)
    assert not stagnated([0.0] * 99, 100, 30)
    assert not stagnated([0.0] * 70 + [0.1] + [0.0] * 29, 100, 30)
    assert stagnated([0.0] * 69 + [0.1] + [0.0] * 30, 100, 30)
    assert not stagnated([0.0] * 500, None, 30)


# -- D the buffer ------------------------------------------------------------------------------


def test_two_entries_per_step_and_a_focus_only_at_the_head():
    assert not buf.stops_before(0, "focus on cup", 2, True)
    assert buf.stops_before(1, "focus on cup", 2, True)
    assert not buf.stops_before(1, "focus on cup", 2, False)
    assert not buf.stops_before(1, "look at cup", 2, True)
    assert buf.stops_before(2, "look at cup", 2, True)


def test_examining_a_room_and_the_guessed_observation_as_an_action():
    assert buf.examines_a_room("examine kitchen") and not buf.examines_a_room("examine cup")
    formal = {"teleport to kitchen": "TELEPORT(kitchen)"}.get
    assert buf.guessed_action("Teleport to kitchen", "open cup", formal) == "teleport to kitchen"
    assert buf.guessed_action("teleport to kitchen", "teleport to kitchen", formal) is None
    assert buf.guessed_action("the cup is open", "open cup", formal) is None
    assert buf.guessed_action(None, "open cup", formal) is None


def test_blind_trials_longest_first():
    assert buf.blind_trials("open cup", "teleport to kitchen") == [
        "teleport to kitchen",
        "open cup",
    ]
    assert buf.blind_trials("open cup", None) == ["open cup"]


def test_same_verb_candidates_ranked_by_shared_words_ties_reverse_alphabetical():
    valid = ["pick up cup", "pick up red cup", "pick up bowl", "look at cup", "pick up apple"]
    ranked = buf.same_verb_candidates("pick up red cup", valid, 30)
    assert ranked == ["pick up red cup", "pick up cup", "pick up bowl", "pick up apple"]
    assert buf.same_verb_candidates("pick up red cup", valid, 2) == ranked[:2]
    assert buf.same_verb_candidates("", valid, 30) == []
