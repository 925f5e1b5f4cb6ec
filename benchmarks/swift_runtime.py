"""Swift's two runtimes side by side: torch float32 vs CTranslate2 int8 at four model shapes.

    python benchmarks/swift_runtime.py [--shapes t5_tiny flan-t5-small flan-t5-base
        flan-t5-large] [--batches 1 4 16] [--contexts 16] [--threads 2] [--no-smoke]
    python benchmarks/swift_runtime.py --device cuda   # GPU: CTranslate2 float16 vs torch bf16

Speed does not depend on the weights, so each shape is a T5 built from its config with
random weights (nothing is downloaded): t5_tiny's, and flan-t5-small's, -base's and
-large's (their d_model, d_ff, heads, layers, gated-GELU and vocabulary of 32,128), with
the tokenizer of ``data=tiny``. Both runtimes run ``SwiftPolicy.propose`` (5 beams, 5
candidates, 16 new tokens) on dev contexts of ``data=tiny`` (about 300 source tokens),
each runtime in a fresh process, and the script prints contexts/s at each batch size
(``--contexts`` contexts, at least one batch), the process's peak RSS (torch's peak GPU
memory on a GPU), CTranslate2's ratio, and the share of contexts its exact stop searched
again (see ``swiftsage.swift.ct2_engine``).

Then, on the t5_tiny Swift trained by the recipes (reused under ``artifacts/``): how often
int8 keeps torch's top-1 candidate and its whole candidate set on every dev context, and
the ``swift_only`` score on ``eval=smoke`` under both runtimes.
"""

from __future__ import annotations

import argparse
import multiprocessing
import os
import resource
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import torch
from datasets import load_from_disk

from common import ROOT, compose_run, prepare_run, tiny_stack
from swiftsage.swift.config import ComputeType, CT2Config, SwiftRuntime
from swiftsage.swift.context import ContextBuilder
from swiftsage.swift.ct2_convert import ensure_converted
from swiftsage.swift.ct2_engine import CT2Engine
from swiftsage.swift.policy import SwiftPolicy

FLAN_VOCAB = 32128
SHAPES: dict[str, dict[str, Any]] = {
    "t5_tiny": {},  # conf/model/t5_tiny.yaml as it is
    "flan-t5-small": {"d_model": 512, "d_ff": 1024, "d_kv": 64, "num_heads": 6,
                      "num_layers": 8, "num_decoder_layers": 8},
    "flan-t5-base": {"d_model": 768, "d_ff": 2048, "d_kv": 64, "num_heads": 12,
                     "num_layers": 12, "num_decoder_layers": 12},
    "flan-t5-large": {"d_model": 1024, "d_ff": 2816, "d_kv": 64, "num_heads": 16,
                      "num_layers": 24, "num_decoder_layers": 24},
}  # fmt: skip


def build(shape: str, artifacts: str, *, model: bool = True) -> tuple[Any, Any, list[str], Any]:
    """The randomly initialised T5 of ``shape`` (``None`` without ``model``), its tokenizer,
    dev contexts, the run config."""
    run = compose_run("data=tiny", "model=t5_tiny", f"paths.artifacts={artifacts}",
                      "progress=false")  # fmt: skip
    prepare_run(run)
    if model:
        network, tokenizer = _scratch(run, shape)
    else:
        network, tokenizer = None, _backbone(run).tokenizer(run.dataset)
    dev = load_from_disk(str(run.dataset / "dataset"))["dev"]
    return network, tokenizer, list(dev["input"]), run


def _scratch(run: Any, shape: str) -> tuple[Any, Any]:
    from transformers import T5Config, T5ForConditionalGeneration

    model, tokenizer = _backbone(run).load(run.dataset)
    if shape == "t5_tiny":
        return model, tokenizer
    config = T5Config(  # type: ignore[call-arg]
        vocab_size=FLAN_VOCAB, feed_forward_proj="gated-gelu", dropout_rate=0.0,
        tie_word_embeddings=False, pad_token_id=tokenizer.pad_token_id,
        eos_token_id=tokenizer.eos_token_id, decoder_start_token_id=tokenizer.pad_token_id,
        **SHAPES[shape],
    )  # fmt: skip
    torch.manual_seed(0)
    return T5ForConditionalGeneration(config).eval(), tokenizer


