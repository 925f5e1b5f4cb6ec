"""The ScienceWorld session against the real simulator."""

from dataclasses import replace

import pytest

from swiftsage.env import (
    ScienceWorldSession,
    SimulatorDied,
    SimulatorError,
    room_of,
    validate_simplifications,
)
from swiftsage.errors import ConfigError
from swiftsage.tasks import get_task


def test_gold_replay_of_a_short_task_reaches_100(session):
    session.load(get_task("4-2"), 0, gold_path=True)
    actions = session.gold_actions()
    steps = [session.step(a, resolve_ambiguity=False) for a in actions]
    assert steps[-1].score == 100 and steps[-1].done
    assert sum(s.reward for s in steps) == 100
    assert [s.action for s in steps] == actions


def test_a_gold_path_does_not_depend_on_what_the_jvm_loaded_before(session, jvm):
    paint = get_task("6-2")  # its oracle searches the rooms for the art studio
    with ScienceWorldSession(jvm) as fresh:
        fresh.load(paint, 0, gold_path=True)
        expected = fresh.gold_actions()
    session.load(paint, 18, gold_path=True)  # a search plan made in another world
    session.load(paint, 0, gold_path=True)
    assert session.gold_actions() == expected


def test_step_records_the_state_before_the_action(session):
    first_look = session.load(get_task("4-2"), 0)
    opened = session.step("open door to kitchen")
    moved = session.step("go to kitchen")
    assert opened.look == first_look and opened.room == "hallway"
    assert moved.room == "hallway" and moved.observation == "You move to the kitchen."
    after = session.step("look around")
    assert after.room == "kitchen" and "In your inventory" in after.inventory
    assert opened.reward == opened.score and moved.reward == moved.score - opened.score
    assert (opened.moves, moved.moves) == (1, 2)


def test_unknown_action_and_step_limit(session):
    session.load(get_task("4-2"), 0, step_limit=2)
    record = session.step("fly to the moon")
    assert record.observation == "No known action matches that input."
    assert not record.done
    session.step("open door to kitchen")
    session.step("close door to kitchen")
    assert session.step("open door to kitchen").done  # moves > step_limit


def test_easy_preset_expands_as_documented(session):
    session.load(get_task("1-1"), 0, simplifications="easy")
    assert set(session.simplifications_in_use()) == {
        "teleportAction",
        "noElectricalAction",
        "openDoors",
        "selfWateringFlowerPots",
    }
    session.load(get_task("3-1"), 0, simplifications="easy")  # electrical: keeps connect actions
    assert set(session.simplifications_in_use()) == {
        "teleportAction",
        "openDoors",
        "selfWateringFlowerPots",
    }
    session.load(get_task("1-1"), 0)
    assert session.simplifications_in_use() == []


def test_valid_actions_only_when_asked(session):
    session.load(get_task("1-1"), 0, simplifications="easy")
    actions = session.valid_actions()
    assert "teleport to kitchen" in actions and "look around" in actions
    assert len(actions) > 100


def test_ambiguous_request_is_answered_and_recorded(session):
    session.load(get_task("1-1"), 0, simplifications="easy")
    session.step("teleport to kitchen")
    record = session.step("pick up substance")
    assert record.ambiguity is not None and record.ambiguity.startswith("Ambiguous request")
    assert record.ambiguity_choice == "0"
    assert not record.observation.startswith("Ambiguous")  # the chosen option was executed
    assert record.observation != "No known action matches that input."


def test_split_lists_and_room_parsing(session):
    session.load(get_task("1-1"), 0)
    train, dev, test = (session.split_variations(s) for s in ("train", "dev", "test"))
    assert (len(train), len(dev), len(test)) == (14, 7, 9)
    assert max(train) < min(dev) and max(dev) < min(test)
    assert room_of("This room is called the green house. In it") == "green house"
    assert room_of("This outside location is called the outside. Here you see:") == "outside"
    assert room_of("nothing here") == ""


def test_out_of_range_variation_is_refused(session):
    with pytest.raises(SimulatorError, match="exceeds the total number of variations"):
        session.load(get_task("1-1"), 999)


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("easy,openContainers", "'easy' must be used alone"),
        ("teleport", "unknown simplification"),
        ("noElectricalAction", "needs electrical actions"),
    ],
)
def test_bad_simplifications_are_refused(spec, message):
    with pytest.raises(ConfigError, match=message):
        validate_simplifications(spec, get_task("3-1"))


def test_simplification_labels_are_normalised():
    assert validate_simplifications(" openDoors, teleportAction", get_task("1-1")) == (
        "openDoors,teleportAction"
    )


def test_missing_java_is_a_clear_error(monkeypatch, jvm):
    monkeypatch.setenv("PATH", "/nonexistent")
    with pytest.raises(SimulatorError, match="Java was not found"):
        ScienceWorldSession(jvm)


@pytest.mark.integration
def test_bad_jvm_option_is_a_clear_error(jvm):
    with pytest.raises(SimulatorError, match="failed to start"):
        ScienceWorldSession(replace(jvm, java_opts=("-XX:NoSuchOption",)))


@pytest.mark.integration
def test_a_call_cut_off_before_the_jvms_exit_is_recorded_is_a_lost_jvm(jvm, monkeypatch):
    """py4j's waiter thread can hold the process when a call fails: ``poll()`` lags."""
    with ScienceWorldSession(jvm) as world:
        world.load(get_task("4-2"), 0)
        process = world._gateway.java_process
        monkeypatch.setattr(process, "poll", lambda: None)  # the exit not yet recorded
        process.kill()
        with pytest.raises(SimulatorDied, match="stopped responding"):
            world.look()
