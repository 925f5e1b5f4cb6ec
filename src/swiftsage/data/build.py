"""Turn stored trajectories into Swift's K-window examples and a Table-2-style summary."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, fields

from datasets import Dataset, DatasetDict

from swiftsage.data.formats import Formatter
from swiftsage.data.selection import StepFilter
from swiftsage.data.trajectories import Trajectory
from swiftsage.tasks import TASK_IDS, get_task

COLUMNS = ("input", "target", "task_id", "variation", "step")


def trajectory_examples(
    trajectory: Trajectory, formatter: Formatter, step_filter: StepFilter, min_steps: int
) -> list[dict[str, object]]:
    """One example per kept step after the first: the context before it → its action."""
    steps = step_filter(trajectory.steps)
    if len(steps) < min_steps:
        return []
    return [
        {
            "input": formatter.context(
                trajectory.task_description, steps[:i], steps[i].look, steps[i].inventory
            ),
            "target": formatter.target(steps[i].action),
            "task_id": trajectory.task_id,
            "variation": trajectory.variation,
            "step": i,
        }
        for i in range(1, len(steps))
    ]


@dataclass
class TaskStats:
    """One row of the summary table."""

    task_id: str
    length_class: str
    train_variations: int = 0
    dev_variations: int = 0
    train_examples: int = 0
    dev_examples: int = 0
    incomplete: int = 0
    too_short: int = 0
    paper_train: int = 0
    paper_examples: int = 0


def build_dataset(
    trajectories: Iterable[Trajectory],
    selection: Mapping[str, Mapping[str, Sequence[int]]],
    formatter: Formatter,
    step_filter: StepFilter,
    min_steps: int,
) -> tuple[DatasetDict, list[TaskStats]]:
    """Examples for the selected variations, per split, plus per-task statistics."""
    wanted = {
        (split, task_id, v)
        for task_id, by_split in selection.items()
        for split, variations in by_split.items()
        for v in variations
    }
    splits = list(dict.fromkeys(split for by_split in selection.values() for split in by_split))
    rows: dict[str, dict[str, list[object]]] = {
        split: {column: [] for column in COLUMNS} for split in splits
    }
    stats: dict[str, TaskStats] = {}
    for task_id in selection:
        spec = get_task(task_id)
        stats[task_id] = TaskStats(
            task_id,
            spec.length_class,
            paper_train=spec.paper_train,
            paper_examples=spec.paper_examples,
        )
    for trajectory in sorted((t for t in trajectories if t.key in wanted), key=_order):
        row = stats[trajectory.task_id]
        if trajectory.status != "success":
            row.incomplete += 1
            continue
        examples = trajectory_examples(trajectory, formatter, step_filter, min_steps)
        if not examples:
            row.too_short += 1
            continue
        for example in examples:
            for column in COLUMNS:
                rows[trajectory.split][column].append(example[column])
        if trajectory.split in ("train", "dev"):
            count = getattr(row, f"{trajectory.split}_variations")
            setattr(row, f"{trajectory.split}_variations", count + 1)
            count = getattr(row, f"{trajectory.split}_examples")
            setattr(row, f"{trajectory.split}_examples", count + len(examples))
    dataset = DatasetDict({split: Dataset.from_dict(columns) for split, columns in rows.items()})
    return dataset, [stats[task_id] for task_id in selection]


def _order(trajectory: Trajectory) -> tuple[str, int, int]:
    return (trajectory.split, TASK_IDS.index(trajectory.task_id), trajectory.variation)


_HEADERS = {
    "task_id": "Task",
    "length_class": "Len",
    "train_variations": "#Vars train",
    "dev_variations": "#Vars dev",
    "train_examples": "#Examples train",
    "dev_examples": "#Examples dev",
    "incomplete": "Replays < 100",
    "too_short": "Too short",
    "paper_train": "Paper #vars train",
    "paper_examples": "Paper #examples",
}


def stats_markdown(stats: Sequence[TaskStats]) -> str:
    """The summary as a markdown table with a totals row (paper: Table 2)."""
    names = [f.name for f in fields(TaskStats)]
    lines = [
        "| " + " | ".join(_HEADERS[n] for n in names) + " |",
        "|" + "|".join("---" if n in ("task_id", "length_class") else "---:" for n in names) + "|",
    ]
    for row in stats:
        lines.append("| " + " | ".join(str(getattr(row, n)) for n in names) + " |")
    totals = ["**Total**", ""] + [
        f"**{sum(getattr(row, n) for row in stats):,}**" for n in names[2:]
    ]
    lines.append("| " + " | ".join(totals) + " |")
    return "\n".join(lines) + "\n"


def stats_csv(stats: Sequence[TaskStats]) -> str:
    names = [f.name for f in fields(TaskStats)]
    lines = [",".join(names)] + [",".join(str(getattr(r, n)) for n in names) for r in stats]
    return "\n".join(lines) + "\n"
