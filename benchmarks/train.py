"""Swift on the CPU: t5_tiny training throughput with vs without length grouping, propose latency.

    python benchmarks/train.py [--artifacts DIR] [--tasks 4-2 7-1 6-2 1-1] [--repeats 1]

Prepares (or reuses) ``data=tiny`` with ``--tasks`` (by default the tiny tasks plus the long
task 1-1, whose full K-window histories spread the input lengths as the paper's data
does), then trains ``model=t5_tiny`` with Lightning, alternating length-grouped and random
batches, each run in a fresh process (so each peak-memory figure is its own) and the best
of ``--repeats`` runs kept (the cores are shared). Every epoch covers the same examples, so
the two modes do identical work apart from padding; the first epoch is warm-up and is not
timed. Prints examples/s, source tokens/s (non-padding), padded vs real source tokens per
batch, peak RSS and the ratio; then ``SwiftPolicy.propose`` (5 beams, 5 candidates) per
context at batch 1 and batch 8 on dev contexts with the model just trained, with 1 torch
thread and with all cores, next to ``transformers``' ``generate`` for the same beams and
the encoder alone.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import resource
import tempfile
import time
from typing import Any

import torch
from datasets import load_from_disk
from hydra.utils import instantiate
from lightning import Callback, Trainer, seed_everything

from common import compose_run, prepare_run
from swiftsage.config.run import RunConfig
from swiftsage.swift.context import ContextBuilder
from swiftsage.swift.datamodule import SwiftDataModule
from swiftsage.swift.module import SwiftModule
from swiftsage.swift.policy import SwiftPolicy


def compose(artifacts: str, *overrides: str) -> RunConfig:
    """The benchmark's config, composed as ``run.py`` would."""
    base = ["recipe=train", "data=tiny", "model=t5_tiny", "trainer=cpu", "logger=none"]
    return compose_run(*base, f"paths.artifacts={artifacts}", "progress=false", *overrides)


class EpochTimer(Callback):
    """Wall time and work of every training epoch after the first."""

    def __init__(self) -> None:
        self.seconds = 0.0
        self.examples = self.tokens = self.padded = self.batches = 0
        self._start = 0.0

    def on_train_epoch_start(self, trainer: Trainer, module: Any) -> None:
        self._start = time.perf_counter()

    def on_train_batch_end(self, trainer: Trainer, module: Any, outputs, batch, batch_idx) -> None:
        if trainer.current_epoch > 0:
            self.examples += batch["input_ids"].shape[0]
            self.tokens += int(batch["attention_mask"].sum())
            self.padded += batch["input_ids"].numel()
            self.batches += 1

    def on_train_epoch_end(self, trainer: Trainer, module: Any) -> None:
        if trainer.current_epoch > 0:
            self.seconds += time.perf_counter() - self._start


