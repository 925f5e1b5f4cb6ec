"""Swift alone: its best valid candidate each step, avoiding an immediate repeat."""

from __future__ import annotations

from collections.abc import Callable, Sequence

from swiftsage.agents.base import Decision, EpisodeInfo
from swiftsage.env.records import StepRecord
from swiftsage.evaluate.episode import EnvView, ground_go_to

ContextFn = Callable[[str, Sequence[StepRecord], str, str], str]


def start_step(view: EnvView) -> StepRecord:
    """The episode's start as step 0: v4 never shows step 0, only the steps after it."""
    return StepRecord("(start)", "", 0, 0, False, 0, "", view.look, view.inventory)


def is_valid(action: str, view: EnvView) -> bool:
    """Whether the simulator accepts ``action`` (or the ``teleport to`` it is sent as)."""
    return view.accepts(action) or view.accepts(ground_go_to(action, view))


class SwiftHistory:
    """The executed steps of the current episode, as Swift's context needs them."""

    def __init__(self, contexts: ContextFn) -> None:
        self.contexts = contexts
        self.task = ""
        self.executed: list[StepRecord] = []

    def start(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.task = episode.task_description
        self.executed = [start_step(view)]

    def observe(self, view: EnvView) -> None:
        """Add the step that led to ``view``."""
        if view.step is not None:
            self.executed.append(view.step)

    def context(self, view: EnvView) -> str:
        return self.contexts(self.task, self.executed, view.look, view.inventory)

    @property
    def last_action(self) -> str | None:
        return self.executed[-1].action if len(self.executed) > 1 else None


def best_candidate(candidates: Sequence[str], view: EnvView, avoid: str | None) -> str | None:
    """The first valid candidate that is not ``avoid``; ``None`` when none is valid."""
    return next((c for c in candidates if c != avoid and is_valid(c, view)), None)


class SwiftOnlyAgent:
    needs_valid_actions = True
    needs_gold_path = False

    def __init__(self, contexts: ContextFn, avoid_repeats: bool = True) -> None:
        self.history = SwiftHistory(contexts)
        self.avoid_repeats = avoid_repeats

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.history.start(episode, view)

    def observe(self, view: EnvView) -> str | None:
        self.history.observe(view)
        return self.history.context(view)

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        candidates = list(candidates or ())
        avoid = self.history.last_action if self.avoid_repeats else None
        choice = best_candidate(candidates, view, avoid)
        fallback = next((c for c in candidates if c != avoid), candidates[0] if candidates else "")
        return Decision(
            choice or fallback or "look around", "swift", info={"valid": choice is not None}
        )
