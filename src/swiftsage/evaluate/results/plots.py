"""Score-vs-step curves per task (paper Figure 4 style): our agents against the oracle."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

from swiftsage.evaluate.play.records import EpisodeRecord
from swiftsage.tasks import TASKS

COLOURS = {"oracle": "0.6", "swiftsage": "tab:blue", "react": "tab:red"}


def plot_trajectories(runs: Mapping[str, Sequence[EpisodeRecord]], path: Path) -> Path:
    """One panel per task (ordered by oracle length), one curve per episode and agent."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    present = {r.task_id for records in runs.values() for r in records}
    tasks = sorted((t for t in TASKS if t.task_id in present), key=lambda t: t.oracle_length)
    cols = min(6, max(1, len(tasks)))
    rows = max(1, math.ceil(len(tasks) / cols))
    fig, axes = plt.subplots(
        rows, cols, figsize=(2.6 * cols, 2.1 * rows), squeeze=False, sharey=True
    )
    palette = iter(["tab:blue", "tab:green", "tab:orange", "tab:purple", "tab:brown"])
    colours = {name: COLOURS.get(name) or next(palette, "tab:cyan") for name in runs}
    for ax, task in zip(axes.flat, tasks, strict=False):
        for name, records in runs.items():
            for record in (
                r for r in records if r.task_id == task.task_id and r.status == "finished"
            ):
                scores = [0] + [max(s.score, 0) for s in record.reported_steps]
                ax.plot(range(len(scores)), scores, color=colours[name], alpha=0.55, lw=1.2)
        ax.set_title(f"{task.task_id} ({task.length_class})", fontsize=9)
        ax.set_ylim(-3, 103)
        ax.tick_params(labelsize=7)
    for ax in list(axes.flat)[len(tasks) :]:
        ax.axis("off")
    handles = [plt.Line2D([], [], color=c, label=n) for n, c in colours.items()]
    fig.legend(handles=handles, loc="upper center", ncol=len(handles), frameon=False)
    fig.supxlabel("step")
    fig.supylabel("score")
    fig.tight_layout(rect=(0, 0, 1, 0.94))
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
