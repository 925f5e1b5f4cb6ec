"""The server's worlds: ids handed out by ``/create``, each on one slot of an env pool.

One thread owns the :class:`~swiftsage.env.EnvPool` (it is not thread-safe): requests
reach it through a queue and a wake-up pipe, and their answers come back to the event
loop as futures. A world's calls run one at a time in the order they came; different
worlds run side by side, one call at a time per JVM. Everything else about a world (its
id, state, AgentGym's ``info`` dict) lives on the event loop, so it needs no lock.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import os
import queue
import select
import threading
import time
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from swiftsage.env import EnvPool, JobResult
from swiftsage.env.agentgym import agentgym_item
from swiftsage.serve.config import ServeConfig
from swiftsage.serve.jobs import Act, LoadItem, act, ask, load_item

log = logging.getLogger(__name__)


class WorldError(Exception):
    """A request the server refuses: ``status`` is its HTTP status."""

    def __init__(self, status: int, message: str) -> None:
        super().__init__(message)
        self.status = status


@dataclass
class World:
    """One world a client created: its slot and what AgentGym's server keeps per id."""

    id: int
    slot: int
    info: dict[str, Any] = field(default_factory=lambda: {"deleted": False, "done": False})
    loaded: bool = False  # reset at least once since it was created (or lost)
    lost: str | None = None  # why its episode is gone (its JVM died)
    last_used: float = field(default_factory=time.monotonic)


@dataclass
class _Call:
    slot: int
    fn: Callable
    payload: Any
    loop: asyncio.AbstractEventLoop
    future: asyncio.Future


class PoolThread:
    """Runs pool calls on one thread; :meth:`call` awaits one from the event loop."""

    def __init__(self, pool: EnvPool) -> None:
        self.pool = pool
        self._calls: queue.SimpleQueue[_Call | None] = queue.SimpleQueue()
        self._wake_read, self._wake_write = os.pipe()
        os.set_blocking(self._wake_read, False)
        self._thread = threading.Thread(target=self._run, name="sw-pool", daemon=True)
        self._thread.start()

    async def call(self, slot: int, fn: Callable, payload: Any) -> JobResult:
        loop = asyncio.get_running_loop()
        future: asyncio.Future = loop.create_future()
        self._calls.put(_Call(slot, fn, payload, loop, future))
        os.write(self._wake_write, b"x")
        return await future

    def stop(self) -> None:
        """Stop the thread (calls still waiting are dropped) and close the pool."""
        self._calls.put(None)
        os.write(self._wake_write, b"x")
        self._thread.join(timeout=30)
        self.pool.close()
        os.close(self._wake_read)
        os.close(self._wake_write)

    def _run(self) -> None:
        waiting: dict[int, deque[_Call]] = {}  # by slot, behind the one in flight
        running: dict[int, _Call] = {}
        while True:
            while True:  # take the new calls
                try:
                    call = self._calls.get_nowait()
                except queue.Empty:
                    break
                if call is None:
                    return
                if call.slot in running:
                    waiting.setdefault(call.slot, deque()).append(call)
                else:
                    self._submit(call, running)
            if running:
                try:
                    finished = self.pool.gather(wake=self._wake_read)
                except Exception as err:  # e.g. a replacement worker failed to start
                    log.error("the simulator pool failed: %s", err)
                    self._fail_all(running, waiting, f"error: the simulator pool failed: {err}")
                    continue
            else:
                select.select([self._wake_read], [], [], 5.0)
                finished = []
            with contextlib.suppress(BlockingIOError):
                os.read(self._wake_read, 4096)
            for slot, result in finished:
                done = running.pop(slot)
                done.loop.call_soon_threadsafe(_settle, done.future, result)
                while waiting.get(slot) and slot not in running:
                    self._submit(waiting[slot].popleft(), running)

    @staticmethod
    def _fail_all(running: dict[int, _Call], waiting: dict[int, deque[_Call]], error: str) -> None:
        """Answer every call in flight or waiting with ``error``."""
        calls = [*running.values(), *(c for queue_ in waiting.values() for c in queue_)]
        running.clear()
        waiting.clear()
        for call in calls:
            failed: JobResult = JobResult(call.slot, None, error, 1)
            call.loop.call_soon_threadsafe(_settle, call.future, failed)

    def _submit(self, call: _Call, running: dict[int, _Call]) -> None:
        try:
            self.pool.submit(call.slot, call.slot, call.fn, call.payload)
        except Exception as err:  # a pool left broken by a failed restart
            failed: JobResult = JobResult(
                call.slot, None, f"error: the simulator pool failed: {err}", 1
            )
            call.loop.call_soon_threadsafe(_settle, call.future, failed)
            return
        running[call.slot] = call


def _settle(future: asyncio.Future, result: JobResult) -> None:
    if not future.done():
        future.set_result(result)


