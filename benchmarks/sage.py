"""Sage's cost on recorded episode states: tokens per call, actions per buffer, cache replay.

    python benchmarks/sage.py [--llm smollm2_local] [--tasks 1-1 2-1 4-2 6-2] [--artifacts DIR]

The states are fixed: for each task, the first dev variation's gold path (the paper's
``easy`` simplifications) cut at 40 % of its steps, i.e. Sage called mid-episode with a
real history. Demonstrations come from two train variations of the same task. Both are
recorded once with the simulator under ``<artifacts>/bench/sage`` and reused afterwards.

Each state gets one Sage call pair (plan, ground) on the chosen LLM with an empty cache
(``--llm gpt4`` with OPENAI_API_KEY set gives the paper-comparable figure; the default,
the offline SmolLM2-135M, is real but weak, and its live pass takes 5–20 minutes on two
cores). Printed: prompt tokens per call as the LLM counted them and with GPT-4's
tokenizer, actions per buffer, tokens per buffered action (the paper's 757 tokens per
action also counts Swift's free actions, so a Sage-only figure is an upper bound on it),
and how fast the same calls replay from the cache (calls/s). A small model that loops
("TELEPORT(stove)" 20 times) inflates the buffer: the distinct count shows it.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

from common import compose_run
from swiftsage.data.collect import GoldJob, replay_gold
from swiftsage.data.trajectories import Trajectory, TrajectoryStore
from swiftsage.env import ScienceWorldSession, jvm_options
from swiftsage.jsonl import read_lines
from swiftsage.llm import LLM
from swiftsage.llm.backend import load_litellm
from swiftsage.sage import Sage, SageState, build_memory
from swiftsage.tasks import get_task

TASKS = ("1-1", "2-1", "4-2", "6-2")
STATE_AT = 0.4
PAPER_TPA = 757.07
MIN_REPLAY_S = 1.0


def record(root: Path, tasks: list[str]) -> TrajectoryStore:
    """Gold replays (1 dev, 2 train per task) in ``root``, collected once."""
    store = TrajectoryStore(root)
    missing = [
        t
        for t in tasks
        if not (store.shard("dev", t).is_file() and store.shard("train", t).is_file())
    ]
    if missing:
        print(f"recording gold replays of {missing} under {root} (once)")
        with ScienceWorldSession(jvm_options(compose_run().env)) as session:
            for task_id in missing:
                session.load(get_task(task_id), 0)
                wanted = [("dev", session.split_variations("dev")[0])]
                wanted += [("train", v) for v in session.split_variations("train")[:2]]
                for split, variation in wanted:
                    job = GoldJob(task_id, variation, split, "easy", 10_000, 3)
                    store.append(replay_gold(session, job)[0])
    return store


def states(store: TrajectoryStore, tasks: list[str]) -> list[SageState]:
    """Per task, the first dev trajectory just before 40 % of its steps."""
    result = []
    for task_id in tasks:
        trajectory = Trajectory.from_dict(next(read_lines(store.shard("dev", task_id))))
        result.append(SageState.before_step(trajectory, int(len(trajectory.steps) * STATE_AT)))
    return result


def gpt4_tokens(messages: list[dict]) -> int:
    return load_litellm().token_counter(model="gpt-4", messages=messages)


def measure(sage: Sage, episode_states: list[SageState]) -> list[dict[str, int]]:
    """One live plan + ground per state; prints a row per state."""
    print(
        "| task | step | plan prompt (LLM / GPT-4 tok) | plan out | ground prompt (LLM / GPT-4)"
        " | ground out | actions (distinct) | reprompt | seconds |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---|---:|")
    rows = []
    for state in episode_states:
        start = time.perf_counter()
        plan = sage.plan(state)
        grounding = sage.ground(state, plan)
        seconds = time.perf_counter() - start
        memory = build_memory(state, sage.memory_cfg)
        demos = sage.demos.for_task(state.task_id) if sage.demos else ()
        row = {
            "tokens": plan.usage.total_tokens + sum(u.total_tokens for u in grounding.usage),
            "plan_prompt": plan.usage.prompt_tokens,
            "ground_prompt": grounding.usage[0].prompt_tokens,
            "plan_gpt4": gpt4_tokens(sage.prompts.plan(memory)),
            "ground_gpt4": gpt4_tokens(sage.prompts.ground(memory, plan.text, demos)),
            "actions": len(grounding.actions),
            "distinct": len(set(grounding.actions)),
        }
        rows.append(row)
        print(
            f"| {state.task_id} | {len(state.steps)} | {row['plan_prompt']:,} / "
            f"{row['plan_gpt4']:,} | {plan.usage.completion_tokens} | "
            f"{sum(u.prompt_tokens for u in grounding.usage):,} / {row['ground_gpt4']:,} | "
            f"{sum(u.completion_tokens for u in grounding.usage)} | "
            f"{row['actions']} ({row['distinct']}) | "
            f"{'yes' if grounding.reprompted else 'no'} | {seconds:.1f} |"
        )
    return rows


def summarise(rows: list[dict[str, int]]) -> None:
    def mean(key: str) -> float:
        return statistics.mean(r[key] for r in rows)

    print(
        f"\nprompt tokens per call, LLM's tokenizer: plan {mean('plan_prompt'):,.0f}, "
        f"ground {mean('ground_prompt'):,.0f}; GPT-4's tokenizer: plan {mean('plan_gpt4'):,.0f}, "
        f"ground {mean('ground_gpt4'):,.0f}"
    )
    print(
        f"actions per buffer: {mean('actions'):.2f}, distinct {mean('distinct'):.2f} "
        "(paper: about 5)"
    )
    actions = sum(r["actions"] for r in rows)
    tpa = f"{sum(r['tokens'] for r in rows) / actions:,.0f}" if actions else "n/a (none parsed)"
    print(f"tokens per buffered action (Sage only): {tpa}; paper, SwiftSage overall: {PAPER_TPA}")


def replay(sage: Sage, episode_states: list[SageState]) -> None:
    """The same calls again, all from the cache, for at least ``MIN_REPLAY_S``."""
    calls, start = 0, time.perf_counter()
    while calls == 0 or time.perf_counter() - start < MIN_REPLAY_S:
        for state in episode_states:
            plan = sage.plan(state)
            grounding = sage.ground(state, plan)
            assert plan.usage.cached and all(u.cached for u in grounding.usage)
            calls += 1 + len(grounding.usage)
    elapsed = time.perf_counter() - start
    print(f"cache replay: {calls} calls in {elapsed:.2f} s = {calls / elapsed:,.0f} calls/s")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--llm", default="smollm2_local")
    parser.add_argument("--tasks", nargs="*", default=list(TASKS))
    parser.add_argument("--artifacts", default=os.environ.get("SWIFTSAGE_ARTIFACTS", "artifacts"))
    parser.add_argument(
        "--cache-dir", help="response cache to use (default: a new, empty one, so calls are live)"
    )
    parser.add_argument(
        "overrides", nargs="*", help="extra config overrides, e.g. llm.max_tokens=512"
    )
    args = parser.parse_args()
    artifacts = Path(args.artifacts)
    store = record(artifacts / "bench" / "sage", args.tasks)
    episode_states = states(store, args.tasks)
    cfg = compose_run(
        f"llm={args.llm}",
        f"paths.artifacts={artifacts}",
        f"llm.cache_dir={args.cache_dir or tempfile.mkdtemp(prefix='sage-bench-cache-')}",
        *args.overrides,
    )
    sage = Sage.from_config(LLM.from_config(cfg.llm), cfg.prompt, store.root)
    print(f"\nllm={args.llm} ({cfg.llm.model}), prompt={cfg.prompt.name}@v{cfg.prompt.version}")
    summarise(measure(sage, episode_states))
    replay(sage, episode_states)


if __name__ == "__main__":
    main()
