"""Config errors: one line each, naming the key as typed, with a "did you mean" for near
misses; unknown keys refused even with ``+``; schemas never offered as options; our own
``--help`` page."""

from __future__ import annotations

import pytest
from omegaconf import open_dict

from helpers.paths import CONF
from swiftsage.config.help import help_page
from swiftsage.config.overrides import group_options, override_problems
from swiftsage.config.run import RunConfig
from swiftsage.config.schema import GROUP_SCHEMAS
from swiftsage.errors import ConfigError


def problems(*overrides: str) -> list[str]:
    return override_problems(list(overrides), CONF)


@pytest.mark.parametrize("group", sorted(GROUP_SCHEMAS))
def test_an_added_key_is_refused_in_every_schema_typed_group(group):
    key = group.replace("/", ".")
    (problem,) = problems(f"+{key}.no_such_setting=3")
    assert problem.startswith(f"+{key}.no_such_setting: ")
    assert "`+` cannot add keys" in problem
    assert problems(f"{key}.no_such_setting=3")[0].startswith(f"{key}.no_such_setting: ")


def test_near_misses_get_a_suggestion_and_the_key_as_typed():
    assert problems("+eval.num_episode=3") == [
        "+eval.num_episode: eval has no key 'num_episode' (did you mean eval.episodes?) "
        "(a `+` cannot add keys to a schema-typed group)"
    ]
    (problem,) = problems("llm.budget.max_usd=1", "llm.budget.max_usdd=1")
    assert problem.startswith("llm.budget.max_usdd: llm.budget has no key 'max_usdd'")
    assert "did you mean llm.budget.max_usd?" in problem
    (problem,) = problems("agent=swiftsag")
    assert problem.startswith("agent=swiftsag: no such option (did you mean swiftsage?)")
    (problem,) = problems("+experiment=swiftsage_gpt")
    assert "+experiment=swiftsage_gpt: no such option (did you mean swiftsage_gpt4?)" in problem


def test_valid_overrides_pass():
    assert problems("eval.tasks=[4-2]", "eval.taks=[4-2]") == [
        "eval.taks: eval has no key 'taks' (did you mean eval.tasks?)"
    ]
    assert not problems(
        "agent=oracle,random", "eval.episodes.4-2=[1]", "eval.scoring.episode=strict",
        "agent.rules.max_turns=3", "trainer.max_steps=3", "paths.outputs=/tmp/x",
        "hydra.run.dir=x", "+experiment=quickstart", "llm.params.top_p=0.5",
    )  # fmt: skip


def test_schemas_are_no_options_of_their_groups():
    options = group_options(CONF)
    assert all(not o.endswith("schema") for names in options.values() for o in names)
    (problem,) = problems("agent=swiftsage_schema")
    assert "did you mean swiftsage?" in problem and "schema;" not in problem
    assert "schema" not in problem.split("choose from")[1]


def test_a_composed_group_with_an_added_key_is_refused(compose_cfg):
    cfg = compose_cfg()
    with open_dict(cfg.eval.scoring):
        cfg.eval.scoring.episod = "strict"  # as `+eval.scoring.episod=strict` adds it
    with pytest.raises(ConfigError, match=r"eval\.scoring\.episod \(did you mean episode\?\)"):
        RunConfig.of(cfg)


def test_the_step_limit_message_names_the_key_set(compose_run):
    run = compose_run("eval.step_limit=-5")
    with pytest.raises(ConfigError, match=r"^eval\.step_limit must be an integer ≥ 1, got -5$"):
        run.eval.step_limit_for(run.agent)


def test_the_help_page_lists_groups_experiments_and_common_overrides():
    page = help_page(CONF).replace("$$", "$")
    lines = page.splitlines()
    options = group_options(CONF)
    for group in ("agent", "llm", "eval", "model", "recipe", "trainer"):
        (line,) = [line for line in lines if line.split()[:1] == [group]]
        assert line.split(None, 1)[1] == ", ".join(options[group])
    for experiment in options["experiment"]:
        assert any(line.split()[:1] == [experiment] for line in lines)
    assert "schema" not in page and "recipe.dry_run=true" in page
    assert len(lines) < 60  # a page, not Hydra's 700 lines
