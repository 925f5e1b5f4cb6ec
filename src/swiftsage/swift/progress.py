"""Training's progress bar: one bar over the run's optimizer steps (``trainer.max_steps``).

Lightning's default bar counts the batches of each epoch and names the epoch against
``max_epochs`` (``Epoch 49/-2 … 11/6`` with ``max_steps`` training, gradient accumulation
and length-grouped batches); this one shows ``global_step / max_steps`` throughout.
"""

from __future__ import annotations

from typing import Any

from lightning import LightningModule, Trainer
from lightning.pytorch.callbacks import TQDMProgressBar


class StepProgressBar(TQDMProgressBar):
    """Optimizer steps done out of ``trainer.max_steps``, with the logged metrics."""

    def on_train_start(self, trainer: Trainer, *_: Any) -> None:
        self.train_progress_bar = self.init_train_tqdm()
        self.train_progress_bar.reset(total=trainer.max_steps)
        self.train_progress_bar.n = trainer.global_step  # a resumed run starts where it was
        self.train_progress_bar.set_description("train (optimizer steps)")

    def on_train_epoch_start(self, trainer: Trainer, *_: Any) -> None:
        """One bar for the whole run: an epoch does not reset it."""

    def on_train_batch_end(self, trainer: Trainer, pl_module: LightningModule, outputs: Any,
                           batch: Any, batch_idx: int) -> None:  # fmt: skip
        bar = self.train_progress_bar
        step = trainer.global_step
        if bar is not None and bar.n != step and self._should_update(step, bar.total):
            bar.n = step
            bar.set_postfix(self.get_metrics(trainer, pl_module), refresh=True)

    def on_train_epoch_end(self, trainer: Trainer, pl_module: LightningModule) -> None:
        if not self.train_progress_bar.disable:
            self.train_progress_bar.set_postfix(self.get_metrics(trainer, pl_module))
