"""The released baselines' grounding and stop rules, as pure functions of strings.

``findValidActionNew`` (docs/released-code.md#f0, ``eval_utils.py:166-255``) turns predictions
into one action; the loop stop (F1) ends an episode that repeats itself. Every threshold
and matched string comes from :class:`~swiftsage.baselines.config.OriginalGroundingConfig`
and :class:`~swiftsage.baselines.config.LoopStopConfig`. "Is this prediction valid" is
:func:`swiftsage.env.grounding.is_valid`, with the released filters on top of it.

One difference cannot be reproduced: the released candidates are a Python set, so among
candidates of equal length its order (hash-seeded) broke ties; ours keep the simulator's
order.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from swiftsage.baselines.config import LoopStopConfig, Nearest, OriginalGroundingConfig
from swiftsage.rules.world import ROOMS

Embed = Callable[[Sequence[str]], np.ndarray]  # unit-length rows, one per text
_NOT_ALNUM = re.compile(r"[^A-Za-z0-9 ]+")


def flatten(text: str) -> str:
    """Newlines and tabs as spaces, nothing else changed (the released ``clean``)."""
    return text.replace("\n", " ").replace("\t", " ")


def loop_detected(recorded: Sequence[str], window: int, distinct: int) -> bool:
    """The last ``window`` recorded actions hold exactly ``distinct`` strings (F1)."""
    return len(recorded) >= window and len(set(recorded[-window:])) == distinct


@dataclass(frozen=True)
class CandidateFilter:
    """Which actions the released V' keeps, besides the simulator's own list (F0.1-2)."""

    cfg: OriginalGroundingConfig
    recent: frozenset[str]  # the last ``exclude_recent`` recorded actions
    seen: str  # look + " " + lowercased inventory, where focus objects must appear

    @classmethod
    def of(
        cls, cfg: OriginalGroundingConfig, recorded: Sequence[str], look: str, inventory: str
    ) -> CandidateFilter:
        recent = recorded[-cfg.exclude_recent :] if cfg.exclude_recent > 0 else ()
        return cls(cfg, frozenset(recent), look + " " + inventory.lower())

    @property
    def additions(self) -> tuple[str, ...]:
        """Actions V' holds even when the simulator does not list them."""
        return tuple(f"open door to {room}" for room in ROOMS) if self.cfg.open_doors else ()

    def excluded(self, action: str) -> str | None:
        """Why ``action`` is not in V' (``None``: it is kept)."""
        if action in self.recent:
            return "recent"
        if action.startswith("focus on ") and action.removeprefix("focus on ") in (
            *self.cfg.unfocusable, *ROOMS,
        ):  # fmt: skip
            return "focus on an unfocusable thing or a room"
        if self.cfg.door_filter and "door" in action and "open" not in action:
            return "door"
        if self.cfg.focus_filter and action.startswith("focus on") and not self._focus_seen(action):
            return "focus object not in sight"
        return None

    def _focus_seen(self, action: str) -> bool:
        """Every word left after deleting the ignored words is a substring of look+inventory."""
        ignored = "|".join(map(re.escape, self.cfg.focus_filter_ignored))
        remainder = re.sub(rf"\b(?:{ignored})\b", "", action, flags=re.IGNORECASE)
        return all(word in self.seen for word in remainder.split(" "))

    def candidates(self, valid: Sequence[str]) -> list[str]:
        """V': the simulator's list and the additions, filtered, in that order, once each."""
        return [a for a in dict.fromkeys([*valid, *self.additions]) if self.excluded(a) is None]

    def accepts(self, action: str, is_valid: Callable[[str], bool]) -> bool:
        """``action`` is in V': valid (or an addition) and not filtered out."""
        return self.excluded(action) is None and (action in self.additions or is_valid(action))

    def ground(
        self,
        predictions: Sequence[str],
        valid: Sequence[str],
        is_valid: Callable[[str], bool],
        embed: Embed | None = None,
    ) -> Grounded:
        """F0 over V' built from the simulator's ``valid`` list."""

        def accept(action: str) -> bool:
            return self.accepts(action, is_valid)

        return ground_released(predictions, self.candidates(valid), accept, self.cfg, embed)


@dataclass(frozen=True)
class Grounded:
    action: str
    how: str  # "prediction <i>", "shared words", "sentence similarity", "prediction 1 kept"


