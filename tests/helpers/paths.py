"""Where the tests find the repository, its configs and their own data."""

from __future__ import annotations

from pathlib import Path

TESTS = Path(__file__).resolve().parents[1]
ROOT = TESTS.parent
CONF = ROOT / "conf"
FIXTURES = TESTS / "fixtures"  # recorded trajectories and simulator states
GOLDEN = TESTS / "golden"
TRAJECTORIES = FIXTURES / "trajectories"  # train/2-1.jsonl: a tiny oracle store
