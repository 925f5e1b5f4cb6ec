"""``python run.py recipe=play eval.tasks=[4-2]``: play an episode yourself in the terminal.

The episode is the first of the protocol's (``eval/``) for the task that this run folder
has no record of yet; it is recorded as ``agent=human`` in an ordinary run folder
(``<outputs>/runs/human/<hash>``), with results and the explorer, so reports and bundles
take it like any agent's run.
"""

from __future__ import annotations

import json
from pathlib import Path

from omegaconf import DictConfig, OmegaConf

from swiftsage.config.assembly import eval_job
from swiftsage.config.run import RunConfig
from swiftsage.env.gym import ScienceWorldEnv
from swiftsage.errors import ConfigError
from swiftsage.evaluate.config import EvalConfig
from swiftsage.evaluate.play.evaluation import EvalRun, conclude_run
from swiftsage.evaluate.play.human import MODULE, HumanPlay, PromptTerminal, Terminal, human_record
from swiftsage.evaluate.play.records import (
    CONFIG_FILE,
    RECORDS_FILE,
    EpisodeLog,
    RunRecords,
    run_records,
)
from swiftsage.evaluate.play.runner import RunSummary
from swiftsage.evaluate.reproduce.provenance import record_provenance
from swiftsage.evaluate.results.sweep import RUN_POINTER
from swiftsage.tasks import TaskSpec, resolve_tasks


def as_human(cfg: DictConfig) -> DictConfig:
    """``cfg`` with ``agent=human``: recomposed from the command line's overrides when the
    command did not choose it (a recipe option cannot override another group)."""
    if cfg.agent.name == MODULE:
        return cfg
    from hydra import compose
    from hydra.core.global_hydra import GlobalHydra
    from hydra.core.hydra_config import HydraConfig

    if not GlobalHydra.instance().is_initialized():
        raise ConfigError("recipe=play records agent=human's episodes: compose with agent=human")
    overrides = list(HydraConfig.get().overrides.task)
    if any(o.split("=")[0].lstrip("+~") == "agent" for o in overrides):
        raise ConfigError("recipe=play is played by a person (agent=human): drop the agent= "
                          "override")  # fmt: skip
    return compose("config", overrides=[*overrides, "agent=human"])


def play_task(protocol: EvalConfig) -> TaskSpec:
    """The one task ``eval/`` names (``eval.tasks``, or the tasks of ``eval.episodes``)."""
    tasks = resolve_tasks(list(protocol.episodes) if protocol.episodes else protocol.tasks)
    if len(tasks) != 1:
        raise ConfigError(f"recipe=play plays one task, eval/ names {len(tasks)}: choose it "
                          "with eval.tasks=[ID], e.g. eval.tasks=[4-2]")  # fmt: skip
    return tasks[0]


def next_variation(protocol: EvalConfig, env: ScienceWorldEnv, played: set[int]) -> int:
    """The first of the protocol's variations of the task not played yet."""
    task = env.task.task_id
    listed = protocol.episodes.get(task) if protocol.episodes else None
    if listed is not None:
        outside = [v for v in listed if v not in env.variations]
        if outside:
            raise ConfigError(f"eval.episodes: {task} variations {outside} are not in the "
                              f"{protocol.split} split")  # fmt: skip
        chosen = [int(v) for v in listed]
    else:
        chosen = env.variations[: protocol.variations_per_task]
    left = [v for v in chosen if v not in played]
    if not left:
        raise ConfigError(f"every {protocol.split} variation of {task} this protocol plays "
                          f"({len(chosen)}) is already recorded; add variations with "
                          "eval.variations_per_task or eval.episodes")  # fmt: skip
    return left[0]


def play(cfg: DictConfig, output_dir: Path, terminal: Terminal | None = None) -> EvalRun | None:
    """Play one episode in the terminal and record it; ``None`` when no step was taken."""
    cfg = as_human(cfg)
    run = RunConfig.of(cfg)
    job = eval_job(run)
    settings = run.eval.settings_for(run.env, run.agent)
    task = play_task(run.eval)
    ours = (MODULE, job.digest)
    played_before = {key[1] for key in RunRecords(job.folder).finished() if key[2:] == ours}
    with ScienceWorldEnv(
        task.task_id, split=run.eval.split, simplifications=settings.simplifications,
        step_limit=settings.limit_for(task.task_id), deterministic=run.env.deterministic,
        resolve_ambiguity=settings.resolve_ambiguity, java_opts=run.env.java_opts,
    ) as env:  # fmt: skip
        variation = next_variation(run.eval, env, played_before)
        played = HumanPlay(env, variation, terminal or PromptTerminal()).run()
    if not played.steps:
        print("No action was taken: nothing recorded.")
        return None
    folder = job.folder
    folder.mkdir(parents=True, exist_ok=True)
    versions = record_provenance(folder, has_records=bool(run_records(folder)))
    (folder / CONFIG_FILE).write_text(OmegaConf.to_yaml(OmegaConf.create(job.config)))
    EpisodeLog(folder / RECORDS_FILE).append(
        human_record(played, task.task_id, variation, job.digest)
    )
    episodes = sorted(key[:2] for key in RunRecords(folder).finished() if key[2:] == ours)
    result = conclude_run(job, settings, episodes, RunSummary(planned=1, finished=1), versions)
    output_dir.mkdir(parents=True, exist_ok=True)
    (output_dir / "results.md").write_text(result.table)
    (output_dir / RUN_POINTER).write_text(json.dumps({"run": str(folder)}) + "\n")
    print(f"\nRecorded {task.task_id} variation {variation} (score {played.score}): {folder}")
    return result
