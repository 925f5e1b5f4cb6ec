"""Writing the explorer: one static HTML file with its data embedded (no server, no network)."""

from __future__ import annotations

import json
from collections.abc import Iterable, Sequence
from importlib import resources
from pathlib import Path
from typing import Any

from omegaconf import OmegaConf

from swiftsage.evaluate.config import ExplorerConfig
from swiftsage.evaluate.explorer.data import RunData, page_data, representative
from swiftsage.evaluate.explorer.tags import TagRules
from swiftsage.evaluate.play.records import CONFIG_FILE, read_goals, run_records

PLACEHOLDER = "__EXPLORER_DATA__"


def render_page(data: dict[str, Any]) -> str:
    """The page template with ``data`` as its embedded JSON."""
    template = resources.files(__package__).joinpath("template.html").read_text("utf-8")
    payload = json.dumps(data, separators=(",", ":"), ensure_ascii=False).replace("</", "<\\/")
    return template.replace(PLACEHOLDER, payload, 1)


def load_run(folder: Path, episodes: set[tuple[str, int]] | None = None) -> RunData:
    """The run in ``folder`` (its ``config.yaml`` and records), optionally some episodes only."""
    config = OmegaConf.load(folder / "config.yaml")
    records = [
        r for r in run_records(folder) if episodes is None or (r.task_id, r.variation) in episodes
    ]
    return RunData(
        label=f"{config.agent.name}@{folder.name[:6]}",
        agent=config.agent.name,
        folder=str(folder),
        step_limit=int(config.eval.step_limit),
        records=tuple(representative(records)),
        goals=read_goals(folder),
    )


def write_page(path: Path, runs: Sequence[RunData], explorer: ExplorerConfig, title: str) -> Path:
    rules = TagRules.from_config(explorer, runs[0].step_limit if runs else 0)
    data = page_data(runs, rules, dict(explorer.module_colours), title)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(render_page(data), encoding="utf-8")
    return path


def write_explorer(folder: Path, explorer: ExplorerConfig, compare: Iterable[Path] = ()) -> Path:
    """``<folder>/explorer.html`` for one run, with the same episodes of the ``compare`` runs
    (e.g. the oracle's) embedded for the diff view."""
    main = load_run(folder)
    episodes = {(r.task_id, r.variation) for r in main.records}
    others = [load_run(f, episodes) for f in compare if Path(f) != Path(folder)]
    title = f"{main.label}: trajectory explorer"
    return write_page(folder / "explorer.html", [main, *(o for o in others if o.records)],
                      explorer, title)  # fmt: skip


def write_index(path: Path, folders: Sequence[Path], explorer: ExplorerConfig, title: str) -> Path:
    """One page over several runs (``recipe=report``): pick a run, diff against any other.
    It opens on the first run that is not the oracle's (the oracle's tells least)."""
    runs = [load_run(f) for f in folders]
    runs.sort(key=lambda run: run.agent == "oracle")  # stable: the others keep their order
    return write_page(path, runs, explorer, title)


def oracle_runs(runs_root: Path) -> list[Path]:
    """The oracle's run folders under ``<outputs>/runs``."""
    return sorted(p.parent for p in (runs_root / "oracle").glob(f"*/{CONFIG_FILE}"))
