"""The simulator's JIT: CPU and wall time of JVM sessions of three sizes, per JIT setting.

    python benchmarks/jvm.py [--short 1] [--long 8] [--repeats 2]

Compares the shipped ``env.java_opts`` (C2-only JIT) with the same options under tiered
compilation (C1, then C2: the JDK's default) and under C1 alone. For each setting and
each session size one JVM is started, and:

* ``start``: one world is loaded and 3 actions are taken (what a pool's JVM does in most
  tests and in a rerun of a finished run);
* ``short`` / ``long``: the gold paths of the first ``--short`` / ``--long`` dev variations
  of 4-2, 6-2 and 7-1 are generated and replayed, with the valid-action list read at every
  step, as an agent that asks for it does.

Prints the JVM's CPU seconds (user + system, from the kernel's accounting of the finished
process) and the session's wall time, each the mean of ``--repeats`` sessions.
"""

from __future__ import annotations

import argparse
import resource
import statistics
import time
from collections.abc import Sequence
from dataclasses import replace

from common import compose_run
from swiftsage.env import JvmOptions, ScienceWorldSession, describe_task, jvm_options
from swiftsage.tasks import get_task

TASKS = ("4-2", "6-2", "7-1")
START_ACTIONS = ("look around", "teleport to kitchen", "look around")
C2_ONLY = ("-XX:-TieredCompilation",)


def jit_settings() -> dict[str, JvmOptions]:
    """The shipped JVM options, and the same without C2-only (tiered) or with C1 only."""
    shipped = jvm_options(compose_run().env)
    tiered = tuple(opt for opt in shipped.java_opts if opt not in C2_ONLY)
    c1 = tuple(opt for opt in tiered if not opt.startswith("-XX:CICompilerCount"))
    return {
        "shipped (C2 only)": shipped,
        "tiered (C1, then C2)": replace(shipped, java_opts=tiered),
        "C1 only": replace(shipped, java_opts=(*c1, "-XX:TieredStopAtLevel=1")),
    }


def children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def play(world: ScienceWorldSession, actions: Sequence[str]) -> int:
    """Take ``actions``, reading the valid-action list before each; how many were taken."""
    for action in actions:
        world.valid_actions()
        world.step(action)
    return len(actions)


def session(options: JvmOptions, per_task: int) -> tuple[float, float, int]:
    """JVM CPU seconds, wall seconds and steps of one session (``per_task`` 0: ``start``)."""
    cpu, start, steps = children_cpu(), time.perf_counter(), 0
    with ScienceWorldSession(options) as world:
        if not per_task:
            world.load(get_task(TASKS[0]), 0, simplifications="easy")
            steps = play(world, START_ACTIONS)
        else:
            for task_id in TASKS:
                for variation in describe_task(world, task_id)["dev"][:per_task]:
                    world.load(get_task(task_id), variation, gold_path=True)
                    steps += play(world, world.gold_actions())
    return children_cpu() - cpu, time.perf_counter() - start, steps


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--short", type=int, default=1, help="dev variations per task")
    parser.add_argument("--long", type=int, default=8, help="dev variations per task")
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    print("| session | JIT | steps | JVM CPU s | wall s |")
    print("|---|---|---:|---:|---:|")
    for name, per_task in (("start", 0), ("short", args.short), ("long", args.long)):
        for jit, options in jit_settings().items():
            runs = [session(options, per_task) for _ in range(args.repeats)]
            cpu = statistics.mean(r[0] for r in runs)
            wall = statistics.mean(r[1] for r in runs)
            print(f"| {name} | {jit} | {runs[0][2]} | {cpu:.1f} | {wall:.1f} |", flush=True)


if __name__ == "__main__":
    main()
