"""Results tables, always recomputed from episode records (paper Tables 1 and 4 layout)."""

from __future__ import annotations

import statistics
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from swiftsage.evaluate.paper import PAPER_SCORES
from swiftsage.evaluate.records import EpisodeRecord
from swiftsage.tasks import TASK_IDS, get_task

GROUPS = {"S": "Short", "M": "Medium", "L": "Long"}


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


def _task_row(task_id: str, records: Sequence[EpisodeRecord], paper_row: str | None) -> Row:
    actions = sum(len(r.steps) for r in records)
    tokens = sum(r.tokens for r in records)
    buffers = [s.info["buffer"] for r in records for s in r.steps if s.info.get("sage_call")]
    score = statistics.mean(r.score for r in records)
    paper = PAPER_SCORES[paper_row][task_id] if paper_row in PAPER_SCORES else None
    return Row(
        name=task_id, length_class=get_task(task_id).length_class, episodes=len(records),
        score=score, paper=paper, actions=actions / len(records),
        tokens_per_action=tokens / actions if actions else 0.0,
        score_per_action=score / (actions / len(records)) if actions else 0.0,
        sage_calls=len(buffers) / len(records),
        buffer_length=statistics.mean(buffers) if buffers else None,
    )  # fmt: skip


def _mean_row(name: str, rows: Sequence[Row]) -> Row:
    """A group's value is the mean of its tasks' values, as in the paper."""

    def mean(values: Iterable[float | None]) -> float | None:
        present = [v for v in values if v is not None]
        return statistics.mean(present) if present else None

    return Row(
        name=name, length_class="", episodes=sum(r.episodes for r in rows),
        score=mean(r.score for r in rows), paper=mean(r.paper for r in rows),
        actions=mean(r.actions for r in rows),
        tokens_per_action=mean(r.tokens_per_action for r in rows),
        score_per_action=mean(r.score_per_action for r in rows),
        sage_calls=mean(r.sage_calls for r in rows),
        buffer_length=mean(r.buffer_length for r in rows),
    )  # fmt: skip


@dataclass(frozen=True)
class Results:
    agent: str
    tasks: tuple[Row, ...]
    groups: tuple[Row, ...]  # Short, Medium, Long (those present), then Overall
    errors: int


def summarize(records: Iterable[EpisodeRecord], agent: str, paper_row: str | None) -> Results:
    """Per-task and per-group results over the finished episodes of ``records``."""
    finished: dict[str, list[EpisodeRecord]] = {}
    errors = 0
    for record in records:
        if record.status == "finished":
            finished.setdefault(record.task_id, []).append(record)
        else:
            errors += 1
    tasks = [_task_row(t, finished[t], paper_row) for t in TASK_IDS if t in finished]
    groups = [
        _mean_row(label, [r for r in tasks if r.length_class == cls])
        for cls, label in GROUPS.items()
        if any(r.length_class == cls for r in tasks)
    ]
    if tasks:
        groups.append(_mean_row("Overall", tasks))
    return Results(agent, tuple(tasks), tuple(groups), errors)


def _fmt(value: float | None, digits: int = 2) -> str:
    return "–" if value is None else f"{value:,.{digits}f}"


def results_markdown(results: Results, *, step_limit: int, paper_row: str | None) -> str:
    """Table 1 (scores, ours beside the paper's) and Table 4 (cost) for one run."""
    paper_note = (
        f"Paper: the published `{paper_row}` row (its baselines used a 100-step limit, "
        "SwiftSage 300)."
        if paper_row in PAPER_SCORES
        else "Paper: no published row."
    )
    lines = [
        f"### {results.agent}: score per task (step limit {step_limit})",
        "",
        paper_note,
        "",
        "| Task | Len | Episodes | Score | Paper | Actions | Tokens/action | Score/action "
        "| Sage calls | Buffer |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for row in (*results.tasks, *results.groups):
        name = f"**{row.name}**" if not row.length_class else row.name
        lines.append(
            f"| {name} | {row.length_class} | {row.episodes} | {_fmt(row.score)} | "
            f"{_fmt(row.paper)} | {_fmt(row.actions, 1)} | {_fmt(row.tokens_per_action, 1)} | "
            f"{_fmt(row.score_per_action)} | {_fmt(row.sage_calls)} | {_fmt(row.buffer_length)} |"
        )
    if results.errors:
        lines += ["", f"{results.errors} episode(s) ended in an error and are not counted."]
    return "\n".join(lines) + "\n"


def results_csv(results: Results) -> str:
    fields = (
        "name",
        "length_class",
        "episodes",
        "score",
        "paper",
        "actions",
        "tokens_per_action",
        "score_per_action",
        "sage_calls",
        "buffer_length",
    )
    lines = [",".join(("agent", *fields))]
    for row in (*results.tasks, *results.groups):
        values = ("" if getattr(row, f) is None else str(getattr(row, f)) for f in fields)
        lines.append(",".join((results.agent, *values)))
    return "\n".join(lines) + "\n"


def side_by_side(runs: Mapping[str, Results]) -> str:
    """Scores of several runs in one table, one column per run."""
    names = list(runs)
    rows = list(dict.fromkeys(r.name for res in runs.values() for r in (*res.tasks, *res.groups)))
    order = {t: i for i, t in enumerate(TASK_IDS)} | {
        g: 100 + i for i, g in enumerate([*GROUPS.values(), "Overall"])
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
