"""Several evaluation runs side by side, and paired episode-by-episode comparisons.

Runs are labelled by the settings that distinguish them (``data.k=5``, ``llm=gpt4o``),
read from each run folder's ``config.yaml``; a group whose option name differs is shown
as ``group=option`` and its other keys are left out. The first run is the baseline that
every other run is paired with, episode by episode.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf

from swiftsage.evaluate.play.records import CONFIG_FILE, EpisodeRecord, finished_by_key, run_records
from swiftsage.evaluate.results.metrics import (
    Bootstrap,
    BootstrapSettings,
    episode_metrics,
    paired_differences,
)
from swiftsage.evaluate.results.tables import DEFAULT_BOOTSTRAP, Results, side_by_side, summarize
from swiftsage.mappings import load_mapping, to_dict
from swiftsage.tasks import TASK_IDS

# settings that say where or how verbosely a run ran, never what it measured
IGNORED_PREFIXES = ("paths.", "progress", "force", "logger.", "recipe.", "hydra.")


@dataclass(frozen=True)
class Run:
    """One run folder: its label, config, finished records and results."""

    folder: Path
    label: str
    config: dict[str, Any]
    records: list[EpisodeRecord]
    results: Results


def _flatten(value: Any, prefix: str = "") -> dict[str, Any]:
    if isinstance(value, Mapping):
        flat: dict[str, Any] = {}
        for key, item in value.items():
            flat.update(_flatten(item, f"{prefix}{key}."))
        return flat
    return {prefix.rstrip("."): value}


def _short(value: Any) -> str:
    text = str(value).replace(" ", "")
    return text if len(text) <= 40 else text[:37] + "..."


def unused_prefixes(config: Mapping[str, Any]) -> tuple[str, ...]:
    """The groups a run's agent does not use (no LLM, no Swift): not part of its label."""
    agent = config.get("agent", {})
    unused: tuple[str, ...] = ()
    if not agent.get("uses_llm", True):
        unused += ("llm.", "prompt.")
    if not agent.get("uses_swift", True):
        unused += ("model.", "data.", "trainer.")
    return unused


def distinguishing_labels(
    configs: Sequence[Mapping[str, Any]], fallbacks: Sequence[str]
) -> list[str]:
    """One label per config: the settings whose values differ between the configs."""
    flats = [
        {
            k: v
            for k, v in _flatten(c).items()
            if not k.startswith((*IGNORED_PREFIXES, *unused_prefixes(c)))
        }
        for c in configs
    ]
    keys = sorted({k for flat in flats for k in flat})
    # a setting differs between the runs it matters to (an oracle run has no LLM to differ)
    differing = [k for k in keys if len({repr(f[k]) for f in flats if k in f}) > 1]
    groups = {k.removesuffix(".name") for k in differing if k.endswith(".name")}
    # a differing option (``agent=…``) stands for everything inside it, nested options too
    shown = [
        k for k in differing if not any(k.startswith(g + ".") and k != f"{g}.name" for g in groups)
    ]
    labels = []
    for flat, fallback in zip(flats, fallbacks, strict=True):
        parts = [
            f"{k.removesuffix('.name')}={_short(flat[k])}" if k.endswith(".name")
            else f"{k}={_short(flat[k])}"
            for k in shown if k in flat
        ]  # fmt: skip
        labels.append(", ".join(parts) or fallback)
    if len(set(labels)) < len(labels):  # the same settings twice: tell them apart by folder
        labels = [
            f"{label} ({fallback})" for label, fallback in zip(labels, fallbacks, strict=True)
        ]
    return labels


def load_runs(
    folders: Iterable[Path], bootstrap: BootstrapSettings = DEFAULT_BOOTSTRAP
) -> list[Run]:
    """The runs in ``folders`` that have finished episodes, labelled against each other."""
    loaded = []
    for folder in folders:
        config = to_dict(load_mapping(Path(folder) / CONFIG_FILE))
        records = list(finished_by_key(run_records(folder)).values())
        if records:
            loaded.append((Path(folder), config, records))
    fallbacks = [f"{c['agent']['name']}@{f.name[:6]}" for f, c, _ in loaded]
    labels = distinguishing_labels([c for _, c, _ in loaded], fallbacks)
    return [
        Run(f, label, c, r, summarize(r, c["agent"]["name"], c["agent"].get("paper_row"),
                                      bootstrap=bootstrap))
        for (f, c, r), label in zip(loaded, labels, strict=True)
    ]  # fmt: skip


