"""Checks a recipe runs before its first stage, for everything its stages will need: one
line per problem, each naming the fix, instead of a failure hours later."""

from __future__ import annotations

import os
import shutil
import tempfile
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path

from hydra.utils import instantiate

from swiftsage.config.run import RunConfig
from swiftsage.env.session import SPLITS
from swiftsage.errors import SwiftsageError
from swiftsage.llm.backend import LLM
from swiftsage.llm.config import BudgetConfig
from swiftsage.llm.credentials import read_api_key
from swiftsage.plan.estimates import is_paid, price_usd
from swiftsage.plan.stages import Stage
from swiftsage.swift.artifact import is_artifact
from swiftsage.tasks import resolve_tasks

Check = Callable[[RunConfig, Sequence[Stage]], list[str]]


class PreflightError(SwiftsageError):
    """What the run would trip over, one problem per line."""

    def __init__(self, problems: Sequence[str]) -> None:
        super().__init__("\n".join(problems))
        self.problems = list(problems)


def _problem(err: Exception) -> str:
    return str(err).strip().splitlines()[0]


def check_tasks(run: RunConfig, stages: Sequence[Stage]) -> list[str]:
    """Task ids, splits and step limits of the stages' ``data`` and ``eval``."""
    problems = []
    checks: list[tuple[str, Callable[[], object]]] = []
    if Stage.prepare in stages:
        checks.append(("data.tasks", lambda: resolve_tasks(run.data.tasks)))
        bad = sorted(set(run.data.splits) - set(SPLITS))
        if bad:
            problems.append(f"data.splits: unknown split(s) {bad}; choose from {', '.join(SPLITS)}")
    if Stage.evaluate in stages:
        checks += [
            ("eval.tasks", lambda: resolve_tasks(run.eval.tasks)),
            ("eval.episodes", lambda: resolve_tasks(list(run.eval.episodes or {}))),
            ("eval.step_limits", lambda: run.eval.limits_by_task()),
            ("step limit", lambda: run.eval.step_limit_for(run.agent)),
        ]
        if run.eval.split not in SPLITS:
            problems.append(
                f"unknown eval.split {run.eval.split!r}; choose from {', '.join(SPLITS)}"
            )
    for key, check in checks:
        try:
            check()
        except SwiftsageError as err:
            problems.append(f"{key}: {_problem(err)}")
    return problems


def check_java(run: RunConfig, stages: Sequence[Stage]) -> list[str]:
    """The simulator's JVM, for stages that play or replay episodes."""
    needs = Stage.evaluate in stages or (
        Stage.prepare in stages and not (run.dataset / "dataset").exists()
    )
    home = os.environ.get("JAVA_HOME")
    found = shutil.which("java") or (home and (Path(home) / "bin" / "java").exists())
    if needs and not found:
        return ["no Java found (ScienceWorld runs in a JVM): install a JDK ≥ 11 "
                "(`apt-get install default-jre-headless`) or set JAVA_HOME"]  # fmt: skip
    return []


def _unwritable(folder: Path, moved_by: str) -> str | None:
    """Why nothing can be written in ``folder`` (creating it), or ``None``."""
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder, prefix=".preflight-"):
            pass
    except OSError as err:
        return (
            f"cannot write {folder} ({_problem(err)}): make it writable, or move it with {moved_by}"
        )
    return None


def check_writable(run: RunConfig, stages: Sequence[Stage]) -> list[str]:
    """Outputs, artifacts and the LLM response cache the stages write to."""
    folders = [(run.outputs, "paths.outputs=<folder>"), (run.artifacts, "paths.artifacts=<folder>")]
    if Stage.evaluate in stages and run.agent.uses_llm and run.llm.cache:
        folders.append((Path(run.llm.cache_dir), "llm.cache_dir=<folder>"))
    return [p for p in (_unwritable(Path(f), key) for f, key in folders) if p is not None]


def check_device(run: RunConfig, stages: Sequence[Stage]) -> list[str]:
    """The accelerator, device count and precision the trainer asks for."""
    if Stage.train not in stages or (is_artifact(run.swift) and not run.force):
        return []
    import torch

    accelerator = str(run.trainer.get("accelerator", "auto"))
    precision = str(run.trainer.get("precision", "32-true"))
    if accelerator in ("gpu", "cuda") and not torch.cuda.is_available():
        return [f"trainer.accelerator={accelerator} (precision {precision}) but this machine has "
                "no CUDA GPU: train on the CPU with trainer=cpu"]  # fmt: skip
    devices = run.trainer.get("devices", 1)
    gpus = accelerator in ("gpu", "cuda") and isinstance(devices, int)
    if gpus and devices > torch.cuda.device_count():
        return [f"trainer.devices={devices} but this machine has "
                    f"{torch.cuda.device_count()} GPU(s): set trainer.devices"]  # fmt: skip
    if precision.startswith("16") and accelerator == "cpu":
        return [
            f"trainer.precision={precision} is not supported on the CPU: trainer.precision=32-true"
        ]
    return []


