"""Results tables, always recomputed from episode records (paper Tables 1 and 4 layout).

The Table-1 and Table-4 columns come first, unchanged; the metrics of
:mod:`swiftsage.evaluate.results.metrics` (intervals, strict score, success, maximum score, fatal
mistakes, steps to success) follow them.
"""

from __future__ import annotations

import statistics
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace

from swiftsage.evaluate.play.records import EpisodeRecord
from swiftsage.evaluate.results.metrics import (
    Bootstrap,
    BootstrapSettings,
    Interval,
    episode_metrics,
)
from swiftsage.evaluate.results.paper import PAPER_SCORES
from swiftsage.tasks import TASK_IDS, get_task

GROUPS = {"S": "Short", "M": "Medium", "L": "Long"}
OVERALL_LABELS = {"all": "Overall", "positive": "Overall (tasks > 0)"}
EPISODE_SCORES = ("lenient", "strict")
DEFAULT_BOOTSTRAP = BootstrapSettings()


@dataclass(frozen=True)
class Scoring:
    """``eval.scoring``: which episode score is *the* score, and which tasks the overall
    mean takes (``positive``: only tasks scoring > 0, the released reporting, Q-27)."""

    episode: str = "lenient"
    overall: str = "all"

    def __post_init__(self) -> None:
        if self.episode not in EPISODE_SCORES or self.overall not in OVERALL_LABELS:
            raise ValueError(
                f"eval.scoring: episode {self.episode!r} (choose from {list(EPISODE_SCORES)}),"
                f" overall {self.overall!r} (choose from {list(OVERALL_LABELS)})"
            )

    @property
    def other_episode(self) -> str:
        return "strict" if self.episode == "lenient" else "lenient"


@dataclass(frozen=True)
class Row:
    """One task (or a group of tasks) of one run."""

    name: str
    length_class: str
    episodes: int
    score: float
    paper: float | None
    actions: float  # mean actions per episode
    tokens_per_action: float
    score_per_action: float
    sage_calls: float  # mean Sage calls per episode
    buffer_length: float | None  # mean actions per Sage buffer
    # after the paper's columns: the metrics (rates in %, intervals at eval.metrics)
    score_low: float | None = None
    score_high: float | None = None
    other_score: float = 0.0  # the episode score that is not ``score`` (strict or lenient)
    success: float = 0.0  # % of episodes reaching the success score
    success_low: float | None = None
    success_high: float | None = None
    max_score: float = 0.0  # mean of the maximum score each episode reached
    fatal: float = 0.0  # % of episodes with a fatal mistake (a negative score)
    steps_to_success: float | None = None  # mean steps of the successful episodes


def _task_row(task_id: str, records: Sequence[EpisodeRecord], paper_row: str | None,
              scoring: Scoring) -> Row:  # fmt: skip
    actions = sum(len(r.steps) for r in records)
    tokens = sum(r.tokens for r in records)
    buffers = [s.info["buffer"] for r in records for s in r.steps if s.info.get("sage_call")]
    metrics = [episode_metrics(r) for r in records]
    score = statistics.mean(getattr(m, scoring.episode) for m in metrics)
    reached = [m.steps_to_success for m in metrics if m.steps_to_success is not None]
    paper = PAPER_SCORES[paper_row][task_id] if paper_row in PAPER_SCORES else None
    return Row(
        name=task_id, length_class=get_task(task_id).length_class, episodes=len(records),
        score=score, paper=paper, actions=actions / len(records),
        tokens_per_action=tokens / actions if actions else 0.0,
        score_per_action=score / (actions / len(records)) if actions else 0.0,
        sage_calls=len(buffers) / len(records),
        buffer_length=statistics.mean(buffers) if buffers else None,
        other_score=statistics.mean(getattr(m, scoring.other_episode) for m in metrics),
        success=100 * statistics.mean(m.success for m in metrics),
        max_score=statistics.mean(m.max_score for m in metrics),
        fatal=100 * statistics.mean(m.fatal for m in metrics),
        steps_to_success=statistics.mean(reached) if reached else None,
    )  # fmt: skip


def _mean(values: Iterable[float | None]) -> float | None:
    present = [v for v in values if v is not None]
    return statistics.mean(present) if present else None


