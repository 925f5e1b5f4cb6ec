"""Every option of the data/ and env/ groups composes; mistakes fail at composition."""

import pytest
from hydra import compose, initialize_config_dir
from hydra.errors import ConfigCompositionException, MissingConfigException
from omegaconf import DictConfig, OmegaConf

from helpers.paths import CONF
from helpers.shipped import compose_config
from helpers.tiers import COMPOSES_EVERY_OPTION
from swiftsage.agents.config import AGENT_SCHEMAS, SwitchConfig
from swiftsage.config.identity import eval_folder, run_identity
from swiftsage.config.run import RunConfig
from swiftsage.data.config import DataConfig
from swiftsage.env.config import EnvConfig
from swiftsage.evaluate.config import EvalConfig, ExplorerConfig, ExportConfig
from swiftsage.swift.config import ModelConfig


def options(group: str) -> list[str]:
    return sorted(p.stem for p in (CONF / group).glob("*.yaml"))


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", options("data"))
def test_every_data_option_composes(compose_cfg, option):
    cfg = compose_cfg(f"data={option}")
    assert cfg.data.name == option
    assert cfg.data.k >= 1


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", options("env"))
def test_every_env_option_composes(compose_cfg, option):
    cfg = compose_cfg(f"env={option}")
    assert cfg.env.num_workers >= 1


def test_defaults_are_the_papers(compose_cfg):
    cfg = compose_cfg()
    assert cfg.data.k == 10 and cfg.data.format == "v4"
    assert cfg.data.simplifications == ""
    assert dict(cfg.data.splits) == {"train": None, "dev": 10}
    assert cfg.data.downsample.variation_caps["3-3"] == 100
    assert all(cfg.data.downsample.variation_caps[t] == 50 for t in ("9-1", "9-2", "10-2"))
    assert cfg.env.simplifications == "easy" and cfg.env.step_limit == 300


@pytest.mark.parametrize(
    "override",
    ["data.kk=3", "data.format=v5", "env.num_workers=two", "data.k=ten", "env.stepLimit=3"],
)
def test_typos_and_wrong_types_fail_at_composition(compose_cfg, override):
    with pytest.raises(ConfigCompositionException):
        compose_cfg(override)


def test_unknown_option_lists_the_available_ones(compose_cfg):
    with pytest.raises(MissingConfigException, match="paper"):
        compose_cfg("data=nope")


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", options("agent"))
def test_every_agent_option_composes_and_builds(compose_cfg, option):
    from hydra.utils import instantiate

    cfg = compose_cfg(f"agent={option}")
    assert cfg.agent.name == option
    assert callable(instantiate(cfg.agent.build))


@pytest.mark.parametrize(
    ("agent", "override", "named"),
    [
        ("swiftsage", "agent.stop.max_steps=many", "max_steps"),
        ("swiftsage", "agent.parts=[sagee]", "sagee"),
        ("reflexion", "agent.build.max_trials=two", "max_trials"),
        ("react", "agent.uses_llm=maybe", "uses_llm"),
        ("react", "agent/rules=saycan_paper", "SayCanRulesConfig"),
    ],
)
def test_the_agent_schemas_refuse_unknown_keys_and_wrong_types(compose_cfg, agent, override,
                                                               named):  # fmt: skip
    with pytest.raises(ConfigCompositionException) as err:
        compose_cfg(f"agent={agent}", override)
    assert named in f"{err.value} {err.value.__cause__}"


@pytest.mark.parametrize(
    ("group", "option", "settings", "named"),
    [
        ("agent", "swiftsage", "stop: {max_step: 5}", "max_step"),
        ("agent", "oracle", "parts: [sage]", "parts"),
        ("agent", "saycan", "rerankr: {device: cpu}", "rerankr"),
        ("agent", "react", "paper_rw: react_gpt4", "paper_rw"),
        ("model", "t5_tiny", "max_sorce_length: 128", "max_sorce_length"),
    ],
)
def test_a_misspelt_key_in_an_experiment_file_fails_at_composition(
    compose_cfg, tmp_path, group, option, settings, named
):
    (tmp_path / "experiment").mkdir()
    (tmp_path / "experiment" / "mine.yaml").write_text(
        f"# @package _global_\ndefaults:\n  - override /{group}: {option}\n"
        f"{group}: {{{settings}}}\n"
    )
    with pytest.raises(ConfigCompositionException, match=named):
        compose_cfg("+experiment=mine", f"hydra.searchpath=[file://{tmp_path}]")


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", options("switch"))
def test_every_switch_option_composes(compose_cfg, option):
    cfg = compose_cfg(f"switch={option}")
    assert cfg.switch.stuck_window >= 1 and cfg.switch.max_buffer_failures >= 1


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", options("eval"))
def test_every_eval_option_composes(compose_cfg, option):
    cfg = compose_cfg(f"eval={option}")
    assert cfg.eval.split in ("train", "dev", "test") and cfg.eval.step_limit >= 1


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", options("experiment"))
def test_every_experiment_composes(compose_cfg, option):
    cfg = compose_cfg(f"+experiment={option}")
    assert cfg.recipe._target_.startswith("recipes.")


