"""Fine-tune Swift on a prepared dataset with Lightning and export the best checkpoint."""

from __future__ import annotations

import logging
import shutil
from collections.abc import Mapping, Sequence
from dataclasses import asdict, replace
from pathlib import Path
from typing import Any

import torch
from hydra.utils import instantiate
from lightning import Callback, Trainer, seed_everything
from lightning.pytorch.callbacks import ModelCheckpoint
from omegaconf import OmegaConf
from transformers import PreTrainedTokenizerBase

from swiftsage.data.config import DataConfig
from swiftsage.errors import ConfigError, SwiftsageError
from swiftsage.swift.artifact import (
    SwiftMeta,
    TrainResult,
    export_artifact,
    reuse_trained,
)
from swiftsage.swift.checkpoint_io import AtomicCheckpointIO
from swiftsage.swift.config import ModelConfig, TrainConfig
from swiftsage.swift.datamodule import SwiftDataModule
from swiftsage.swift.loggers import RunLogger
from swiftsage.swift.module import SwiftModule
from swiftsage.swift.progress import StepProgressBar

log = logging.getLogger(__name__)


class MissingDatasetError(SwiftsageError):
    """The prepared dataset that training reads has not been made yet."""


class OutOfMemory(SwiftsageError):
    """Training ran out of (GPU or CPU) memory."""


def train_swift(
    model_cfg: ModelConfig,
    data: DataConfig,
    dataset: Path,
    out: Path,
    output_dir: Path,
    *,
    trainer: Mapping[str, Any],
    logger: Mapping[str, Any],
    config: Mapping[str, Any],
    force: bool = False,
    resume: bool = False,
    callbacks: Sequence[Callback] = (),
) -> TrainResult:
    """Train ``model_cfg`` on the dataset ``data`` prepared in ``dataset`` and export it to
    ``out``, or reuse the artifact already there (``force``: train again).

    ``trainer`` and ``logger`` are ``_target_`` nodes (``trainer/``, ``logger/``);
    ``config``, the run's config without secrets, is logged and saved with the artifact.
    Checkpoints go to ``<out>.work/checkpoints`` (``last.ckpt`` and the best by dev loss);
    ``resume`` continues from ``last.ckpt``. The best checkpoint is exported with
    ``save_pretrained`` and the work folder removed.
    """
    if not model_cfg.trainable:
        raise ConfigError(
            f"model={model_cfg.name} is a released checkpoint for evaluation only; train "
            "model=flan_t5_large (the paper's), flan_t5_base, flan_t5_small, or model=t5_tiny "
            "offline"
        )
    accelerator = str(trainer.get("accelerator", "auto"))
    if accelerator in ("gpu", "cuda") and not torch.cuda.is_available():
        raise ConfigError(
            f"trainer.accelerator={accelerator} but this machine has no CUDA GPU; "
            "train on the CPU with trainer=cpu"
        )
    reused = reuse_trained(out, force=force)
    if reused is not None:
        return reused
    _require_dataset(data, dataset)

    if model_cfg.train.num_threads:
        torch.set_num_threads(model_cfg.train.num_threads)
    seed_everything(model_cfg.train.seed, workers=True, verbose=False)
    module, tokenizer, datamodule = _build(model_cfg, dataset)
    checkpoints = out.with_name(out.name + ".work") / "checkpoints"
    ckpt_path = _resume_from(checkpoints, resume)
    checkpoint = ModelCheckpoint(
        dirpath=checkpoints,
        filename="best-{step}",
        monitor="val/loss",
        mode="min",
        save_top_k=1,
        save_last=True,
    )
    run_logger = RunLogger.from_config(logger, output_dir)
    run_logger.log_config(config)
    bars = [StepProgressBar()] if trainer.get("enable_progress_bar", True) else []
    lightning = _trainer(trainer, model_cfg.train, output_dir, [checkpoint, *bars, *callbacks],
                         run_logger)  # fmt: skip
    try:
        lightning.fit(module, datamodule=datamodule, ckpt_path=ckpt_path)
    except RuntimeError as err:
        if _is_out_of_memory(err):
            raise _out_of_memory(model_cfg, lightning.global_step, err) from err
        raise
    # Lightning sets Trainer.fast_dev_run at run time without declaring it
    if lightning.fast_dev_run or not lightning.is_global_zero:  # type: ignore[attr-defined]
        run_logger.finish()
        return TrainResult(None, None, trained=True)

    meta = SwiftMeta(
        data_format=str(data.format),
        k=int(data.k),
        drop_actions=list(data.downsample.drop_actions),
        drop_action_prefixes=list(data.downsample.drop_action_prefixes),
        max_source_length=int(model_cfg.max_source_length),
        model=str(model_cfg.name),
        dataset=dataset.name,
        config_hash=out.name,
        global_step=lightning.global_step,
        lengths=[asdict(lengths) for lengths in datamodule.lengths],
    )
    meta = _export_best(meta, module, tokenizer, checkpoint, out, config)
    run_logger.log_artifact(out, f"swift-{out.name}", asdict(meta))
    run_logger.finish()
    shutil.rmtree(checkpoints.parent, ignore_errors=True)
    return TrainResult(out, meta, trained=True)


