"""The loop's report: one row per round (``improve.md``), its curves (``improve.png``), W&B.

Every figure is recomputed from the round's dev run records: score and success with
their bootstrap intervals (the run's own results), the share of actions each module took
(and Sage's share from calls made for a need: not the switch's critical hand-over),
Sage calls (and the critical ones), the critical actions Swift took on its own confidence
(``switch.critical_confidence``), LLM calls, prompt and completion tokens and dollars
per episode; beside them the examples the round harvested and the harvested examples its
Swift trained on. A per-task table splits each round's score, actions, Sage's share and
LLM calls by task.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from swiftsage.evaluate.play.records import EpisodeRecord, StepLog
from swiftsage.evaluate.results.tables import Results


@dataclass(frozen=True)
class TaskRow:
    """One task's dev episodes in one round: where a round's LLM calls went."""

    task: str
    episodes: int
    score: float
    actions: float  # per episode
    sage_share: float  # % of actions from Sage's buffers
    llm_calls: float  # per episode


@dataclass(frozen=True)
class RoundRow:
    """One round's Swift, evaluated inside the agent on the dev episodes."""

    round: int
    run: str  # the dev run folder
    episodes: int
    score: float
    score_low: float | None
    score_high: float | None
    success: float
    success_low: float | None
    success_high: float | None
    swift_share: float  # % of actions chosen by Swift
    sage_share: float  # % of actions from Sage's buffers
    sage_need_share: float  # % of actions from buffers of Sage calls not made by `critical`
    sage_calls: float  # per episode
    critical_calls: float  # per episode: Sage calls the switch's critical rule made
    swift_critical: float  # per episode: critical actions Swift took (critical_confidence)
    llm_calls: float  # per episode
    prompt_tokens: float  # per episode
    completion_tokens: float  # per episode
    usd: float | None  # per episode: recorded prices, else ``price_model``'s, else None
    harvested: int  # new examples this round's play gave (0 for round 0)
    used: int  # harvested examples (with repeats) in this round's training split
    tasks: tuple[TaskRow, ...] = ()  # per task, in the results' order


CRITICAL = "critical"  # the switch's reason for a hand-over Swift's skill cannot avoid


def _call_reason(step: StepLog) -> str | None:
    """Why the switch called Sage at ``step`` (``None``: no call there)."""
    return str(step.switch_reason) if step.info.get("sage_call") else None


def _needed_sage_steps(steps: Sequence[StepLog]) -> int:
    """Sage's actions from buffers of calls made for a need (stuck, invalid, exception…):
    each Sage step belongs to the last call before it."""
    reason, count = None, 0
    for step in steps:
        reason = _call_reason(step) or reason
        count += step.module == "sage" and reason != CRITICAL
    return count


def episode_costs(records: Sequence[EpisodeRecord]) -> dict[str, float]:
    """Per-episode means of the modules' actions and the LLM calls' counts and tokens."""
    n = max(len(records), 1)
    steps = [s for r in records for s in r.reported_steps]
    calls = [c for r in records for s in r.steps for c in s.llm_calls]
    reasons = [_call_reason(s) for r in records for s in r.steps]
    actions = max(len(steps), 1)
    needed = sum(_needed_sage_steps(r.reported_steps) for r in records)
    priced = [c["cost_usd"] for c in calls if c.get("cost_usd") is not None]
    return {
        "swift_share": 100 * sum(s.module == "swift" for s in steps) / actions,
        "sage_share": 100 * sum(s.module == "sage" for s in steps) / actions,
        "sage_need_share": 100 * needed / actions,
        "sage_calls": sum(reason is not None for reason in reasons) / n,
        "critical_calls": reasons.count(CRITICAL) / n,
        "swift_critical": sum(bool(s.info.get("confident_critical")) for s in steps) / n,
        "llm_calls": len(calls) / n,
        "prompt_tokens": sum(int(c.get("prompt_tokens", 0)) for c in calls) / n,
        "completion_tokens": sum(int(c.get("completion_tokens", 0)) for c in calls) / n,
        "recorded_usd": sum(priced) / n if priced else -1.0,
    }


