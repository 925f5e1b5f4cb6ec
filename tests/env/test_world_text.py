"""The released code's readings of simulator text (docs/released-code.md#a4, B9.9)."""

from __future__ import annotations

from swiftsage.rules.world import current_room, drop_option_letters, focus_targets


def test_current_room_reads_the_first_sentence_only() -> None:
    assert current_room("This room is called the kitchen. In it, you see: a bedroom door") == (
        "kitchen"
    )
    assert current_room("This room is called the green house. You see a kitchen.") == (
        "green house"
    )
    assert current_room("You are outside. This room is called the kitchen.") is None


def test_focus_targets_keep_the_released_quirks() -> None:
    task = (
        "Your task is to boil water. When you are done, focus on the water. "
        "Then focus on the green-blue paint, and focus on the animal with  longest life span."
    )
    assert focus_targets(task) == ["water", "green", "animal with  longest life span"]
    # case-sensitive: a capitalised "Focus on" is missed
    assert focus_targets("Focus on the animal with the longest life span.") == []
    # "the " inside a word is replaced too, then the ends are stripped
    assert focus_targets("focus on breathe air") == ["brea air"]


def test_drop_option_letters_only_for_unknown_substances() -> None:
    assert drop_option_letters("move unknown substance B to green box") == (
        "move unknown substance to green box"
    )
    assert drop_option_letters("pick up The Box") == "pick up The Box"
    # every space + capital goes, inside "The" too (B9.9)
    assert drop_option_letters("unknown substance B in The kitchen") == (
        "unknown substance inhe kitchen"
    )
