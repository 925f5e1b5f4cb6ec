"""The two test tiers and the fast tier's guard.

A test is in the integration tier when it is marked ``integration`` (it starts a JVM,
trains a model, starts another Python process, or composes every option of a config
group: ``COMPOSES_EVERY_OPTION``) or uses one of ``INTEGRATION_FIXTURES`` (they start a
simulator or train a model); every other test is in the fast tier. The
guard fails a fast-tier test that launches ``java`` or a Python interpreter, or starts a
multiprocessing worker (where a JVM would start out of its sight).
"""

from __future__ import annotations

import multiprocessing.process
import os
import sys
from collections.abc import Iterable, Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

INTEGRATION = "integration"
# a Hydra composition costs ~0.35 s of CPU: a test that composes every shipped option of
# a group (or every documented command) runs with the integration tier
COMPOSES_EVERY_OPTION = pytest.mark.integration
INTEGRATION_FIXTURES = frozenset({"session", "prepared_tiny", "trained_tiny_swift", "tiny_stack"})


def mark_integration(items: Iterable[pytest.Item]) -> None:
    """Mark every test that uses an integration fixture as ``integration``."""
    for item in items:
        if INTEGRATION_FIXTURES.intersection(getattr(item, "fixturenames", ())):
            item.add_marker(INTEGRATION)


def fast_test(item: pytest.Item) -> str | None:
    """The id of ``item`` if it is in the fast tier, else ``None``."""
    return None if item.get_closest_marker(INTEGRATION) else item.nodeid


class OutOfTier(RuntimeError):
    """A fast-tier test started what only the integration tier may start."""


def _program(args: tuple) -> str:
    """The program of a ``subprocess.Popen`` audit event (executable, args, cwd, env)."""
    executable, argv = args[0], args[1]
    if executable is None:
        argv = [argv] if isinstance(argv, str | bytes | os.PathLike) else list(argv)
        executable = argv[0] if argv else ""
    return Path(os.fsdecode(executable)).name


class FastTierGuard:
    """Refuses JVMs, Python processes and multiprocessing workers while a fast-tier test
    runs (its setup, call and teardown). Its hooks last as long as the interpreter."""

    def __init__(self) -> None:
        self.test: str | None = None  # the fast-tier test running now
        self.violations: list[str] = []
        sys.addaudithook(self._audit)
        start = multiprocessing.process.BaseProcess.start

        def guarded_start(process: multiprocessing.process.BaseProcess) -> None:
            if self.test is not None:
                self._refuse(f"started the worker process {process.name}")
            start(process)

        multiprocessing.process.BaseProcess.start = guarded_start

    def _audit(self, event: str, args: tuple) -> None:
        if self.test is None or event != "subprocess.Popen":
            return
        program = _program(args)
        if program == "java" or program.startswith("python"):  # a JVM, or what may start one
            self._refuse(f"started the process {program}")

    def _refuse(self, what: str) -> None:
        message = f"{self.test} {what}, which only `{INTEGRATION}` tests may do"
        self.violations.append(message)
        raise OutOfTier(message)

    @contextmanager
    def watching(self, test: str | None) -> Iterator[None]:
        """Guard one phase of the fast-tier test ``test`` (``None``: an integration test,
        left alone); fail it if it broke the rule, even if it caught the refusal."""
        if test is None:
            yield
            return
        self.test, self.violations = test, []
        try:
            yield
        finally:
            self.test = None
        if self.violations:
            raise OutOfTier("; ".join(self.violations))
