"""The worker pool with real JVMs: parallelism, crash recovery, clean shutdown."""

import contextlib
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, replace
from pathlib import Path

import psutil
import pytest

from helpers import pool_jobs
from swiftsage.env import open_pool

pytestmark = pytest.mark.integration


def _ended(process: psutil.Process) -> bool:
    """Whether ``process`` exited (a zombie has: only its exit status is left)."""
    try:
        return not process.is_running() or process.status() == psutil.STATUS_ZOMBIE
    except psutil.NoSuchProcess:
        return True


@pytest.fixture(scope="module")
def pool(env_config):
    with open_pool(replace(env_config, max_attempts=2), workers=2, worlds_per_jvm=1) as p:
        yield p


def test_jobs_run_on_both_workers(pool):
    results = list(pool.map_unordered(pool_jobs.jvm_pid, [(i, None) for i in range(6)]))
    assert sorted(r.key for r in results) == list(range(6))
    assert all(r.ok and r.attempts == 1 for r in results)
    assert len({r.value[0] for r in results}) == 2  # two worker processes
    assert len({r.value[1] for r in results}) == 2  # two JVMs


def test_a_dead_worker_process_is_replaced_and_its_job_retried(pool, tmp_path):
    restarts = pool.restarts
    [result] = pool.map_unordered(pool_jobs.exit_once, [("job", str(tmp_path / "m"))])
    assert result.ok and result.attempts == 2
    assert "This room is called" in result.value
    assert pool.restarts == restarts + 1


def test_a_dead_jvm_is_restarted_and_the_job_retried(pool, tmp_path):
    [result] = pool.map_unordered(pool_jobs.kill_jvm_once, [("job", str(tmp_path / "m"))])
    assert result.ok and result.attempts == 2


def test_a_job_that_keeps_crashing_is_reported_not_raised(pool):
    results = list(pool.map_unordered(pool_jobs.always_kill_jvm, [("doomed", None)]))
    assert [r.ok for r in results] == [False]
    assert results[0].attempts == 2 and "stopped responding" in results[0].error


def test_a_bug_in_a_job_is_reported_with_its_traceback(pool):
    [result] = pool.map_unordered(pool_jobs.raise_bug, [("bug", None)])
    assert not result.ok and "ZeroDivisionError" in result.error and result.attempts == 1
    [again] = pool.map_unordered(pool_jobs.jvm_pid, [("after", None)])
    assert again.ok


def test_close_stops_every_jvm(env_config):
    with open_pool(env_config, workers=2, worlds_per_jvm=1) as pool:
        results = pool.map_unordered(pool_jobs.jvm_pid, [(i, None) for i in range(4)])
        pids = {pid for result in results for pid in result.value}
        processes = [psutil.Process(pid) for pid in pids]  # while they run: pids get reused
    assert len(pids) == 4  # two workers, two JVMs
    _wait_for(lambda: all(_ended(p) for p in processes), 30, "every worker and JVM gone")


# -- Ctrl-C: a pool in a child process, as a terminal's Ctrl-C reaches it (SIGINT to its
# whole process group). The waits end on events, with deadlines far above their usual times.

RUN = """
import signal, sys
# Python's Ctrl-C handler, as in a terminal: this test's process may ignore SIGINT (a
# background job of a non-interactive shell), and a child would inherit that
signal.signal(signal.SIGINT, signal.default_int_handler)
sys.path.insert(0, {tests!r})
from helpers import pool_jobs
from swiftsage.env import EnvConfig, open_pool
if __name__ == "__main__":
    with open_pool(EnvConfig(**{env!r}), workers=2, worlds_per_jvm=1) as pool:
        list(pool.map_unordered(pool_jobs.{job}, [(0, {folder!r}), (1, {folder!r})]))
"""
MARK = "SWIFTSAGE_POOL_TEST_RUN"  # in the environment of the run and all it starts


