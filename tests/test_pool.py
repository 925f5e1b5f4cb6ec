"""The worker pool with real JVMs: parallelism, crash recovery, clean shutdown."""

import os
import signal
import subprocess
import sys
import textwrap
import time
from dataclasses import asdict, replace
from pathlib import Path

import psutil
import pytest

import pool_jobs
from swiftsage.env import open_pool


def _gone(pid: int) -> bool:
    try:
        return psutil.Process(pid).status() == psutil.STATUS_ZOMBIE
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
        pids = [
            r.value for r in pool.map_unordered(pool_jobs.jvm_pid, [(i, None) for i in range(4)])
        ]
    time.sleep(0.5)
    assert all(_gone(worker) and _gone(jvm) for worker, jvm in pids)


def test_ctrl_c_closes_every_jvm(tmp_path, env_config):
    script = textwrap.dedent(
        """
        import sys
        sys.path.insert(0, {tests!r})
        import pool_jobs
        from swiftsage.env import EnvConfig, open_pool
        if __name__ == "__main__":
            with open_pool(EnvConfig(**{env!r}), workers=2, worlds_per_jvm=1) as pool:
                jobs = [(0, None), (1, None)]
                pids = [r.value for r in pool.map_unordered(pool_jobs.jvm_pid, jobs)]
                print(" ".join(str(p) for pair in pids for p in pair), flush=True)
                list(pool.map_unordered(pool_jobs.sleep, [(0, 60.0), (1, 60.0)]))
        """
    ).format(tests=str(Path(pool_jobs.__file__).parent), env=asdict(env_config))
    (tmp_path / "script.py").write_text(script)
    proc = subprocess.Popen(
        [sys.executable, str(tmp_path / "script.py")],
        stdout=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    pids = [int(p) for p in proc.stdout.readline().split()]
    assert len(pids) == 4
    os.killpg(proc.pid, signal.SIGINT)  # as a terminal's Ctrl-C: the whole process group
    proc.wait(timeout=30)
    time.sleep(0.5)
    assert all(_gone(pid) for pid in pids)
