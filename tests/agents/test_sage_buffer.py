"""The Sage buffer of SwiftSage and Sage-only: skipping, failure counts, dropping, sending."""

from __future__ import annotations

from collections import deque

from swiftsage.agents.sage_buffer import SageBuffer
from swiftsage.env.view import EnvView
from swiftsage.phrases import PhraseMatcher

VIEW = EnvView("task", "obs", "look", "inv", 0, False, 0, ("teleport to kitchen", "look around"))


def buffer_of(*entries: str, max_failures: int = 2) -> SageBuffer:
    """A buffer holding ``entries`` as a grounding would leave them (no Sage is asked)."""
    buffer = SageBuffer(None, max_failures, PhraseMatcher(["can't"]))
    buffer.entries = deque(entries)
    return buffer


def test_invalid_entries_at_the_head_are_skipped_as_failures_and_reported_once() -> None:
    buffer = buffer_of("fly", "look around", "swim")
    assert buffer.prune(VIEW) == 1 and list(buffer.entries) == ["look around", "swim"]
    assert buffer.failures == 1
    assert buffer.pop(VIEW) == ("look around", {"buffer_event": "ran"})
    assert buffer.take_dropped() == {"buffer_dropped": ["fly"]}
    assert buffer.take_dropped() == {}


def test_the_limit_drops_the_rest_and_the_count_restarts_when_empty() -> None:
    buffer = buffer_of("fly", "swim", "look around")
    assert buffer.prune(VIEW) == 2 and not buffer and buffer.failures == 0
    assert buffer.take_dropped() == {"buffer_dropped": ["fly", "swim", "look around"]}


def test_an_observation_that_signals_an_exception_is_a_failure() -> None:
    buffer = buffer_of("look around", "look around")
    buffer.outcome("You can't do that.")
    assert buffer.failures == 1
    buffer.outcome("You see a kitchen.")
    assert buffer.failures == 0
    buffer.outcome("You can't do that.")
    buffer.outcome("You can't do that.")
    assert buffer.prune(VIEW) == 0 and not buffer  # two in a row: the buffer is dropped
    assert buffer.take_dropped() == {"buffer_dropped": ["look around", "look around"]}


def test_a_go_to_is_sent_as_the_teleport_the_simulator_accepts() -> None:
    buffer = buffer_of("go to kitchen")
    assert buffer.prune(VIEW) == 0
    sent = ("teleport to kitchen", {"buffer_event": "repaired", "buffer_from": "go to kitchen"})
    assert buffer.pop(VIEW) == sent and not buffer


def test_clear_forgets_the_episode() -> None:
    buffer = buffer_of("fly", "look around")
    buffer.prune(VIEW)
    buffer.clear()
    assert not buffer and buffer.failures == 0 and buffer.take_dropped() == {}
