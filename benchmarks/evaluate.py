"""Evaluation speed of ``swift_only``: 1 vs 2 workers, Swift waiting for all episodes or not.

    python benchmarks/evaluate.py [--episodes-per-task 4] [--steps 30] [--split-only]

Uses the tiny offline setup (data=tiny, model=t5_tiny; prepared and trained first if
missing, under artifacts/) and prints episodes/min, agent steps/s, the ratios, and where
the time goes (simulator steps, valid-action lists, Swift, the agent itself). Then the
wall time of one 1-worker run split into simulator, Swift, agent logic and bookkeeping
(the rest: records, scheduling), under each Swift runtime: torch and CTranslate2 int8.
The trained t5_tiny decides what is played; what Swift would cost at the paper's model
size is measured apart, per context, by ``benchmarks/swift_runtime.py``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import torch

from common import assemble_agents, tiny_stack
from swiftsage.config.run import RunConfig
from swiftsage.env import open_pool
from swiftsage.evaluate.play.evaluation import select_episodes
from swiftsage.evaluate.play.records import EpisodeLog
from swiftsage.evaluate.play.runner import Evaluator, RunSummary


def run(cfg: RunConfig, make_agent, policy, episodes, workers: int, wait: bool) -> RunSummary:
    settings = replace(cfg.eval.settings_for(cfg.env, cfg.agent, policy), batch_swift=wait)
    with tempfile.TemporaryDirectory() as tmp, open_pool(cfg.env, workers=workers) as pool:
        warm = Evaluator(pool, make_agent, agent_name="warm", config_hash="w",
                         episode_log=EpisodeLog(Path(tmp) / "warm.jsonl"), settings=settings,
                         policy=policy, progress=False)  # fmt: skip
        warm.run(episodes[:workers])
        evaluator = Evaluator(pool, make_agent, agent_name="swift_only", config_hash="b",
                              episode_log=EpisodeLog(Path(tmp) / "episodes.jsonl"),
                              settings=settings, policy=policy, progress=False)  # fmt: skip
        return evaluator.run(episodes)


RUNTIMES = {"torch float32": (), "ctranslate2 int8": ("model.runtime=ctranslate2",
                                                      "model.ct2.compute_type=int8")}  # fmt: skip


def runtime_split(overrides: tuple[str, ...], episodes) -> None:
    """One worker, so that the parts add up: the wall time into simulator, Swift, agent
    logic and bookkeeping, under each runtime."""
    print("\nwall time of a 1-worker run (t5_tiny plays; the same episodes):")
    for name, runtime in RUNTIMES.items():
        cfg = tiny_stack(*overrides, *runtime)
        make_agent, policy = assemble_agents(cfg)
        start = time.perf_counter()
        summary = run(cfg, make_agent, policy, episodes, workers=1, wait=True)
        wall = summary.seconds
        t = summary.timings
        rest = wall - t["simulator"] - t["swift"] - t["agent"]
        print(
            f"  {name}: {wall:.1f} s for {summary.steps} steps = simulator {t['simulator']:.1f}"
            f" s ({100 * t['simulator'] / wall:.0f}%), Swift {t['swift']:.1f} s "
            f"({100 * t['swift'] / wall:.0f}%), agent {t['agent']:.2f} s "
            f"({100 * t['agent'] / wall:.0f}%), bookkeeping {rest:.1f} s "
            f"({100 * rest / wall:.0f}%)  [{time.perf_counter() - start:.0f} s with start-up]"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--episodes-per-task", type=int, default=4)
    parser.add_argument("--steps", type=int, default=30)
    parser.add_argument("--split-only", action="store_true", help="only the runtime split")
    args = parser.parse_args()
    torch.set_num_threads(1)  # the JVMs need the other core
    overrides = (
        "agent=swift_only", "eval=smoke", "eval.tasks=[4-2,7-1,6-2]",
        f"eval.step_limit={args.steps}", f"eval.variations_per_task={args.episodes_per_task}",
    )  # fmt: skip
    cfg = tiny_stack(*overrides)
    make_agent, policy = assemble_agents(cfg)
    episodes = select_episodes(cfg.eval, cfg.env)
    print(f"{len(episodes)} swift_only episodes of up to {args.steps} steps (t5_tiny, CPU)\n")
    if args.split_only:
        runtime_split(overrides, episodes)
        return

    results = {}
    for workers, wait in ((1, True), (2, True), (2, False), (4, True), (4, False)):
        start = time.perf_counter()
        summary = run(cfg, make_agent, policy, episodes, workers, wait)
        seconds = time.perf_counter() - start
        results[(workers, wait)] = summary
        t = summary.timings
        print(
            f"{workers} worker(s), {'waiting for all' if wait else 'steps as they come'}: "
            f"{60 * summary.finished / summary.seconds:6.1f} episodes/min  "
            f"{summary.steps / summary.seconds:6.1f} steps/s  ({seconds:.0f} s with start-up)"
        )
        print(
            f"    time: simulator {t['simulator']:.1f} s (valid-action lists "
            f"{t['valid_actions']:.1f} s), Swift {t['swift']:.1f} s, agent {t['agent']:.2f} s"
        )
    speed = {key: s.steps / s.seconds for key, s in results.items()}
    print(f"\n2 vs 1 workers (waiting): {speed[(2, True)] / speed[(1, True)]:.2f}x steps/s")
    for workers in (2, 4):
        ratio = speed[(workers, True)] / speed[(workers, False)]
        print(f"waiting for all vs not ({workers} workers): {ratio:.2f}x steps/s")
    print("(the simulator runs in the workers in parallel, so its time can exceed the wall time)")
    runtime_split(overrides, episodes)


if __name__ == "__main__":
    main()
