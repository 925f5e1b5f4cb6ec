"""The released baselines' rules without an episode (docs/released-code.md#f0 to #f5): the
grounding's candidate set and picks, the loop stop, the length control, and the
``agent/rules`` presets, one rule per test."""

import numpy as np
import pytest
from hydra.errors import ConfigCompositionException
from hydra.utils import instantiate

from helpers.tiers import COMPOSES_EVERY_OPTION
from swiftsage.baselines.config import Nearest, OriginalGroundingConfig
from swiftsage.baselines.original import (
    CandidateFilter,
    RecordedActions,
    by_sentence_similarity,
    by_shared_words,
    flatten,
    ground_released,
    loop_detected,
)
from swiftsage.baselines.transcript import cut_demos, fit
from swiftsage.errors import ConfigError

LOOK = "This room is called the kitchen. In it, you see: a red apple, a stove, a table"
VALID = (
    "look around", "focus on red apple", "focus on stove", "focus on banana", "focus on agent",
    "focus on kitchen", "close door to hallway", "open door to hallway", "pick up red apple",
    "teleport to hallway", "move red apple to table", "focus on table in kitchen",
)  # fmt: skip


def _filter(recorded=("look around",), inventory="In your inventory: A Banana", **changes):
    cfg = OriginalGroundingConfig(**changes)
    return CandidateFilter.of(cfg, list(recorded), LOOK, inventory)


# -- F0.1-2: the candidate set V' --------------------------------------------------------------


def test_candidates_add_open_doors_and_drop_agent_air_and_room_focus():
    candidates = _filter().candidates(VALID)
    assert "open door to art studio" in candidates and "open door to green house" in candidates
    assert "focus on agent" not in candidates and "focus on kitchen" not in candidates
    assert _filter(open_doors=False).additions == ()


def test_candidates_exclude_the_last_three_recorded_actions_placeholder_included():
    assert "look around" not in _filter().candidates(VALID)  # the placeholder is recorded
    recorded = ["look around", "pick up red apple", "teleport to hallway", "focus on stove"]
    candidates = _filter(recorded).candidates(VALID)
    assert "look around" in candidates  # four actions ago: no longer excluded
    assert not {"pick up red apple", "teleport to hallway", "focus on stove"} & set(candidates)
    assert "pick up red apple" in _filter(recorded, exclude_recent=0).candidates(VALID)


def test_the_door_filter_keeps_only_actions_that_open_a_door():
    rules = _filter()
    assert rules.excluded("close door to hallway") == "door"
    assert rules.excluded("open door to hallway") is None
    assert _filter(door_filter=False).excluded("close door to hallway") is None


def test_the_focus_filter_wants_each_word_in_the_look_or_the_lowercased_inventory():
    rules = _filter()
    assert rules.excluded("focus on red apple") is None  # in the look
    assert rules.excluded("focus on banana") is None  # "A Banana" lowercased
    assert rules.excluded("focus on table in kitchen") is None  # "in" is ignored
    assert rules.excluded("focus on thermometer") == "focus object not in sight"
    assert rules.excluded("focus on red") is None  # a substring test, not a word test
    assert _filter(focus_filter=False).excluded("focus on thermometer") is None


def test_a_prediction_is_accepted_when_valid_or_added_and_not_filtered():
    rules = _filter()

    def valid(action):
        return action in VALID

    assert rules.accepts("pick up red apple", valid)
    assert rules.accepts("open door to workshop", valid)  # an addition, not in the list
    assert not rules.accepts("look around", valid)  # recent
    assert not rules.accepts("eat table", valid)  # not valid


# -- F0.3-4: the pick ----------------------------------------------------------------------------


def test_the_first_accepted_of_the_first_five_predictions_wins_after_the_rewrite():
    cfg = OriginalGroundingConfig()
    accepted = {"teleport to greenhouse", "pick up red apple"}
    predictions = ["fly", "teleport to green house ", "pick up red apple"]
    grounded = ground_released(predictions, [], accepted.__contains__, cfg)
    assert (grounded.action, grounded.how) == ("teleport to greenhouse", "prediction 2")
    late = ["pick it", "b", "c", "d", "e", "pick up red apple"]  # the sixth: never looked at
    assert ground_released(late, ["pick up red apple"], accepted.__contains__, cfg).how == (
        "shared words"
    )


def test_shared_words_wants_strictly_more_words_ties_go_to_the_shorter():
    candidates = ["move red apple to table", "pick up red apple", "eat red apple"]
    assert by_shared_words("grab the red apple", candidates, True).action == "eat red apple"
    assert by_shared_words("move apple to the table", candidates, True).action == (
        "move red apple to table"
    )


def test_shared_words_keeps_a_prediction_nothing_shares_a_word_with_sanitized():
    kept = by_shared_words("fly (quickly)!", ["look around"], sanitize=True)
    assert (kept.action, kept.how) == ("fly quickly", "prediction 1 kept")
    assert by_shared_words("fly (quickly)!", ["look around"], sanitize=False).action == (
        "fly (quickly)!"
    )


