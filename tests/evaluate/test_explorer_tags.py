"""The explorer's failure-tag rules, each on records built to fire it and records that don't."""

from __future__ import annotations

from dataclasses import replace

import pytest
from hydra.errors import ConfigCompositionException

from helpers.shipped import shipped
from swiftsage.evaluate.explorer import TagRules, episode_tags
from swiftsage.evaluate.play.records import EpisodeRecord, StepLog, TrialRecord

REJECTED = "No known action matches that input."


def step(action: str, score: int = 0, reward: int = 0, obs: str = "ok", **info) -> StepLog:
    return StepLog(action, action, obs, score, reward, "swift", info=info)


def record(steps, status="finished", score=None, **extra) -> EpisodeRecord:
    final = score if score is not None else (steps[-1].score if steps else 0)
    return EpisodeRecord("4-2", 1, "swiftsage", "h", status, final, tuple(steps), **extra)


def tags(rec: EpisodeRecord, **rules) -> dict[str, tuple[int | None, str]]:
    shipped_rules = TagRules.from_config(shipped().explorer, step_limit=300)
    found = episode_tags(rec, replace(shipped_rules, **rules))
    return {t.name: (t.step, t.detail) for t in found}


def test_a_negative_score_is_a_fatal_focus_at_its_step():
    rec = record([step("go to kitchen", 8, 8), step("focus on chair", -100, -108)], score=8)
    assert tags(rec)["fatal_focus"] == (2, "score -100 after 'focus on chair'")
    assert "fatal_focus" not in tags(record([step("focus on apple", 100, 100)]))


def test_a_loop_is_a_short_cycle_repeated_without_reward():
    same = [step("look around")] * 3
    assert tags(record([step("go to kitchen", 8, 8), *same]))["loop"] == (2, "look around ×3")
    assert "loop" not in tags(record([step("look around")] * 2))
    pair = [step("open door"), step("close door")] * 3
    assert tags(record(pair))["loop"] == (1, "open door → close door ×3")
    assert "loop" not in tags(record(pair), loop_max_period=1)
    assert "loop" in tags(record(pair[:4]), loop_min_repeats=2)


def test_a_repeat_that_earns_a_reward_breaks_the_loop():
    steps = [step("look around"), step("look around", 5, 5), step("look around", 5)]
    assert "loop" not in tags(record(steps))


def test_an_invalid_streak_counts_consecutive_rejected_actions():
    bad = step("fly", obs=REJECTED)
    rec = record([step("look around"), bad, bad, bad])
    assert tags(rec)["invalid_streak"][0] == 2
    broken = record([bad, bad, step("look around"), bad, bad])
    assert "invalid_streak" not in tags(broken)
    assert "invalid_streak" in tags(broken, invalid_streak=2)
    assert "invalid_streak" not in tags(rec, invalid_phrases=("Unknown action",))


def test_the_step_limit_tag_needs_the_whole_limit_and_no_success():
    played = [step(f"a{i}", 10 * i, 10) for i in range(5)]
    assert tags(record(played), step_limit=5)["step_limit"] == (5, "5 steps played at score 40")
    assert "step_limit" not in tags(record(played), step_limit=6)
    solved = [*played[:4], step("focus on x", 100, 60)]
    assert "step_limit" not in tags(record(solved), step_limit=5)


def test_the_step_limit_is_checked_per_trial():
    steps = [step(f"a{i}", 0) for i in range(6)]
    trials = (TrialRecord(0, 2), TrialRecord(0, 4))
    rec = record(steps, trials=trials)
    assert tags(rec, step_limit=4)["step_limit"] == (6, "4 steps played at score 0 (trial 2)")
    assert "step_limit" not in tags(rec, step_limit=5)


def test_a_budget_stop_is_read_from_the_error_or_the_end_reason():
    err = record([step("look around")], status="error", error="BudgetExceeded: 60 tokens")
    found = tags(err)
    assert found["budget_stop"] == (None, "BudgetExceeded: 60 tokens") and "error" in found
    ended = record([step("look around")], end_reason="the token budget of the episode is spent")
    assert set(tags(ended)) == {"budget_stop"}
    assert "budget_stop" not in tags(record([step("look around")], end_reason="done"))


def test_an_answered_ambiguity_and_an_error_are_tagged():
    asked = step("pick up substance", ambiguity="Ambiguous request: …", ambiguity_choice="0")
    assert tags(record([step("look around"), asked]))["ambiguity"][0] == 2
    failed = record([], status="error", error="Traceback …\nRuntimeError: the JVM died")
    assert tags(failed)["error"] == (None, "RuntimeError: the JVM died")
    assert tags(record([step("look around", 10, 10)])) == {}


def test_the_rules_come_from_the_explorer_config(compose_cfg):
    cfg = compose_cfg("explorer.invalid_streak=2", "explorer.loop_min_repeats=4")
    rules = TagRules.from_config(cfg.explorer, step_limit=cfg.eval.step_limit)
    assert (rules.invalid_streak, rules.loop_min_repeats, rules.step_limit) == (2, 4, 300)
    assert rules.invalid_phrases == ("No known action matches that input.",)
    with pytest.raises(ConfigCompositionException):
        compose_cfg("explorer.loop_repeats=3")
