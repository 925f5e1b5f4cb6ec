"""Agents' slow work (LLM calls) on threads, so that many episodes wait on their LLM at once.

The evaluation loop stays on the main thread: it owns the simulator pool and Swift, hands
each ready episode's ``act`` (or ``retry``) to :class:`Decisions`, and waits on the pool's
pipes and on :attr:`Decisions.wake` together. Each episode has at most one job in flight,
so its steps stay in order; jobs of different episodes overlap.
"""

from __future__ import annotations

import contextlib
import os
import queue
import select
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor
from typing import Any


class Decisions:
    """A thread pool whose finished jobs wake the loop through a pipe."""

    def __init__(self, threads: int) -> None:
        self._executor = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="decide")
        self._done: queue.SimpleQueue[tuple[int, Future]] = queue.SimpleQueue()
        self._read, self._write = os.pipe()
        os.set_blocking(self._read, False)
        self.in_flight = 0

    @property
    def wake(self) -> int:
        """A file descriptor that is readable while a finished job waits to be collected."""
        return self._read

    def submit(self, index: int, fn: Callable[..., Any], *args: Any) -> None:
        """Run ``fn(*args)`` on a thread for the episode in slot ``index``."""
        self.in_flight += 1
        future = self._executor.submit(fn, *args)
        future.add_done_callback(lambda done: self._finished(index, done))

    def _finished(self, index: int, future: Future) -> None:
        self._done.put((index, future))
        os.write(self._write, b".")

    def wait(self) -> None:
        """Block until a job has finished (call only with jobs in flight)."""
        select.select([self._read], [], [])

    def collect(self) -> list[tuple[int, Future]]:
        """The jobs finished since the last call, by slot (their futures are done).

        The pipe is emptied first: a job that finishes meanwhile leaves its byte for the
        next wait, so no finished job is ever left unannounced.
        """
        with contextlib.suppress(BlockingIOError):
            while os.read(self._read, 4096):
                pass
        finished = []
        with contextlib.suppress(queue.Empty):
            while True:
                finished.append(self._done.get_nowait())
        self.in_flight -= len(finished)
        return finished

    def close(self) -> None:
        """Let go of the threads. After a normal run none is busy; after an interrupt the
        calls still running are abandoned (nothing of theirs would be recorded), and the
        pipe stays open for them to write to."""
        self._executor.shutdown(wait=False, cancel_futures=True)
        if self.in_flight == 0:
            os.close(self._read)
            os.close(self._write)
