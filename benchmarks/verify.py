"""Verifying a bundle against making the run: seconds per episode (ratio) and bundle size.

    python benchmarks/verify.py [--run DIR ...] [--variations 2] [--steps 30]

Without ``--run`` it makes its own runs under artifacts/bench/verify, all offline on the
CPU with one simulator worker, on the short test variations of 4-2 and 7-1: ``swift_only``
and ``swiftsage`` with the tiny t5_tiny Swift (data=tiny, prepared and trained first if
missing), SwiftSage's Sage answering from the scripted OpenAI-compatible server of the
tests (instant answers: the figures leave out LLM latency, which a replay never pays).
Each run is bundled and verified (one worker); the figures are the mean seconds per
episode of the run and of its replay, their ratio, the bundle's bytes per episode and how
many episodes replayed exactly.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from pathlib import Path

import torch

from common import TINY, compose_config, tiny_stack
from helpers.llm_server import Reply, ScriptedLLMServer
from recipes.bundle import bundle_run
from recipes.evaluate import evaluate
from recipes.verify import replay_bundle
from swiftsage.evaluate.play.records import finished_by_key, run_records


def _answer(body: dict) -> Reply:
    """Sage's scripted answers: a plan, then a two-action buffer."""
    if "Action 1:" in body["messages"][-1]["content"]:
        return Reply("Action 1: TELEPORT(kitchen)\nAction 2: LOOK(bowl)", prompt_tokens=400)
    return Reply("Q1: find the thing.\nQ2: go to the kitchen.", prompt_tokens=900)


def make_runs(root: Path, variations: int, steps: int) -> list[Path]:
    """The benchmark's own runs (reused when they exist)."""
    folders = []
    with ScriptedLLMServer(_answer) as server:
        common = [
            "eval=smoke", "eval.tasks=[4-2,7-1]", "env.num_workers=1",
            f"paths.outputs={root / 'outputs'}", "recipe=evaluate",
            f"eval.variations_per_task={variations}", f"eval.step_limit={steps}",
            "env.start_timeout_s=600", "llm=vllm", "llm.model=openai/scripted",
            f"llm.api_base={server.base_url}", f"llm.cache_dir={root / 'llm_cache'}",
        ]  # fmt: skip
        for agent in ("swift_only", "swiftsage"):
            tiny_stack(*common, f"agent={agent}")
            cfg = compose_config(*TINY, *common, f"agent={agent}")
            folders.append(evaluate(cfg, root / "hydra" / agent).folder)
    return folders


def measure(folder: Path, work: Path) -> None:
    records = list(finished_by_key(run_records(folder)).values())
    bundle = work / f"{folder.parent.name}-{folder.name}.tar.gz"
    bundle_run(folder, bundle)
    report = replay_bundle(bundle, work / f"replay-{folder.name}", workers=1)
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
    parser.add_argument("--root", type=Path, default=Path("artifacts/bench/verify"))
    args = parser.parse_args()
    torch.set_num_threads(1)  # the JVM needs the other core
    folders = args.run or make_runs(args.root.resolve(), args.variations, args.steps)
    with tempfile.TemporaryDirectory() as tmp:
        for folder in folders:
            measure(folder, Path(tmp))


if __name__ == "__main__":
    main()
