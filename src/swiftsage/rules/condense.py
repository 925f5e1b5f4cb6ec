"""The released code's condensed histories for Sage's prompts (docs/released-code.md#c2, C2.1–C2.3,
C3.8): pure functions of the history lists (:class:`~swiftsage.rules.history.HistoryEntry`,
the seed entry at index 0 included, as the released lists hold it)."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

from swiftsage.rules.history import HistoryEntry, clean_history


@dataclass(frozen=True)
class PlanEntry:
    """One entry of the planning history: a step, a move (its observation only), or a
    note that the entry above stands for ``count`` more collapsed ones."""

    kind: Literal["step", "move", "repeat"]
    location: str | None = None
    action: str = ""
    observation: str = ""
    count: int = 0


@dataclass(frozen=True)
class GroundEntry:
    """One line of the grounding history: a formal step, or a repeat note."""

    kind: Literal["step", "repeat"]
    location: str | None = None
    formal: str = ""
    observation: str = ""
    count: int = 0


def _window_before(actions: Sequence[str], index: int, size: int, wraps: bool) -> Sequence[str]:
    """``actions[index - size : index]``; a negative start wraps as a Python slice does in
    the released code [Q-16] (usually an empty window) unless ``wraps`` is false."""
    start = index - size
    return actions[start:index] if wraps else actions[max(0, start) : index]


def plan_history(entries: Sequence[HistoryEntry], cfg: Any, *, lite: bool) -> list[PlanEntry]:
    """C2.1-C2.3 (``cfg``: ``prompt.original.plan``) on the history as Swift's cleaning
    left it; entry 0 is the seed and is skipped. The lite version keeps the last entries."""
    actions = [e.action for e in entries]
    collected: list[PlanEntry] = []
    seen: set[tuple[str | None, str]] = set()
    repeat = 0
    for j in range(1, len(entries)):
        entry, observation = entries[j], entries[j].observation
        if observation.startswith(tuple(cfg.move_prefixes)):
            for phrase in cfg.move_phrases:
                observation = observation.replace(phrase, cfg.move_phrase)
        if observation in cfg.skip_observations:
            continue
        key = (entry.location, observation)
        if key in seen:  # only lite entries are comparable, unless dedupe_full
            continue
        before = _window_before(actions, j, cfg.collapse_window, cfg.negative_window_wraps)
        after = actions[j + 1 : j + 1 + cfg.collapse_window]
        if actions[j] in before and actions[j] in after:
            repeat += 1
            continue
        if cfg.move_marker in observation:
            collected.append(PlanEntry("move", observation=observation))
        else:
            collected.append(PlanEntry("step", entry.location, entry.action, observation))
            if lite or cfg.dedupe_full:
                seen.add(key)
        if repeat > 0:
            collected.append(PlanEntry("repeat", count=repeat))
            repeat = 0
    kept = []
    for i, item in enumerate(collected):
        follows = collected[i + 1] if i + 1 < len(collected) else None
        if item.kind == "move" and follows is not None and follows.kind == "move":
            continue  # C2.2: the last of a run of moves stays
        old, new = cfg.substance.old, cfg.substance.new
        kept.append(
            PlanEntry(
                item.kind,
                item.location,
                item.action.replace(old, new),
                item.observation.replace(old, new),
                item.count,
            )
        )
    return kept[-cfg.lite_lines :] if lite else kept


def ground_history(
    entries: Sequence[HistoryEntry],
    formalize: Callable[[str], str | None],
    demo_text: str | None,
    cfg: Any,
    placeholder_observation: str,
) -> list[GroundEntry]:
    """C3.8 (``cfg``: ``prompt.original.ground``): the history cleaned with every score −1
    (go to → teleport to, open door and examine steps dropped), formalized, limited to the
    types found in ``demo_text`` (demonstration 1's lines; ``None``: no limit), collapsed,
    and cut to the last ``cfg.lines`` lines.

    An action with no formal form is left out (the released code raises there [Q-15]).
    """
    cleaned = clean_history(entries, [-1.0] * len(entries)).kept_entries
    actions = [e.action for e in cleaned]
    lines: list[GroundEntry] = []
    repeat = 0
    for index, entry in enumerate(cleaned):
        if entry.observation == placeholder_observation:
            continue
        formal = formalize(entry.action)
        if formal is None or "(" not in formal:
            continue
        type_name = formal[: formal.index("(")]
        if cfg.demo_types_only and demo_text is not None and type_name not in demo_text:
            continue
        before = actions[max(0, index - cfg.collapse_before) : index]
        after = actions[index + 1 : min(len(actions), index + 1 + cfg.collapse_after)]
        if index + 1 < len(actions) and entry.action in before and entry.action in after:
            repeat += 1
            continue
        lines.append(GroundEntry("step", entry.location, formal, entry.observation))
        if repeat > 0:
            lines.append(GroundEntry("repeat", count=repeat))
            repeat = 0
    return lines[-cfg.lines :] if cfg.lines else []
