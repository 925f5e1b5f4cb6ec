"""The ``llm/`` options compose, build, read keys only from the environment and never leak them."""

from __future__ import annotations

import logging
from pathlib import Path

import pytest
from hydra.errors import ConfigCompositionException
from omegaconf import OmegaConf

from helpers.llm_server import Reply
from helpers.paths import CONF
from helpers.tiers import COMPOSES_EVERY_OPTION
from swiftsage.errors import ConfigError
from swiftsage.llm import LLM, MissingCredentials, ResponseCache, redact_secrets

OPTIONS = sorted(p.stem for p in (CONF / "llm").glob("*.yaml"))
KEYED = {"gpt4": "OPENAI_API_KEY", "gpt35": "OPENAI_API_KEY", "gpt4o": "OPENAI_API_KEY"}
KEYED["claude"] = "ANTHROPIC_API_KEY"
SECRET = "sk-test-SECRET-0123456789abcdef"


def test_the_issue_options_exist():
    assert set(OPTIONS) >= {"gpt4", "gpt35", "gpt4o", "claude", "ollama", "vllm", "smollm2_local"}


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", OPTIONS)
def test_every_llm_option_composes(compose_cfg, option):
    cfg = compose_cfg(f"llm={option}", "paths.artifacts=/tmp/a")
    assert cfg.llm.name == option
    assert cfg.llm.temperature == 0
    assert cfg.llm.cache and cfg.llm.cache_dir == "/tmp/a/llm_cache"
    assert cfg.llm.api_key_env == KEYED.get(option)


def test_the_default_is_the_papers_gpt4(compose_cfg):
    cfg = compose_cfg()
    assert cfg.llm.name == "gpt4" and cfg.llm.model.startswith("gpt-4")
    assert cfg.prompt.name == "sage_paper"


@pytest.mark.parametrize(
    "override", ["llm.temprature=0", "llm.max_tokens=many", "llm.budget.max_dollars=3"]
)
def test_llm_typos_fail_at_composition(compose_cfg, override):
    with pytest.raises(ConfigCompositionException):
        compose_cfg(override)


@COMPOSES_EVERY_OPTION
@pytest.mark.parametrize("option", sorted(KEYED))
def test_a_missing_key_fails_early_naming_the_variable(compose_run, monkeypatch, option):
    monkeypatch.delenv(KEYED[option], raising=False)
    cfg = compose_run(f"llm={option}")
    with pytest.raises(MissingCredentials, match=KEYED[option]) as info:
        LLM.from_config(cfg.llm)
    assert f"llm={option}" in str(info.value)


@pytest.mark.parametrize("option", ["ollama", "vllm", "smollm2_local"])
def test_local_options_need_no_key(compose_run, tmp_path, option):
    cfg = compose_run(f"llm={option}", f"paths.artifacts={tmp_path}")
    llm = LLM.from_config(cfg.llm)
    assert llm.model == cfg.llm.model
    assert llm.cache is not None and llm.cache.folder == tmp_path / "llm_cache"


def test_cache_false_disables_the_cache(compose_run, llm_server, tmp_path):
    cfg = compose_run(
        "llm=vllm",
        "llm.cache=false",
        f"llm.api_base={llm_server.base_url}",
        f"paths.artifacts={tmp_path}",
    )
    llm = LLM.from_config(cfg.llm)
    assert llm.cache is None
    messages = [{"role": "user", "content": "hi"}]
    llm.complete(messages)
    llm.complete(messages)
    assert llm_server.count == 2


def test_the_cache_refuses_the_package_folder():
    import swiftsage

    with pytest.raises(ConfigError, match="inside the swiftsage package"):
        ResponseCache(Path(swiftsage.__file__).parent / "cache")


def test_keys_are_sent_but_never_logged_cached_or_saved(
    compose_run, llm_server, tmp_path, monkeypatch, caplog
):
    monkeypatch.setenv("SWIFTSAGE_TEST_API_KEY", SECRET)
    cfg = compose_run(
        "llm=vllm",
        "llm.api_key_env=SWIFTSAGE_TEST_API_KEY",
        f"llm.api_base={llm_server.base_url}",
        f"paths.artifacts={tmp_path}",
    )
    caplog.set_level(logging.DEBUG)
    llm_server.script(Reply(status=500), Reply(text="fine"))
    llm = LLM.from_config(cfg.llm)
    assert llm.complete([{"role": "user", "content": "hi"}]).text == "fine"
    assert llm_server.request_headers[-1]["Authorization"] == f"Bearer {SECRET}"
    assert SECRET not in caplog.text
    assert SECRET not in repr(llm)
    cache_bytes = b"".join(p.read_bytes() for p in (tmp_path / "llm_cache").iterdir())
    assert SECRET.encode() not in cache_bytes
    saved = OmegaConf.to_yaml(OmegaConf.create(cfg.saved))  # redact_secrets of the config
    assert SECRET not in saved and "SWIFTSAGE_TEST_API_KEY" in saved


def test_redact_secrets_hides_keys_and_interpolated_values(monkeypatch):
    monkeypatch.setenv("MY_SERVICE_TOKEN", SECRET)
    cfg = OmegaConf.create(
        {
            "llm": {"api_key": "literal-key-value", "max_tokens": 512, "api_key_env": "X"},
            "logger": {"url": "https://x/?t=${oc.env:MY_SERVICE_TOKEN}", "token": None},
            "list": [{"password": "hunter2hunter2"}],
        }
    )
    clean = redact_secrets(cfg)
    assert clean["llm"] == {"api_key": "***", "max_tokens": 512, "api_key_env": "X"}
    assert clean["logger"] == {"url": "https://x/?t=***", "token": None}
    assert clean["list"] == [{"password": "***"}]