def _backbone(run: Any) -> Any:
    from hydra.utils import instantiate

    return instantiate(run.model.backbone)


def time_runtime(job: dict[str, Any]) -> dict[str, Any]:
    """Contexts/s of one runtime at each batch size, in this (fresh) process."""
    torch.set_num_threads(job["threads"])
    torch_runtime = job["runtime"] == "torch"  # the CTranslate2 process never builds it
    model, tokenizer, contexts, run = build(job["shape"], job["artifacts"], model=torch_runtime)
    builder = ContextBuilder.from_data_config(run.data)
    settings = {"max_source_length": run.model.max_source_length}
    device = job["device"]
    if torch_runtime:
        if device == "cuda":
            model = model.to(torch.bfloat16)
        policy = SwiftPolicy.on_torch(model, tokenizer, builder, device=device, **settings)
    else:
        engine = CT2Engine(Path(job["converted"]), CT2Config(ComputeType(job["compute_type"]),
                                                             job["threads"]), device)  # fmt: skip
        policy = SwiftPolicy(engine, tokenizer, builder, **settings)
    if device == "cuda":
        torch.cuda.reset_peak_memory_stats()
    policy.batch_size = 1
    policy.propose(contexts[:1])  # warm-up
    rates = {}
    for batch in job["batches"]:
        chunk = contexts[: max(batch, job["contexts"])]
        policy.batch_size = batch
        start = time.perf_counter()
        for i in range(0, len(chunk), batch):
            policy.propose(chunk[i : i + batch])
        rates[batch] = len(chunk) / (time.perf_counter() - start)
        print(f"    {job['shape']} {job['runtime']} batch {batch}: {rates[batch]:.3f} contexts/s",
              flush=True)  # fmt: skip
    peak = (torch.cuda.max_memory_allocated() if device == "cuda" and job["runtime"] == "torch"
            else resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024)  # fmt: skip
    cuts = getattr(policy.engine, "cut_searches", 0) / max(1, getattr(policy.engine, "contexts", 1))
    return {"rates": rates, "peak_gib": peak / 2**30, "cut_share": cuts}


def speed(args: argparse.Namespace, artifacts: str) -> None:
    ctx = multiprocessing.get_context("spawn")
    compute_type = "float16" if args.device == "cuda" else "int8"
    torch_name = "torch bf16" if args.device == "cuda" else "torch float32"
    print(
        f"| shape | runtime | {' | '.join(f'batch {b} ctx/s' for b in args.batches)} | "
        "peak memory | cut searches |"
    )
    print("|---|---|" + "---:|" * (len(args.batches) + 2))
    for shape in args.shapes:
        model, tokenizer, _, _ = build(shape, artifacts)
        parameters = sum(p.numel() for p in model.parameters()) / 1e6
        converted = Path(tempfile.mkdtemp(prefix=f"ct2-{shape}-")) / compute_type
        start = time.perf_counter()
        ensure_converted(converted, ComputeType(compute_type), {"random": shape},
                         lambda m=model, t=tokenizer: (m, t), force=True)  # fmt: skip
        print(f"  {shape}: {parameters:.0f} M parameters, converted to {compute_type} in "
              f"{time.perf_counter() - start:.0f} s", flush=True)  # fmt: skip
        del model
        job = {"shape": shape, "artifacts": artifacts, "threads": args.threads,
               "batches": args.batches, "contexts": args.contexts, "device": args.device,
               "converted": str(converted), "compute_type": compute_type}  # fmt: skip
        results = {}
        for runtime in ("torch", "ctranslate2"):
            with ctx.Pool(1) as pool:
                results[runtime] = pool.apply(time_runtime, ({**job, "runtime": runtime},))
        names = {"torch": torch_name, "ctranslate2": f"ctranslate2 {compute_type}"}
        for runtime, name in names.items():
            r = results[runtime]
            rates = " | ".join(f"{r['rates'][b]:.3f}" for b in args.batches)
            cuts = f"{100 * r['cut_share']:.0f}%" if runtime == "ctranslate2" else ""
            print(f"| {shape} | {name} | {rates} | {r['peak_gib']:.2f} GiB | {cuts} |")
        ratios = ", ".join(
            f"batch {b}: {results['ctranslate2']['rates'][b] / results['torch']['rates'][b]:.2f}x"
            for b in args.batches
        )
        print(f"| {shape} | ratio | {ratios} | | |", flush=True)


