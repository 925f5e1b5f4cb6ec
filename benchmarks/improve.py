"""The improvement loop offline: does Swift need Sage less after each round?

    python benchmarks/improve.py [--rounds 3] [--llm gold_expert] [--train 6]
                                 [--order spread] [--variations 6] [--dev 8] [--steps 40]
                                 [--train-steps 40] [--harvested-weight 2]
                                 [--critical-confidence P] [--seeds 0,1,2]
                                 [EXTRA_OVERRIDE …]

Runs ``recipe=improve`` on the tiny stack (data=tiny with ``--train`` train and ``--dev``
dev variations per task, chosen by ``--order``: ``spread`` evenly over each split, or its
``first`` ones; the t5_tiny Swift trained on the CPU by the recipes for 100 steps, reused
once made under ``artifacts/``): ``--rounds`` rounds of SwiftSage playing ``--variations``
of the prepared train variations per task, harvesting, fine-tuning for
``--train-steps`` optimizer steps on the oracle data with each harvested example
``--harvested-weight`` times, and evaluating on the prepared dev variations. Sage's
LLM is ``--llm``: the gold-path expert by default (``llm=gold_expert``, the imitation
loop's expert, not a model), or e.g. ``smollm2_local`` (a real 135M LLM, slow on a CPU).
With ``--critical-confidence P`` Swift takes a critical action (``focus on``) itself when
its beam gives it probability P or more (``switch.critical_confidence``; off by default,
as in every preset). ``--seeds 0,1,2`` runs the whole loop once per training seed of the
tiny Swift (``model.train.seed``: its round-0 training and every fine-tune), since one
seed's 6-2 episodes can move the figures by more than the rounds do.

Prints the loop's table (``improve.md``) and the target per seed, then a line per seed:
Sage's share of actions and LLM calls per episode fall from round 1 to the last round,
while the dev score does not fall by more than its confidence interval.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from common import TINY, compose_config
from recipes.improve import improve
from swiftsage.improve.report import RoundRow


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--llm", default="gold_expert")
    parser.add_argument("--train", type=int, default=6, help="prepared train variations per task")
    parser.add_argument(
        "--order",
        choices=("spread", "first"),
        default="spread",
        help="data.variation_order: which train and dev variations are prepared",
    )
    parser.add_argument(
        "--variations", type=int, default=6, help="prepared train variations played per task"
    )
    parser.add_argument("--dev", type=int, default=8, help="prepared dev variations per task")
    parser.add_argument("--steps", type=int, default=40, help="episode step limit")
    parser.add_argument("--train-steps", type=int, default=40, help="fine-tune steps per round")
    parser.add_argument(
        "--harvested-weight",
        type=float,
        default=2.0,
        help="times each harvested example enters a round's training split",
    )
    parser.add_argument(
        "--critical-confidence",
        type=float,
        default=None,
        help="switch.critical_confidence: Swift's probability at which it takes a focus itself",
    )
    parser.add_argument("--seeds", default="0,1,2", help="training seeds, comma-separated")
    parser.add_argument("overrides", nargs="*", help="more run.py overrides")
    args = parser.parse_args()
    verdicts = {seed: run_seed(args, seed) for seed in map(int, args.seeds.split(","))}
    print("\nseed | Sage % r1 → last | LLM calls/ep r1 → last | score r1 → last | target")
    for seed, (first, last, met) in verdicts.items():
        print(f"{seed} | {first.sage_share:.1f} → {last.sage_share:.1f} | "
              f"{first.llm_calls:.2f} → {last.llm_calls:.2f} | "
              f"{first.score:.1f} → {last.score:.1f} | {'met' if met else 'NOT met'}")  # fmt: skip
    print(f"target met on {sum(met for *_, met in verdicts.values())} of {len(verdicts)} seeds")


def run_seed(args: argparse.Namespace, seed: int) -> tuple[RoundRow, RoundRow, bool]:
    """One whole loop with Swift trained from ``seed``: round 1's row, the last, and
    whether the target was met."""
    out = Path(tempfile.mkdtemp(prefix=f"improve-bench-seed{seed}-"))
    cfg = compose_config(
        *TINY, "recipe=improve", f"llm={args.llm}", f"improve.rounds={args.rounds}",
        f"improve.play.variations_per_task={args.variations}", f"eval.step_limit={args.steps}",
        f"data.splits.train={args.train}", f"data.variation_order={args.order}",
        f"improve.max_steps={args.train_steps}", f"data.splits.dev={args.dev}",
        f"improve.mix.harvested={args.harvested_weight}", "explorer.enabled=false",
        f"switch.critical_confidence={_null(args.critical_confidence)}",
        f"model.train.seed={seed}", *args.overrides,
    )  # fmt: skip
    start = time.perf_counter()
    rows = improve(cfg, out)
    minutes = (time.perf_counter() - start) / 60
    print(f"\nseed {seed}: {len(rows) - 1} rounds with llm={args.llm} in {minutes:.1f} min; "
          f"report in {out}")  # fmt: skip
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
    target = ("Sage's share of actions falls", "LLM calls per episode fall",
              "dev score falls by no more than its CI")  # fmt: skip
    return first, last, all(checks[name] for name in target)


def _null(value: float | None) -> str:
    return "null" if value is None else str(value)


if __name__ == "__main__":
    main()