def _letters(texts):
    """A deterministic sentence vector: letter counts, unit length."""
    rows = np.array([[t.count(c) for c in "abcdefghijklmnopqrstuvwxyz "] for t in texts], float)
    return rows / np.linalg.norm(rows, axis=1, keepdims=True)


def test_sentence_similarity_sums_over_the_predictions_and_q30_is_a_flag():
    predictions = ["aaaa", "aaab"]
    candidates = ["a", "aa", "b", "ab", "abb", "bbbb", "abbbb"]
    best = by_sentence_similarity(predictions, candidates, _letters, top5_first=False)
    assert best.action in ("a", "aa")  # all a's: the greatest summed similarity
    quirk = by_sentence_similarity(predictions, candidates, _letters, top5_first=True)
    sums = (_letters(sorted(candidates, key=len)) @ _letters(predictions).T).sum(axis=1)
    top5 = {sorted(candidates, key=len)[i] for i in np.argsort(-sums)[:5]}
    assert quirk.action in top5 and quirk.action != best.action  # not the best
    cfg = OriginalGroundingConfig(nearest=Nearest.sentence_similarity)
    with pytest.raises(ValueError, match="sentence model"):
        ground_released(predictions, candidates, lambda a: False, cfg)


# -- F1: the loop stop and the recorded actions -----------------------------------------------


def test_the_loop_stop_wants_exactly_two_distinct_strings_in_the_last_five():
    assert loop_detected(["look around", "a", "look around", "a", "a"], 5, 2)
    assert loop_detected(["x", "y", "a", "b", "a", "b", "b"], 5, 2)  # only the last five count
    assert not loop_detected(["a", "a", "a", "a", "a"], 5, 2)  # one string: no stop
    assert not loop_detected(["a", "b", "a", "b"], 5, 2)  # fewer than five
    assert not loop_detected(["x", "a", "b", "a", "b"], 5, 2)  # three strings


def test_recorded_actions_start_with_the_placeholder():
    from swiftsage.baselines.config import LoopStopConfig

    recorded = RecordedActions(None, LoopStopConfig(), "look around")
    for action in ["teleport to kitchen", "look around", "teleport to kitchen"]:
        recorded.record(action)
        assert recorded.stop_reason() is None
    recorded.record("look around")  # with the placeholder: five actions, two strings
    assert recorded.turns == 4 and "loop" in recorded.stop_reason()
    recorded.start()
    assert recorded.actions == ["look around"] and recorded.stop_reason() is None
    assert RecordedActions(None, None, "x").stop_reason() is None


def test_flatten_is_the_released_clean():
    assert flatten("a\n\tb  c") == "a  b  c"


# -- F2: the length control ----------------------------------------------------------------------


def test_the_length_control_cuts_example_turns_then_episode_turns():
    def render(example_cut, episode_cut):
        return "E" * (3 - example_cut) + "G" * (4 - episode_cut)

    assert fit(render, (3, 4), (0, 0), 5, len) == (2, 0, "EGGGG")
    assert fit(render, (3, 4), (0, 0), 2, len) == (3, 2, "GG")
    assert fit(render, (3, 4), (1, 0), 6, len) == (1, 0, "EEGGGG")
    assert fit(render, (3, 4), (0, 0), 0, len) == (3, 4, "")  # nothing left: sent as it is


def test_cut_demos_drops_turns_from_the_first_demo_on():
    from swiftsage.baselines.demos import Demo
    from swiftsage.baselines.turns import Turn

    demos = [
        Demo("2-1", v, "t", tuple(Turn(action=str(i)) for i in range(2)), False) for v in (1, 2)
    ]
    kept = cut_demos(demos, 3)
    assert [[t.action for t in d.turns] for d in kept] == [[], ["1"]]


# -- the agent/rules presets -----------------------------------------------------------------


PRESETS = {
    "swift_only": ("swift_only_paper", "swift_only_original"),
    "saycan": ("saycan_paper", "saycan_original"),
    "react": ("react_paper", "react_original"),
    "reflexion": ("reflexion_paper", "reflexion_original"),
}


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize(("agent", "preset"), [(a, p) for a, ps in PRESETS.items() for p in ps])
def test_every_rules_preset_composes_and_builds(compose_cfg, agent, preset):
    cfg = compose_cfg(f"agent={agent}", f"agent/rules={preset}")
    assert cfg.agent.rules.name == preset and callable(instantiate(cfg.agent.build))
    if agent != "swift_only":
        assert cfg.prompt.name == preset  # each preset brings its prompt
    original = preset.endswith("original")
    assert (cfg.agent.step_limit, cfg.agent.resolve_ambiguity) == (
        (100, False) if original else (None, None)
    )
    assert (cfg.agent.rules.loop_stop is not None) == original


