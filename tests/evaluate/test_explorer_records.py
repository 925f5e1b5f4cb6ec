"""What the records now carry for the explorer, for every agent: the simulator's ambiguity
answers, a budget stop, and how a buffered Sage action was sent."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import pytest

from swiftsage.agents.base import Decision, EpisodeInfo, NoSwift
from swiftsage.agents.sage_buffer import ground_buffered
from swiftsage.env import open_pool
from swiftsage.env.view import EnvView
from swiftsage.evaluate.explorer import TagRules, episode_tags
from swiftsage.evaluate.play.records import EpisodeLog
from swiftsage.evaluate.play.runner import Evaluator
from swiftsage.llm.errors import BudgetExceeded


class Scripted(NoSwift):
    """Plays a fixed list of actions; past its end, its LLM budget runs out."""

    needs_valid_actions = False
    needs_gold_path = False
    actions: tuple[str, ...] = ()

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        self.todo = list(self.actions)

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        if not self.todo:
            raise BudgetExceeded("60 tokens of llm.budget.max_tokens=50", tokens=60, usd=0.0)
        return Decision(self.todo.pop(0), "scripted")


class AmbiguousThenBroke(Scripted):
    actions = ("teleport to kitchen", "pick up substance")


@pytest.mark.integration
def test_ambiguity_answers_and_a_budget_stop_are_recorded(tmp_path, compose_run, env_config,
                                                          settings_of):  # fmt: skip
    log = EpisodeLog(tmp_path / "episodes.jsonl")
    settings = replace(settings_of("eval.step_limit=10"), batch_swift=True)
    with open_pool(env_config, workers=1, worlds_per_jvm=1) as pool:
        summary = Evaluator(
            pool, AmbiguousThenBroke, agent_name="scripted", config_hash="h", episode_log=log,
            settings=settings, progress=False,
        ).run([("1-1", 0)])  # fmt: skip
    assert summary.stopped and summary.errors == 1
    (record,) = list(EpisodeLog(tmp_path / "episodes.jsonl"))
    assert record.status == "error" and record.error.startswith("BudgetExceeded: 60 tokens")
    assert [s.action for s in record.steps] == list(AmbiguousThenBroke.actions)
    assert "ambiguity" not in record.steps[0].info
    asked = record.steps[1].info
    assert asked["ambiguity"].startswith("Ambiguous request") and asked["ambiguity_choice"] == "0"
    rules = TagRules.from_config(compose_run().explorer, step_limit=10)
    names = [t.name for t in episode_tags(record, rules)]
    assert names == ["budget_stop", "ambiguity", "error"]


def view_with(valid: tuple[str, ...]) -> EnvView:
    return EnvView("task", "obs", "look", "inv", 0, False, 0, valid)


def test_a_buffered_go_to_sent_as_teleport_is_marked_repaired():
    teleport = view_with(("teleport to kitchen", "look around"))
    assert ground_buffered("go to kitchen", teleport) == (
        "teleport to kitchen",
        {"buffer_event": "repaired", "buffer_from": "go to kitchen"},
    )
    assert ground_buffered("look around", teleport) == ("look around", {"buffer_event": "ran"})
