"""Golden run identities and artifact keys: every shipped experiment (each job of its sweep)
and every agent's default evaluation names the same run folder, Swift artifact and data
folders as ``tests/golden/identities.json``. Composition only; SWIFTSAGE_UPDATE_GOLDEN=1
rewrites the golden file."""

from __future__ import annotations

import itertools
import json
import os
from typing import Any

from hydra import compose, initialize_config_dir
from hydra.core.override_parser.overrides_parser import OverridesParser
from omegaconf import DictConfig

from helpers.paths import CONF, GOLDEN
from helpers.tiers import COMPOSES_EVERY_OPTION
from swiftsage.config.identity import run_identity
from swiftsage.config.paths import run_folder, swift_key
from swiftsage.config.run import RunConfig
from swiftsage.hashing import config_hash

pytestmark = COMPOSES_EVERY_OPTION  # every experiment's sweep, composed as run.py would
IDENTITIES = GOLDEN / "identities.json"
UPDATE = os.environ.get("SWIFTSAGE_UPDATE_GOLDEN") == "1"
# fixed roots, so that no SWIFTSAGE_ARTIFACTS / SWIFTSAGE_OUTPUTS of the machine leaks in
PATHS = ("paths.artifacts=ARTIFACTS", "paths.outputs=OUTPUTS")


def _compose(overrides: list[str]) -> DictConfig:
    """The config ``run.py`` composes, its ``hydra`` node (and sweep) included."""
    return compose("config", overrides=overrides, return_hydra_config=True)


def sweep_jobs(cfg: DictConfig) -> list[list[str]]:
    """The overrides each job of ``cfg``'s sweep adds (``[[]]``: no sweep, one job)."""
    params = cfg.hydra.sweeper.get("params") or {}
    parser = OverridesParser.create()
    axes = [
        [f"{key}={value}" for value in parser.parse_override(f"{key}={sweep}").sweep_iterator()]
        for key, sweep in params.items()
    ]
    return [list(job) for job in itertools.product(*axes)]


def keys_of(cfg: DictConfig) -> dict[str, Any]:
    """The run identity, its folder, and the artifact keys the run reads."""
    identity = run_identity(RunConfig.of(cfg))
    run = RunConfig.of(cfg)
    folder, digest = run_folder(run.outputs, run.agent.name, identity)
    assert digest == config_hash(identity)
    keys: dict[str, Any] = {"run_folder": str(folder), "identity": identity}
    uses_data = cfg.agent.uses_swift or "demos" in cfg.agent.get("parts", [])
    if uses_data:
        keys["data_folder"] = str(run.dataset)
        keys["trajectories_folder"] = str(run.trajectories)
    if cfg.agent.uses_swift:
        keys["swift_folder"] = str(run.swift)
        keys["swift_key"] = swift_key(run.model, run.trainer, run.dataset)
    return keys


def shipped_configs() -> dict[str, list[str]]:
    """Every experiment, and every agent's default ``recipe=evaluate``, by name."""
    configs = {
        f"experiment={path.stem}": [f"+experiment={path.stem}"]
        for path in sorted((CONF / "experiment").glob("*.yaml"))
    }
    for path in sorted((CONF / "agent").glob("*.yaml")):
        configs[f"agent={path.stem}"] = ["recipe=evaluate", f"agent={path.stem}"]
    return configs


def current_keys() -> dict[str, Any]:
    """``keys_of`` every shipped config and every job of its sweep, by label."""
    keys: dict[str, Any] = {}
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        for name, overrides in shipped_configs().items():
            base = _compose([*overrides, *PATHS])
            for job in sweep_jobs(base):
                cfg = _compose([*overrides, *PATHS, *job]) if job else base
                keys[" ".join([name, *job])] = keys_of(cfg)
    return keys


def test_run_identities_and_artifact_keys_match_the_golden_file():
    text = json.dumps(current_keys(), indent=1, sort_keys=True, default=str) + "\n"
    if UPDATE:
        IDENTITIES.write_text(text)
    assert text == IDENTITIES.read_text(), "a shipped config now names another run or artifact"


def test_the_golden_file_covers_every_sweep_job():
    golden = json.loads(IDENTITIES.read_text())
    assert {"experiment=ablation_k data.k=10", "experiment=ablation_llm llm=claude"} <= set(golden)
    assert "experiment=quickstart +quickstart=swiftsage" in golden
