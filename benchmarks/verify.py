"""Verifying a bundle against making the run: seconds per episode (ratio) and bundle size.

    python benchmarks/verify.py [--run DIR ...] [--variations 2] [--steps 30] [--sage-steps 10]

Without ``--run`` it makes its own runs under artifacts/bench/verify, all offline on the
CPU with one simulator worker: ``swift_only`` and ``swiftsage`` with the tiny t5_tiny
Swift (data=tiny, prepared and trained first if missing) and, for SwiftSage, the in-process
SmolLM2-135M (``llm=smollm2_local``, the quickstart's LLM), on the short test variations
of 4-2 and 7-1 (SwiftSage as in the quickstart: one variation each, 10 steps). Each run is
bundled and verified (one worker); the figures are the mean
seconds per episode of the run and of its replay, their ratio, the bundle's bytes per
episode and how many episodes replayed exactly.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

import torch
from hydra import compose, initialize_config_dir

from recipes.evaluate import evaluate
from swiftsage.config import register_schemas
from swiftsage.data.prepare import prepare_data
from swiftsage.evaluate.bundle import write_bundle
from swiftsage.evaluate.records import finished_by_key, run_records
from swiftsage.evaluate.verify import verify_bundle
from swiftsage.swift.training import train_swift

CONF = Path(__file__).resolve().parents[1] / "conf"


def make_runs(root: Path, variations: int, steps: int, sage_steps: int) -> list[Path]:
    """The benchmark's own runs (reused when they exist)."""
    common = [
        "data=tiny", "model=t5_tiny", "trainer=cpu", "trainer.max_steps=100", "logger=none",
        "eval=smoke", "eval.tasks=[4-2,7-1]", "env.num_workers=1", "progress=false",
        f"paths.outputs={root / 'outputs'}", "llm=smollm2_local", "llm.max_tokens=128",
        "recipe=evaluate", "env.start_timeout_s=600",
    ]  # fmt: skip
    agents = {
        "swift_only": [f"eval.variations_per_task={variations}", f"eval.step_limit={steps}"],
        "swiftsage": ["eval.variations_per_task=1", f"eval.step_limit={sage_steps}"],
    }
    folders = []
    for agent, overrides in agents.items():
        with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
            cfg = compose("config", overrides=[*common, f"agent={agent}", *overrides])
        prepare_data(cfg.data, cfg.env, Path(cfg.paths.artifacts), progress=False)
        train_swift(cfg, Path(tempfile.mkdtemp()))
        folders.append(evaluate(cfg, root / "hydra" / agent).folder)
    return folders


def measure(folder: Path, work: Path) -> None:
    records = list(finished_by_key(run_records(folder)).values())
    bundle = work / f"{folder.parent.name}-{folder.name}.tar.gz"
    write_bundle(folder, bundle)
    report = verify_bundle(bundle, work / f"replay-{folder.name}", num_workers=1)
    made = statistics.mean(r.seconds for r in records)
    again = report.episode_seconds
    print(
        f"{records[0].agent:>10}: {len(records)} episodes, "
        f"{statistics.mean(len(r.steps) for r in records):.1f} steps each | run "
        f"{made:7.2f} s/episode | verify {again:6.2f} s/episode | ratio {again / made:5.3f} | "
        f"bundle {bundle.stat().st_size / len(records) / 1024:7.1f} KiB/episode | "
        f"{report.matched}/{len(report.checks)} replayed exactly"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--run", action="append", type=Path, help="a run folder to bundle")
    parser.add_argument("--variations", type=int, default=2)
    parser.add_argument("--steps", type=int, default=30)
    parser.add_argument("--sage-steps", type=int, default=10)
    parser.add_argument("--root", type=Path, default=Path("artifacts/bench/verify"))
    args = parser.parse_args()
    torch.set_num_threads(1)  # the JVM needs the other core
    register_schemas()
    folders = args.run or make_runs(
        args.root.resolve(), args.variations, args.steps, args.sage_steps
    )
    with tempfile.TemporaryDirectory() as tmp:
        for folder in folders:
            measure(folder, Path(tmp))


if __name__ == "__main__":
    main()
