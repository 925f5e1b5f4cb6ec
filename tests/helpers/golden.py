"""Golden renders: Sage's prompt options, and the check of a render against its file."""

from __future__ import annotations

import os

from helpers.paths import CONF, GOLDEN

UPDATE = os.environ.get("SWIFTSAGE_UPDATE_GOLDEN") == "1"

# Sage's options (typed by `schemas/prompt/schema`); the baselines' prompts are tested in
# tests/baselines/test_baselines_parts.py
SAGE_PROMPTS = sorted(
    p.stem
    for p in (CONF / "prompt").glob("*.yaml")
    if "\n  - /schemas/prompt/schema@_here_\n" in p.read_text()
)
assert SAGE_PROMPTS, "no Sage prompt option found"


def as_text(messages) -> str:
    return "".join(f"### {m['role']}\n{m['content']}\n" for m in messages)


def check_golden(name: str, text: str) -> None:
    """Compare with ``tests/golden/<name>``; SWIFTSAGE_UPDATE_GOLDEN=1 rewrites it."""
    path = GOLDEN / name
    if UPDATE:
        path.parent.mkdir(exist_ok=True)
        path.write_text(text)
    assert text == path.read_text(), f"{name} changed: bump prompt.version and re-record"
