"""The on-disk response cache: identical temperature-0 calls are replayed for free."""

from __future__ import annotations

import hashlib
import json
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swiftsage.errors import ConfigError
from swiftsage.llm.sqlite import SharedSqlite

_SCHEMA = """
CREATE TABLE IF NOT EXISTS responses (
    key TEXT PRIMARY KEY,
    model TEXT NOT NULL,
    text TEXT NOT NULL,
    prompt_tokens INTEGER NOT NULL,
    completion_tokens INTEGER NOT NULL,
    cost_usd REAL,
    created REAL NOT NULL
);
"""
_PACKAGE_DIR = Path(__file__).resolve().parents[1]


def cache_key(model: str, messages: Sequence[Mapping[str, Any]], params: Mapping[str, Any]) -> str:
    """SHA-256 of the model, the messages and every parameter that shapes the answer."""
    payload = {"model": model, "messages": [dict(m) for m in messages], "params": dict(params)}
    canonical = json.dumps(payload, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(canonical.encode("utf-8")).hexdigest()


@dataclass(frozen=True)
class CachedResponse:
    """A stored answer and the usage of the call that produced it."""

    text: str
    prompt_tokens: int
    completion_tokens: int
    cost_usd: float | None


class ResponseCache:
    """``<folder>/responses.sqlite``; safe for concurrent threads and processes.

    Two workers that miss the same key at once both call the LLM; the first answer
    stored wins, so every later replay sees one answer.
    """

    def __init__(self, folder: Path) -> None:
        folder = Path(folder).resolve()
        if folder.is_relative_to(_PACKAGE_DIR):
            raise ConfigError(
                f"llm.cache_dir {folder} is inside the swiftsage package; "
                "point it elsewhere (the default is <paths.artifacts>/llm_cache)"
            )
        self.folder = folder
        self._db = SharedSqlite(
            folder / "responses.sqlite", _SCHEMA, moved_by="llm.cache_dir=<folder>"
        )

    def get(self, key: str) -> CachedResponse | None:
        row = (
            self._db.connect()
            .execute(
                "SELECT text, prompt_tokens, completion_tokens, cost_usd "
                "FROM responses WHERE key = ?",
                (key,),
            )
            .fetchone()
        )
        return CachedResponse(*row) if row else None

    def put(self, key: str, model: str, response: CachedResponse) -> None:
        self._db.connect().execute(
            "INSERT OR IGNORE INTO responses VALUES (?, ?, ?, ?, ?, ?, ?)",
            (
                key,
                model,
                response.text,
                response.prompt_tokens,
                response.completion_tokens,
                response.cost_usd,
                time.time(),
            ),
        )

    def __len__(self) -> int:
        return self._db.connect().execute("SELECT COUNT(*) FROM responses").fetchone()[0]
