"""One run split across processes or machines: ``eval.shard=I/N`` plays every N-th episode.

Every shard writes its own records file in the run folder (``episodes.shard-I-of-N.jsonl``;
an unsharded run writes ``episodes.jsonl``), held by a lock so that two processes never
play the same shard at once; :class:`~swiftsage.evaluate.play.records.RunRecords` reads them as
one.
"""

from __future__ import annotations

import contextlib
import fcntl
import os
import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TypeVar

from swiftsage.errors import ConfigError

T = TypeVar("T")
_SPEC = re.compile(r"(\d+)/(\d+)")
UNSHARDED_LOG = "episodes.jsonl"


@dataclass(frozen=True)
class Shard:
    """Shard ``index`` (0-based) of ``count``."""

    index: int = 0
    count: int = 1

    @classmethod
    def parse(cls, spec: str | None) -> Shard:
        """``"I/N"`` with ``0 <= I < N``; ``None`` (the default) is the whole run."""
        if spec is None:
            return cls()
        match = _SPEC.fullmatch(str(spec).strip())
        if match is None:
            raise ConfigError(
                f"eval.shard={spec!r}: write I/N, shard I (counted from 0) of N, e.g. 0/4; "
                "null runs every episode"
            )
        index, count = int(match[1]), int(match[2])
        if count < 1 or index >= count:
            raise ConfigError(f"eval.shard={spec!r}: need 0 <= I < N (shards 0/{count} to "
                              f"{max(count - 1, 0)}/{count})")  # fmt: skip
        return cls(index, count)

    def select(self, episodes: Sequence[T]) -> list[T]:
        """This shard's episodes: every ``count``-th from ``index`` (tasks stay mixed)."""
        return list(episodes[self.index :: self.count])

    @property
    def log_name(self) -> str:
        """The shard's records file in the run folder."""
        if self.count == 1:
            return UNSHARDED_LOG
        return f"episodes.shard-{self.index}-of-{self.count}.jsonl"

    @property
    def tag(self) -> str:
        """``-shardIofN`` for a shard, else nothing (names a shard's W&B run)."""
        return f"-shard{self.index}of{self.count}" if self.count > 1 else ""

    def __str__(self) -> str:
        return f"{self.index}/{self.count}"


@contextlib.contextmanager
def shard_lock(records: Path, shard: Shard) -> Iterator[None]:
    """Hold ``<records>.lock`` for the run; refuse when another process holds it.

    The lock is the kernel's (``flock``): it goes with its process, however that ends, so a
    killed run leaves nothing to clean up.
    """
    path = records.with_suffix(".lock")
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("a+") as handle:
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            handle.seek(0)
            holder = handle.read().strip() or "another process"
            raise ConfigError(
                f"shard {shard} of the run in {records.parent} is being played by {holder} "
                f"(it holds {path.name}); wait for it, or play another eval.shard"
            ) from None
        handle.seek(0)
        handle.truncate()
        handle.write(f"pid {os.getpid()} on {os.uname().nodename}\n")
        handle.flush()
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
