"""A run's identity: the settings that change what is played, which name its folder.

Two evaluations with the same identity are the same run, so a rerun resumes it. The
identity is computed from the typed config (:class:`~swiftsage.config.run.RunConfig`):
how results are computed and described, how calls are paced and which share of a run a
process plays are left out, and so are the keys added after runs existed, at the values
those runs played with (:mod:`swiftsage.config.added`). Identities are users' caches:
any change here re-runs their work, and ``tests/golden/identities.json`` pins them.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from omegaconf import OmegaConf

from swiftsage.config.added import without_added
from swiftsage.config.paths import run_folder
from swiftsage.config.run import RunConfig
from swiftsage.evaluate.config import EvalConfig
from swiftsage.llm.credentials import redact_secrets
from swiftsage.swift.config import ModelConfig

# how results are computed and described, or which share of the run a process plays (every
# shard of a run shares its folder), not how episodes are played
NOT_IDENTITY_KEYS = ("source", "notes", "published", "scoring", "metrics", "shard")


def plain(settings: Any, *, enum_to_str: bool = True) -> Any:
    """A schema object as plain containers; enums as their names, or (``enum_to_str=False``)
    as enum members, which a hash spells as ``str()`` does: ``agent`` and ``prompt`` have
    named their runs that way from the start."""
    node = OmegaConf.structured(settings)
    return OmegaConf.to_container(node, resolve=True, enum_to_str=enum_to_str)


def eval_identity(settings: EvalConfig) -> dict[str, Any]:
    """The ``eval`` settings that change what is played."""
    return without_added({k: v for k, v in plain(settings).items() if k not in NOT_IDENTITY_KEYS})


def agent_identity(settings: Any) -> dict[str, Any]:
    """``agent`` as it names a run: the validity in effect (``agent.validity``), without the
    presets' proposals of it (``agent.rules.validity``, ``switch.validity``)."""
    agent = plain(settings, enum_to_str=False)
    for node in (agent.get("rules"), agent.get("build", {}).get("switch")):
        if isinstance(node, dict):
            node.pop("validity", None)
    return without_added(agent)


def swift_identity(settings: ModelConfig) -> dict[str, Any]:
    """The ``model`` settings that change Swift's candidates. The runtime is left out for
    torch (runs made before it existed keep their folder); a CTranslate2 run is its own
    run, named by its compute type: quantised weights can rank candidates differently.
    How many threads compute them does not change what is played."""
    model = plain(settings)
    runtime, ct2 = model.pop("runtime"), model.pop("ct2")
    if runtime != "torch":
        model["runtime"] = {"engine": runtime, "compute_type": ct2["compute_type"]}
    return model


def run_identity(run: RunConfig) -> dict[str, Any]:
    """What makes two evaluation runs the same run (it names the run's folder)."""
    identity: dict[str, Any] = {
        "agent": agent_identity(run.agent),
        "eval": eval_identity(run.eval),
        "env": {"deterministic": run.env.deterministic},
    }
    if run.agent.uses_swift:
        identity["swift"] = {
            "model": swift_identity(run.model),
            "data": without_added(plain(run.data)),
        }
    if run.agent.uses_llm:
        # how calls are paced does not change what is played
        llm = redact_secrets(plain(run.llm))
        identity["llm"] = {k: v for k, v in llm.items() if k != "rate_limit"}
        identity["prompt"] = without_added(plain(run.prompt, enum_to_str=False))
    return identity


def eval_folder(run: RunConfig) -> Path:
    """The folder of the evaluation ``run`` describes: ``<outputs>/runs/<agent>/<hash>``."""
    folder, _ = run_folder(run.outputs, run.agent.name, run_identity(run))
    return folder