def usd_per_episode(costs: Mapping[str, float], price_model: str | None) -> float | None:
    """Recorded dollars, or the tokens priced as ``price_model`` (litellm's price map)."""
    if costs["recorded_usd"] >= 0:
        return costs["recorded_usd"]
    if price_model is None:
        return None
    from swiftsage.llm.backend import load_litellm

    prompt, completion = load_litellm().cost_per_token(
        model=price_model, prompt_tokens=int(costs["prompt_tokens"]),
        completion_tokens=int(costs["completion_tokens"]),
    )  # fmt: skip
    return float(prompt + completion)


def round_row(index: int, folder: Path, results: Results, records: Sequence[EpisodeRecord],
              harvested: int, used: int, price_model: str | None) -> RoundRow:  # fmt: skip
    overall = results.groups[-1]
    costs = episode_costs(records)
    return RoundRow(
        round=index, run=str(folder), episodes=len(records), score=overall.score,
        score_low=overall.score_low, score_high=overall.score_high, success=overall.success,
        success_low=overall.success_low, success_high=overall.success_high,
        swift_share=costs["swift_share"], sage_share=costs["sage_share"],
        sage_need_share=costs["sage_need_share"], sage_calls=costs["sage_calls"],
        critical_calls=costs["critical_calls"], swift_critical=costs["swift_critical"],
        llm_calls=costs["llm_calls"],
        prompt_tokens=costs["prompt_tokens"], completion_tokens=costs["completion_tokens"],
        usd=usd_per_episode(costs, price_model), harvested=harvested, used=used,
        tasks=task_rows(results, records),
    )  # fmt: skip


def task_rows(results: Results, records: Sequence[EpisodeRecord]) -> tuple[TaskRow, ...]:
    """Each task's score (the results'), actions, Sage's share and LLM calls per episode."""
    rows = []
    for task in results.tasks:
        costs = episode_costs([r for r in records if r.task_id == task.name])
        rows.append(TaskRow(task.name, task.episodes, task.score, task.actions,
                            costs["sage_share"], costs["llm_calls"]))  # fmt: skip
    return tuple(rows)


def _interval(value: float, low: float | None, high: float | None) -> str:
    if low is None or high is None:
        return f"{value:.1f}"
    return f"{value:.1f} [{low:.1f}, {high:.1f}]"


HEADER = (
    "| Round | Episodes | Score [CI] | Success % [CI] | Swift % | Sage % | Sage % for need "
    "| Sage calls/ep | critical/ep | Swift critical/ep | LLM calls/ep | Prompt tok/ep "
    "| Completion tok/ep | $/ep "
    "| Harvested | Used |"
)


def improve_markdown(rows: Sequence[RoundRow], notes: Sequence[str] = ()) -> str:
    """The per-round table, then the dev run folders and ``notes``."""
    lines = [HEADER, "|" + "---:|" * (HEADER.count("|") - 1)]
    for r in rows:
        usd = "—" if r.usd is None else f"{r.usd:.4f}"
        lines.append(
            f"| {r.round} | {r.episodes} | {_interval(r.score, r.score_low, r.score_high)} | "
            f"{_interval(r.success, r.success_low, r.success_high)} | {r.swift_share:.1f} | "
            f"{r.sage_share:.1f} | {r.sage_need_share:.1f} | {r.sage_calls:.2f} | "
            f"{r.critical_calls:.2f} | {r.swift_critical:.2f} | {r.llm_calls:.2f} | "
            f"{r.prompt_tokens:,.0f} | {r.completion_tokens:,.0f} | {usd} | {r.harvested:,} | "
            f"{r.used:,} |"
        )
    lines += _task_table(rows)
    lines += ["", "Dev runs (`recipe=report` reads them):", ""]
    lines += [f"- round {r.round}: `{r.run}`" for r in rows]
    lines += ["", *notes] if notes else []
    return "\n".join(lines) + "\n"


