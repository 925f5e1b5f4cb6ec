"""Swift on a GPU: training and propose throughput of a flan_t5_base-sized T5 built from config.

    python benchmarks/gpu.py [--steps 40] [--batch-size 16] [--artifacts DIR]
    python benchmarks/gpu.py --device cpu --shape tiny --steps 6   # checks the script itself

Builds a T5 of flan-t5-base's shape (d_model 768, 12 encoder and 12 decoder layers, 12
heads, d_ff 2048, gated-GELU; nothing is downloaded) with the tokenizer of ``data=tiny``
plus the long task 1-1 (2,100 pieces instead of 32,128: 200 M parameters, not 248 M),
trains it ``--steps`` optimizer steps with Lightning (``trainer=gpu``: bf16-mixed where
the GPU supports it) and prints examples/s, source tokens/s and peak GPU memory over the
steps after the first 5; then ``SwiftPolicy.propose`` (5 beams) per context at batch 1
and batch 8 on dev contexts, and their ratio.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from typing import Any

import torch
from datasets import load_from_disk
from hydra.utils import instantiate
from lightning import Callback, Trainer, seed_everything

from common import prepare_run
from swiftsage.swift.context import ContextBuilder
from swiftsage.swift.datamodule import SwiftDataModule
from swiftsage.swift.module import SwiftModule
from swiftsage.swift.policy import SwiftPolicy
from swiftsage.swift.training import supported_precision
from train import compose, per_context_ms

SHAPES = {
    "base": ["model.backbone.d_model=768", "model.backbone.d_ff=2048", "model.backbone.d_kv=64",
             "model.backbone.num_heads=12", "model.backbone.num_layers=12",
             "model.backbone.num_decoder_layers=12", "model.backbone.feed_forward_proj=gated-gelu"],
    "tiny": [],
}  # fmt: skip
WARM_UP_STEPS = 5


class StepTimer(Callback):
    """Wall time and work of the training steps after the warm-up ones."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self.examples = self.tokens = 0
        self._start = 0.0

    def on_train_batch_start(self, trainer: Trainer, module: Any, batch, batch_idx) -> None:
        if torch.cuda.is_available():
            torch.cuda.synchronize()
        self._start = time.perf_counter()

    def on_train_batch_end(self, trainer: Trainer, module: Any, outputs, batch, batch_idx) -> None:
        if torch.cuda.is_available():
            torch.cuda.synchronize()
        if batch_idx >= WARM_UP_STEPS:
            self.seconds += time.perf_counter() - self._start
            self.examples += batch["input_ids"].shape[0]
            self.tokens += int(batch["attention_mask"].sum())


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--artifacts", default=os.environ.get("SWIFTSAGE_ARTIFACTS"))
    parser.add_argument("--batch-size", type=int, default=16)
    parser.add_argument("--steps", type=int, default=40)
    parser.add_argument("--shape", choices=sorted(SHAPES), default="base")
    parser.add_argument("--device", choices=["cuda", "cpu"], default="cuda")
    args = parser.parse_args()
    if args.device == "cuda" and not torch.cuda.is_available():
        parser.error("no CUDA GPU here; `--device cpu --shape tiny` checks the script on a CPU")
    if args.steps <= WARM_UP_STEPS:
        parser.error(f"--steps must exceed the {WARM_UP_STEPS} warm-up steps")
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    artifacts = args.artifacts or tempfile.mkdtemp(prefix="swift-gpu-bench-")
    trainer_name = "gpu" if args.device == "cuda" else "cpu"
    cfg = compose(artifacts, "data.tasks=[4-2,7-1,6-2,1-1]", f"trainer={trainer_name}",
                  *SHAPES[args.shape])  # fmt: skip
    prepare_run(cfg)

    seed_everything(0, verbose=False)
    data_dir = cfg.dataset
    model, tokenizer = instantiate(cfg.model.backbone).load(data_dir)
    parameters = sum(p.numel() for p in model.parameters())
    datamodule = SwiftDataModule(
        data_dir, tokenizer, batch_size=args.batch_size, eval_batch_size=args.batch_size,
        max_source_length=cfg.model.max_source_length,
        max_target_length=cfg.model.max_target_length,
    )  # fmt: skip
    module = SwiftModule(model, instantiate(cfg.model.optimizer))
    timer = StepTimer()
    trainer = Trainer(
        accelerator=cfg.trainer["accelerator"], devices=1,
        precision=supported_precision(cfg.trainer["precision"]),
        max_steps=args.steps, logger=False, enable_checkpointing=False,
        enable_progress_bar=False, enable_model_summary=False, limit_val_batches=0,
        callbacks=[timer],
    )  # fmt: skip
    if args.device == "cuda":
        torch.cuda.reset_peak_memory_stats()
    trainer.fit(module, datamodule=datamodule)
    device_name = torch.cuda.get_device_name() if args.device == "cuda" else "CPU"
    print(f"\n{args.shape}-shaped T5, {parameters / 1e6:.0f} M parameters, on {device_name}, "
          f"precision {trainer.precision}, batch {args.batch_size}")  # fmt: skip
    print(
        f"training: {timer.examples / timer.seconds:.1f} examples/s, "
        f"{timer.tokens / timer.seconds:,.0f} source tokens/s over {args.steps - WARM_UP_STEPS} "
        "timed steps"
    )
    if args.device == "cuda":
        print(f"peak GPU memory: {torch.cuda.max_memory_allocated() / 2**30:.1f} GiB")

    dev = load_from_disk(str(data_dir / "dataset"))["dev"]
    contexts = list(dev["input"][:: max(1, len(dev) // 16)][:16])
    policy = SwiftPolicy.on_torch(
        module.model, tokenizer, ContextBuilder.from_data_config(cfg.data),
        max_source_length=cfg.model.max_source_length, batch_size=8, device=args.device,
    )  # fmt: skip
    policy.propose(contexts[:8])  # warm-up
    b1, b8 = (per_context_ms(policy.propose, contexts, batch) for batch in (1, 8))
    print(
        f"propose (5 beams): {b1:.1f} ms per context at batch 1, {b8:.1f} at batch 8 -> "
        f"{b1 / b8:.2f}x contexts/s (target >= 3x)"
    )


if __name__ == "__main__":
    main()
