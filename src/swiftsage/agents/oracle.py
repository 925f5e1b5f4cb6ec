"""The oracle: replays the simulator's gold path (the upper bound and a harness check)."""

from __future__ import annotations

from collections.abc import Sequence

from swiftsage.agents.base import Decision, EpisodeInfo, NoSwift
from swiftsage.env.view import EnvView


class OracleAgent(NoSwift):
    needs_valid_actions = False
    needs_gold_path = True

    def __init__(self) -> None:
        self._plan: list[str] = []

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        if view.gold_actions is None:
            raise RuntimeError("the oracle needs the gold path: load with gold_path=True")
        self._plan = list(view.gold_actions)

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        # once the gold path is spent the task is done; waiting keeps the episode valid
        return Decision(self._plan.pop(0) if self._plan else "wait1", "oracle")
