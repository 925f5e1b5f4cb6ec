"""Gold-trajectory collection speed: 1 vs 2 workers, per-stage time, full-dataset projection.

    python benchmarks/collect.py [--per-task 2] [--tasks 1-1 4-2 ...]

Replays the same variation set (the first ``--per-task`` selected train variations of each
task) with 1 and then 2 workers, each pool warmed up first (a cold JVM's JIT alone keeps
a core busy), and prints variations/s, steps/s, the speed-up, where a replay's time goes,
and the projected wall time for the paper's full train + dev selection.
"""

from __future__ import annotations

import argparse
import statistics
import time
from collections import defaultdict

from common import compose_run
from swiftsage.data.collect import GoldJob, replay_gold
from swiftsage.data.selection import select_variations
from swiftsage.env import EnvConfig, ScienceWorldSession, open_pool, splits_of
from swiftsage.tasks import TASK_IDS, get_task


def valid_action_cost(session: ScienceWorldSession, job: GoldJob) -> list[float]:
    """Seconds per valid-action enumeration along one gold replay (a pool job)."""
    task = get_task(job.task_id)
    session.load(task, job.variation, gold_path=True, step_limit=job.step_limit)
    costs = []
    for action in session.gold_actions():
        start = time.perf_counter()
        session.valid_actions()
        costs.append(time.perf_counter() - start)
        session.step(action, resolve_ambiguity=False)
    return costs


def timed_run(env: EnvConfig, workers: int, jobs: list[tuple]) -> tuple[float, list]:
    with open_pool(env, workers=workers, worlds_per_jvm=1) as pool:
        warm = [(("warm", i), jobs[i % len(jobs)][1]) for i in range(workers)]
        list(pool.map_unordered(replay_gold, warm))
        start = time.perf_counter()
        results = list(pool.map_unordered(replay_gold, jobs))
        return time.perf_counter() - start, results


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--per-task", type=int, default=2)
    parser.add_argument("--tasks", nargs="*", default=list(TASK_IDS))
    args = parser.parse_args()
    run = compose_run()  # data=paper, env=scienceworld
    data, down, env = run.data, run.data.downsample, run.env

    catalog = splits_of(TASK_IDS, env)
    selection = {
        t: select_variations(get_task(t), catalog[t], data.splits, down.variation_caps, down.seed)
        for t in TASK_IDS
    }
    jobs = [
        ((t, v), GoldJob(t, v, "train", "", data.collect_step_limit, data.max_attempts))
        for t in args.tasks
        for v in selection[t]["train"][: args.per_task]
    ]
    jobs.sort(key=lambda job: -get_task(job[0][0]).oracle_length)
    print(f"{len(jobs)} gold replays ({args.per_task} per task, {len(args.tasks)} tasks)\n")

    runs = {}
    for workers in (1, 2):
        seconds, results = timed_run(env, workers, jobs)
        failed = [r.key for r in results if not r.ok]
        steps = sum(r.value[1].steps for r in results if r.ok)
        runs[workers] = (seconds, results)
        print(
            f"{workers} worker{'s' if workers > 1 else ' '}: {seconds:7.1f} s  "
            f"{len(jobs) / seconds:6.2f} variations/s  {steps / seconds:7.1f} steps/s"
            + (f"  ({len(failed)} failed: {failed})" if failed else "")
        )
    speedup = runs[1][0] / runs[2][0]
    print(f"speed-up 1 → 2 workers: {speedup:.2f}x (target >= 1.7x)\n")

    timings = [r.value[1] for r in runs[1][1] if r.ok]
    gold, replay = sum(t.gold_s for t in timings), sum(t.replay_s for t in timings)
    steps = sum(t.steps for t in timings)
    with open_pool(env, workers=1, worlds_per_jvm=1) as pool:
        sample = jobs[:: max(1, len(jobs) // 10)]
        costs = [c for r in pool.map_unordered(valid_action_cost, sample) if r.ok for c in r.value]
    valid_ms = 1000 * statistics.mean(costs)
    print("where a replay's time goes (1 worker):")
    print(f"  gold-sequence computation  {gold:7.1f} s  ({1000 * gold / len(timings):6.0f} ms/var)")
    print(f"  replay (fast step path)    {replay:7.1f} s  ({1000 * replay / steps:6.1f} ms/step)")
    print(
        f"  valid-action enumeration   {valid_ms:7.1f} ms/call (never on the collection path; "
        f"every step would add {valid_ms * steps / 1000:.0f} s here)\n"
    )

    per_task = defaultdict(list)
    for result in runs[1][1]:
        if result.ok:
            per_task[result.key[0]].append(result.value[1].gold_s + result.value[1].replay_s)
    one_worker = sum(
        statistics.mean(per_task[t]) * (len(selection[t]["train"]) + len(selection[t]["dev"]))
        for t in args.tasks
        if per_task[t]
    )
    total = sum(len(selection[t]["train"]) + len(selection[t]["dev"]) for t in args.tasks)
    print(f"projected full default dataset ({total:,} train + dev variations):")
    print(f"  1 worker  {one_worker / 60:6.1f} min")
    print(f"  2 workers {one_worker / speedup / 60:6.1f} min (target < 45 min)")


if __name__ == "__main__":
    main()