def limit_of(run) -> int:
    """The step limit a run's episodes get (the agent's own, else eval's)."""
    return run.eval.step_limit_for(run.agent)


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize(
    ("experiment", "preset"),
    [
        ("saycan_gpt4", "saycan_original"), ("saycan_chatgpt", "saycan_original"),
        ("react_gpt4", "react_original"), ("react_chatgpt", "react_original"),
        ("reflexion_gpt4", "reflexion_original"), ("reflexion_chatgpt", "reflexion_original"),
        ("swift_only", "swift_only_original"),
    ],
)  # fmt: skip
def test_the_baseline_experiments_use_the_released_rules(compose_run, experiment, preset):
    run = compose_run(f"+experiment={experiment}")
    assert run.agent.rules.name == preset and limit_of(run) == 100
    back = compose_run(
        f"+experiment={experiment}", f"agent/rules={preset[: -len('original')]}paper"
    )
    assert limit_of(back) == 300 and back.agent.rules.loop_stop is None


def test_the_context_window_follows_the_llm(compose_cfg):
    assert compose_cfg("+experiment=react_gpt4").prompt.length.context_tokens == 8192
    assert compose_cfg("+experiment=react_chatgpt").prompt.length.context_tokens == 4096
    assert compose_cfg("+experiment=react_gpt4", "llm=claude").prompt.length.context_tokens is None


def test_the_released_call_and_trial_values(compose_cfg):
    saycan = compose_cfg("+experiment=saycan_gpt4").prompt.call
    assert (saycan.samples, list(saycan.temperatures), saycan.max_tokens) == (5, [0.5], 50)
    assert list(saycan.stop) == ["\n"] and saycan.top_p == 1.0
    react = compose_cfg("+experiment=react_gpt4")
    assert (react.prompt.call.samples, list(react.prompt.call.temperatures)) == (1, [0.0])
    assert react.agent.rules.grounding.nearest == "shared_words"
    assert (react.agent.rules.max_turns, react.agent.rules.think_turns_count) == (200, True)
    reflexion = compose_cfg("+experiment=reflexion_gpt4")
    assert list(reflexion.prompt.call.temperatures) == [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
    assert (
        reflexion.prompt.call.min_chars == 5 and reflexion.prompt.reflection_call.max_tokens == 256
    )
    rules = reflexion.agent.rules
    assert (rules.max_trials, rules.memory_size, rules.success_score) == (10, 3, 100)


@pytest.mark.parametrize(
    ("override", "key", "value"),
    [
        ("agent.rules.grounding.exclude_recent=0", "exclude_recent", 0),
        ("agent.rules.grounding.nearest=shared_words", "nearest", "shared_words"),
        ("agent.rules.grounding.sentence_top5_first=false", "sentence_top5_first", False),
        ("agent.rules.grounding.focus_filter=false", "focus_filter", False),
    ],
)
def test_one_override_flips_one_rule(compose_cfg, override, key, value):
    base = compose_cfg("+experiment=saycan_gpt4")
    cfg = compose_cfg("+experiment=saycan_gpt4", override)
    changed = {
        k
        for k in base.agent.build.grounding
        if base.agent.build.grounding[k] != cfg.agent.build.grounding[k]
    }
    assert changed == {key} and cfg.agent.build.grounding[key] == value


def test_rule_flags_reach_the_agents(compose_run, settings_of):
    run = compose_run(
        "+experiment=react_gpt4",
        "agent.rules.loop_stop=null",
        "agent.rules.think_turns_count=false",
        "agent.rules.step_limit=null",
    )
    assert run.agent.build.loop_stop is None and run.agent.build.think_turns_count is False
    assert limit_of(run) == 300
    assert settings_of("+experiment=react_gpt4").resolve_ambiguity is False


@pytest.mark.parametrize(
    "override",
    ["agent.rules.grounding.nearest=sbert", "agent.rules.loop_stopp=null",
     "agent.rules.max_turns=many", "agent.rules.grounding.top_kk=3"],
)  # fmt: skip
def test_rule_typos_fail_at_composition(compose_cfg, override):
    with pytest.raises(ConfigCompositionException):
        compose_cfg("+experiment=react_gpt4", override)


def test_an_unknown_preset_lists_the_valid_ones(compose_cfg):
    from hydra.errors import MissingConfigException

    with pytest.raises(MissingConfigException, match="react_original"):
        compose_cfg("agent=react", "agent/rules=react_faithful")


def test_the_agent_step_limit_overrides_eval_and_is_checked(compose_run):
    assert limit_of(compose_run("agent=react", "eval.step_limit=40")) == 40
    assert limit_of(compose_run("agent=react", "agent.rules.step_limit=7")) == 7
    assert limit_of(compose_run("agent=swiftsage", "eval=smoke")) == 30  # no agent limit
    with pytest.raises(ConfigError, match=r"agent\.step_limit"):
        limit_of(compose_run("agent=react", "agent.rules.step_limit=0"))
