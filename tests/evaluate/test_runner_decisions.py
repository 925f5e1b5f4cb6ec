"""What the runner records of a decision: Swift's candidates, and an agent ending its episode."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import pytest

from swiftsage.agents.base import Decision, EpisodeInfo
from swiftsage.env import open_pool
from swiftsage.env.view import EnvView
from swiftsage.evaluate.play.records import EpisodeLog
from swiftsage.evaluate.play.runner import Evaluator
from swiftsage.swift.candidates import Candidates


class RankedProposer:
    """Ranks every context the same way (a real policy is not needed for the runner)."""

    def rank(self, contexts: Sequence[str], k: int | None = None) -> list[Candidates]:
        return [Candidates(["look around", "inventory"]) for _ in contexts]


class LookTwiceThenStop:
    needs_valid_actions = False
    needs_gold_path = False

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.steps = 0

    def observe(self, view: EnvView) -> str | None:
        return "context"

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        self.steps += 1
        if self.steps > 2:
            return Decision("", "swift", end_episode="two looks are enough")
        return Decision(candidates[0], "swift")


@pytest.mark.integration
def test_candidates_are_recorded_and_an_agent_can_end_its_episode(tmp_path, env_config,
                                                                  settings_of):  # fmt: skip
    log = EpisodeLog(tmp_path / "episodes.jsonl")
    settings = replace(settings_of(), batch_swift=True)
    with open_pool(env_config, workers=1, worlds_per_jvm=1) as pool:
        summary = Evaluator(
            pool, LookTwiceThenStop, agent_name="looker", config_hash="h", episode_log=log,
            settings=settings, policy=RankedProposer(), progress=False,
        ).run([("4-2", 0)])  # fmt: skip
    assert summary.finished == 1
    (record,) = list(EpisodeLog(tmp_path / "episodes.jsonl"))
    assert record.end_reason == "two looks are enough"
    assert [s.action for s in record.steps] == ["look around", "look around"]
    assert all(s.candidates == ("look around", "inventory") for s in record.steps)
    assert EpisodeLog(tmp_path / "episodes.jsonl").finished()[record.key] == record
