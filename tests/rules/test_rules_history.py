"""The released code's history cleaning, rule by rule (docs/released-code.md#b5, #c3)."""

from __future__ import annotations

from swiftsage.rules.history import HistoryEntry, clean_history


def _entries(*actions: str, score: float = 0.0) -> list[HistoryEntry]:
    return [HistoryEntry(a, f"obs of {a}", score, 0.0, "kitchen") for a in actions]


def test_for_swift_teleports_read_as_go_and_examines_go() -> None:
    history = _entries("look around", "teleport to kitchen", "examine table", "pick up cup")
    history[1] = HistoryEntry(
        "teleport to kitchen", "You teleport to the kitchen.", 0.1, 0.1, "hallway"
    )
    cleaned = clean_history(history)
    assert [e.action for e in cleaned.kept_entries] == [
        "look around",
        "go to kitchen",
        "pick up cup",
    ]
    # the rewrite is returned for every entry, to persist as the released lists did
    assert cleaned.entries[1].observation == "You go to the kitchen."


def test_a_repeat_of_one_of_the_next_two_is_dropped() -> None:
    cleaned = clean_history(_entries("open box", "wait", "open box", "open box", "wait"))
    assert cleaned.kept == (1, 3, 4)


def test_the_repeat_test_sees_the_next_entries_before_their_rewrite() -> None:
    # "teleport to X" twice: the first is rewritten to "go to X" and then compared with the
    # second, still "teleport to X", so it is not collapsed on that pass
    cleaned = clean_history(_entries("teleport to kitchen", "teleport to kitchen"))
    assert cleaned.kept == (0, 1)
    assert [e.action for e in cleaned.kept_entries] == ["go to kitchen", "go to kitchen"]


def test_for_grounding_go_reads_as_teleport_and_door_openings_go() -> None:
    history = _entries("go to kitchen", "open door to kitchen", "go to kitchen", "examine cup")
    cleaned = clean_history(history, [-1] * len(history))
    assert [e.action for e in cleaned.kept_entries] == [
        "teleport to kitchen",
        "teleport to kitchen",
    ]
    # with negative scores the repeat rule is off
    assert cleaned.kept == (0, 2)