def _mean_row(name: str, rows: Sequence[Row]) -> Row:
    """A group's value is the mean of its tasks' values, as in the paper (``rows``: not empty;
    optional values: the mean of those present)."""
    mean = statistics.mean
    return Row(
        name=name, length_class="", episodes=sum(r.episodes for r in rows),
        score=mean(r.score for r in rows), paper=_mean(r.paper for r in rows),
        actions=mean(r.actions for r in rows),
        tokens_per_action=mean(r.tokens_per_action for r in rows),
        score_per_action=mean(r.score_per_action for r in rows),
        sage_calls=mean(r.sage_calls for r in rows),
        buffer_length=_mean(r.buffer_length for r in rows),
        other_score=mean(r.other_score for r in rows), success=mean(r.success for r in rows),
        max_score=mean(r.max_score for r in rows), fatal=mean(r.fatal for r in rows),
        steps_to_success=_mean(r.steps_to_success for r in rows),
    )  # fmt: skip


@dataclass(frozen=True)
class Results:
    agent: str
    tasks: tuple[Row, ...]
    groups: tuple[Row, ...]  # Short, Medium, Long (those present), then Overall
    errors: int
    # the overall mean under the other ``eval.scoring.overall`` choice, when it differs
    other_overall: Row | None = None
    scoring: Scoring = Scoring()


def _with_intervals(
    rows: Sequence[Row],
    tasks_of: Mapping[str, Sequence[str]],
    replicates: Mapping[str, Mapping],
    bootstrap: Bootstrap,
) -> list[Row]:
    """``rows`` with the score and success-rate intervals of their tasks' replicates."""

    def bounds(metric: str, tasks: Sequence[str]) -> Interval:
        return bootstrap.mean_of_means(replicates[metric], tasks)

    out = []
    for row in rows:
        tasks = tasks_of[row.name]
        score, success = bounds("score", tasks), bounds("success", tasks)
        out.append(
            replace(
                row,
                score_low=score[0],
                score_high=score[1],
                success_low=100 * success[0],
                success_high=100 * success[1],
            )
        )
    return out


def summarize(
    records: Iterable[EpisodeRecord],
    agent: str,
    paper_row: str | None,
    *,
    scoring: Scoring = Scoring(),
    bootstrap: BootstrapSettings = DEFAULT_BOOTSTRAP,
) -> Results:
    """Per-task and per-group results over the finished episodes of ``records``."""
    finished: dict[str, list[EpisodeRecord]] = {}
    errors = 0
    for record in records:
        if record.status == "finished":
            finished.setdefault(record.task_id, []).append(record)
        else:
            errors += 1
    order = [t for t in TASK_IDS if t in finished]
    tasks = [_task_row(t, finished[t], paper_row, scoring) for t in order]
    tasks_of: dict[str, list[str]] = {t: [t] for t in order}
    groups = []
    for cls, label in GROUPS.items():
        members = [r for r in tasks if r.length_class == cls]
        if members:
            groups.append(_mean_row(label, members))
            tasks_of[label] = [r.name for r in members]
    overall = {"all": tasks, "positive": [r for r in tasks if r.score > 0]}
    main, other = scoring.overall, "positive" if scoring.overall == "all" else "all"
    summary_rows = []
    for choice in (main, other):
        label = OVERALL_LABELS[choice]
        members = overall[choice]
        if members and (choice == main or members != overall[main]):
            summary_rows.append(_mean_row(label, members))
            tasks_of[label] = [r.name for r in members]
    engine = Bootstrap(bootstrap)
    values = {
        metric: {t: [getattr(episode_metrics(r), field) for r in finished[t]] for t in order}
        for metric, field in (("score", scoring.episode), ("success", "success"))
    }
    replicates = {metric: engine.task_replicates(v) for metric, v in values.items()}
    tasks = _with_intervals(tasks, tasks_of, replicates, engine)
    groups = _with_intervals(groups, tasks_of, replicates, engine)
    summary_rows = _with_intervals(summary_rows, tasks_of, replicates, engine)
    if summary_rows and summary_rows[0].name == OVERALL_LABELS[main]:
        groups.append(summary_rows.pop(0))
    other_overall = summary_rows[0] if summary_rows else None
    return Results(agent, tuple(tasks), tuple(groups), errors, other_overall, scoring)


def _fmt(value: float | None, digits: int = 2) -> str:
    return "–" if value is None else f"{value:,.{digits}f}"


def _interval(low: float | None, high: float | None, digits: int = 1) -> str:
    return "–" if low is None or high is None else f"[{low:.{digits}f}, {high:.{digits}f}]"


