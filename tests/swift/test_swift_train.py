"""The train recipe end to end: t5_tiny on the prepared data=tiny, with real Lightning runs."""

import csv
from pathlib import Path

import pytest
import torch
from datasets import load_from_disk
from lightning import Callback
from omegaconf import open_dict

from recipes.train import train_run
from swiftsage.config.run import RunConfig
from swiftsage.llm.credentials import REDACTED
from swiftsage.swift.artifact import is_artifact, read_meta
from swiftsage.swift.checkpoint_io import AtomicCheckpointIO
from swiftsage.swift.training import MissingDatasetError, OutOfMemory


def train_swift(cfg, output_dir, **options):
    """Train (or reuse) the Swift that ``cfg`` describes, as the train recipe does."""
    return train_run(RunConfig.of(cfg), output_dir, **options)


def swift_dir(cfg) -> Path:
    return RunConfig.of(cfg).swift


FAST = (
    "recipe=train",
    "data=tiny",
    "model=t5_tiny",
    "trainer=cpu",
    "logger=none",
    "progress=false",
    "model.max_source_length=128",
    "model.train.batch_size=8",
    "model.train.effective_batch_size=8",
)


@pytest.fixture
def tiny_cfg(compose_cfg, prepared_tiny, tmp_path):
    def _cfg(*overrides: str):
        paths = (f"paths.artifacts={prepared_tiny}", f"paths.outputs={tmp_path}")
        return compose_cfg(*FAST, *paths, *overrides)

    return _cfg


def logged(out: Path, metric: str) -> list[float]:
    (metrics,) = out.glob("csv/version_*/metrics.csv")
    with metrics.open() as handle:
        return [float(row[metric]) for row in csv.DictReader(handle) if row.get(metric)]


def test_fast_dev_run_trains_one_batch_and_exports_nothing(tiny_cfg, tmp_path):
    cfg = tiny_cfg("+trainer.fast_dev_run=true")
    result = train_swift(cfg, tmp_path / "out")
    assert result.trained and result.path is None
    assert not is_artifact(swift_dir(cfg))


def test_a_short_run_lowers_the_dev_loss_and_exports_the_best_checkpoint(trained_tiny_swift):
    cfg, out, result = trained_tiny_swift
    losses = logged(out, "val/loss")
    assert len(losses) == 4
    assert losses[-1] < 0.8 * losses[0]
    meta = result.meta
    assert result.path == swift_dir(cfg) and is_artifact(result.path)
    assert meta.best_val_loss == pytest.approx(min(losses), rel=1e-4)
    assert meta.best_step == 4 * (losses.index(min(losses)) + 1)
    assert (meta.data_format, meta.k, meta.global_step) == ("v4", 10, 16)
    assert {"model.safetensors", "tokenizer.json", "config.yaml"} <= {
        p.name for p in result.path.iterdir()
    }
    assert logged(out, "train/tokens_per_s")[-1] > 0
    assert logged(out, "train/lr")[-1] == pytest.approx(1e-3)
    assert not result.path.with_name(result.path.name + ".work").exists()


def test_truncation_is_counted_and_recorded(trained_tiny_swift):
    cfg, _, result = trained_tiny_swift
    dataset = load_from_disk(str(RunConfig.of(cfg).dataset / "dataset"))
    for entry in result.meta.lengths:
        assert entry["examples"] == dataset[entry["split"]].num_rows
        assert entry["longest_source"] > cfg.model.max_source_length  # inputs run ~200-450
        assert 0 < entry["sources_truncated"] <= entry["examples"]
        assert entry["targets_truncated"] < entry["examples"]


def test_an_existing_artifact_is_reused_unless_forced(trained_tiny_swift, tmp_path):
    cfg, _, first = trained_tiny_swift
    again = train_swift(cfg, tmp_path / "again")
    assert not again.trained and again.path == first.path
    forced_cfg = cfg.copy()
    with open_dict(forced_cfg):
        forced_cfg.force = True
        forced_cfg.trainer.fast_dev_run = True  # trains one batch, exports nothing
    assert swift_dir(forced_cfg) == first.path
    assert train_swift(forced_cfg, tmp_path / "forced").trained
    assert is_artifact(first.path)


