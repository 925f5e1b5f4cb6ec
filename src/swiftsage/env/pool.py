"""A pool of worker processes, each owning one ScienceWorld JVM.

Jobs are plain picklable functions ``fn(session, payload)``. A worker whose JVM dies
restarts it and the job is retried; a worker process that dies (killed, crashed) is
replaced and its job retried; after ``max_attempts`` a job is reported as failed. Every
JVM is closed when the pool closes, on Ctrl-C too (workers ignore SIGINT and shut down on
the parent's word).
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing as mp
import signal
import sys
import traceback
from collections import deque
from collections.abc import Callable, Hashable, Iterable, Iterator
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any, Generic, TypeVar

from swiftsage.env.session import JvmOptions, ScienceWorldSession, SimulatorDied, SimulatorError

log = logging.getLogger(__name__)

P = TypeVar("P")
R = TypeVar("R")
JobFn = Callable[[ScienceWorldSession, P], R]


@dataclass(frozen=True)
class JobResult(Generic[R]):
    """The outcome of one job: ``value`` on success, else ``error``."""

    key: Hashable
    value: R | None
    error: str | None
    attempts: int

    @property
    def ok(self) -> bool:
        return self.error is None


def _terminate(*_: object) -> None:
    sys.exit(0)


def _worker_main(conn: Connection, options: JvmOptions) -> None:
    """Worker loop: start a JVM, then run jobs until told to stop."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _terminate)
    session: ScienceWorldSession | None = None
    try:
        try:
            session = ScienceWorldSession(options)
        except SimulatorError as err:
            conn.send(("fatal", str(err)))
            return
        conn.send(("ready", None))
        while (message := conn.recv()) is not None:
            fn, payload = message
            try:
                if session is None or not session.alive:
                    session = ScienceWorldSession(options)
                conn.send(("ok", fn(session, payload)))
            except SimulatorDied as err:
                session.close()
                session = None
                conn.send(("died", str(err)))
            except Exception:
                conn.send(("error", traceback.format_exc(limit=8)))
    except (EOFError, BrokenPipeError, KeyboardInterrupt):
        pass
    finally:
        if session is not None:
            session.close()


class _Worker:
    def __init__(self, ctx: Any, options: JvmOptions, index: int) -> None:
        self.conn, child = ctx.Pipe()
        self.process = ctx.Process(
            target=_worker_main, args=(child, options), name=f"sw-worker-{index}", daemon=True
        )
        self.process.start()
        child.close()
        self.job: tuple[Hashable, Any, int] | None = None
        self.abandoned = False

    def await_ready(self, timeout: float) -> None:
        if not self.conn.poll(timeout):
            raise SimulatorError(f"a ScienceWorld worker did not start within {timeout:.0f} s")
        status, detail = self.conn.recv()
        if status != "ready":
            raise SimulatorError(detail)

    def stop(self, timeout: float = 10.0) -> None:
        with contextlib.suppress(OSError):
            self.conn.send(None)
        self.process.join(timeout)
        if self.process.is_alive():
            self.process.terminate()
            self.process.join(timeout)
        self.conn.close()


