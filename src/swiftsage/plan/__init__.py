"""Before a recipe's first stage: the plan (stages, what is cached, estimates) and the
preflight checks of everything the stages will need."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from swiftsage.config.run import RunConfig
from swiftsage.plan.preflight import PreflightError, preflight
from swiftsage.plan.stages import Stage, StagePlan, plan_stages, render_plan

__all__ = ["PreflightError", "Stage", "StagePlan", "begin", "plan_stages", "render_plan"]


def begin(run: RunConfig, recipe: str, stages: Sequence[Stage], *, eval_folder: Path | None = None,
          dry_run: bool = False) -> bool:  # fmt: skip
    """Print the plan, then check what the stages need (raising :class:`PreflightError`);
    ``True`` when the recipe should go on (not a dry run)."""
    plans = plan_stages(run, stages, eval_folder)
    print(render_plan(plans, recipe), flush=True)
    todo = [p.stage for p in plans if not p.cached]
    preflight(run, todo, call_llms=run.check_keys and not dry_run)
    if dry_run:
        print("recipe.dry_run=true: nothing was run (drop it to start)")
    return not dry_run