def test_a_missing_dataset_names_the_prepare_command(compose_cfg, tmp_path):
    cfg = compose_cfg(*FAST, f"paths.artifacts={tmp_path}")
    with pytest.raises(
        MissingDatasetError,
        match=rf"python run.py recipe=prepare data=tiny paths.artifacts={tmp_path}",
    ):
        train_swift(cfg, tmp_path / "out")


class CrashAt(Callback):
    """Stops training with an error when ``step`` optimizer steps are done (a killed run)."""

    def __init__(self, step: int) -> None:
        self.step = step

    def on_train_batch_start(self, trainer, module, batch, batch_idx) -> None:
        if trainer.global_step == self.step:
            raise KeyError("simulated crash")


class CountBatches(Callback):
    def __init__(self) -> None:
        self.batches = 0

    def on_train_batch_end(self, trainer, module, outputs, batch, batch_idx) -> None:
        self.batches += 1


def test_an_interrupted_run_resumes_from_its_last_checkpoint(tiny_cfg, tmp_path):
    cfg = tiny_cfg("trainer.max_steps=4", "model.train.val_every_n_steps=2")
    work = swift_dir(cfg).with_name(swift_dir(cfg).name + ".work")
    with pytest.raises(KeyError, match="simulated crash"):
        train_swift(cfg, tmp_path / "first", callbacks=[CrashAt(3)])
    assert {p.name for p in (work / "checkpoints").iterdir()} == {"last.ckpt", "best-step=2.ckpt"}
    assert not is_artifact(swift_dir(cfg))

    counter = CountBatches()
    result = train_swift(cfg, tmp_path / "second", resume=True, callbacks=[counter])
    assert counter.batches == 2  # steps 3 and 4 only
    assert result.meta.global_step == 4 and result.meta.best_step in (2, 4)
    assert not work.exists()


class OutOfMemoryOnFirstBatch(Callback):
    def on_train_batch_start(self, trainer, module, batch, batch_idx) -> None:
        raise torch.OutOfMemoryError("CUDA out of memory. Tried to allocate 20.00 GiB")


def test_out_of_memory_on_the_first_batch_suggests_smaller_batches(tiny_cfg, tmp_path):
    cfg = tiny_cfg("trainer.max_steps=4", "model.train.val_every_n_steps=4")
    with pytest.raises(OutOfMemory, match=r"first batch.*model.train.batch_size=4.*effective"):
        train_swift(cfg, tmp_path / "out", callbacks=[OutOfMemoryOnFirstBatch()])


def test_wandb_runs_offline_with_the_resolved_config_and_no_secrets(
    tiny_cfg, tmp_path, monkeypatch
):
    for name in ("WANDB_DATA_DIR", "WANDB_CACHE_DIR", "WANDB_CONFIG_DIR"):
        monkeypatch.setenv(name, str(tmp_path / "wandb-home"))
    cfg = tiny_cfg(
        "logger=wandb",
        "logger.mode=offline",
        "logger.upload_best=true",
        "trainer.max_steps=4",
        "model.train.val_every_n_steps=4",
        "+hf_token=abc-secret-123",
    )
    result = train_swift(cfg, tmp_path / "out")
    assert is_artifact(result.path) and read_meta(result.path).global_step == 4
    (run_file,) = (tmp_path / "out" / "wandb").glob("offline-run-*/run-*.wandb")
    records = run_file.read_bytes()
    assert b"abc-secret-123" not in records and REDACTED.encode() in records
    assert b'"name":"t5_tiny"' in records  # the resolved model config
    assert f"swift-{result.path.name}".encode() in records  # the best checkpoint as an artifact
    assert b"model.safetensors" in records


def test_a_checkpoint_save_that_dies_leaves_the_previous_file(tmp_path, monkeypatch):
    io, path = AtomicCheckpointIO(), tmp_path / "last.ckpt"
    io.save_checkpoint({"step": 1}, path)

    def dying_save(obj, handle) -> None:
        handle.write(b"half a checkpoint")
        raise OSError("No space left on device")

    monkeypatch.setattr(torch, "save", dying_save)
    with pytest.raises(OSError, match="No space"):
        io.save_checkpoint({"step": 2}, path)
    monkeypatch.undo()
    assert torch.load(path)["step"] == 1
    assert list(tmp_path.iterdir()) == [path]
