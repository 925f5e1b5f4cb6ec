"""The released code's decisions between Swift and Sage (docs/released-code.md#b3, B7, B8, B11–B14).

Pure functions of the episode's counters, lists and strings. ``rules`` is the
``switch.original`` config (:class:`swiftsage.agents.config.OriginalSwitchConfig`);
``valid`` is the caller's test for "∈ V".
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

from swiftsage.rules.repair import try_to_replace
from swiftsage.rules.world import drop_option_letters

Valid = Callable[[str], bool]
FOCUS = "focus on"


def is_failure(observation: str, exact: Sequence[str], substrings: Sequence[str]) -> bool:
    """B12.5: an exact failure message, or any substring anywhere, case-sensitive, so
    ``not`` matches inside "nothing" and "cannot" [Q-14]."""
    return observation in exact or any(s in observation for s in substrings)


def required_focuses(counts: dict[str, int], task_id: str, task_description: str) -> int:
    """A4.3: the task's count from the table (1 when absent), or the number of times the
    description says ``focus``, whichever is larger (case-sensitive)."""
    return max(counts.get(task_id, 1), task_description.count("focus"))


def waits_again(step: int, actions: Sequence[str], looks: Sequence[str]) -> bool:
    """B3: one more ``wait`` after a single wait that left the room description unchanged."""
    return (
        step > 3
        and len(actions) >= 2
        and len(looks) >= 2
        and actions[-1] == "wait"
        and actions[-2] != "wait"
        and looks[-1] == looks[-2]
    )


def stagnated(rewards: Sequence[float], min_entries: int | None, window: int) -> bool:
    """B14.1: at least ``min_entries`` rewards (the placeholder counts) and the last
    ``window`` sum to 0; ``min_entries`` ``None`` turns the rule off."""
    return min_entries is not None and len(rewards) >= min_entries and sum(rewards[-window:]) == 0


def repair(action: str, valid: Valid, look: str, inventory: str, rules: Any) -> str:
    """:func:`~swiftsage.rules.repair.try_to_replace` with the ``rules``' quirk switches."""
    return try_to_replace(
        action, valid, look, inventory, container_slice=rules.pick_up_container_slice
    )


@dataclass(frozen=True)
class Forcing:
    sage: bool
    swift: bool
    reason: str | None  # the first forcing rule that fired


def force_flags(
    idle_iterations: int,
    failed_messages: int,
    sage_focused: bool,
    swift_focus_attempts: int,
    consecutive_sage: int,
    rules: Any,
) -> Forcing:
    """B7, in order: forcing Sage after a step-less iteration or repeated failures, after a
    Swift focus attempt before Sage has focused [Q-10]; then forcing Swift once Sage has
    been called ``max_consecutive_sage`` times in a row, which overrides both."""
    reason = None
    if idle_iterations >= rules.force_after_idle_iterations:
        reason = "force_idle"
    elif failed_messages >= rules.force_after_failures:
        reason = "force_failures"
    elif rules.force_sage_after_swift_focus and not sage_focused and swift_focus_attempts >= 1:
        reason = "force_focus"
    if consecutive_sage >= rules.max_consecutive_sage:
        return Forcing(False, True, "force_swift")
    return Forcing(reason is not None, False, reason)


@dataclass(frozen=True)
class Arbitration:
    """B8's outcome. ``source`` "sage": call Sage with ``action`` as the hint (``None``: no
    hint); otherwise ``action`` is Swift's (``None`` when it has none)."""

    source: Literal["swift", "fallback", "sage"]
    action: str | None
    reason: str | None
    top1: str | None  # the repaired top beam
    top1_ok: bool


@dataclass(frozen=True)
class History:
    """What arbitration reads of the episode (the released history lists)."""

    step: int  # recorded steps so far
    last_sage_step: int  # −1 before the first Sage call
    actions: Sequence[str]  # placeholder first, as compared
    rewards: Sequence[float]  # placeholder first


def arbitrate(
    beams: Sequence[str],
    history: History,
    focus_done: bool,
    valid: Valid,
    look: str,
    inventory: str,
    forcing: Forcing,
    rules: Any,
) -> Arbitration:
    """B8.2–B8.5: Swift's top beam (repaired) when it is valid and the episode is calm,
    Swift's top-3 non-focus fallback when Sage was just used or Swift is forced, else Sage."""
    beams = list(beams)
    if rules.drop_repeated_wait_beam and beams and history.actions[-1].startswith("wait"):
        beams = beams[1:] if beams[0].startswith("wait") else beams
    top1, ok = None, False
    if beams:
        top1 = repair(beams[0], valid, look, inventory, rules).strip()
        ok = not (top1.startswith(FOCUS) and focus_done) and valid(top1)
    since_sage = history.step - history.last_sage_step
    calm = (
        len(history.actions) < rules.calm_history
        or since_sage < rules.calm_since_sage
        or sum(history.rewards[-rules.calm_reward_window :]) > 0
        or top1 not in history.actions[-rules.calm_recent_actions :]
    )
    if ok and calm and not forcing.sage:
        return Arbitration("swift", top1, None, top1, ok)
    if ((not ok and since_sage <= rules.fallback_since_sage) or forcing.swift) and not forcing.sage:
        return Arbitration(
            "fallback",
            top_fallback(beams, valid, look, inventory, rules),
            forcing.reason or "top1_invalid",
            top1,
            ok,
        )
    reason = forcing.reason or ("not_calm" if ok else "top1_invalid")
    return Arbitration("sage", top1 if ok else None, reason, top1, ok)


def top_fallback(
    beams: Sequence[str], valid: Valid, look: str, inventory: str, rules: Any
) -> str | None:
    """B8.5 D2: the first valid of the first ``fallback_beams`` repaired non-focus beams,
    else the first of them (possibly invalid), else ``None``."""
    repaired = [repair(b, valid, look, inventory, rules) for b in beams if not b.startswith(FOCUS)]
    repaired = repaired[: rules.fallback_beams]
    return next((a for a in repaired if valid(a)), repaired[0] if repaired else None)


@dataclass(frozen=True)
class FocusGate:
    """B11's verdict on a focus action and the counters it updates."""

    allowed: bool
    sage_focused: bool
    swift_attempts: int
    reason: str | None = None  # why it was skipped


def gate_focus(
    action: str,
    focus_done: bool,
    sage_active: bool,
    sage_focused: bool,
    swift_attempts: int,
    targets: Sequence[str],
    rules: Any,
) -> FocusGate:
    """B11: skip a focus once the task's focuses are done; a focus while a Sage buffer is
    active marks Sage as having focused; until then a focus must name a focus target or be
    the ``focus_veto_attempts``-th attempt."""
    if not action.startswith(FOCUS):
        return FocusGate(True, sage_focused, swift_attempts)
    if focus_done:
        return FocusGate(False, sage_focused, swift_attempts, "focus_done")
    sage_focused = sage_focused or sage_active
    if sage_focused:
        return FocusGate(True, sage_focused, swift_attempts)
    swift_attempts += 1
    named = any(drop_option_letters(t) in drop_option_letters(action) for t in targets)
    if swift_attempts >= rules.focus_veto_attempts or named:
        return FocusGate(True, sage_focused, swift_attempts)
    return FocusGate(False, sage_focused, swift_attempts, "focus_vetoed")