def agreement(artifacts: str, threads: int) -> None:
    """int8 against torch on the trained t5_tiny: top-1 and candidate sets on dev contexts."""
    run = tiny_stack(f"paths.artifacts={artifacts}")
    dev = list(load_from_disk(str(run.dataset / "dataset"))["dev"]["input"])
    torch_policy = SwiftPolicy.from_artifact(run.swift, device="cpu")
    ranked = {"torch float32": torch_policy.propose(dev)}
    for compute_type in (ComputeType.float32, ComputeType.int8):
        policy = SwiftPolicy.from_artifact(run.swift, runtime=SwiftRuntime.ctranslate2,
                                           ct2=CT2Config(compute_type, threads))  # fmt: skip
        ranked[f"ctranslate2 {compute_type}"] = policy.propose(dev)
    reference = ranked["torch float32"]
    print(f"\ntrained t5_tiny, {len(dev)} dev contexts, against torch float32:")
    for name, candidates in ranked.items():
        same_top = sum(a[0] == b[0] for a, b in zip(candidates, reference, strict=True))
        same_set = sum(set(a) == set(b) for a, b in zip(candidates, reference, strict=True))
        same = sum(a == b for a, b in zip(candidates, reference, strict=True))
        print(f"  {name}: same top-1 {same_top}/{len(dev)}, same candidate set "
              f"{same_set}/{len(dev)}, same list in order {same}/{len(dev)}")  # fmt: skip


def smoke(artifacts: str) -> None:
    """The swift_only score on eval=smoke under each runtime (real simulator)."""
    from recipes.evaluate import evaluate

    print("\nswift_only on eval=smoke (trained t5_tiny):")
    for overrides in ([], ["model.runtime=ctranslate2", "model.ct2.compute_type=int8"]):
        cfg = _root_config(artifacts, *overrides)
        start = time.perf_counter()
        with tempfile.TemporaryDirectory() as out:
            run = evaluate(cfg, Path(out))
        overall = run.results.groups[-1]
        name = "ctranslate2 int8" if overrides else "torch float32"
        print(
            f"  {name}: score {overall.score:.1f} over {overall.episodes} episodes, "
            f"{overall.actions:.1f} actions each ({time.perf_counter() - start:.0f} s)"
        )


def _root_config(artifacts: str, *overrides: str) -> Any:
    from common import TINY, compose_config

    return compose_config("recipe=evaluate", *TINY, "agent=swift_only", "eval=smoke",
                          f"paths.artifacts={artifacts}",
                          f"paths.outputs={tempfile.mkdtemp(prefix='swift-runtime-')}",
                          *overrides)  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    default_artifacts = os.environ.get("SWIFTSAGE_ARTIFACTS", str(ROOT / "artifacts"))
    parser.add_argument("--artifacts", default=default_artifacts)
    parser.add_argument("--shapes", nargs="+", choices=list(SHAPES), default=list(SHAPES))
    parser.add_argument("--batches", nargs="+", type=int, default=[1, 4, 16])
    parser.add_argument("--contexts", type=int, default=16, help="contexts per batch size")
    parser.add_argument("--threads", type=int, default=1, help="per runtime (shared cores)")
    parser.add_argument("--device", choices=["cpu", "cuda"], default="cpu")
    parser.add_argument("--no-smoke", action="store_true", help="skip agreement and smoke")
    args = parser.parse_args()
    if args.device == "cuda" and not torch.cuda.is_available():
        parser.error("no CUDA GPU here (torch sees none)")
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    print(f"{os.cpu_count()} CPU cores, {args.threads} threads per runtime, device {args.device},"
          f" {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}", flush=True)  # fmt: skip
    speed(args, args.artifacts)
    if not args.no_smoke:
        agreement(args.artifacts, args.threads)
        smoke(args.artifacts)
    sys.stdout.flush()


if __name__ == "__main__":
    main()
