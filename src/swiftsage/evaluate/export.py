"""Oracle trajectories and run episodes exported as chat-format training data.

Each episode's split is the simulator's split of its variation (read once per task into
the trajectory store's ``catalog.json``), whatever split a run says it played, so no
test-split variation can reach a train export. A run episode's first observation is not
in its record: it is read again by loading the variation (the worlds are deterministic, so
it is the text the agent saw); runs played on non-deterministic worlds are refused.

Every format is written as a Hugging Face ``DatasetDict`` (``save_to_disk``, one split per
split present) and as one JSON-lines file per split: ``<out>/<format>/dataset`` and
``<out>/<format>/<split>.jsonl``.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from swiftsage.data.chat import RENDERERS, ChatEpisode, ChatFormat, oracle_episode
from swiftsage.data.collect import Collector
from swiftsage.data.trajectories import TrajectoryStore
from swiftsage.env import EnvConfig, EnvPool, ScienceWorldSession, open_pool
from swiftsage.env.session import SPLITS
from swiftsage.errors import ConfigError
from swiftsage.evaluate.play.records import EpisodeRecord, finished_by_key, run_records
from swiftsage.evaluate.reproduce.bundle import saved_config
from swiftsage.tasks import get_task, resolve_tasks

Catalog = Mapping[str, Mapping[str, Sequence[int]]]  # task id -> split -> variations


class _LazyPool:
    """One worker pool, opened on first use, for the catalog and the openings."""

    def __init__(self, env: EnvConfig) -> None:
        self.env = env
        self.pool: EnvPool | None = None

    def __call__(self) -> EnvPool:
        if self.pool is None:
            self.pool = open_pool(self.env)
        return self.pool

    def close(self) -> None:
        if self.pool is not None:
            self.pool.close()


@dataclass(frozen=True)
class ExportSources:
    """What to export: the oracle store's trajectories and the run folders' episodes."""

    trajectories: Path | None  # the oracle store (None: no oracle trajectories)
    runs: tuple[Path, ...] = ()
    tasks: tuple[str, ...] = ()  # the oracle trajectories' tasks (empty: all stored)


@dataclass
class ExportReport:
    """How many items each format and split got, and where they went."""

    out: Path
    counts: dict[str, int] = field(default_factory=dict)  # by split

    def summary(self, formats: Iterable[ChatFormat]) -> str:
        splits = ", ".join(f"{split} {n:,}" for split, n in self.counts.items()) or "nothing"
        return f"{splits} episodes, as {', '.join(map(str, formats))}: {self.out}"


def split_of(catalog: Catalog, task_id: str, variation: int) -> str:
    """The simulator's split of ``variation`` of ``task_id``."""
    for split in SPLITS:
        if variation in catalog[task_id][split]:
            return split
    raise ConfigError(f"{task_id} variation {variation} is in no split of the simulator")


def opening(session: ScienceWorldSession, job: tuple[str, int, str]) -> tuple[str, str]:
    """(A pool job.) The task description and first observation of a variation."""
    task_id, variation, simplifications = job
    look = session.load(get_task(task_id), variation, simplifications=simplifications)
    return session.task_description(), look


def _run_episodes(folder: Path) -> tuple[list[EpisodeRecord], str]:
    """A run's finished episodes and the simplifications it played them under."""
    if not folder.is_dir():
        raise ConfigError(f"export.runs: {folder} is not a run folder (a folder of "
                          "<outputs>/runs/<agent>/, holding episodes.jsonl)")  # fmt: skip
    config = saved_config(folder)
    if not config.env.deterministic:
        raise ConfigError(f"export.runs: {folder} was played on non-deterministic worlds "
                          "(env.deterministic=false), so its first observations cannot be "
                          "read again; export runs of deterministic worlds only")  # fmt: skip
    return list(finished_by_key(run_records(folder)).values()), str(config.eval.simplifications)


