"""The released code's history cleaning (``clean_history``, docs/released-code.md#b5 and #c3).

The released code rewrites its history lists in place every time it cleans them, so a
rewrite persists into every later use [Q-6]. :func:`clean_history` returns the rewritten
entries (to be kept by the caller, as the released lists were) and the indices that survive.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace


@dataclass(frozen=True)
class HistoryEntry:
    """One entry of the released code's history lists (the placeholder included)."""

    action: str
    observation: str
    score: float  # 0–1, as the released lists keep it; −1 marks "clean for grounding"
    reward: float
    location: str | None


@dataclass(frozen=True)
class CleanedHistory:
    entries: tuple[HistoryEntry, ...]  # every entry, rewritten: the caller keeps these
    kept: tuple[int, ...]  # indices of the entries that survive the cleaning

    @property
    def kept_entries(self) -> list[HistoryEntry]:
        return [self.entries[i] for i in self.kept]


def _rewrite(entry: HistoryEntry, old: str, new: str) -> HistoryEntry:
    return replace(
        entry,
        action=entry.action.replace(old, new),
        observation=entry.observation.replace(old, new),
    )


def clean_history(
    entries: Sequence[HistoryEntry], scores: Sequence[float] | None = None
) -> CleanedHistory:
    """Clean the history as the released code does before Swift (``scores`` = the real ones)
    and before grounding (``scores`` all −1; B5.1, C3.8).

    Per index, in order: an ``examine`` action is dropped; with score ≥ 0 a ``teleport to``
    action becomes ``go to`` (the word rewritten in its observation too); with score < 0 a
    ``go to`` action has every ``go`` turned into ``teleport`` and an ``open door`` action is
    dropped; with score ≥ 0 an action equal to one of the next two is dropped. The
    repeat test compares the rewritten entry with the next two *before* they are rewritten
    [Q-7].
    """
    rewritten = list(entries)
    scores = [e.score for e in entries] if scores is None else list(scores)
    if len(scores) != len(rewritten):
        raise ValueError(f"{len(scores)} scores for {len(rewritten)} history entries")
    dropped: set[int] = set()
    for i, score in enumerate(scores):
        if rewritten[i].action.startswith("examine"):
            dropped.add(i)
        if rewritten[i].action.startswith("teleport to") and score >= 0:
            rewritten[i] = _rewrite(rewritten[i], "teleport", "go")
        if rewritten[i].action.startswith("go to") and score < 0:
            rewritten[i] = _rewrite(rewritten[i], "go", "teleport")
        if rewritten[i].action.startswith("open door") and score < 0:
            dropped.add(i)
        following = {e.action for e in rewritten[i + 1 : i + 3]}
        if rewritten[i].action in following and score >= 0:
            dropped.add(i)
    kept = tuple(i for i in range(len(rewritten)) if i not in dropped)
    return CleanedHistory(tuple(rewritten), kept)
