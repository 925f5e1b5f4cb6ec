"""The validity test against the real simulator: gold actions are accepted in any spelling
the simulator reads, inputs it rejects stay rejected, and the agents' checks use it."""

from __future__ import annotations

import re

import pytest

from swiftsage.agents.saycan import rerank_targets
from swiftsage.agents.swift_only import best_candidate
from swiftsage.env.episode import EpisodeSpec, StepRequest, start_episode, take_step
from swiftsage.env.grounding import Validity, is_valid, nearest_valid, validity_test
from swiftsage.env.validity import ParserTable, Trigger, simulator_text
from swiftsage.env.view import EnvView
from swiftsage.tasks import get_task

REJECTED = "No known action matches that input."

PICK = Trigger("pick up", (("pick up", "get", "take"), None))
MOVE = Trigger("move object", (("move", "put"), None, ("to", "in", "into", "on"), None))
TELEPORT = Trigger("teleport to location", (("teleport", "teleport to"), None), oracle=True)
SEEN = ["metal pot", "metal pot in cupboard", "unknown substance b", "unknown substance"]
TABLE = ParserTable.from_raw(
    [PICK, MOVE, TELEPORT], [*SEEN, "green box", "the box"], ["kitchen", "workshop"]
)


def _first_test_variation(session, task_id: str) -> int:
    session.load(get_task(task_id), 0, simplifications="easy")
    return session.split_variations("test")[0]


def _gold_walk(session, task_id: str):
    """Yield (gold action, valid list, parser table) before each gold step, then step it."""
    variation = _first_test_variation(session, task_id)
    session.load(get_task(task_id), variation, simplifications="easy", gold_path=True)
    for action in session.gold_actions():
        yield action, session.valid_actions(), session.parser_table()
        record = session.step(action, resolve_ambiguity=False)
        assert record.observation != REJECTED, action


# -- the rules, on a hand-made table --------------------------------------------------


@pytest.mark.parametrize(
    "action",
    [
        "pick up metal pot",
        "Pick Up Metal Pot",
        "pick up the metal pot",
        "  take   a metal pot ",
        "pick up metal pot in cupboard",
        "move unknown substance B to green box",
        "put unknown substance into box",  # "the box" is read as "box"
        "teleport to workshop",  # oracle slots take any object of the world
        "teleport kitchen",
        "teleport to metal pot",  # and the visible ones
    ],
)
def test_what_the_parser_reads_is_accepted(action):
    assert TABLE.accepts(action)


@pytest.mark.parametrize(
    "action",
    [
        "pick up workshop",  # not visible: only oracle slots see the whole world
        "pick up metal",
        "pick up metal pot now",
        "pick up metal pot on cupboard",
        "fly to the moon",
        "",
        "move metal pot",
    ],
)
def test_what_the_parser_cannot_read_is_rejected(action):
    assert not TABLE.accepts(action)


def test_object_names_match_as_string_prefixes_like_the_simulator():
    table = ParserTable.from_raw([PICK], ["pot", "potato"])
    assert [r.referents for r in table.readings("pick up potato")] == [("potato",)]
    assert table.accepts("pick uppotato")  # the simulator's startsWith, then trim


def test_a_pending_ambiguity_accepts_only_an_option_number():
    table = ParserTable(choices=2)
    assert table.accepts("0") and table.accepts("1")
    assert not table.accepts("2") and not table.accepts(" 0") and not table.accepts("look around")


def test_simulator_text_lowercases_and_drops_articles():
    assert simulator_text("  Put THE  Metal pot\ton a Stove ") == "put metal pot on stove"
    assert simulator_text("theater an") == "theater"


def test_canonical_form_is_the_listed_spelling():
    listed = ("pick up metal pot", "move unknown substance to green box")
    assert TABLE.canonical("Pick up the METAL pot", listed) == "pick up metal pot"
    assert TABLE.canonical("pick up metal pot", listed) == "pick up metal pot"
    assert TABLE.canonical("move unknown substance B to green box", listed) is None
    assert TABLE.canonical("fly", listed) is None


# -- against the real simulator ---------------------------------------------------------