class Run:
    """``RUN`` in its own session: its jobs report ``<worker pid>.pids`` in ``folder``
    once running, then sleep for an hour."""

    def __init__(self, tmp_path: Path, job: str, env: dict) -> None:
        self.folder = tmp_path / "running"
        self.folder.mkdir()
        script = tmp_path / "run.py"
        tests = str(Path(pool_jobs.__file__).parents[1])
        script.write_text(RUN.format(tests=tests, job=job, folder=str(self.folder), env=env))
        self.marker = f"{os.getpid()}-{tmp_path.name}"
        self.stderr = tmp_path / "stderr.txt"
        with self.stderr.open("w") as stderr:
            self.proc = subprocess.Popen(
                [sys.executable, str(script)], env={**os.environ, MARK: self.marker},
                stderr=stderr, start_new_session=True,
            )  # fmt: skip

    def reported(self) -> list[Path]:
        return list(self.folder.glob("*.pids"))

    def ctrl_c(self) -> None:
        os.killpg(self.proc.pid, signal.SIGINT)

    def processes(self, name: str | None = None) -> list[int]:
        """The run's live processes (named ``name``): the run itself, its workers, their
        JVMs and multiprocessing's resource tracker, found by the marker they inherit, so
        one that outlives the run is found too."""
        found = []
        for proc in psutil.process_iter(["name"]):
            if name is not None and proc.info["name"] != name:
                continue
            with contextlib.suppress(psutil.NoSuchProcess, psutil.AccessDenied):
                live = proc.status() != psutil.STATUS_ZOMBIE
                if live and proc.environ().get(MARK) == self.marker:
                    found.append(proc.pid)
        return found

    def wait_for(self, condition: Callable[[], object], what: str, timeout: float = 300) -> None:
        """Poll ``condition`` until it holds; fail if the run exits first."""
        _wait_for(condition, timeout, what, run=self)

    def exited_by_ctrl_c(self, timeout: float = 120) -> None:
        """The run ends within ``timeout``, by its KeyboardInterrupt (its jobs never end)."""
        try:
            self.proc.wait(timeout)
        except subprocess.TimeoutExpired:
            pytest.fail(f"the run still runs {timeout:.0f} s after Ctrl-C:\n{self.errors()}")
        assert self.proc.returncode == -signal.SIGINT, self.errors()

    def errors(self) -> str:
        return self.stderr.read_text()[-4000:]

    def kill(self) -> None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(self.proc.pid, signal.SIGKILL)
        self.proc.wait()


@pytest.fixture
def start_run(tmp_path, env_config):
    """``start_run(job)`` starts a :class:`Run`; whatever the test's outcome, it is killed
    (its JVMs exit when their workers do)."""
    runs: list[Run] = []

    def start(job: str) -> Run:
        runs.append(Run(tmp_path, job, asdict(env_config)))
        return runs[-1]

    yield start
    for run in runs:
        run.kill()


@pytest.mark.parametrize("job", ["report_then_sleep", "report_then_sleep_deaf_to_sigterm"])
def test_ctrl_c_closes_every_jvm(start_run, job):
    run = start_run(job)
    run.wait_for(lambda: len(run.reported()) == 2, "both jobs running")
    pids = {int(pid) for ready in run.reported() for pid in ready.read_text().split()}
    assert len(pids) == 4  # two workers, two JVMs
    processes = [psutil.Process(pid) for pid in pids]  # while they run: pids get reused
    run.ctrl_c()
    run.exited_by_ctrl_c()
    _wait_for(
        lambda: all(_ended(p) for p in processes) and run.processes() == [],
        60, "every worker and JVM gone",
    )  # fmt: skip


def test_ctrl_c_while_the_jvms_start_closes_them(start_run):
    run = start_run("report_then_sleep")
    run.wait_for(lambda: run.processes("java"), "a JVM launched")  # it takes seconds to start
    run.ctrl_c()
    run.exited_by_ctrl_c()
    _wait_for(lambda: run.processes() == [], 60, "every worker and JVM gone")


def _wait_for(
    condition: Callable[[], object], timeout: float, what: str, run: Run | None = None
) -> None:
    """Poll ``condition`` until it holds; fail after ``timeout`` s, or when ``run`` exits."""
    deadline = time.monotonic() + timeout
    while not condition():
        if run is not None and run.proc.poll() is not None:
            pytest.fail(f"the run exited ({run.proc.returncode}) before: {what}\n{run.errors()}")
        if time.monotonic() > deadline:
            pytest.fail(f"not within {timeout:.0f} s: {what}")
        time.sleep(0.1)
