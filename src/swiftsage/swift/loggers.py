"""The ``logger/`` group: a Lightning logger from config, the run's config, the artifact."""

from __future__ import annotations

import logging
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hydra.utils import instantiate
from lightning.pytorch.loggers import Logger, WandbLogger
from lightning.pytorch.utilities import rank_zero_only

log = logging.getLogger(__name__)


@dataclass
class RunLogger:
    """The Lightning logger of a run (``None``: ``logger=none``) and what it should upload."""

    logger: Logger | None
    upload_best: bool = False

    @classmethod
    def from_config(cls, node: Mapping[str, Any], save_dir: Path) -> RunLogger:
        """``logger/<option>``, a ``_target_`` node (empty: none); ``upload_best`` is ours,
        the rest the logger's."""
        if "_target_" not in node:
            return cls(None)
        settings = dict(node)
        upload_best = bool(settings.pop("upload_best", False))
        save_dir.mkdir(parents=True, exist_ok=True)
        return cls(instantiate(settings, save_dir=str(save_dir)), upload_best)

    def log_config(self, config: Mapping[str, Any]) -> None:
        """Log the run's config (resolved, secrets removed) as its hyperparameters."""
        if self.logger is not None:
            self.logger.log_hyperparams(dict(config))

    @rank_zero_only
    def log_artifact(self, path: Path, name: str, metadata: dict[str, Any]) -> None:
        """Upload the exported checkpoint folder as a W&B model artifact (when enabled)."""
        if not (self.upload_best and isinstance(self.logger, WandbLogger)):
            return
        import wandb

        artifact = wandb.Artifact(name, type="model", metadata=metadata)
        artifact.add_dir(str(path))
        self.logger.experiment.log_artifact(artifact, aliases=["best", "latest"])
        log.info("logged %s to W&B as the model artifact %r", path, name)

    @rank_zero_only
    def finish(self) -> None:
        """Close the W&B run (offline runs are then complete on disk, ready for ``wandb sync``)."""
        if isinstance(self.logger, WandbLogger):
            self.logger.experiment.finish()