def _build(
    model_cfg: ModelConfig, data_dir: Path
) -> tuple[SwiftModule, PreTrainedTokenizerBase, SwiftDataModule]:
    """The LightningModule around the configured network, its tokenizer and the data."""
    train = model_cfg.train
    model, tokenizer = instantiate(model_cfg.backbone).load(data_dir)
    # from_pretrained returns the network in eval mode and Lightning keeps the modes it
    # finds, so a loaded checkpoint would be fine-tuned with its dropout off
    model.train()
    datamodule = SwiftDataModule(
        data_dir,
        tokenizer,
        batch_size=train.batch_size,
        eval_batch_size=train.eval_batch_size,
        max_source_length=model_cfg.max_source_length,
        max_target_length=model_cfg.max_target_length,
        group_by_length=train.group_by_length,
        num_workers=train.num_workers,
        seed=train.seed,
    )
    scheduler = instantiate(model_cfg.scheduler) if model_cfg.scheduler else None
    return SwiftModule(model, instantiate(model_cfg.optimizer), scheduler), tokenizer, datamodule


def _trainer(
    settings: Mapping[str, Any],
    train: TrainConfig,
    output_dir: Path,
    callbacks: list[Callback],
    run_logger: RunLogger,
) -> Trainer:
    """``trainer/`` with accumulation and validation interval counted in optimizer steps."""
    accumulate = _accumulation(train.effective_batch_size, train.batch_size, world_size(settings))
    trainer: Trainer = instantiate(
        settings,
        callbacks=callbacks,
        logger=run_logger.logger or False,
        accumulate_grad_batches=accumulate,
        val_check_interval=train.val_every_n_steps * accumulate,
        check_val_every_n_epoch=None,
        use_distributed_sampler=False,  # the length-grouped sampler shards batches itself
        default_root_dir=str(output_dir),
        precision=supported_precision(settings["precision"]),
        plugins=[AtomicCheckpointIO()],
    )
    log.info(
        "effective batch %d = %d per device x %d device(s) x %d accumulated",
        train.batch_size * trainer.world_size * accumulate,
        train.batch_size,
        trainer.world_size,
        accumulate,
    )
    return trainer


def _require_dataset(data: DataConfig, dataset: Path) -> None:
    if not (dataset / "dataset").exists():
        command = f"python run.py recipe=prepare data={data.name}"
        artifacts = dataset.parent.parent  # datasets live in <artifacts>/data/<hash>
        if str(artifacts) != "artifacts":
            command += f" paths.artifacts={artifacts}"
        raise MissingDatasetError(
            f"no prepared dataset for data={data.name} at {dataset}; make it first with "
            f"`{command}` (with the same data.* overrides as this run)"
        )