def check_models(run: RunConfig, stages: Sequence[Stage]) -> list[str]:
    """Checkpoints the stages load: a hub model offline must be in the local cache; an
    evaluation of a trained Swift needs it trained (or a train stage before it)."""
    needs_backbone = (Stage.train in stages and not is_artifact(run.swift)) or (
        Stage.evaluate in stages and run.agent.uses_swift and not run.model.trainable
    )
    problems = []
    if needs_backbone:
        why = instantiate(run.model.backbone).unavailable()
        if why:
            problems.append(f"model={run.model.name}: {why}")
    if (
        Stage.train in stages
        and Stage.prepare not in stages
        and not (run.dataset / "dataset").exists()
    ):
        problems.append(
            f"recipe=train needs the prepared dataset at {run.dataset}: prepare it with "
            f"`python run.py recipe=prepare data={run.data.name}`, or run recipe=pipeline"
        )
    evaluates_swift = Stage.evaluate in stages and run.agent.uses_swift and run.model.trainable
    if evaluates_swift and Stage.train not in stages and not is_artifact(run.swift):
        problems.append(
            f"agent={run.agent.name} needs a trained Swift at {run.swift}, which does not "
            f"exist: train it with `python run.py recipe=train data={run.data.name} "
            f"model={run.model.name}`, or run recipe=pipeline"
        )
    return problems


def _llm_needed(run: RunConfig, stages: Sequence[Stage]) -> bool:
    return Stage.evaluate in stages and run.agent.uses_llm and not run.llm.cache_only


def check_keys(run: RunConfig, stages: Sequence[Stage]) -> list[str]:
    """The API key of the LLM the evaluation calls is set."""
    if not _llm_needed(run, stages):
        return []
    try:
        read_api_key(run.llm.name, run.llm.model, run.llm.api_key_env)
    except SwiftsageError as err:
        return [_problem(err)]
    return []


def check_budget(run: RunConfig, stages: Sequence[Stage]) -> list[str]:
    """A dollar budget needs a model litellm can price."""
    budget = run.llm.budget
    if not _llm_needed(run, stages) or budget.max_usd is None:
        return []
    if price_usd(run.llm.model, 1000, 0.5) is None:
        return [f"llm.budget.max_usd={budget.max_usd} but litellm has no price for "
                f"{run.llm.model}: use llm.budget.max_tokens instead"]  # fmt: skip
    return []


def check_key_accepted(run: RunConfig, stages: Sequence[Stage]) -> list[str]:
    """One 1-token call (never cached, never budgeted) to the paid LLM the evaluation
    calls: a key the provider rejects fails here."""
    llm_cfg = run.llm
    if not _llm_needed(run, stages) or not is_paid(llm_cfg.model, llm_cfg.api_key_env):
        return []
    probe = replace(llm_cfg, cache=False, budget=BudgetConfig(), max_tokens=1,
                    retry=replace(llm_cfg.retry, max_retries=0))  # fmt: skip
    try:
        LLM.from_config(probe).complete([{"role": "user", "content": "Say OK."}])
    except SwiftsageError as err:
        return [
            f"llm={llm_cfg.name}: a 1-token test call failed ({_problem(err)}): check "
            f"{llm_cfg.api_key_env}, or skip this check with preflight.check_keys=false"
        ]
    return []


CHECKS: tuple[Check, ...] = (
    check_tasks, check_java, check_writable, check_device, check_models, check_keys,
    check_budget,
)  # fmt: skip


def preflight(run: RunConfig, stages: Sequence[Stage], *, call_llms: bool) -> None:
    """Run every check for ``stages``; raise :class:`PreflightError` listing every problem
    (``call_llms``: also make the 1-token call to each paid LLM, once the rest pass)."""
    problems = [problem for check in CHECKS for problem in check(run, stages)]
    if not problems and call_llms:
        problems = check_key_accepted(run, stages)
    if problems:
        raise PreflightError(problems)
