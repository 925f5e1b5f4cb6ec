"""The fast tier's guard: what a fast-tier test may not start, and what it may."""

import multiprocessing
import re
import subprocess
import sys
from contextlib import suppress

import pytest

from helpers.tiers import FastTierGuard, OutOfTier

FAST = "tests/test_x.py::test_fast"


@pytest.fixture(scope="module")
def guard() -> FastTierGuard:
    return FastTierGuard()  # a second guard, inert outside `watching`


# the session's own guard would refuse these starts first: the test is in the integration tier
@pytest.mark.integration
@pytest.mark.parametrize(
    ("start", "refused"),
    [
        (lambda: subprocess.run(["java", "-version"]), "started the process java"),
        (lambda: subprocess.run([sys.executable, "-c", "pass"]), "started the process python"),
        (
            lambda: multiprocessing.get_context("spawn").Process(target=print).start(),
            "started the worker process",
        ),
    ],
    ids=["java", "python", "worker"],
)
def test_a_fast_test_that_starts_a_jvm_or_python_fails_even_if_it_catches_that(
    guard, start, refused
):
    refusal = re.escape(f"{FAST} {refused}")
    with pytest.raises(OutOfTier, match=refusal), guard.watching(FAST), suppress(OutOfTier):
        start()


@pytest.mark.integration
def test_other_programs_and_integration_tests_are_let_be(guard):
    with guard.watching(FAST):
        assert subprocess.run(["uname"], capture_output=True).returncode == 0
    with guard.watching(None):  # an integration test
        assert subprocess.run([sys.executable, "-c", "pass"]).returncode == 0