def test_the_paper_protocol_is_the_default(compose_cfg):
    cfg = compose_cfg("+experiment=swiftsage_gpt4")
    assert (cfg.eval.split, cfg.eval.variations_per_task, cfg.eval.step_limit) == ("test", 10, 300)
    assert cfg.eval.simplifications == "easy" and cfg.llm.name == "gpt4"
    assert (cfg.switch.stuck_window, cfg.switch.max_buffer_failures) == (5, 2)
    assert cfg.agent.name == "swiftsage" and cfg.model.name == "flan_t5_large"


def test_a_command_line_choice_beats_the_experiments(compose_cfg):
    cfg = compose_cfg("+experiment=swiftsage_gpt4", "llm=claude", "model=swift_sw")
    assert cfg.llm.name == "claude" and cfg.model.name == "swift_sw"


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", options("agent/rules"))
def test_every_agent_rules_preset_composes_and_builds(compose_cfg, option):
    from hydra.utils import instantiate

    agent = option.rsplit("_", 1)[0]  # swift_only_original -> swift_only
    cfg = compose_cfg(f"agent={agent}", f"agent/rules={option}")
    assert cfg.agent.name == agent and cfg.agent.rules.name == option
    assert callable(instantiate(cfg.agent.build))


def held_values(node: DictConfig, path: str = "") -> list[str]:
    """The keys of a schema that hold a value (not ``MISSING``), nested schemas walked."""
    held = []
    for key in node:
        if OmegaConf.is_missing(node, key):
            continue
        child = node[key]
        if isinstance(child, DictConfig) and OmegaConf.get_type(child) not in (dict, None):
            held += held_values(child, f"{path}{key}.")
        else:
            held.append(f"{path}{key}")
    return held


# the defaults no YAML option sets: every task; no released rules under the paper's switch
SCHEMA_DEFAULTS = {DataConfig: ["tasks"], EvalConfig: ["tasks"], SwitchConfig: ["original"]}


@pytest.mark.parametrize(
    "schema",
    [EnvConfig, DataConfig, ModelConfig, EvalConfig, SwitchConfig, ExplorerConfig,
     ExportConfig, *AGENT_SCHEMAS.values()],
)  # fmt: skip
def test_a_value_the_yaml_sets_is_not_in_the_schema_too(schema):
    assert held_values(OmegaConf.structured(schema)) == SCHEMA_DEFAULTS.get(schema, [])


def test_a_config_saved_before_keys_were_added_reads_at_their_old_values(compose_cfg):
    saved = OmegaConf.to_container(
        compose_cfg("agent=swiftsage", "switch=original"), resolve=True, enum_to_str=True
    )
    for node, key in [
        (saved["agent"], "validity"), (saved["agent"]["build"], "validity"),
        (saved["agent"]["build"]["switch"], "validity"), (saved["switch"], "validity"),
        (saved["model"], "runtime"), (saved["model"], "ct2"), (saved["eval"], "published"),
        (saved["switch"], "critical_confidence"),
        (saved["agent"]["build"]["switch"], "critical_confidence"),
        (saved["data"], "variation_order"),
    ]:  # fmt: skip
        del node[key]
    run = RunConfig.of(OmegaConf.create(saved))
    assert run.agent.validity == "accepted" and run.switch.validity == "accepted"
    assert run.agent.build.validity == "accepted" and run.model.runtime == "torch"
    assert run.eval.published == []
    assert run.switch.critical_confidence is None
    assert run.agent.build.switch.critical_confidence is None
    assert run.data.variation_order == "first"


def test_a_spread_selection_names_its_own_dataset_and_runs(compose_cfg):
    """``data.variation_order=first`` (the presets') keeps every folder name it had before
    the key existed; ``spread`` is other data, so another dataset, Swift and run."""
    first = RunConfig.of(compose_cfg("agent=swift_only", "data=tiny"))
    spread = RunConfig.of(
        compose_cfg("agent=swift_only", "data=tiny", "data.variation_order=spread")
    )
    assert "variation_order" not in run_identity(first)["swift"]["data"]
    assert first.dataset != spread.dataset and first.swift != spread.swift
    assert eval_folder(first) != eval_folder(spread)
    with pytest.raises(ConfigCompositionException, match="variation_order"):
        compose_cfg("data.variation_order=middle")


@pytest.mark.parametrize(
    "overrides",
    [
        ("agent=swiftsage", "agent.stop.max_steps=7", "progress=false"),
        ("+experiment=swiftsage_gpt4", "eval.tasks=[4-2]", "llm.temperature=0.5"),
        ("recipe=train", "data=tiny", "model=t5_tiny", "trainer.max_steps=3"),
    ],
)
def test_the_shared_composition_is_hydras_own(overrides):
    """``compose_cfg`` composes the group choices once and applies the values to a copy:
    the result is the config Hydra composes from the whole command line."""
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        direct = compose("config", overrides=list(overrides))
    shared = compose_config(*overrides)
    assert OmegaConf.to_container(shared) == OmegaConf.to_container(direct)
    assert OmegaConf.get_type(shared.agent) is OmegaConf.get_type(direct.agent)
    with pytest.raises(ConfigCompositionException, match="max_stepz"):
        compose_config(*overrides[:1], "agent.stop.max_stepz=7")
