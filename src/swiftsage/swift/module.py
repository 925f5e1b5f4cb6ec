"""Swift's LightningModule: seq2seq cross-entropy on (context → next action) pairs."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from typing import Any

import torch
from lightning import LightningModule
from torch.optim import Optimizer
from torchmetrics.aggregation import MeanMetric
from transformers import PreTrainedModel

from swiftsage.swift.batching import LABEL_PAD

OptimizerFactory = Callable[[Iterable[torch.nn.Parameter]], Optimizer]
SchedulerFactory = Callable[[Optimizer], torch.optim.lr_scheduler.LRScheduler]


class SwiftModule(LightningModule):
    """Fine-tunes any ``transformers`` seq2seq model (``AutoModelForSeq2SeqLM``).

    ``optimizer`` and ``scheduler`` are factories (Hydra ``_partial_`` configs): the
    optimizer takes the parameters, the scheduler the optimizer and is stepped every
    optimizer step. Logs ``train/loss``, ``train/lr``, ``train/tokens_per_s`` (non-padding
    source and target tokens per second of wall time) and ``val/loss`` (mean over the dev
    set's target tokens).
    """

    def __init__(
        self,
        model: PreTrainedModel,
        optimizer: OptimizerFactory,
        scheduler: SchedulerFactory | None = None,
    ) -> None:
        super().__init__()
        self.model = model
        self.optimizer_factory = optimizer
        self.scheduler_factory = scheduler
        self.val_loss = MeanMetric()
        self._batch_start = 0.0

    def training_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> torch.Tensor:
        loss = self.model(**batch).loss
        self.log("train/loss", loss, prog_bar=True, batch_size=batch["input_ids"].shape[0])
        return loss

    def on_train_batch_start(self, batch: Any, batch_idx: int) -> None:
        self._batch_start = time.perf_counter()

    def on_train_batch_end(
        self, outputs: Any, batch: dict[str, torch.Tensor], batch_idx: int
    ) -> None:
        elapsed = max(time.perf_counter() - self._batch_start, 1e-9)
        tokens = batch["attention_mask"].sum() + (batch["labels"] != LABEL_PAD).sum()
        self.log("train/tokens_per_s", tokens.float() / elapsed)
        self.log("train/lr", self.trainer.optimizers[0].param_groups[0]["lr"])

    def validation_step(self, batch: dict[str, torch.Tensor], batch_idx: int) -> None:
        loss = self.model(**batch).loss
        self.val_loss.update(loss, weight=(batch["labels"] != LABEL_PAD).sum())
        self.log("val/loss", self.val_loss, prog_bar=True, on_step=False, on_epoch=True)

    def configure_optimizers(self) -> Any:
        optimizer = self.optimizer_factory(self.model.parameters())
        if self.scheduler_factory is None:
            return optimizer
        scheduler = self.scheduler_factory(optimizer)
        return {
            "optimizer": optimizer,
            "lr_scheduler": {"scheduler": scheduler, "interval": "step"},
        }
