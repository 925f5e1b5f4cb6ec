"""A pool of worker processes, each owning one ScienceWorld JVM with one or more worlds.

Jobs are plain picklable functions ``fn(session, payload)``. Pinned calls address a slot,
one world (``worlds_per_jvm`` slots per worker); the worlds of a worker take turns, one
call at a time, in the order the calls were submitted. A worker whose JVM dies
restarts it and the job is retried; a worker process that dies (killed, crashed) is
replaced and its job retried; after ``max_attempts`` a job is reported as failed. Every
JVM is closed when the pool closes, on Ctrl-C too: workers ignore SIGINT and stop on the
parent's word; one still busy is terminated (it closes its JVM on SIGTERM), and killed if
it does not exit (its JVM then exits when its standard input closes).
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing as mp
import signal
import sys
import time
import traceback
from collections import deque
from collections.abc import Callable, Hashable, Iterable, Iterator, Sequence
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any, Generic, TypeVar

from swiftsage.env.config import EnvConfig
from swiftsage.env.session import (
    JvmOptions,
    ScienceWorldSession,
    SimulatorDied,
    SimulatorError,
    jvm_options,
)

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


def _open_worlds(options: JvmOptions, count: int) -> list[ScienceWorldSession]:
    """One JVM and ``count`` worlds on it (the first owns the JVM)."""
    host = ScienceWorldSession(options)
    return [host, *(ScienceWorldSession(host=host) for _ in range(count - 1))]


def _close_worlds(worlds: list[ScienceWorldSession]) -> None:
    for world in reversed(worlds):
        world.close()


def _worker_main(conn: Connection, options: JvmOptions, worlds_per_jvm: int) -> None:
    """Worker loop: start a JVM and its worlds, then run jobs until told to stop.

    A dead JVM takes every world with it: all are reopened for the next job (an episode
    that lived in another world then fails its next step and is reported as an error).
    """
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, _terminate)
    worlds: list[ScienceWorldSession] = []
    try:
        try:
            worlds = _open_worlds(options, worlds_per_jvm)
        except SimulatorError as err:
            conn.send(("fatal", str(err)))
            return
        conn.send(("ready", None))
        while (message := conn.recv()) is not None:
            world, fn, payload = message
            try:
                if not worlds or not worlds[0].alive:
                    _close_worlds(worlds)
                    worlds = _open_worlds(options, worlds_per_jvm)
                conn.send(("ok", fn(worlds[world], payload)))
            except SimulatorDied as err:
                _close_worlds(worlds)
                worlds = []
                conn.send(("died", str(err)))
            except Exception:
                conn.send(("error", traceback.format_exc(limit=8)))
    except (EOFError, BrokenPipeError, KeyboardInterrupt):
        pass
    finally:
        _close_worlds(worlds)


Job = tuple[Hashable, Any, int]  # key, payload, attempts


class _Worker:
    """One worker process: its slots' jobs (one running, the others waiting their turn)."""

    def __init__(self, ctx: Any, options: JvmOptions, index: int, worlds: int) -> None:
        self.conn, child = ctx.Pipe()
        self.process = ctx.Process(
            target=_worker_main, args=(child, options, worlds), name=f"sw-worker-{index}",
            daemon=True,
        )  # fmt: skip
        self.process.start()
        child.close()
        self.jobs: dict[int, Job] = {}  # world -> its job, sent or waiting
        self.waiting: deque[tuple[int, Callable]] = deque()  # (world, fn) not yet sent
        self.running: int | None = None  # the world whose job the process is running
        self.abandoned = False

    def send_next(self) -> None:
        """Hand the process the next waiting job, if it is free."""
        if self.running is None and self.waiting:
            world, fn = self.waiting.popleft()
            self.running = world
            self.conn.send((world, fn, self.jobs[world][1]))

    def await_ready(self, timeout: float) -> None:
        if not self.conn.poll(timeout):
            raise SimulatorError(f"a ScienceWorld worker did not start within {timeout:.0f} s")
        status, detail = self.conn.recv()
        if status != "ready":
            raise SimulatorError(detail)

    def ask_to_stop(self) -> None:
        """Tell the process to stop after its current job (a no-op once its pipe is shut)."""
        with contextlib.suppress(OSError):
            self.conn.send(None)


def _stop_workers(workers: Sequence[_Worker], grace: float) -> None:
    """Stop ``workers`` together: ask each to stop, then terminate (SIGTERM) those still
    running after ``grace`` seconds, then kill (SIGKILL) those still running ``grace``
    seconds later. Stopping all at once bounds the wait by ``3 * grace`` whatever their
    number, and the kill leaves no worker behind to block the interpreter's exit."""
    for worker in workers:
        worker.ask_to_stop()
    _join(workers, grace)
    for escalate in ("terminate", "kill"):
        running = [worker for worker in workers if worker.process.is_alive()]
        if not running:
            break
        log.debug("%s %d ScienceWorld worker(s) still running", escalate, len(running))
        for worker in running:
            getattr(worker.process, escalate)()
        _join(running, grace)
    for worker in workers:
        worker.conn.close()


def _join(workers: Sequence[_Worker], timeout: float) -> None:
    """Wait for the processes of ``workers`` to exit, ``timeout`` seconds for all."""
    deadline = time.monotonic() + timeout
    for worker in workers:
        worker.process.join(max(0.0, deadline - time.monotonic()))


