"""A sqlite file shared safely by threads and processes (WAL journal, busy timeout)."""

from __future__ import annotations

import os
import sqlite3
import threading
import time
from pathlib import Path

from swiftsage.errors import unwritable

_BUSY_TIMEOUT_S = 60.0


def _enable_wal(conn: sqlite3.Connection) -> None:
    """Switch the file to WAL once; the switch may fail "locked" without waiting, so retry."""
    deadline = time.monotonic() + _BUSY_TIMEOUT_S
    while True:
        try:
            if conn.execute("PRAGMA journal_mode").fetchone()[0].lower() != "wal":
                conn.execute("PRAGMA journal_mode=WAL")
            return
        except sqlite3.OperationalError as err:
            if "locked" not in str(err) or time.monotonic() > deadline:
                raise
            time.sleep(0.02)


class SharedSqlite:
    """One database file; each thread of each process gets its own connection.

    WAL lets readers run beside one writer, and the busy timeout makes concurrent writers
    wait for each other instead of failing with "database is locked". WAL needs a local
    file system (not NFS).
    """

    def __init__(self, path: Path, schema: str, *, moved_by: str) -> None:
        """Open (or create) ``path``; ``moved_by`` names the setting that moves it, for the
        error raised when it cannot be written."""
        self.path = Path(path)
        self._schema = schema
        self._local = threading.local()
        try:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            with self.connect() as conn:
                conn.executescript(schema)
                conn.execute("BEGIN IMMEDIATE")  # a read-only file fails here, not mid-run
                conn.execute("ROLLBACK")
        except (OSError, sqlite3.OperationalError) as err:
            raise unwritable(self.path, err, moved_by) from err

    def connect(self) -> sqlite3.Connection:
        """This thread's connection (a new one after a fork)."""
        conn = getattr(self._local, "conn", None)
        if conn is None or self._local.pid != os.getpid():
            conn = sqlite3.connect(self.path, timeout=_BUSY_TIMEOUT_S, isolation_level=None)
            _enable_wal(conn)
            conn.execute("PRAGMA synchronous=NORMAL")
            self._local.conn, self._local.pid = conn, os.getpid()
        return conn
