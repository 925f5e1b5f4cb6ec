"""An episode that fails, in whichever phase, is recorded once as an error; the others go on.
An exhausted budget, wherever it is raised, stops the run the same way."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import pytest

from swiftsage.agents.base import Decision, EpisodeInfo, Retry
from swiftsage.env import open_pool
from swiftsage.env.view import EnvView
from swiftsage.evaluate.play.records import EpisodeLog, EpisodeRecord
from swiftsage.evaluate.play.runner import Evaluator
from swiftsage.llm.errors import BudgetExceeded

pytestmark = pytest.mark.integration  # a real pool of simulators

TASK = "4-2"
FAILS_IN = {0: "reset", 1: "observe", 2: "act", 3: "retry"}  # by variation
PLAYS = 4  # this variation's agent plays two steps, then ends its episode
OUT_OF_RANGE = 99_999  # the simulator refuses to load it


class FailsByVariation:
    """Raises in the phase :data:`FAILS_IN` names for its episode's variation."""

    needs_valid_actions = False
    needs_gold_path = False

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.phase = FAILS_IN.get(episode.variation)
        self.steps = 0
        self._fail_in("reset")

    def _fail_in(self, phase: str) -> None:
        if self.phase == phase:
            raise ValueError(f"boom in {phase}")

    def observe(self, view: EnvView) -> str | None:
        self._fail_in("observe")
        return None

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        self._fail_in("act")
        self.steps += 1
        if self.steps > 2:
            return Decision("", "scripted", end_episode="two looks are enough")
        return Decision("look around", "scripted")

    def retry(self, score: int) -> Retry | None:
        self._fail_in("retry")
        return None


class BrokeInObserve:
    """Variation 0's budget runs out while it observes: the run stops there."""

    needs_valid_actions = False
    needs_gold_path = False

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.variation = episode.variation

    def observe(self, view: EnvView) -> str | None:
        if self.variation == 0:
            raise BudgetExceeded("60 tokens of llm.budget.max_tokens=50", tokens=60, usd=0.0)
        return None

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        return Decision("look around", "scripted")


def test_a_failure_in_any_phase_is_recorded_once_and_the_others_go_on(
    tmp_path, env_config, settings_of
):
    path = tmp_path / "episodes.jsonl"
    seen: list[EpisodeRecord] = []
    episodes = [(TASK, v) for v in (*FAILS_IN, PLAYS, OUT_OF_RANGE)]
    settings = replace(settings_of("eval.step_limit=10"), batch_swift=True)
    with open_pool(env_config, workers=2, worlds_per_jvm=1) as pool:
        summary = Evaluator(
            pool, FailsByVariation, agent_name="failing", config_hash="h",
            episode_log=EpisodeLog(path), settings=settings,
            on_episode=seen.append, progress=False,
        ).run(episodes)  # fmt: skip
        stopped = Evaluator(
            pool, BrokeInObserve, agent_name="broke", config_hash="h",
            episode_log=EpisodeLog(path), settings=settings, progress=False,
        ).run([(TASK, 0), (TASK, 1), (TASK, 2)])  # fmt: skip
    records = list(EpisodeLog(path))
    failing = {r.variation: r for r in records if r.agent == "failing"}
    assert len(failing) == len(episodes) == len(seen) == len(records) - 1
    assert (summary.finished, summary.errors, summary.stopped) == (1, 5, None)
    for variation, phase in FAILS_IN.items():
        error = failing[variation].error
        assert failing[variation].status == "error"
        assert error.strip().splitlines()[-1] == f"ValueError: boom in {phase}"
    assert failing[OUT_OF_RANGE].status == "error"
    assert "exceeds the total number of variations" in failing[OUT_OF_RANGE].error
    played = failing[PLAYS]
    assert played.status == "finished" and [s.action for s in played.steps] == ["look around"] * 2
    assert played.trials[0].info["end_episode"] == "two looks are enough"
    assert failing[3].steps and failing[3].trials == ()  # its steps are kept with the error

    (broke,) = [r for r in records if r.agent == "broke"]  # the others go unrecorded
    assert stopped.stopped == "60 tokens of llm.budget.max_tokens=50"
    assert (stopped.finished, stopped.errors) == (0, 1)
    assert broke.variation == 0 and broke.error == f"BudgetExceeded: {stopped.stopped}"
