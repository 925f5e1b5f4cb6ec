"""``python run.py recipe=train``: fine-tune Swift on the prepared dataset and export it."""

from __future__ import annotations

from pathlib import Path

from omegaconf import DictConfig

from swiftsage.swift.training import TrainResult, train_swift


def train(cfg: DictConfig, output_dir: Path, *, resume: bool = False) -> TrainResult:
    """Train (or reuse) the Swift that ``cfg`` describes and print where it is."""
    result = train_swift(cfg, output_dir, resume=resume)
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