def rewrite(prediction: str, cfg: OriginalGroundingConfig) -> str:
    """A prediction as the released code tests it: ``rewrites`` applied, then stripped."""
    for old, new in cfg.rewrites.items():
        prediction = prediction.replace(old, new)
    return prediction.strip()


def first_accepted(
    predictions: Sequence[str], cfg: OriginalGroundingConfig, accept: Callable[[str], bool]
) -> tuple[int, str] | None:
    """The rank and rewritten form of the first of the first ``top_k`` predictions accepted."""
    for rank, prediction in enumerate(predictions[: cfg.top_k]):
        if accept(rewrite(prediction, cfg)):
            return rank, rewrite(prediction, cfg)
    return None


def by_shared_words(prediction: str, candidates: Sequence[str], sanitize: bool) -> Grounded:
    """The candidate sharing strictly the most space-separated words with ``prediction``
    (ties: the shorter, then the earlier); none shares a word: ``prediction`` itself.
    With ``sanitize`` the result keeps only letters, digits and spaces."""
    words = set(prediction.split(" "))
    best, best_shared = prediction, 0
    for candidate in sorted(candidates, key=len):
        shared = len(words & set(candidate.split(" ")))
        if shared > best_shared:
            best, best_shared = candidate, shared
    how = "shared words" if best_shared else "prediction 1 kept"
    return Grounded(_NOT_ALNUM.sub("", best) if sanitize else best, how)


def by_sentence_similarity(
    predictions: Sequence[str], candidates: Sequence[str], embed: Embed, top5_first: bool
) -> Grounded:
    """The candidate with the greatest summed cosine similarity to the first 5 predictions;
    with ``top5_first`` [Q-30], the first index numpy's ``argpartition`` puts in the top 5."""
    ordered = sorted(candidates, key=len)
    sums = (embed(ordered) @ embed(list(predictions[:5])).T).sum(axis=1)
    if top5_first:
        top = min(5, len(ordered))
        index = int(np.argpartition(sums, -top)[-top:][0])
    else:
        index = int(np.argmax(sums))
    return Grounded(ordered[index], "sentence similarity")


def ground_released(
    predictions: Sequence[str],
    candidates: Sequence[str],
    accept: Callable[[str], bool],
    cfg: OriginalGroundingConfig,
    embed: Embed | None = None,
) -> Grounded:
    """F0: the first accepted prediction, else the nearest candidate by ``cfg.nearest``."""
    if not predictions:
        raise ValueError("the released grounding needs at least one prediction")
    found = first_accepted(predictions, cfg, accept)
    if found is not None:
        return Grounded(found[1], f"prediction {found[0] + 1}")
    if cfg.nearest == Nearest.sentence_similarity and candidates:
        if embed is None:
            raise ValueError("grounding.nearest=sentence_similarity needs a sentence model")
        return by_sentence_similarity(predictions, candidates, embed, cfg.sentence_top5_first)
    return by_shared_words(predictions[0], candidates, cfg.sanitize)


class RecordedActions:
    """One episode's recorded actions as the released loops keep them: seeded with a
    placeholder, each executed action (and, for ReAct [Q-32], each thought) appended.

    They feed the grounding's last-N exclusion and the loop stop.
    """

    def __init__(
        self,
        grounding: OriginalGroundingConfig | None,
        loop_stop: LoopStopConfig | None,
        placeholder: str,
    ) -> None:
        self.grounding = grounding
        self.loop_stop = loop_stop
        self.placeholder = placeholder
        self.actions: list[str] = [placeholder]

    def start(self) -> None:
        self.actions = [self.placeholder]

    def record(self, action: str) -> None:
        self.actions.append(action)

    @property
    def turns(self) -> int:
        """Recorded turns so far, the placeholder not counted."""
        return len(self.actions) - 1

    def stop_reason(self) -> str | None:
        """Why the loop stop ends the episode now, if it does."""
        rule = self.loop_stop
        if rule is None or not loop_detected(self.actions, rule.window, rule.distinct):
            return None
        return f"loop: the last {rule.window} recorded actions hold {rule.distinct} strings"

    def filter(self, look: str, inventory: str) -> CandidateFilter:
        """The released V' rules in the state (``look``, ``inventory``) after these actions."""
        if self.grounding is None:
            raise ValueError("no released grounding is configured")
        return CandidateFilter.of(self.grounding, self.actions, look, inventory)
