"""Opening a page in the system's headless Chromium (Debian's ``chromium`` package) through
Playwright, for the explorer's browser test and benchmark. Nothing is downloaded: Playwright
drives ``/usr/bin/chromium`` with a fresh profile and no background networking."""

from __future__ import annotations

import tempfile
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

CHROMIUM = Path("/usr/bin/chromium")
FLAGS = (
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
)  # fmt: skip


@contextmanager
def headless_page(executable: Path = CHROMIUM) -> Iterator[Any]:
    """A Playwright page in a headless Chromium with a throw-away user-data dir."""
    if not executable.exists():
        raise FileNotFoundError(
            f"{executable} is missing: install Debian's chromium (`make install` does, as root)"
        )
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory(prefix="chromium-") as profile, sync_playwright() as pw:
        context = pw.chromium.launch_persistent_context(
            profile, executable_path=str(executable), args=list(FLAGS), headless=True,
            viewport={"width": 1400, "height": 900},
        )  # fmt: skip
        try:
            yield context.new_page()
        finally:
            context.close()
