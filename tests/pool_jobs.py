"""Jobs for the worker-pool tests (module level, so spawned workers can import them)."""

from __future__ import annotations

import os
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


def sleep(session: ScienceWorldSession, seconds: float) -> None:
    time.sleep(seconds)
