"""Sage's action buffer as SwiftSage and Sage-only run it (paper §3.4, appendix B.3).

Sage plans and grounds a buffer of actions (:meth:`SageBuffer.refill`); the agent sends
them one per step (:meth:`SageBuffer.pop`). An entry that is not valid when it comes up is
skipped and counts as a failure, as does an action whose observation signals an exception
(``switch.exception_phrases``); ``switch.max_buffer_failures`` failures in a row drop the
rest of the buffer (:meth:`SageBuffer.prune`). Entries removed unused are reported with
the next decision, as ``buffer_dropped``. The released code's buffer (``switch=original``)
follows other rules (:mod:`swiftsage.agents.original`).
"""

from __future__ import annotations

from collections import deque
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from swiftsage.env.grounding import Validity, ground_go_to, validity_test
from swiftsage.env.view import EnvView
from swiftsage.sage.memory import SageState
from swiftsage.sage.sage import Grounding, Plan, Sage


def ground_buffered(entry: str, view: EnvView) -> tuple[str, dict[str, str]]:
    """A buffered Sage action as sent (see :func:`ground_go_to`), with its ``buffer_event``
    (``ran``, or ``repaired`` and ``buffer_from`` when grounding changed it)."""
    action = ground_go_to(entry, view)
    if action == entry:
        return action, {"buffer_event": "ran"}
    return action, {"buffer_event": "repaired", "buffer_from": entry}


@dataclass(frozen=True)
class SageCall:
    """One consultation of Sage: its plan and the grounding that filled the buffer."""

    plan: Plan
    grounding: Grounding

    @property
    def llm_calls(self) -> tuple[dict[str, Any], ...]:
        """The usage records of the plan call and of every grounding call, in order."""
        return (self.plan.usage.to_dict(), *(u.to_dict() for u in self.grounding.usage))


class SageBuffer:
    """The buffered actions of one episode, their failure count, and what was dropped.

    ``sage`` plans and grounds (:class:`~swiftsage.sage.sage.Sage`); ``signals_exception``
    tells whether an observation reports a failed action; ``validity`` which entries are
    valid.
    """

    def __init__(
        self,
        sage: Sage,
        max_failures: int,
        signals_exception: Callable[[str], bool],
        validity: Validity = Validity.accepted,
    ) -> None:
        self.sage = sage
        self.max_failures = max_failures
        self.signals_exception = signals_exception
        self.validity = validity
        self.entries: deque[str] = deque()
        self.failures = 0  # consecutive failures of buffered actions
        self._dropped: list[str] = []  # entries removed since the last decision

    def __len__(self) -> int:
        return len(self.entries)

    def clear(self) -> None:
        """Empty the buffer for a new episode."""
        self.entries.clear()
        self.failures = 0
        self._dropped = []

    def refill(self, state: SageState) -> SageCall:
        """Ask Sage to plan and ground from ``state``; its actions replace the buffer."""
        plan = self.sage.plan(state)
        grounding = self.sage.ground(state, plan)
        self.entries = deque(grounding.actions)
        self.failures = 0
        return SageCall(plan, grounding)

    def outcome(self, observation: str) -> None:
        """Count the observation of a buffered action: a failure, or the count restarts."""
        self.failures = self.failures + 1 if self.signals_exception(observation) else 0

    def prune(self, view: EnvView) -> int:
        """Skip invalid entries at the head (each a failure) and drop the buffer at the
        limit; the count restarts once the buffer is empty. Returns how many were skipped."""
        skipped = 0
        valid = validity_test(self.validity, view)
        while self.entries and self.failures < self.max_failures and not valid(self.entries[0]):
            self._dropped.append(self.entries.popleft())
            skipped += 1
            self.failures += 1
        if self.failures >= self.max_failures:
            self._dropped += self.entries
            self.entries.clear()
        if not self.entries:
            self.failures = 0
        return skipped

    def pop(self, view: EnvView) -> tuple[str, dict[str, str]]:
        """The next entry as sent, with its ``buffer_event`` (:func:`ground_buffered`)."""
        return ground_buffered(self.entries.popleft(), view)

    def take_dropped(self) -> dict[str, list[str]]:
        """``buffer_dropped`` for a decision's info: the entries removed since the last
        call (nothing when none was)."""
        dropped, self._dropped = self._dropped, []
        return {"buffer_dropped": dropped} if dropped else {}
