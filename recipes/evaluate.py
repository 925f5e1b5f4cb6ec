"""``python run.py recipe=evaluate agent=NAME``: play test episodes, then tables and plots."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from swiftsage.agents.factory import agent_factory
from swiftsage.evaluate.session import EvalRun, evaluate_agent
from swiftsage.evaluate.shards import Shard
from swiftsage.llm.credentials import redact_secrets


def run_identity(cfg: DictConfig) -> dict:
    """What makes two evaluation runs the same run (it names the run's folder)."""
    identity = {
        "agent": OmegaConf.to_container(cfg.agent, resolve=True),
        "eval": _without_shard(OmegaConf.to_container(cfg.eval, resolve=True)),
        "env": {"deterministic": cfg.env.deterministic},
    }
    if cfg.agent.uses_swift:
        identity["swift"] = {
            "model": OmegaConf.to_container(cfg.model, resolve=True),
            "data": OmegaConf.to_container(cfg.data, resolve=True, enum_to_str=True),
        }
    if cfg.agent.uses_llm:
        identity["llm"] = redact_secrets(cfg.llm)
        identity["prompt"] = OmegaConf.to_container(cfg.prompt, resolve=True)
    return identity


def _without_shard(eval_cfg: dict) -> dict:
    """The eval settings that name the run: every shard of a run shares its folder."""
    return {key: value for key, value in eval_cfg.items() if key != "shard"}


def evaluate(cfg: DictConfig, output_dir: Path) -> EvalRun:
    """Evaluate ``cfg.agent`` on ``cfg.eval``; rerunning the command resumes the run."""
    Shard.parse(cfg.eval.shard)  # a bad spec fails before any model loads
    make_agent, policy = agent_factory(cfg)
    run = evaluate_agent(cfg, make_agent, identity=run_identity(cfg), policy=policy)
    output_dir.mkdir(parents=True, exist_ok=True)
    (output_dir / "results.md").write_text(run.table)
    print(
        f"\n{run.summary.finished} episodes played, {run.summary.skipped} already done, "
        f"{run.summary.errors} failed: {run.folder}\n"
    )
    print(run.table)
    return run