def find_runs(root: Path, eval_name: str | None = None) -> list[Path]:
    """Run folders under ``root`` (``<agent>/<hash>``), optionally of one ``eval`` option."""
    folders = sorted(p.parent for p in root.glob(f"*/*/{CONFIG_FILE}"))
    if eval_name is None:
        return folders
    return [f for f in folders if OmegaConf.load(f / CONFIG_FILE).eval.name == eval_name]


def played_under(config: Mapping[str, Any]) -> dict[str, Any]:
    """What a run's episodes were played under: its protocol and its effective step limit."""
    protocol = config.get("eval", {})
    own = config.get("agent", {}).get("step_limit")
    return {
        "eval": protocol.get("name"),
        "step limit": own if own is not None else protocol.get("step_limit"),
        "step limits": protocol.get("step_limits") or {},
        "simplifications": protocol.get("simplifications"),
        "moves counted": protocol.get("limit_moves", True),
    }


def protocol_difference(one: Mapping[str, Any], other: Mapping[str, Any]) -> str:
    """``''`` when both runs played under the same protocol, else what differs."""
    mine, theirs = played_under(one), played_under(other)
    return "; ".join(
        f"{key} {mine[key]} vs {theirs[key]}" for key in mine if mine[key] != theirs[key]
    )


def _signed(value: float) -> str:
    return f"{value:+.2f}"


def paired_comparison(base: Run, other: Run, bootstrap: BootstrapSettings) -> list[str]:
    """Rows ``| task | n | Δ | CI | mark |`` of ``other − base`` over shared episodes."""
    engine = Bootstrap(bootstrap)

    def scores(run: Run) -> dict[tuple[str, int], float]:
        return {(r.task_id, r.variation): episode_metrics(r).lenient for r in run.records}

    diffs = paired_differences(scores(base), scores(other))
    order = [t for t in TASK_IDS if t in diffs]
    if not order:
        return []
    replicates = engine.task_replicates({t: diffs[t] for t in order})
    rows = []
    for name, tasks in [*((t, [t]) for t in order), ("**Overall**", order)]:
        mean = sum(sum(diffs[t]) / len(diffs[t]) for t in tasks) / len(tasks)
        low, high = engine.mean_of_means(replicates, tasks)
        noise = "≈ within noise" if low <= 0 <= high else ""
        count = sum(len(diffs[t]) for t in tasks)
        rows.append(f"| {name} | {count} | {_signed(mean)} | [{low:+.1f}, {high:+.1f}] | {noise} |")
    return rows


def render_report(
    root_or_runs: Path | Iterable[Path],
    eval_name: str | None = None,
    bootstrap: BootstrapSettings = DEFAULT_BOOTSTRAP,
) -> str:
    """Every run's scores side by side, then each run paired with the first, episode by
    episode (differences of the lenient score with bootstrap CIs); '' without runs."""
    folders = (
        find_runs(root_or_runs, eval_name) if isinstance(root_or_runs, Path) else list(root_or_runs)
    )
    runs = load_runs(folders, bootstrap)
    if not runs:
        return ""
    legend = [f"- **{run.label}**: `{run.folder}`" for run in runs]
    lines = ["### Runs", "", *legend, "", "### Scores", "",
             side_by_side({run.label: run.results for run in runs}).rstrip("\n")]  # fmt: skip
    base = runs[0]
    for other in runs[1:]:
        lines += ["", f"### {other.label} − {base.label}, paired by episode", ""]
        unlike = protocol_difference(base.config, other.config)
        if unlike:
            lines.append(f"Not paired: the runs were played under different protocols ({unlike}).")
            continue
        rows = paired_comparison(base, other, bootstrap)
        if not rows:
            lines.append("No episode in common.")
            continue
        ci = f"{100 * bootstrap.confidence:g}% CI"
        lines += [f"| Task | Episodes | Δ score | {ci} | |", "|---|---:|---:|---|---|", *rows]
    return "\n".join(lines) + "\n"
