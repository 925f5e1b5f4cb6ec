"""Shared fixtures: in-process Hydra composition and real ScienceWorld sessions."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator
from pathlib import Path

import pytest
from omegaconf import DictConfig

from helpers.llm_server import ScriptedLLMServer
from helpers.shipped import compose_config
from helpers.tiers import FastTierGuard, fast_test, mark_integration
from swiftsage.config.run import RunConfig
from swiftsage.env import EnvConfig, JvmOptions, ScienceWorldSession, jvm_options
from swiftsage.evaluate.config import EvalSettings

os.environ.setdefault("WANDB_MODE", "offline")
os.environ.setdefault("HF_HUB_OFFLINE", "1")

# the t5_tiny Swift the session's tests share: 16 optimizer steps of 8 examples, sources
# cut to 128 tokens, the dev loss measured every 4 steps
TINY_SWIFT = (
    "data=tiny", "model=t5_tiny", "trainer=cpu", "model.max_source_length=128",
    "model.train.effective_batch_size=8", "trainer.max_steps=16",
    "model.train.val_every_n_steps=4", "progress=false",
)  # fmt: skip

_GUARD = FastTierGuard()


@pytest.hookimpl(tryfirst=True)  # before `-m` selects by marker
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    mark_integration(items)


# A fast-tier test may not launch a JVM or another Python process, in its fixtures
# (whatever their scope) or its body: see tests/helpers/tiers.py.
@pytest.hookimpl(wrapper=True)
def pytest_runtest_setup(item: pytest.Item) -> Iterator[None]:
    with _GUARD.watching(fast_test(item)):
        return (yield)


@pytest.hookimpl(wrapper=True)
def pytest_runtest_call(item: pytest.Item) -> Iterator[None]:
    with _GUARD.watching(fast_test(item)):
        return (yield)


@pytest.hookimpl(wrapper=True)
def pytest_runtest_teardown(item: pytest.Item) -> Iterator[None]:
    with _GUARD.watching(fast_test(item)):
        return (yield)


@pytest.fixture(scope="session")
def compose_cfg() -> Callable[..., DictConfig]:
    """Compose the project's config in-process, as ``run.py`` would (each call gets its
    own copy; see ``helpers/shipped.py`` for what is composed once per session)."""
    return compose_config


@pytest.fixture(scope="session")
def compose_run(compose_cfg) -> Callable[..., RunConfig]:
    """Compose the project's config and convert its groups, as a recipe does."""

    def _compose_run(*overrides: str) -> RunConfig:
        return RunConfig.of(compose_cfg(*overrides))

    return _compose_run


@pytest.fixture(scope="session")
def settings_of(compose_run) -> Callable[..., EvalSettings]:
    """How the evaluator plays episodes under a config's ``eval/``, ``env/`` and agent."""

    def _settings(*overrides: str) -> EvalSettings:
        run = compose_run(*overrides)
        return run.eval.settings_for(run.env, run.agent)

    return _settings


@pytest.fixture(scope="session")
def env_config(compose_run) -> EnvConfig:
    """The shipped ``env/`` settings: the JVM options and pool sizes the CLI runs with."""
    return compose_run().env


@pytest.fixture(scope="session")
def jvm(env_config) -> JvmOptions:
    """How the shipped ``env/`` launches a simulator's JVM."""
    return jvm_options(env_config)


@pytest.fixture
def llm_server() -> Iterator[ScriptedLLMServer]:
    """A scripted OpenAI-compatible server on 127.0.0.1 (see ``tests/helpers/llm_server.py``)."""
    with ScriptedLLMServer() as server:
        yield server


@pytest.fixture(scope="session")
def session(jvm) -> Iterator[ScienceWorldSession]:
    """One real simulator shared by the tests that only load and step."""
    with ScienceWorldSession(jvm) as sw:
        yield sw


@pytest.fixture(scope="session")
def prepared_tiny(compose_cfg, tmp_path_factory) -> Path:
    """An artifacts folder holding the prepared data=tiny dataset (real simulator, ~30 s)."""
    from recipes.prepare import prepare_run

    artifacts = tmp_path_factory.mktemp("tiny-artifacts")
    prepare_run(RunConfig.of(compose_cfg("data=tiny", f"paths.artifacts={artifacts}",
                                         "progress=false")))  # fmt: skip
    return artifacts


@pytest.fixture(scope="session")
def trained_tiny_swift(compose_cfg, prepared_tiny, tmp_path_factory):
    """``(cfg, output_dir, TrainResult)`` of the ``TINY_SWIFT`` run on ``prepared_tiny``."""
    from recipes.train import train

    out = tmp_path_factory.mktemp("tiny-swift")
    cfg = compose_cfg("recipe=train", *TINY_SWIFT, "logger=csv", f"paths.artifacts={prepared_tiny}")
    return cfg, out, train(cfg, out)


@pytest.fixture(scope="session")
def tiny_stack(prepared_tiny, trained_tiny_swift) -> list[str]:
    """Overrides that select ``prepared_tiny`` and the Swift of ``trained_tiny_swift``."""
    return [*TINY_SWIFT, f"paths.artifacts={prepared_tiny}"]


@pytest.fixture(scope="session")
def oracle_test_run(compose_cfg, tmp_path_factory):
    """The runner's oracle on the first test variation of 4-2 (``eval=smoke``, one JVM):
    the ``EvalRun`` of its folder under a fresh outputs folder."""
    from recipes.evaluate import evaluate

    out = tmp_path_factory.mktemp("oracle-outputs")
    cfg = compose_cfg("recipe=evaluate", "agent=oracle", "eval=smoke", "eval.tasks=[4-2]",
                      "eval.variations_per_task=1", "env.num_workers=1", "logger=none",
                      f"paths.outputs={out}", "progress=false")  # fmt: skip
    return evaluate(cfg, out / "hydra")
