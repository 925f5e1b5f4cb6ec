"""Uniform over the currently valid actions (a floor for every table)."""

from __future__ import annotations

import random
from collections.abc import Sequence

from swiftsage.agents.base import Decision, EpisodeInfo, NoSwift
from swiftsage.env import LOOK_AROUND
from swiftsage.env.view import EnvView


class RandomAgent(NoSwift):
    needs_valid_actions = True
    needs_gold_path = False

    def __init__(self) -> None:
        self._rng = random.Random(0)

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self._rng = random.Random(episode.seed)

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        return Decision(self._rng.choice(sorted(view.valid_actions or (LOOK_AROUND,))), "random")