class WorldHost:
    """The worlds clients created, over a pool of ``pool.slots`` worlds."""

    def __init__(self, pool: EnvPool, settings: ServeConfig) -> None:
        if settings.max_worlds > pool.slots:
            raise ValueError(f"max_worlds {settings.max_worlds} > the pool's {pool.slots} worlds")
        self.settings = settings
        self.calls = PoolThread(pool)
        self.worlds: dict[int, World] = {}
        self.closed: dict[int, str] = {}  # id -> why it was closed
        per = pool.worlds_per_jvm  # new worlds go round the JVMs
        self._free = sorted(range(pool.slots), key=lambda s: (s % per, s // per))
        del self._free[settings.max_worlds :]
        self._next_id = 0

    def close(self) -> None:
        self.calls.stop()

    # -- ids -----------------------------------------------------------------------

    def create(self) -> World:
        if not self._free:
            raise WorldError(
                429,
                f"all {self.settings.max_worlds} worlds are open (serve.max_worlds): close one "
                "with POST /close, or wait for idle ones to close",
            )
        world = World(self._next_id, self._free.pop(0))
        self.worlds[world.id] = world
        self._next_id += 1
        return world

    def get(self, world_id: int, *, finished_ok: bool = False) -> World:
        """The open world ``world_id``; finished episodes only with ``finished_ok``."""
        world = self.worlds.get(world_id)
        if world is None:
            if world_id in self.closed:
                raise WorldError(410, f"environment {world_id} {self.closed[world_id]}")
            raise WorldError(404, f"the id {world_id} is not valid: create one with POST /create")
        world.last_used = time.monotonic()
        if not finished_ok:
            if world.lost:
                raise WorldError(
                    409, f"environment {world_id} lost its episode ({world.lost}); reset it"
                )
            if not world.loaded:
                raise WorldError(409, f"environment {world_id} has no task yet: POST /reset first")
            if world.info.get("done"):
                raise WorldError(409, f"the task with environment {world_id} has finished")
        return world

    def close_world(self, world_id: int, why: str = "has been closed") -> None:
        world = self.get(world_id, finished_ok=True)
        del self.worlds[world_id]
        self.closed[world_id] = why
        world.info["deleted"] = True
        self._free.append(world.slot)

    def close_idle(self, now: float | None = None) -> list[int]:
        """Close the worlds not called for ``idle_timeout_s``; their ids."""
        now = time.monotonic() if now is None else now
        limit = self.settings.idle_timeout_s
        idle = [w.id for w in self.worlds.values() if now - w.last_used > limit]
        for world_id in idle:
            self.close_world(world_id, f"was closed after {limit:g} s without a call")
        return idle

    def slots_of_jvm(self, jvm: int) -> list[int]:
        per = self.calls.pool.worlds_per_jvm
        return list(range(jvm * per, (jvm + 1) * per))

    # -- calls ---------------------------------------------------------------------

    async def reset(self, world_id: int, data_idx: int) -> dict[str, Any]:
        world = self.get(world_id, finished_ok=True)
        try:
            task, variation = agentgym_item(data_idx)
        except IndexError as err:
            raise WorldError(422, str(err)) from None
        job = LoadItem(task.task_id, variation, self.settings.simplifications,
                       self.settings.step_limit)  # fmt: skip
        answer = await self._run(world, load_item, job)
        world.loaded, world.lost = True, None
        world.info = {**answer, "deleted": False}
        return dict(world.info)

    async def step(self, world_id: int, action: str, *, visual: bool = False) -> dict[str, Any]:
        world = self.get(world_id)
        answer = await self._run(world, act, Act(action, self.settings.resolve_ambiguity, visual))
        world.info.update(answer)
        return answer

    async def ask(self, world_id: int, query: str) -> Any:
        return await self._run(self.get(world_id), ask, query)

    async def _run(self, world: World, fn: Callable, payload: Any) -> Any:
        result = await self.calls.call(world.slot, fn, payload)
        if self.worlds.get(world.id) is not world:
            raise WorldError(410, f"environment {world.id} {self.closed.get(world.id, 'closed')}")
        if result.ok and result.value is not None:
            return result.value
        error = result.error or "its world was restarted"
        if result.ok or error.startswith("died"):
            world.lost = "its ScienceWorld JVM stopped and was restarted"
            raise WorldError(
                503, f"environment {world.id} lost its episode: {world.lost}; reset it"
            )
        last = error.strip().splitlines()[-1]
        log.warning("environment %d: the simulator failed: %s", world.id, last)
        raise WorldError(500, f"environment {world.id}: the simulator failed: {last}")


@contextlib.contextmanager
def hosting(pool: EnvPool, settings: ServeConfig) -> Iterator[WorldHost]:
    """A :class:`WorldHost` over ``pool``; closes the pool at the end."""
    host = WorldHost(pool, settings)
    try:
        yield host
    finally:
        host.close()