@pytest.mark.parametrize(
    ("task_id", "unlisted"),
    [
        ("2-3", r"focus on thermometer in inventory"),
        ("3-1", r"connect .* terminal \d"),
        ("3-4", r"move unknown substance [A-Z] to"),
    ],
)
def test_every_gold_action_is_accepted(session, task_id, unlisted):
    not_listed = []
    for action, valid, table in _gold_walk(session, task_id):
        assert table.accepts(action), action
        assert table.choices or table.accepts(action.upper()), action
        if action not in valid:
            not_listed.append(action)
    assert any(re.fullmatch(f"{unlisted}.*", a) for a in not_listed), not_listed


def test_rejected_inputs_stay_rejected_and_the_simulator_agrees(session):
    variation = _first_test_variation(session, "2-3")
    session.load(get_task("2-3"), variation, simplifications="easy")
    session.step("teleport to kitchen")
    table = session.parser_table()
    elsewhere = "pick up " + next(
        r for r in table.world_referents if r.startswith("bathtub") and r not in table.referents
    )
    probes = ["pick up unicorn", "focus on thermometer in sink", elsewhere, "teleport to the moon",
              "pick up thermometer thermometer"]  # fmt: skip
    for probe in probes:
        assert not table.accepts(probe), probe
        assert session.step(probe).observation == REJECTED, probe
    assert table.accepts("Pick Up The Thermometer")
    assert session.step("Pick Up The Thermometer").observation != REJECTED


def test_the_list_names_objects_the_parser_cannot_reach(session):
    """Objects inside a closed container are listed, but the simulator rejects them."""
    variation = _first_test_variation(session, "2-3")
    session.load(get_task("2-3"), variation, simplifications="easy")
    session.step("teleport to kitchen")
    valid, table = session.valid_actions(), session.parser_table()
    hidden = [a for a in valid if a.startswith("pick up") and not table.accepts(a)]
    assert hidden
    assert session.step(hidden[0]).observation == REJECTED


# -- the agents' checks use it ----------------------------------------------------------


@pytest.fixture
def kitchen(session) -> EnvView:
    spec = EpisodeSpec("2-3", _first_test_variation(session, "2-3"), "easy", 100)
    start_episode(session, spec)
    return take_step(session, StepRequest("teleport to kitchen"))


def test_agents_accept_what_the_simulator_accepts(kitchen):
    unlisted = "Pick Up The Thermometer"
    assert unlisted not in kitchen.valid_actions
    assert is_valid(unlisted, kitchen) and kitchen.accepts(unlisted)
    assert kitchen.canonical(unlisted) == "pick up thermometer"
    assert not is_valid("pick up unicorn", kitchen)
    accepted = validity_test(Validity.accepted, kitchen)
    assert best_candidate(["pick up unicorn", unlisted], accepted, avoid=None) == unlisted
    listed = validity_test(Validity.listed, kitchen)
    assert not listed(unlisted) and listed("pick up thermometer")
    assert best_candidate([unlisted, "pick up thermometer"], listed, None) == "pick up thermometer"
    grounded = nearest_valid(unlisted, kitchen.valid_actions, kitchen.accepts)
    assert grounded.exact and grounded.action == unlisted
    assert nearest_valid("pick up thermometr", kitchen.valid_actions, kitchen.accepts).distance == 1


def test_saycan_ranks_accepted_candidates_the_list_spells_otherwise(kitchen):
    listed = list(kitchen.valid_actions)
    unlisted = next(
        f"pick up {r}" for r in sorted(kitchen.parser.referents) if r.endswith(" in kitchen")
    )
    assert kitchen.accepts(unlisted) and kitchen.canonical(unlisted) is None
    candidates = [unlisted, "Pick Up The Thermometer", "pick up unicorn", unlisted]
    assert rerank_targets(candidates, kitchen, Validity.accepted) == [*listed, unlisted]
    assert rerank_targets(candidates, kitchen, Validity.listed) == listed


def test_a_view_without_a_parser_falls_back_to_the_list():
    view = EnvView("t", "o", "l", "i", 0, False, 0, ("look around",))
    assert view.accepts("look around") and not view.accepts("Look around")
    assert view.canonical("look around") == "look around" and view.canonical("x") is None