def train_run(
    artifacts: str, overrides: list[str], group: bool, batch_size: int, epochs: int
) -> dict[str, Any]:
    """One timed training run (in its own process); with ``group``, also time ``propose``."""
    cfg = compose(artifacts, *overrides)
    torch.set_num_threads(cfg.model.train.num_threads)
    seed_everything(0, verbose=False)
    data_dir = cfg.dataset
    model, tokenizer = instantiate(cfg.model.backbone).load(data_dir)
    datamodule = SwiftDataModule(
        data_dir,
        tokenizer,
        batch_size=batch_size,
        eval_batch_size=batch_size,
        max_source_length=cfg.model.max_source_length,
        max_target_length=cfg.model.max_target_length,
        group_by_length=group,
    )
    module = SwiftModule(model, instantiate(cfg.model.optimizer))
    timer = EpochTimer()
    trainer = Trainer(
        accelerator="cpu",
        devices=1,
        max_epochs=epochs,
        logger=False,
        enable_checkpointing=False,
        enable_progress_bar=False,
        enable_model_summary=False,
        limit_val_batches=0,
        use_distributed_sampler=False,
        callbacks=[timer],
    )
    trainer.fit(module, datamodule=datamodule)
    result = {
        "group": group,
        "examples_per_s": timer.examples / timer.seconds,
        "tokens_per_s": timer.tokens / timer.seconds,
        "padded_per_batch": timer.padded / timer.batches,
        "real_per_batch": timer.tokens / timer.batches,
        "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }
    if group:
        dev = load_from_disk(str(data_dir / "dataset"))["dev"]
        contexts = list(dev["input"][:: max(1, len(dev) // 16)][:16])  # all tasks, all lengths
        policy = SwiftPolicy.on_torch(
            module.model,
            tokenizer,
            ContextBuilder.from_data_config(cfg.data),
            max_source_length=cfg.model.max_source_length,
            batch_size=8,
            device="cpu",
        )
        result.update(propose_latency(policy, module.model, contexts), beams=policy.num_beams)
    return result


def per_context_ms(run: Any, contexts: list[str], batch: int, repeats: int = 3) -> float:
    """Best-of-``repeats`` milliseconds per context of ``run`` over ``batch``-sized chunks."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for i in range(0, len(contexts), batch):
            run(contexts[i : i + batch])
        best = min(best, (time.perf_counter() - start) / len(contexts))
    return best * 1e3


@torch.inference_mode()
def propose_latency(policy: SwiftPolicy, model: Any, contexts: list[str]) -> dict[str, float]:
    """Per context at batch 1 and 8, with 1 and all torch threads: ``propose``, the same
    beams from ``transformers``' ``generate``, and the encoder alone (the floor per context).
    """
    beams = policy.num_beams

    def generate(chunk: list[str]) -> None:
        inputs = policy.tokenizer(chunk, padding=True, return_tensors="pt")
        model.generate(**inputs, num_beams=beams, num_return_sequences=beams,
                              max_new_tokens=policy.max_new_tokens, min_new_tokens=1)  # fmt: skip

    def encode(chunk: list[str]) -> None:
        model.get_encoder()(**policy.tokenizer(chunk, return_tensors="pt"))

    figures, threads = {}, torch.get_num_threads()
    for count in sorted({1, os.cpu_count() or 1}):
        torch.set_num_threads(count)
        policy.propose(contexts[:8])  # warm-up
        for batch in (1, 8):
            figures[f"propose_b{batch}_t{count}"] = per_context_ms(policy.propose, contexts, batch)
            figures[f"generate_b{batch}_t{count}"] = per_context_ms(generate, contexts, batch)
        figures[f"encoder_t{count}"] = per_context_ms(encode, contexts, 1)
    torch.set_num_threads(threads)
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--artifacts", default=os.environ.get("SWIFTSAGE_ARTIFACTS"))
    parser.add_argument("--batch-size", type=int, default=16)
    parser.add_argument("--epochs", type=int, default=2)
    parser.add_argument("--repeats", type=int, default=1)
    parser.add_argument("--tasks", nargs="+", default=["4-2", "7-1", "6-2", "1-1"])
    parser.add_argument("--threads", type=int, default=1, help="torch CPU threads")
    args = parser.parse_args()
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    artifacts = args.artifacts or tempfile.mkdtemp(prefix="swift-bench-")
    overrides = [f"data.tasks=[{','.join(args.tasks)}]", f"model.train.num_threads={args.threads}"]

    cfg = compose(artifacts, *overrides)
    start = time.perf_counter()
    prepared = prepare_run(cfg)
    sizes = {split: len(rows) for split, rows in prepared.dataset.items()}
    print(f"data=tiny, tasks {args.tasks}: {sizes} examples ({time.perf_counter() - start:.0f} s)")

    ctx = multiprocessing.get_context("spawn")
    measured: dict[bool, list[dict[str, Any]]] = {True: [], False: []}
    for _ in range(args.repeats):
        for group in (True, False):
            with ctx.Pool(1) as pool:
                job = (artifacts, overrides, group, args.batch_size, args.epochs)
                measured[group].append(pool.apply(train_run, job))
    runs = {group: best_of(results) for group, results in measured.items()}
    print(
        f"\nt5_tiny training on {os.cpu_count()} CPU cores ({args.threads} torch "
        f"thread(s)), batch {args.batch_size}, {args.epochs - 1} timed epochs of {sizes['train']}"
    )
    print("| batches | examples/s | source tokens/s | padded / real tokens per batch | peak RSS |")
    print("|---|---:|---:|---:|---:|")
    for group, run in runs.items():
        name = "length-grouped" if group else "random"
        print(
            f"| {name} | {run['examples_per_s']:.1f} | {run['tokens_per_s']:,.0f} | "
            f"{run['padded_per_batch']:,.0f} / {run['real_per_batch']:,.0f} | "
            f"{run['peak_rss_mb']:,.0f} MB |"
        )
    ratio = runs[True]["examples_per_s"] / runs[False]["examples_per_s"]
    print(f"\nlength grouping: {ratio:.2f}x examples/s over random batches (target >= 1.5x)")
    print_propose(runs[True])


def print_propose(figures: dict[str, float]) -> None:
    """The ``propose`` latency table and its batch-8 over batch-1 ratios."""
    print(
        f"\npropose ({figures['beams']:.0f} beams and candidates), ms per context; "
        "generate(): transformers' beam search, same beams"
    )
    print("| torch threads | propose b1 | b8 | ratio | generate() b1 | b8 | ratio | encoder |")
    print("|---:|---:|---:|---:|---:|---:|---:|---:|")
    for count in sorted({1, os.cpu_count() or 1}):
        ours = [figures[f"propose_b{batch}_t{count}"] for batch in (1, 8)]
        theirs = [figures[f"generate_b{batch}_t{count}"] for batch in (1, 8)]
        print(
            f"| {count} | {ours[0]:.1f} | {ours[1]:.1f} | {ours[0] / ours[1]:.2f}x | "
            f"{theirs[0]:.1f} | {theirs[1]:.1f} | {theirs[0] / theirs[1]:.2f}x | "
            f"{figures[f'encoder_t{count}']:.1f} |"
        )
    print(
        "batched propose target: >= 3x contexts/s at batch 8 over batch 1; ceiling while the "
        "encoder's work per context stays (propose b1 / encoder): "
        + ", ".join(
            f"{figures[f'propose_b1_t{count}'] / figures[f'encoder_t{count}']:.2f}x "
            f"({count} thread{'s' if count > 1 else ''})"
            for count in sorted({1, os.cpu_count() or 1})
        )
    )


def best_of(results: list[dict[str, Any]]) -> dict[str, Any]:
    """Per figure, the best of repeated runs (highest rate, lowest latency and memory)."""
    best = {}
    for key in results[0]:
        values = [result[key] for result in results]
        best[key] = max(values) if key.endswith("_per_s") else min(values)
    return best


if __name__ == "__main__":
    main()
