"""Each task's train, dev and test variations: measured once for the pinned simulator, read
from a JVM for any other version.

In ScienceWorld 1.2.3 every task's splits are contiguous ranges, train from variation 0,
then dev, then test (``tests/env/test_splits.py`` checks the table below against the
simulator). Knowing them without a JVM lets a rerun of a finished evaluation start none.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from contextlib import ExitStack
from importlib.metadata import version
from typing import cast

from swiftsage.env.config import EnvConfig
from swiftsage.env.pool import EnvPool, open_pool
from swiftsage.env.session import SPLITS, ScienceWorldSession, SimulatorError
from swiftsage.tasks import get_task

Splits = dict[str, list[int]]  # split name: its variation ids, ascending

MEASURED_VERSION = "1.2.3"  # the scienceworld release the table was read from
# task id: (first dev variation, first test variation, number of variations)
_BOUNDS: dict[str, tuple[int, int, int]] = {
    "1-1": (14, 21, 30), "1-2": (14, 21, 30), "1-3": (14, 21, 30), "1-4": (14, 21, 30),
    "2-1": (270, 405, 540), "2-2": (218, 327, 436), "2-3": (150, 225, 300),
    "3-1": (10, 15, 20), "3-2": (10, 15, 20), "3-3": (450, 675, 900), "3-4": (300, 450, 600),
    "4-1": (150, 225, 300), "4-2": (150, 225, 300), "4-3": (150, 225, 300),
    "4-4": (150, 225, 300),
    "5-1": (62, 93, 126), "5-2": (62, 93, 126),
    "6-1": (16, 24, 32), "6-2": (18, 27, 36), "6-3": (18, 27, 36),
    "7-1": (62, 93, 125), "7-2": (62, 93, 125), "7-3": (62, 93, 125),
    "8-1": (6, 9, 14), "8-2": (4, 6, 10),
    "9-1": (84, 126, 168), "9-2": (692, 1038, 1386), "9-3": (80, 120, 162),
    "10-1": (60, 90, 120), "10-2": (240, 360, 480),
}  # fmt: skip


def describe_task(session: ScienceWorldSession, task_id: str) -> Splits:
    """The variation ids of each split of ``task_id``, read from the simulator (a pool job)."""
    session.load(get_task(task_id), 0)
    return {split: session.split_variations(split) for split in SPLITS}


def measured_splits(task_id: str) -> Splits | None:
    """The table's splits of ``task_id``, or None when the installed simulator is not the
    release the table was measured on."""
    if version("scienceworld") != MEASURED_VERSION:
        return None
    dev, test, end = _BOUNDS[task_id]
    return {"train": list(range(dev)), "dev": list(range(dev, test)),
            "test": list(range(test, end))}  # fmt: skip


def task_splits(task_ids: Sequence[str], pool: Callable[[], EnvPool]) -> dict[str, Splits]:
    """The splits of each task: from the table, else read through the pool that ``pool``
    returns (called only when a task is not in the table, or the simulator is another
    release)."""
    found = {t: s for t in task_ids if (s := measured_splits(t)) is not None}
    unmeasured = [(t, t) for t in task_ids if t not in found]
    if unmeasured:
        for result in pool().map_unordered(describe_task, unmeasured):
            if not result.ok:
                raise SimulatorError(
                    f"could not read the splits of task {result.key}: {result.error}"
                )
            found[str(result.key)] = cast(Splits, result.value)
    return {t: found[t] for t in task_ids}


def splits_of(task_ids: Sequence[str], env: EnvConfig) -> dict[str, Splits]:
    """:func:`task_splits` through a one-JVM pool of ``env``, opened only when needed."""
    with ExitStack() as opened:
        return task_splits(
            task_ids, lambda: opened.enter_context(open_pool(env, workers=1, worlds_per_jvm=1))
        )