class EnvPool:
    """``num_workers`` simulator processes that run jobs side by side.

    Use as a context manager; :meth:`map_unordered` yields results as they finish. Each
    process hosts ``worlds_per_jvm`` worlds: ``num_workers * worlds_per_jvm`` slots.
    """

    def __init__(
        self,
        num_workers: int,
        options: JvmOptions,
        *,
        max_attempts: int,
        start_timeout_s: float,
        worlds_per_jvm: int = 1,
    ) -> None:
        if num_workers < 1 or worlds_per_jvm < 1:
            raise ValueError(
                f"num_workers and worlds_per_jvm must be >= 1, got {num_workers} and "
                f"{worlds_per_jvm}"
            )
        self.worlds_per_jvm = worlds_per_jvm
        self.options = options
        self.max_attempts = max_attempts
        self.start_timeout_s = start_timeout_s
        self._ctx = mp.get_context("spawn")
        self._workers: list[_Worker] = []
        try:
            for index in range(num_workers):  # one by one: close() reaches every started one
                self._workers.append(self._spawn(index))
            for worker in self._workers:
                worker.await_ready(start_timeout_s)
        except BaseException:
            self.close()
            raise
        self.restarts = 0

    def _spawn(self, index: int) -> _Worker:
        return _Worker(self._ctx, self.options, index, self.worlds_per_jvm)

    @property
    def num_workers(self) -> int:
        return len(self._workers)

    @property
    def slots(self) -> int:
        """Worlds in the pool: how many episodes can be in flight."""
        return len(self._workers) * self.worlds_per_jvm

    def _slot(self, index: int) -> tuple[_Worker, int]:
        return self._workers[index // self.worlds_per_jvm], index % self.worlds_per_jvm

    def __enter__(self) -> EnvPool:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        """Stop every worker and its JVM."""
        workers, self._workers = self._workers, []
        _stop_workers(workers, grace=10.0)

    def _replace(self, worker: _Worker) -> _Worker:
        index = self._workers.index(worker)
        _stop_workers([worker], grace=1.0)
        self.restarts += 1
        fresh = self._spawn(index)
        fresh.jobs, fresh.waiting = worker.jobs, worker.waiting  # the other worlds' turns
        self._workers[index] = fresh  # before it is ready: close() stops it all the same
        fresh.await_ready(self.start_timeout_s)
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
            stale = [worker for worker in self._workers if worker.jobs]
            for worker in stale:  # the caller stopped early (or Ctrl-C): drop their jobs
                worker.jobs.clear()
                worker.waiting.clear()
                worker.running, worker.abandoned = None, True
            _stop_workers(stale, grace=1.0)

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
        """The slots with no call in flight or waiting."""
        return [i for i in range(self.slots) if not self._has_job(i)]

    def busy(self) -> list[int]:
        return [i for i in range(self.slots) if self._has_job(i)]

    def _has_job(self, index: int) -> bool:
        worker, world = self._slot(index)
        return world in worker.jobs

    def submit(
        self, index: int, key: Hashable, fn: JobFn[P, R], payload: P, *, attempts: int = 1
    ) -> None:
        """Queue ``fn(session, payload)`` on slot ``index`` (which must be idle)."""
        worker, world = self._slot(index)
        if world in worker.jobs:
            raise RuntimeError(f"slot {index} is busy")
        worker.jobs[world] = (key, payload, attempts)
        worker.waiting.append((world, fn))
        worker.send_next()

    def gather(self, wake: int | None = None) -> list[tuple[int, JobResult]]:
        """Wait until at least one call finishes; return every finished one, by slot.

        ``wake``: a file descriptor that also ends the wait when readable (the caller's
        other work); the result may then be empty. Nothing is retried here: a call whose
        JVM or worker died comes back as an error (the episode it belonged to is gone) and
        the slot is ready for the next call.
        """
        return [(index, result) for index, result, _ in self._receive(wake)]

    def _receive(self, wake: int | None = None) -> list[tuple[int, JobResult, Any]]:
        busy = {w.conn: (w, w.running) for w in self._workers if w.running is not None}
        if not busy:
            return []
        finished = []
        for conn in wait([*busy, *(() if wake is None else (wake,))]):
            if conn == wake:
                continue
            worker, world = busy[conn]
            position = self._workers.index(worker)
            worker.running = None
            key, payload, attempts = worker.jobs.pop(world)
            try:
                status, detail = worker.conn.recv()
            except (EOFError, OSError):
                status, detail = "died", "the worker process exited"
                worker = self._replace(worker)
            index = position * self.worlds_per_jvm + world
            if status == "ok":
                finished.append((index, JobResult(key, detail, None, attempts), payload))
            else:
                finished.append(
                    (index, JobResult(key, None, f"{status}: {detail}", attempts), payload)
                )
            worker.send_next()
        return finished


def open_pool(
    env: EnvConfig, *, workers: int | None = None, worlds_per_jvm: int | None = None
) -> EnvPool:
    """The pool ``env/`` describes (``workers``, ``worlds_per_jvm``: other counts)."""
    return EnvPool(
        env.num_workers if workers is None else workers,
        jvm_options(env),
        max_attempts=env.max_attempts,
        start_timeout_s=env.start_timeout_s,
        worlds_per_jvm=env.worlds_per_jvm if worlds_per_jvm is None else worlds_per_jvm,
    )