def results_markdown(
    results: Results,
    *,
    step_limit: int | str,
    paper_row: str | None,
    card: str = "",
    notes: Sequence[str] = (),
) -> str:
    """Table 1 (scores, ours beside the paper's) and Table 4 (cost) for one run, then the
    metrics; ``card`` (the protocol card) opens the file and ``notes`` close it."""
    paper_note = (
        f"Paper: the published `{paper_row}` row (its baselines used a 100-step limit, "
        "SwiftSage 300)."
        if paper_row in PAPER_SCORES
        else "Paper: no published row."
    )
    scoring = results.scoring
    other = scoring.other_episode.capitalize()
    limit = step_limit
    if isinstance(step_limit, int):
        limit = f"step limit {step_limit}"
    lines = [*([card, ""] if card else []), f"### {results.agent}: score per task ({limit})", "",
             paper_note, "",
             f"Score: the {scoring.episode} episode score (lenient: the last non-negative score; "
             "strict: 0 after a fatal −100); CIs are 95% bootstrap intervals over episodes; "
             "Success: % of episodes at 100; Max: the mean highest score reached; Fatal: % of "
             "episodes with a −100; Steps: mean steps of the successful episodes.", "",
             "| Task | Len | Episodes | Score | Paper | Actions | Tokens/action | Score/action "
             f"| Sage calls | Buffer | Score CI | {other} | Success | Success CI | Max | Fatal "
             "| Steps |",
             "|---|---|" + "---:|" * 15]  # fmt: skip
    rows = (*results.tasks, *results.groups)
    if results.other_overall is not None:
        rows += (results.other_overall,)
    for row in rows:
        name = f"**{row.name}**" if not row.length_class else row.name
        lines.append(
            f"| {name} | {row.length_class} | {row.episodes} | {_fmt(row.score)} | "
            f"{_fmt(row.paper)} | {_fmt(row.actions, 1)} | {_fmt(row.tokens_per_action, 1)} | "
            f"{_fmt(row.score_per_action)} | {_fmt(row.sage_calls)} | {_fmt(row.buffer_length)} |"
            f" {_interval(row.score_low, row.score_high)} | {_fmt(row.other_score)} | "
            f"{_fmt(row.success, 1)} | {_interval(row.success_low, row.success_high)} | "
            f"{_fmt(row.max_score)} | {_fmt(row.fatal, 1)} | {_fmt(row.steps_to_success, 1)} |"
        )
    if results.other_overall is not None:
        lines += ["", f"Two overall means differ: **{results.groups[-1].name}** is the one "
                  f"`eval.scoring.overall={scoring.overall}` reports; "
                  f"{results.other_overall.name} is the other (the released code reported the "
                  "mean over tasks scoring > 0, Q-27)."]  # fmt: skip
    if results.errors:
        lines += ["", f"{results.errors} episode(s) ended in an error and are not counted."]
    lines += [line for note in notes for line in ("", note)]
    return "\n".join(lines) + "\n"


CSV_FIELDS = (
    "name", "length_class", "episodes", "score", "paper", "actions", "tokens_per_action",
    "score_per_action", "sage_calls", "buffer_length", "score_low", "score_high",
    "other_score", "success", "success_low", "success_high", "max_score", "fatal",
    "steps_to_success",
)  # fmt: skip


def results_csv(results: Results) -> str:
    """One line per task and group; the Table-1/Table-4 columns first, then the metrics."""
    lines = [",".join(("agent", *CSV_FIELDS))]
    rows = (*results.tasks, *results.groups)
    if results.other_overall is not None:
        rows += (results.other_overall,)
    for row in rows:
        values = ("" if getattr(row, f) is None else str(getattr(row, f)) for f in CSV_FIELDS)
        lines.append(",".join((results.agent, *values)))
    return "\n".join(lines) + "\n"


def side_by_side(runs: Mapping[str, Results]) -> str:
    """Scores of several runs in one table, one column per run."""
    names = list(runs)
    rows = list(dict.fromkeys(r.name for res in runs.values() for r in (*res.tasks, *res.groups)))
    order = {t: i for i, t in enumerate(TASK_IDS)} | {
        g: 100 + i for i, g in enumerate([*GROUPS.values(), *OVERALL_LABELS.values()])
    }
    rows.sort(key=order.__getitem__)
    lines = ["| Task | " + " | ".join(names) + " |", "|---|" + "---:|" * len(names)]
    for name in rows:
        cells = []
        for run in names:
            found = {r.name: r for r in (*runs[run].tasks, *runs[run].groups)}.get(name)
            cells.append(_fmt(found.score) if found else "")
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"