def gather(sources: ExportSources, env: EnvConfig, catalog_root: Path) -> list[ChatEpisode]:
    """Every episode of ``sources``, each with the simulator's split of its variation."""
    pools = _LazyPool(env)
    try:
        runs = [(folder, *_run_episodes(folder)) for folder in sources.runs]
        trajectories = []
        if sources.trajectories is not None:
            store = TrajectoryStore(sources.trajectories)
            wanted = {t.task_id for t in resolve_tasks(list(sources.tasks))} if sources.tasks \
                else None  # fmt: skip
            trajectories = [t for t in store if t.status == "success" and t.steps
                            and (wanted is None or t.task_id in wanted)]  # fmt: skip
        task_ids = {t.task_id for t in trajectories}
        task_ids |= {r.task_id for _, records, _ in runs for r in records}
        catalog = Collector(catalog_root, pools, progress=False).catalog(resolve_tasks(task_ids))
        episodes = [oracle_episode(t, split_of(catalog, t.task_id, t.variation))
                    for t in trajectories]  # fmt: skip
        for folder, records, simplifications in runs:
            episodes += _from_run(folder, records, simplifications, catalog, pools)
    finally:
        pools.close()
    return episodes


def _from_run(folder: Path, records: list[EpisodeRecord], simplifications: str,
              catalog: Catalog, pools: _LazyPool) -> list[ChatEpisode]:  # fmt: skip
    jobs = [((r.task_id, r.variation), (r.task_id, r.variation, simplifications))
            for r in records]  # fmt: skip
    openings = {}
    if jobs:
        for result in pools().map_unordered(opening, jobs):
            if not result.ok or result.value is None:
                raise ConfigError(f"could not load {result.key} of {folder}: {result.error}")
            openings[result.key] = result.value
    source = f"runs/{folder.parent.name}/{folder.name}"
    episodes = []
    for r in records:
        description, look = openings[(r.task_id, r.variation)]
        steps = r.reported_steps
        episodes.append(ChatEpisode(
            source=source, agent=r.agent, task_id=r.task_id, variation=r.variation,
            split=split_of(catalog, r.task_id, r.variation), simplifications=simplifications,
            task_description=description, opening=look,
            turns=tuple((s.executed, s.observation) for s in steps), score=r.score,
        ))  # fmt: skip
    return episodes


def write_export(
    episodes: Sequence[ChatEpisode], formats: Sequence[ChatFormat], splits: Sequence[str],
    out: Path, *, progress: bool = True,
) -> ExportReport:  # fmt: skip
    """Write the episodes of ``splits`` in every format under ``out``."""
    import datasets
    from datasets import Dataset, DatasetDict

    if not progress:
        datasets.disable_progress_bars()

    unknown = [s for s in splits if s not in SPLITS]
    if unknown:
        raise ConfigError(f"export.splits: unknown {unknown}; choose from {', '.join(SPLITS)}")
    if not formats:
        raise ConfigError("export.formats is empty; choose from "
                          f"{', '.join(f.value for f in ChatFormat)}")  # fmt: skip
    by_split = {s: [e for e in episodes if e.split == s] for s in SPLITS if s in splits}
    by_split = {s: chosen for s, chosen in by_split.items() if chosen}
    report = ExportReport(out, {s: len(chosen) for s, chosen in by_split.items()})
    for fmt in formats:
        folder = out / str(fmt)
        folder.mkdir(parents=True, exist_ok=True)
        items = {s: [RENDERERS[fmt](e) for e in chosen] for s, chosen in by_split.items()}
        for split, rows in items.items():
            lines = "".join(json.dumps(row, ensure_ascii=False) + "\n" for row in rows)
            (folder / f"{split}.jsonl").write_text(lines, encoding="utf-8")
        if items:
            DatasetDict({s: Dataset.from_list(rows) for s, rows in items.items()}).save_to_disk(
                str(folder / "dataset")
            )
    return report
