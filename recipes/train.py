"""``python run.py recipe=train``: fine-tune Swift on the prepared dataset and export it."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from omegaconf import DictConfig

from swiftsage.config.run import RunConfig
from swiftsage.plan import Stage, begin
from swiftsage.swift.artifact import TrainResult, reuse_trained

if TYPE_CHECKING:
    from lightning import Callback


def train_run(run: RunConfig, output_dir: Path, *, resume: bool = False,
              callbacks: Sequence[Callback] = ()) -> TrainResult:  # fmt: skip
    """Train (or reuse) the Swift that ``run`` describes, on its prepared dataset; a reuse
    imports neither torch nor Lightning."""
    reused = reuse_trained(run.swift, force=run.force)
    if reused is not None:
        return reused
    from swiftsage.swift.training import train_swift

    return train_swift(
        run.model, run.data, run.dataset, run.swift, output_dir, trainer=run.trainer,
        logger=run.logger, config=run.saved, force=run.force, resume=resume, callbacks=callbacks,
    )  # fmt: skip


def train(cfg: DictConfig, output_dir: Path, *, resume: bool = False,
          dry_run: bool = False) -> TrainResult | None:  # fmt: skip
    """Train (or reuse) the Swift that ``cfg`` describes and print where it is (the plan
    and the checks first; ``dry_run``: only they)."""
    run = RunConfig.of(cfg)
    if not begin(run, "train", [Stage.train], dry_run=dry_run):
        return None
    result = train_run(run, output_dir, resume=resume)
    if result.path is None:
        print("\nfast_dev_run: nothing exported\n")
        return result
    meta = result.meta
    status = "trained" if result.trained else "already trained (force=true retrains)"
    print(f"\nSwift {status}: {result.path}")
    print(f"best dev loss {meta.best_val_loss} at step {meta.best_step} of {meta.global_step}")
    for lengths in meta.lengths:
        print(
            f"  {lengths['split']}: {lengths['examples']:,} examples, "
            f"{lengths['sources_truncated']:,} sources and {lengths['targets_truncated']:,} "
            f"targets truncated (longest {lengths['longest_source']} / "
            f"{lengths['longest_target']} tokens)"
        )
    return result