class EnvPool:
    """``num_workers`` simulator processes that run jobs side by side.

    Use as a context manager; :meth:`map_unordered` yields results as they finish.
    """

    def __init__(
        self,
        num_workers: int,
        options: JvmOptions | None = None,
        *,
        max_attempts: int = 3,
        start_timeout_s: float = 120.0,
    ) -> None:
        if num_workers < 1:
            raise ValueError(f"num_workers must be >= 1, got {num_workers}")
        self.options = options or JvmOptions()
        self.max_attempts = max_attempts
        self.start_timeout_s = start_timeout_s
        self._ctx = mp.get_context("spawn")
        self._workers: list[_Worker] = []
        try:
            self._workers = [self._spawn(i) for i in range(num_workers)]
            for worker in self._workers:
                worker.await_ready(start_timeout_s)
        except BaseException:
            self.close()
            raise
        self.restarts = 0

    def _spawn(self, index: int) -> _Worker:
        return _Worker(self._ctx, self.options, index)

    @property
    def num_workers(self) -> int:
        return len(self._workers)

    def __enter__(self) -> EnvPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Stop every worker and its JVM."""
        workers, self._workers = self._workers, []
        for worker in workers:
            worker.stop()

    def _replace(self, worker: _Worker) -> _Worker:
        index = self._workers.index(worker)
        worker.stop(timeout=1.0)
        self.restarts += 1
        fresh = self._spawn(index)
        fresh.await_ready(self.start_timeout_s)
        self._workers[index] = fresh
        return fresh

    def map_unordered(
        self, fn: JobFn[P, R], jobs: Iterable[tuple[Hashable, P]]
    ) -> Iterator[JobResult[R]]:
        """Run ``fn(session, payload)`` for each ``(key, payload)``, yielding as they finish.

        Jobs are handed out in the given order to whichever worker is free, so put the
        longest first for the best balance.
        """
        for worker in [w for w in self._workers if w.abandoned]:
            self._replace(worker)
        queue: deque[tuple[Hashable, P, int]] = deque((key, p, 0) for key, p in jobs)
        try:
            yield from self._run(fn, queue)
        finally:
            for worker in self._workers:
                if worker.job is not None:  # the caller stopped early: drop the stale job
                    worker.job, worker.abandoned = None, True
                    worker.stop(timeout=1.0)

    def _run(
        self, fn: JobFn[P, R], queue: deque[tuple[Hashable, P, int]]
    ) -> Iterator[JobResult[R]]:
        while queue or self.busy():
            for index in self.idle():
                if queue:
                    key, payload, attempts = queue.popleft()
                    self.submit(index, key, fn, payload, attempts=attempts + 1)
            for _, result, payload in self._receive():
                if (
                    result.error
                    and result.error.startswith("died")
                    and (result.attempts < self.max_attempts)
                ):
                    log.warning("retrying %s after a simulator crash: %s", result.key, result.error)
                    queue.appendleft((result.key, payload, result.attempts))
                else:
                    yield result

    # -- pinned calls: the building blocks for stepping episodes that live in workers ----

    def idle(self) -> list[int]:
        """Indices of the workers with no call in flight."""
        return [i for i, w in enumerate(self._workers) if w.job is None]

    def busy(self) -> list[int]:
        return [i for i, w in enumerate(self._workers) if w.job is not None]

    def submit(
        self, index: int, key: Hashable, fn: JobFn[P, R], payload: P, *, attempts: int = 1
    ) -> None:
        """Start ``fn(session, payload)`` on worker ``index`` (which must be idle)."""
        worker = self._workers[index]
        if worker.job is not None:
            raise RuntimeError(f"worker {index} is busy")
        worker.job = (key, payload, attempts)
        worker.conn.send((fn, payload))

    def gather(self) -> list[tuple[int, JobResult]]:
        """Wait until at least one call finishes; return every finished one, by worker.

        Nothing is retried here: a call whose JVM or worker died comes back as an error
        (the episode it belonged to is gone) and the worker is ready for the next call.
        """
        return [(index, result) for index, result, _ in self._receive()]

    def _receive(self) -> list[tuple[int, JobResult, Any]]:
        busy = {w.conn: i for i, w in enumerate(self._workers) if w.job is not None}
        if not busy:
            return []
        finished = []
        for conn in wait(list(busy)):
            index = busy[conn]
            worker = self._workers[index]
            key, payload, attempts = worker.job
            worker.job = None
            try:
                status, detail = conn.recv()
            except (EOFError, OSError):
                status, detail = "died", "the worker process exited"
                self._replace(worker)
            if status == "ok":
                finished.append((index, JobResult(key, detail, None, attempts), payload))
            else:
                finished.append(
                    (index, JobResult(key, None, f"{status}: {detail}", attempts), payload)
                )
        return finished
