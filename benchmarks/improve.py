"""The improvement loop offline: does Swift need Sage less after each round?

    python benchmarks/improve.py [--rounds 3] [--llm gold_expert] [--variations 4]
                                 [--dev 4] [--steps 40] [--train-steps 40]
                                 [--harvested-weight 2] [EXTRA_OVERRIDE …]

Runs ``recipe=improve`` on the tiny stack (data=tiny with ``--dev`` dev variations per
task, the t5_tiny Swift trained on the CPU by the recipes for 100 steps, reused once made
under ``artifacts/``): ``--rounds`` rounds of SwiftSage playing ``--variations`` train
variations per task (data=tiny prepares 4), harvesting, fine-tuning for ``--train-steps``
optimizer steps on the oracle data with each harvested example ``--harvested-weight``
times, and evaluating on the prepared dev variations. Sage's
LLM is ``--llm``: the gold-path expert by default (``llm=gold_expert``, the imitation
loop's expert, not a model), or e.g. ``smollm2_local`` (a real 135M LLM, slow on a CPU).

Prints the loop's table (``improve.md``) and the target: Sage's share of actions and LLM
calls per episode fall from round 1 to the last round, while the dev score does not fall
by more than its confidence interval.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from common import TINY, compose_config
from recipes.improve import improve


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--llm", default="gold_expert")
    parser.add_argument("--variations", type=int, default=4, help="train variations per task")
    parser.add_argument("--dev", type=int, default=4, help="prepared dev variations per task")
    parser.add_argument("--steps", type=int, default=40, help="episode step limit")
    parser.add_argument("--train-steps", type=int, default=40, help="fine-tune steps per round")
    parser.add_argument(
        "--harvested-weight",
        type=float,
        default=2.0,
        help="times each harvested example enters a round's training split",
    )
    parser.add_argument("overrides", nargs="*", help="more run.py overrides")
    args = parser.parse_args()
    out = Path(tempfile.mkdtemp(prefix="improve-bench-"))
    cfg = compose_config(
        *TINY, "recipe=improve", f"llm={args.llm}", f"improve.rounds={args.rounds}",
        f"improve.play.variations_per_task={args.variations}", f"eval.step_limit={args.steps}",
        f"improve.max_steps={args.train_steps}", f"data.splits.dev={args.dev}",
        f"improve.mix.harvested={args.harvested_weight}", "explorer.enabled=false",
        *args.overrides,
    )  # fmt: skip
    start = time.perf_counter()
    rows = improve(cfg, out)
    minutes = (time.perf_counter() - start) / 60
    print(f"\n{len(rows) - 1} rounds with llm={args.llm} in {minutes:.1f} min; report in {out}")
    first, last = rows[1], rows[-1]
    ci = first.score - (first.score_low if first.score_low is not None else first.score)
    checks = {
        "Sage's share of actions falls": last.sage_share < first.sage_share,
        "Sage's share of actions for need (not critical hand-overs) falls": (
            last.sage_need_share < first.sage_need_share
        ),
        "LLM calls per episode fall": last.llm_calls < first.llm_calls,
        "dev score falls by no more than its CI": last.score >= first.score - ci,
    }
    for check, passed in checks.items():
        print(f"  round 1 → {last.round}: {check}: {'yes' if passed else 'NO'}")


if __name__ == "__main__":
    main()
