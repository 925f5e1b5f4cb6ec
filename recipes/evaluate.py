"""``python run.py recipe=evaluate agent=NAME``: play test episodes, then tables and plots."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from omegaconf import DictConfig, OmegaConf

from swiftsage.agents.base import Agent
from swiftsage.agents.factory import agent_factory
from swiftsage.config.paths import run_folder
from swiftsage.config.run import RunConfig
from swiftsage.evaluate.session import EvalJob, EvalRun, evaluate_agent
from swiftsage.evaluate.shards import Shard
from swiftsage.evaluate.sweep import RUN_POINTER
from swiftsage.llm.credentials import redact_secrets

if TYPE_CHECKING:
    from swiftsage.swift.policy import SwiftPolicy

# how results are computed and described, or which share of the run a process plays (every
# shard of a run shares its folder), not how episodes are played
NOT_IDENTITY_KEYS = ("source", "notes", "scoring", "metrics", "shard")
# protocol keys that leave a run's identity unchanged at these values (runs made before
# the keys existed keep their folder)
NEUTRAL_VALUES = {"episodes": {}, "step_limits": {}, "limit_moves": True}


def eval_identity(eval_cfg: DictConfig) -> dict:
    """The ``eval`` settings that change what is played (older runs keep their folder)."""
    settings = OmegaConf.to_container(eval_cfg, resolve=True, enum_to_str=True)
    return {
        key: value
        for key, value in settings.items()
        if key not in NOT_IDENTITY_KEYS
        and not (key in NEUTRAL_VALUES and value == NEUTRAL_VALUES[key])
    }


# keys added after runs existed, at the values those runs played with: left out of the
# identity at these values, so the runs keep their folder
NEUTRAL_KEYS: dict[str, Any] = {
    "validity": "accepted",  # agent.validity (and agent.build.validity)
    "formal_keeps_spaces": False,  # prompt.original
    "formal_literals": {},  # prompt.original
}


def without_neutral(node: Any) -> Any:
    """``node`` (a plain container) without the :data:`NEUTRAL_KEYS` at their values."""
    if isinstance(node, dict):
        return {
            key: without_neutral(value)
            for key, value in node.items()
            if not (key in NEUTRAL_KEYS and value == NEUTRAL_KEYS[key])
        }
    if isinstance(node, list):
        return [without_neutral(value) for value in node]
    return node


def agent_identity(agent_cfg: DictConfig) -> dict:
    """``agent`` as it names a run: the validity in effect (``agent.validity``) without the
    presets' proposals of it (``agent.rules.validity``, ``switch.validity``), and without
    the :data:`NEUTRAL_KEYS`."""
    agent = OmegaConf.to_container(agent_cfg, resolve=True)
    assert isinstance(agent, dict)
    for node in (agent.get("rules"), agent.get("build", {}).get("switch")):
        if isinstance(node, dict):
            node.pop("validity", None)
    return without_neutral(agent)


def run_identity(cfg: DictConfig) -> dict:
    """What makes two evaluation runs the same run (it names the run's folder)."""
    identity = {
        "agent": agent_identity(cfg.agent),
        "eval": eval_identity(cfg.eval),
        "env": {"deterministic": cfg.env.deterministic},
    }
    if cfg.agent.uses_swift:
        identity["swift"] = {
            "model": OmegaConf.to_container(cfg.model, resolve=True),
            "data": OmegaConf.to_container(cfg.data, resolve=True, enum_to_str=True),
        }
    if cfg.agent.uses_llm:
        # how calls are paced does not change what is played
        identity["llm"] = {k: v for k, v in redact_secrets(cfg.llm).items() if k != "rate_limit"}
        identity["prompt"] = without_neutral(OmegaConf.to_container(cfg.prompt, resolve=True))
    return identity


def make_agents(run: RunConfig) -> tuple[Callable[[], Agent], SwiftPolicy | None]:
    """``(make_agent, swift_policy)`` for ``run.agent``; the policy is ``None`` for agents
    without Swift. The run-wide parts are built first: a missing key fails before Swift loads."""
    parts = run.parts().build(run.agent.parts)
    if not run.agent.uses_swift:
        return agent_factory(run.agent, parts), None
    from swiftsage.swift.policy import load_policy

    policy = load_policy(run.model, run.data, run.swift)
    return agent_factory(run.agent, parts, policy.contexts), policy


def eval_job(run: RunConfig, identity: dict) -> EvalJob:
    """The evaluation ``run`` describes, in the folder its ``identity`` names."""
    folder, _ = run_folder(run.outputs, run.agent.name, identity)
    return EvalJob(run.agent, run.eval, run.env, run.explorer, folder, run.runs, run.saved,
                   run.logger, run.progress)  # fmt: skip


def evaluate(cfg: DictConfig, output_dir: Path) -> EvalRun:
    """Evaluate ``cfg.agent`` on ``cfg.eval``; rerunning the command resumes the run."""
    typed = RunConfig.of(cfg)
    Shard.parse(typed.eval.shard)  # a bad spec fails before any model loads
    make_agent, policy = make_agents(typed)
    run = evaluate_agent(eval_job(typed, run_identity(cfg)), make_agent, policy=policy)
    output_dir.mkdir(parents=True, exist_ok=True)
    (output_dir / "results.md").write_text(run.table)
    (output_dir / RUN_POINTER).write_text(json.dumps({"run": str(run.folder)}) + "\n")
    print(
        f"\n{run.summary.finished} episodes played, {run.summary.skipped} already done, "
        f"{run.summary.errors} failed: {run.folder}\n"
    )
    print(run.table)
    return run
