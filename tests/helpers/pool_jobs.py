"""Jobs for the worker-pool tests (module level, so spawned workers can import them)."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

from swiftsage.env import ScienceWorldSession
from swiftsage.tasks import get_task


def jvm_pid(session: ScienceWorldSession, _: object) -> tuple[int, int]:
    """(worker pid, JVM pid)."""
    session.load(get_task("4-2"), 0)
    return os.getpid(), session._gateway.java_process.pid


def exit_once(session: ScienceWorldSession, marker: str) -> str:
    """Kill the worker process the first time, succeed the second."""
    if not Path(marker).exists():
        Path(marker).touch()
        os._exit(3)
    return session.load(get_task("4-2"), 0)


def kill_jvm_once(session: ScienceWorldSession, marker: str) -> str:
    """Kill this worker's JVM the first time (the worker must restart it)."""
    if not Path(marker).exists():
        Path(marker).touch()
        session._gateway.java_process.kill()
        session._gateway.java_process.wait()
    session.load(get_task("4-2"), 0)
    return session.look()


def always_kill_jvm(session: ScienceWorldSession, _: object) -> None:
    session._gateway.java_process.kill()
    session._gateway.java_process.wait()
    session.look()


def raise_bug(session: ScienceWorldSession, _: object) -> None:
    raise ZeroDivisionError("a bug in the job")


def report_then_sleep(session: ScienceWorldSession, folder: str) -> None:
    """Write ``<worker pid>.pids`` ("worker-pid jvm-pid") into ``folder``, then sleep for
    good: the job is running, and stays so until the worker is stopped."""
    pids = f"{os.getpid()} {session._gateway.java_process.pid}"
    ready = Path(folder) / f"{os.getpid()}.pids"
    ready.with_suffix(".tmp").write_text(pids)
    ready.with_suffix(".tmp").rename(ready)  # whole, or not there
    time.sleep(3600)


def report_then_sleep_deaf_to_sigterm(session: ScienceWorldSession, folder: str) -> None:
    """:func:`report_then_sleep` in a worker that SIGTERM cannot stop (as one stuck in a
    C call that never returns to the interpreter)."""
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    report_then_sleep(session, folder)
