"""The oracle's check on another harness's protocol: do the gold paths fit its step limit?

    python benchmarks/protocols.py [--eval tales] [--workers 2]

For every episode ``eval=NAME`` selects, loads it under the protocol's simplifications
with the simulator's gold path, plays that path up to the protocol's step limit (counting
actions, and the simulator's moves too where ``eval.limit_moves``), and prints per task
the gold path's length, the score it reached and whether it reached 100 within the limit;
then how many of the episodes fit. (``agent=oracle eval=NAME`` records the same check as a
run, whose oracle line every later run of the protocol then prints.)
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

from common import compose_run
from swiftsage.env import ScienceWorldSession, open_pool
from swiftsage.evaluate.play.evaluation import select_episodes
from swiftsage.tasks import TASK_IDS, get_task


@dataclass(frozen=True)
class GoldCheck:
    task_id: str
    variation: int
    simplifications: str
    step_limit: int  # actions
    move_limit: int  # the simulator's moves


def play_gold(session: ScienceWorldSession, job: GoldCheck) -> tuple[int, int, int]:
    """(gold length, score reached, actions taken) within the limits."""
    session.load(get_task(job.task_id), job.variation, simplifications=job.simplifications,
                 step_limit=job.move_limit, gold_path=True)  # fmt: skip
    gold = session.gold_actions()
    score = taken = 0
    for action in gold[: job.step_limit]:
        record = session.step(action)
        score, taken = record.score, taken + 1
        if record.done:
            break
    return len(gold), score, taken


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--eval", default="tales", help="the eval/ option")
    parser.add_argument("--workers", type=int, default=None)
    args = parser.parse_args()
    run = compose_run(f"eval={args.eval}", "agent=oracle")
    settings = run.eval.settings_for(run.env, run.agent)
    with open_pool(run.env, workers=args.workers) as pool:
        episodes = select_episodes(run.eval, run.env)
        jobs = [((t, v), GoldCheck(t, v, settings.simplifications, settings.limit_for(t),
                                   min(settings.move_limit_for(t), 10**9)))
                for t, v in episodes]  # fmt: skip
        found = {r.key: r for r in pool.map_unordered(play_gold, jobs)}
    print(
        f"eval={args.eval}: simplifications {settings.simplifications or 'none'}, "
        f"moves counted: {settings.limit_moves}\n"
    )
    print("| task | variation | limit | gold length | score reached | fits |")
    print("|---|---:|---:|---:|---:|---|")
    fits = 0
    for t, v in sorted(episodes, key=lambda e: (TASK_IDS.index(e[0]), e[1])):
        result = found[t, v]
        if not result.ok or result.value is None:
            print(f"| {t} | {v} | {settings.limit_for(t)} | – | failed: "
                  f"{(result.error or '').splitlines()[-1]} | no |")  # fmt: skip
            continue
        length, score, _ = result.value
        fits += score == 100
        print(f"| {t} | {v} | {settings.limit_for(t)} | {length} | {score} | "
              f"{'yes' if score == 100 else 'no'} |")  # fmt: skip
    print(f"\n{fits} of {len(episodes)} gold paths reach 100 within the limit")


if __name__ == "__main__":
    main()