def _task_table(rows: Sequence[RoundRow]) -> list[str]:
    """Rounds × tasks: score, actions/ep, Sage % and LLM calls/ep of each task."""
    tasks = list(dict.fromkeys(t.task for r in rows for t in r.tasks))
    if not tasks:
        return []
    lines = ["", "Per task (score · actions/ep · Sage % · LLM calls/ep):", "",
             "| Round | " + " | ".join(tasks) + " |", "|---:|" + "---|" * len(tasks)]  # fmt: skip
    for r in rows:
        by_task = {t.task: t for t in r.tasks}
        cells = [_task_cell(by_task.get(task)) for task in tasks]
        lines.append(f"| {r.round} | " + " | ".join(cells) + " |")
    return lines


def _task_cell(row: TaskRow | None) -> str:
    if row is None:
        return "—"
    return f"{row.score:.1f} · {row.actions:.1f} · {row.sage_share:.1f} · {row.llm_calls:.2f}"


def plot_rounds(rows: Sequence[RoundRow], path: Path) -> Path:
    """Score and success (with intervals), module shares, and LLM calls over rounds."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    x = [r.round for r in rows]
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    curves = (("score", "score", "tab:blue"), ("success %", "success", "tab:green"))
    for name, key, colour in curves:
        values = [getattr(r, key) for r in rows]
        lows = [getattr(r, f"{key}_low") for r in rows]
        highs = [getattr(r, f"{key}_high") for r in rows]
        axes[0].plot(x, values, marker="o", label=name, color=colour)
        if all(v is not None for v in (*lows, *highs)):
            axes[0].fill_between(x, lows, highs, alpha=0.2, color=colour)
    axes[0].set(title="Dev score and success (95% CI)", xlabel="round", ylim=(0, 100))
    axes[1].plot(x, [r.swift_share for r in rows], marker="o", label="Swift")
    axes[1].plot(x, [r.sage_share for r in rows], marker="o", label="Sage")
    axes[1].plot(x, [r.sage_need_share for r in rows], marker="o", linestyle="--",
                 label="Sage, for need")  # fmt: skip
    axes[1].set(title="Share of actions (%)", xlabel="round", ylim=(0, 100))
    axes[2].plot(x, [r.llm_calls for r in rows], marker="o", label="LLM calls")
    axes[2].plot(x, [r.sage_calls for r in rows], marker="o", label="Sage calls")
    axes[2].set(title="Per episode", xlabel="round")
    for ax in axes:
        ax.set_xticks(x)
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def log_rounds(logger: Mapping[str, Any], rows: Sequence[RoundRow], plot: Path, *,
               name: str, config: dict[str, Any], save_dir: Path) -> None:  # fmt: skip
    """With ``logger=wandb``: one W&B run, each round's metrics one step of it."""
    if not str(logger.get("_target_", "")).endswith("WandbLogger"):
        return
    import wandb

    run = wandb.init(
        project=logger["project"], group=logger.get("group"), name=name,
        tags=[*(logger.get("tags") or []), "improve"], mode=logger["mode"],
        dir=str(save_dir), config=config, reinit="finish_previous", job_type="improve",
    )  # fmt: skip
    for row in rows:
        metrics = {k: v for k, v in _flat(row).items() if k != "run" and v is not None}
        for task in row.tasks:
            metrics |= {f"{task.task}/{k}": v for k, v in asdict(task).items() if k != "task"}
        run.log({f"improve/{k}": v for k, v in metrics.items()}, step=row.round)
    columns: list[str | int] = list(_flat(rows[0])) if rows else []
    run.log({"improve/rounds": wandb.Table(columns=columns,
                                           data=[list(_flat(r).values()) for r in rows]),
             "improve/curves": wandb.Image(str(plot))})  # fmt: skip
    run.finish()


def _flat(row: RoundRow) -> dict[str, Any]:
    """The round's own figures, without its per-task rows."""
    return {k: v for k, v in asdict(row).items() if k != "tasks"}
