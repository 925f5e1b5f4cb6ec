"""The switch group's presets and every rule of switch=original compose; mistakes fail."""

from dataclasses import fields

import pytest
from hydra.errors import ConfigCompositionException
from omegaconf import OmegaConf

from helpers.tiers import COMPOSES_EVERY_OPTION
from swiftsage.agents.config import OriginalSwitchConfig
from swiftsage.config.identity import run_identity
from swiftsage.config.run import RunConfig
from swiftsage.rules.valid import FilterRules
from swiftsage.tasks import TASK_IDS

SCALARS = {
    f.name: f.type for f in fields(OriginalSwitchConfig) if f.type in ("int", "bool", "str | None")
}


def test_the_original_preset_holds_the_released_values(compose_cfg):
    rules = compose_cfg("switch=original").switch.original
    assert compose_cfg("switch=original").switch.policy == "original"
    assert (rules.max_consecutive_sage, rules.buffer_tries_per_step, rules.fallback_beams) == (
        2,
        2,
        3,
    )
    assert rules.failure_substrings == ["can't", "not", "doesn't"]
    assert rules.valid_filter.focus_overlap_exempt == [
        "4-4",
        "4-1",
        "4-2",
        "4-3",
        "7-1",
        "7-3",
        "7-2",
        "2-2",
    ]
    # the preset is the one source of these values: the schema holds none of them
    empty = OmegaConf.structured(OriginalSwitchConfig)
    assert all(OmegaConf.is_missing(empty, f.name) for f in fields(OriginalSwitchConfig)
               if f.name != "valid_filter")  # fmt: skip
    assert all(OmegaConf.is_missing(empty.valid_filter, f.name) for f in fields(FilterRules))
    assert compose_cfg().switch.original is None  # the paper's preset has none


def test_the_per_task_tables_name_known_tasks(compose_cfg):
    rules = compose_cfg("switch=original").switch.original
    tables = [*rules.focus_target_counts, *rules.valid_filter.focus_overlap_exempt,
              *rules.valid_filter.examine_overlap_exempt]  # fmt: skip
    assert set(tables) <= set(TASK_IDS)


@COMPOSES_EVERY_OPTION
def test_every_rule_overrides_alone(compose_cfg):
    values = {"int": ("7", 7), "bool": ("false", False), "str | None": ("some/model", "some/model")}
    overrides = {name: values[kind] for name, kind in SCALARS.items()}
    texts = [f"switch.original.{n}={text}" for n, (text, _) in overrides.items()]
    cfg = compose_cfg("switch=original", *texts)
    assert {n: cfg.switch.original[n] for n in overrides} == {
        n: v for n, (_, v) in overrides.items()
    }
    one = compose_cfg("switch=original", "switch.original.blind_trials=false").switch.original
    base = compose_cfg("switch=original").switch.original
    assert {k for k in base if base[k] != one[k]} == {"blind_trials"}


@COMPOSES_EVERY_OPTION
def test_every_filter_rule_composes(compose_cfg):
    names = [f.name for f in fields(FilterRules)]
    cfg = compose_cfg("switch=original", *(
        f"switch.original.valid_filter.{n}={'false' if f.type == 'bool' else '[]'}"
        for n, f in zip(names, fields(FilterRules), strict=True)
    ))  # fmt: skip
    assert all(cfg.switch.original.valid_filter[n] in ([], False) for n in names)


@pytest.mark.parametrize(
    "override",
    ["switch.policy=released", "switch.original.max_consecutive_sage=two",
     "switch.original.calm_windw=5", "switch.original.valid_filter.added=wait"],
)  # fmt: skip
def test_typos_and_wrong_types_fail_at_composition(compose_cfg, override):
    with pytest.raises(ConfigCompositionException):
        compose_cfg("switch=original", override)


def test_an_unknown_policy_names_the_valid_ones(compose_cfg):
    with pytest.raises(ConfigCompositionException) as err:
        compose_cfg("switch.policy=released")
    assert "paper" in str(err.value.__cause__) and "original" in str(err.value.__cause__)


def test_the_paper_experiments_use_the_released_presets(compose_cfg):
    for experiment in ("swiftsage_gpt4", "swiftsage_chatgpt"):
        cfg = compose_cfg(f"+experiment={experiment}")
        assert cfg.switch.policy == "original" and cfg.prompt.name == "sage_original"
        assert cfg.agent.stop.min_entries == 100 and cfg.agent.stop.zero_reward_window == 30
    back = compose_cfg("+experiment=swiftsage_gpt4", "switch=paper")
    assert back.switch.policy == "paper" and back.switch.original is None


@pytest.mark.parametrize(
    ("overrides", "validity"),
    [
        (("agent=swiftsage",), "accepted"),
        (("agent=swiftsage", "switch=original"), "listed"),
        (("agent=sage_only",), "accepted"),
        (("agent=swift_only",), "accepted"),
        (("agent=swift_only", "agent/rules=swift_only_original"), "listed"),
        (("agent=saycan", "agent/rules=saycan_original"), "listed"),
        (("agent=react", "agent/rules=react_original"), "listed"),
        (("agent=reflexion", "agent/rules=reflexion_original"), "listed"),
        (("agent=react", "agent/rules=react_original", "agent.validity=accepted"), "accepted"),
        (("agent=swiftsage", "switch=original", "agent.validity=accepted"), "accepted"),
        (("agent=react", "agent.validity=listed"), "listed"),
    ],
)
def test_validity_comes_from_the_preset_and_one_override_flips_it(compose_cfg, overrides, validity):
    agent = compose_cfg(*overrides).agent
    assert agent.validity == validity and agent.build.validity == validity


def test_validity_accepted_leaves_a_run_identity_as_it_was(compose_cfg):
    listed = run_identity(RunConfig.of(compose_cfg("agent=swiftsage", "switch=original")))["agent"]
    assert listed["validity"] == "listed" and listed["build"]["validity"] == "listed"
    accepted = compose_cfg("agent=swiftsage", "switch=original", "agent.validity=accepted")
    assert "validity" not in str(
        run_identity(RunConfig.of(accepted))["agent"]
    )  # the switch's proposal too
    react = compose_cfg("agent=react", "agent/rules=react_original", "agent.validity=accepted")
    assert "validity" not in str(run_identity(RunConfig.of(react))["agent"])
    assert "validity" not in str(run_identity(RunConfig.of(compose_cfg("agent=react")))["agent"])


def test_the_critical_confidence_is_off_in_every_preset_and_names_its_own_runs(compose_cfg):
    for switch in ("paper", "original"):
        assert compose_cfg("agent=swiftsage", f"switch={switch}").switch.critical_confidence is None
    plain = run_identity(RunConfig.of(compose_cfg("agent=swiftsage")))
    assert "critical_confidence" not in str(plain)  # runs made before the option keep their folder
    confident = compose_cfg("agent=swiftsage", "switch.critical_confidence=0.9")
    assert (
        run_identity(RunConfig.of(confident))["agent"]["build"]["switch"]["critical_confidence"]
        == 0.9
    )