def _resume_from(checkpoints: Path, resume: bool) -> str | None:
    last = checkpoints / "last.ckpt"
    if resume:
        if last.is_file():
            log.info("resuming from %s", last)
            return str(last)
        log.warning("recipe.resume=true but there is no %s: training from the start", last)
    elif last.is_file():
        log.warning(
            "an unfinished run left checkpoints in %s; starting over (recipe.resume=true "
            "continues it instead)",
            checkpoints,
        )
    shutil.rmtree(checkpoints, ignore_errors=True)
    return None


def world_size(trainer: Mapping[str, Any]) -> int:
    """How many processes ``trainer`` will train with (devices x nodes), as Lightning counts."""
    devices = trainer.get("devices", "auto")
    accelerator = str(trainer.get("accelerator", "auto"))
    if isinstance(devices, Sequence) and not isinstance(devices, str):
        count = len(devices)
    elif isinstance(devices, str) and "," in devices:
        count = len([d for d in devices.split(",") if d.strip()])
    elif str(devices) in ("auto", "-1"):
        gpus = torch.cuda.device_count() if accelerator in ("auto", "gpu", "cuda") else 0
        count = gpus or 1
    else:
        count = int(devices)
    return max(1, count) * int(trainer.get("num_nodes", 1))


def _accumulation(effective: int, per_device: int, devices: int) -> int:
    per_step = per_device * devices
    accumulate = max(1, round(effective / per_step))
    if accumulate * per_step != effective:
        log.warning(
            "effective batch %d is not a multiple of %d per device x %d device(s); using %d",
            effective,
            per_device,
            devices,
            accumulate * per_step,
        )
    return accumulate


def supported_precision(precision: str | int) -> str | int:
    """``bf16-*`` where the GPU supports it; full precision on GPUs without bf16.

    (T5 is known to overflow in fp16, so fp16 is not a fallback.)
    """
    wants_bf16 = str(precision).startswith("bf16")
    if wants_bf16 and torch.cuda.is_available() and not torch.cuda.is_bf16_supported():
        log.warning("this GPU has no bf16: training in 32-true instead of %s", precision)
        return "32-true"
    return precision


def _is_out_of_memory(err: BaseException) -> bool:
    text = str(err).lower()
    return (
        isinstance(err, torch.OutOfMemoryError)
        or "out of memory" in text
        or "can't allocate memory" in text
    )


def _out_of_memory(model_cfg: ModelConfig, step: int, err: BaseException) -> OutOfMemory:
    train = model_cfg.train
    when = "on the first batch" if step == 0 else f"at step {step}"
    smaller = max(1, train.batch_size // 2)
    return OutOfMemory(
        f"out of memory {when} with model={model_cfg.name}, model.train.batch_size="
        f"{train.batch_size} and model.max_source_length={model_cfg.max_source_length} "
        f"({str(err).splitlines()[0][:160]}). The longest batch comes first, so a setting "
        f"that passes the first step fits: try model.train.batch_size={smaller} (gradient "
        f"accumulation keeps the effective batch at model.train.effective_batch_size="
        f"{train.effective_batch_size}), model.train.eval_batch_size={smaller}, or a shorter "
        "model.max_source_length"
    )


def _export_best(
    meta: SwiftMeta,
    module: SwiftModule,
    tokenizer: PreTrainedTokenizerBase,
    checkpoint: ModelCheckpoint,
    out: Path,
    config: Mapping[str, Any],
) -> SwiftMeta:
    """Export the best checkpoint by dev loss (or the last weights) with ``config``."""
    best_step = best_loss = None
    if checkpoint.best_model_path:
        state = torch.load(checkpoint.best_model_path, map_location="cpu", weights_only=False)
        module.load_state_dict(state["state_dict"])
        assert checkpoint.best_model_score is not None  # monitored: a best path has its score
        best_step, best_loss = state["global_step"], float(checkpoint.best_model_score)
    else:
        log.warning("no validation ran (max_steps < val_every_n_steps): exporting the last weights")
    meta = replace(meta, best_step=best_step, best_val_loss=best_loss)
    config_yaml = OmegaConf.to_yaml(OmegaConf.create(dict(config)))
    export_artifact(module.model, tokenizer, meta, out, config_yaml)
    log.info("exported the best Swift (step %s, dev loss %s) to %s", best_step, best_loss, out)
    return meta
