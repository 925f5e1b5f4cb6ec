"""Replay the oracle's gold action sequences over the worker pool, resumably."""

from __future__ import annotations

import errno
import json
import logging
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from functools import partial
from pathlib import Path
from typing import cast

from tqdm.auto import tqdm

from swiftsage import jsonl
from swiftsage.data.selection import VariationOrder, select_variations
from swiftsage.data.trajectories import Trajectory, TrajectoryStore
from swiftsage.env import EnvPool, ScienceWorldSession, StepRecord, task_splits
from swiftsage.tasks import TaskSpec, get_task

log = logging.getLogger(__name__)

GoldKey = tuple[str, str, int]  # (split, task id, variation)


@dataclass(frozen=True)
class GoldJob:
    """Replay the gold path of one variation."""

    task_id: str
    variation: int
    split: str
    simplifications: str
    step_limit: int
    max_attempts: int


@dataclass(frozen=True)
class ReplayTiming:
    """Where one gold replay's time went (seconds, summed over attempts)."""

    gold_s: float
    replay_s: float
    steps: int


def replay_gold(session: ScienceWorldSession, job: GoldJob) -> tuple[Trajectory, ReplayTiming]:
    """Generate and replay the gold path in one load, retrying until it reaches 100.

    ScienceWorld 1.2.3 can produce a different gold sequence on each load and a replay
    occasionally falls short, so the sequence is always replayed in the load that made it.
    """
    task = get_task(job.task_id)
    gold_s = replay_s = 0.0
    attempt = 0
    while True:  # at least one attempt
        attempt += 1
        start = time.perf_counter()
        session.load(
            task,
            job.variation,
            simplifications=job.simplifications,
            step_limit=job.step_limit,
            gold_path=True,
        )
        description = session.task_description()
        actions = session.gold_actions()
        generated = time.perf_counter()
        steps: list[StepRecord] = []
        for action in actions:
            steps.append(session.step(action, resolve_ambiguity=False))
            if steps[-1].score < 0:
                break
        gold_s += generated - start
        replay_s += time.perf_counter() - generated
        final = steps[-1].score if steps else 0
        if final == 100 or attempt >= job.max_attempts:
            break
    trajectory = Trajectory(
        task_id=task.task_id,
        variation=job.variation,
        split=job.split,
        simplifications=job.simplifications,
        task_description=description,
        steps=tuple(steps),
        final_score=final,
        status="success" if final == 100 else "incomplete",
        attempts=attempt,
    )
    return trajectory, ReplayTiming(gold_s, replay_s, len(steps))


@dataclass
class CollectReport:
    """What a collection run did."""

    selected: int = 0
    already_done: int = 0
    collected: int = 0
    incomplete: list[tuple[str, str, int]] = field(default_factory=list)
    errors: list[dict[str, object]] = field(default_factory=list)
    seconds: float = 0.0


