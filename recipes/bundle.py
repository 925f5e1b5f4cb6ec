"""``python run.py recipe=bundle recipe.run=DIR``: one replayable archive of a run."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from swiftsage.config.run import RunConfig
from swiftsage.evaluate.reproduce.bundle import BundledRun, Manifest, saved_config, write_bundle


def bundle_run(folder: Path, target: Path) -> Manifest:
    """Bundle the run in ``folder`` into ``target``, as its saved config describes it."""
    saved = RunConfig.of(saved_config(folder))
    run = BundledRun(saved.agent, saved.llm, saved.model, saved.swift, saved.trajectories)
    return write_bundle(folder, target, run)


def bundle(cfg: DictConfig, output_dir: Path, *, run: str, out: str | None = None) -> Manifest:
    """Write ``<run>/bundle.tar.gz`` (or ``out``) and say what it holds."""
    target = Path(out) if out else Path(run) / "bundle.tar.gz"
    manifest = bundle_run(Path(run), target)
    print(
        f"\nbundle {target} ({target.stat().st_size:,} bytes): {manifest.episodes} episodes, "
        f"{manifest.responses} LLM responses, ScienceWorld {manifest.versions['scienceworld']}"
    )
    if manifest.missing_responses or manifest.uncached_calls:
        print(
            f"warning: {manifest.missing_responses} recorded call(s) have no cached response "
            f"and {manifest.uncached_calls} were never cached (sampled): the episodes that "
            "made them will not replay"
        )
    return manifest
