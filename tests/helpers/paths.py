"""Where the tests find the repository, its configs and their own data."""

from __future__ import annotations

from pathlib import Path

TESTS = Path(__file__).resolve().parents[1]
ROOT = TESTS.parent
CONF = ROOT / "conf"
DATA = TESTS / "data"
GOLDEN = TESTS / "golden"
TRAJECTORIES = DATA / "trajectories"
