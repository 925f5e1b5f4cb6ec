"""An agent that plays the valid action sharing the most words with its task.

It never consults Swift or an LLM: each step it scores the valid actions by the words they
share with the task description, leaves out the actions it took in its last ``memory``
steps, and breaks ties with a generator seeded per episode, so a run is reproducible.
"""

from __future__ import annotations

import random
import re
from collections import deque
from collections.abc import Sequence

from swiftsage.agents.base import Decision, EpisodeInfo, NoSwift
from swiftsage.env.view import EnvView

_WORD = re.compile(r"[a-z]+")


def words(text: str) -> set[str]:
    """The lower-case words of ``text``."""
    return set(_WORD.findall(text.lower()))


class KeywordAgent(NoSwift):
    """The valid action with the most task words, never one of its last ``memory``."""

    needs_valid_actions = True  # the evaluator lists the valid actions for this agent
    needs_gold_path = False

    def __init__(self, memory: int = 3, ignored: Sequence[str] = ()) -> None:
        self.memory = memory
        self.ignored = frozenset(ignored)
        self._task_words: set[str] = set()
        self._recent: deque[str] = deque(maxlen=memory)
        self._rng = random.Random(0)

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self._task_words = words(episode.task_description) - self.ignored
        self._recent = deque(maxlen=self.memory)
        self._rng = random.Random(episode.seed)

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        options = [a for a in sorted(view.valid_actions or ()) if a not in self._recent]
        if not options:
            return Decision("look around", "keyword", info={"shared_words": 0})
        shared = {a: len(words(a) & self._task_words) for a in options}
        best = max(shared.values())
        action = self._rng.choice([a for a in options if shared[a] == best])
        self._recent.append(action)
        return Decision(action, "keyword", info={"shared_words": best})