class Collector:
    """Collects the selected gold trajectories into a :class:`TrajectoryStore`.

    ``root`` holds the shards, ``catalog.json`` (each task's split variation ids, read
    once from the simulator), ``collect_log.jsonl`` (per-replay timings) and
    ``errors.jsonl`` (jobs that failed; they are retried on the next run).
    """

    def __init__(
        self, root: Path, pool_factory: Callable[[], EnvPool], *, progress: bool = True
    ) -> None:
        self.root = Path(root)
        self.store = TrajectoryStore(self.root)
        self.pool_factory = pool_factory
        self.progress = progress
        self._pool: EnvPool | None = None

    def _pool_(self) -> EnvPool:
        if self._pool is None:
            self._pool = self.pool_factory()
        return self._pool

    def close(self) -> None:
        if self._pool is not None:
            self._pool.close()
            self._pool = None

    def catalog(self, tasks: Sequence[TaskSpec]) -> dict[str, dict[str, list[int]]]:
        """Split variation ids per task, cached in ``catalog.json``."""
        path = self.root / "catalog.json"
        cached = json.loads(path.read_text()) if path.exists() else {}
        missing = [t.task_id for t in tasks if t.task_id not in cached]
        if missing:
            cached |= task_splits(missing, self._pool_)
            self.root.mkdir(parents=True, exist_ok=True)
            tmp = path.with_suffix(".tmp")
            tmp.write_text(json.dumps(cached, indent=1, sort_keys=True))
            tmp.replace(path)
        return {t.task_id: cached[t.task_id] for t in tasks}

    def plan(
        self,
        tasks: Sequence[TaskSpec],
        splits: Mapping[str, int | None],
        variation_caps: Mapping[str, int],
        seed: int,
        order: VariationOrder,
    ) -> dict[str, dict[str, list[int]]]:
        """``{task_id: {split: [variation, …]}}`` after the variation caps."""
        catalog = self.catalog(tasks)
        return {
            t.task_id: select_variations(t, catalog[t.task_id], splits, variation_caps, seed, order)
            for t in tasks
        }

    def collect(
        self,
        selection: Mapping[str, Mapping[str, Sequence[int]]],
        *,
        simplifications: str,
        step_limit: int,
        max_attempts: int,
    ) -> CollectReport:
        """Replay every selected variation not already on disk; safe to interrupt."""
        report = CollectReport()
        start = time.perf_counter()
        self.store.repair()
        done = self.store.keys()
        wanted = [
            (split, task_id, v)
            for task_id, by_split in selection.items()
            for split, variations in by_split.items()
            for v in variations
        ]
        report.selected = len(wanted)
        todo = [key for key in wanted if key not in done]
        report.already_done = report.selected - len(todo)
        # longest tasks first, so no worker is left with a long tail
        todo.sort(key=lambda key: (-get_task(key[1]).oracle_length, key))
        jobs = [
            (key, GoldJob(key[1], key[2], key[0], simplifications, step_limit, max_attempts))
            for key in todo
        ]
        if jobs:
            self._run(jobs, report)
        self.store.canonicalise()
        report.incomplete = sorted(
            t.key for t in self.store if t.status != "success" and t.key in set(wanted)
        )
        report.seconds = time.perf_counter() - start
        return report

    def _run(self, jobs: list[tuple[GoldKey, GoldJob]], report: CollectReport) -> None:
        bar = tqdm(
            total=report.selected,
            initial=report.already_done,
            desc="collect gold",
            unit="var",
            disable=not self.progress,
            dynamic_ncols=True,
        )
        steps, begun = 0, time.perf_counter()
        log_path = self.root / "collect_log.jsonl"
        try:
            for result in self._pool_().map_unordered(replay_gold, jobs):
                key = list(cast(GoldKey, result.key))  # as submitted in ``jobs``
                if result.ok:
                    assert result.value is not None  # replay_gold always returns one
                    trajectory, timing = result.value
                    self._write(partial(self.store.append, trajectory))
                    entry = {
                        "key": key,
                        **asdict(timing),
                        "attempts": trajectory.attempts,
                    }
                    self._write(partial(jsonl.append_line, log_path, entry))
                    report.collected += 1
                    steps += timing.steps
                else:
                    error: dict[str, object] = {
                        "key": key,
                        "error": result.error,
                        "attempts": result.attempts,
                    }
                    report.errors.append(error)
                    self._write(partial(jsonl.append_line, self.root / "errors.jsonl", error))
                bar.update(1)
                bar.set_postfix(
                    steps_per_s=f"{steps / (time.perf_counter() - begun):.0f}",
                    errors=len(report.errors),
                    refresh=False,
                )
        finally:
            bar.close()

    def _write(self, write: Callable[[], object]) -> None:
        try:
            write()
        except OSError as err:
            if err.errno == errno.ENOSPC:
                raise OSError(
                    err.errno,
                    f"disk full while writing under {self.root}; every trajectory written so far "
                    "is kept: free some space and rerun the same command to resume",
                ) from err
            raise
