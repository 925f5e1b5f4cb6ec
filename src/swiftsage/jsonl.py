"""Append-only JSON-lines files that survive being killed mid-write."""

from __future__ import annotations

import json
import logging
import os
from collections.abc import Iterator
from pathlib import Path
from typing import Any

log = logging.getLogger(__name__)
# every records file this process writes to (what an interrupted run has kept)
_WRITTEN: set[Path] = set()


def append_line(path: Path, record: dict[str, Any], *, sync: bool = True) -> None:
    """Append one JSON object as a line, flushed (and fsynced) before returning."""
    track(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("a", encoding="utf-8") as handle:
        handle.write(json.dumps(record, ensure_ascii=False) + "\n")
        handle.flush()
        if sync:
            os.fsync(handle.fileno())


def _parsed(line: str) -> dict[str, Any] | None:
    """The JSON object on ``line``, or ``None`` when it is not one."""
    try:
        value = json.loads(line)
    except ValueError:
        return None
    return value if isinstance(value, dict) else None


def read_lines(path: Path) -> Iterator[dict[str, Any]]:
    """Every complete line of ``path`` (a torn last line is skipped); nothing if absent.

    A malformed complete line (the writer quarantines it, see :func:`quarantine`) is
    skipped with a warning naming the file and line, so readers beside a writer never fail.
    """
    if not path.exists():
        return
    with path.open(encoding="utf-8", errors="replace") as handle:
        for number, line in enumerate(handle, 1):
            if not line.endswith("\n"):
                continue
            value = _parsed(line)
            if value is None:
                log.warning("%s line %d is not a JSON object: skipped", path, number)
                continue
            yield value


def track(path: Path) -> None:
    """Count ``path``'s records among those :func:`kept_records` reports."""
    _WRITTEN.add(Path(path).resolve())


def kept_records() -> int:
    """The finished records (lines without ``status`` or with ``status: finished``) on disk
    in every file this process wrote to or opened for writing."""
    return sum(
        1
        for path in _WRITTEN
        for record in read_lines(path)
        if record.get("status", "finished") == "finished"
    )


def quarantine_path(path: Path) -> Path:
    """The side file that keeps the malformed lines taken out of ``path``."""
    return path.with_name(path.name + ".quarantine")


def repair(path: Path) -> int:
    """Truncate ``path`` after its last complete line; return the bytes dropped."""
    if not path.exists():
        return 0
    data = path.read_bytes()
    end = data.rfind(b"\n") + 1
    if end < len(data):
        with path.open("r+b") as handle:
            handle.truncate(end)
    return len(data) - end


def quarantine(path: Path) -> int:
    """Move every complete line of ``path`` that is not a JSON object to its side file
    (:func:`quarantine_path`), keeping all the others in order; return how many moved.

    The file is rewritten in one step (a new file renamed over it); the side file is
    appended to, so lines quarantined by earlier runs stay too.
    """
    if not path.exists():
        return 0
    lines = path.read_bytes().splitlines(keepends=True)
    bad = [
        line
        for line in lines
        if line.endswith(b"\n") and _parsed(line.decode("utf-8", "replace")) is None
    ]
    if not bad:
        return 0
    side = quarantine_path(path)
    with side.open("ab") as handle:
        handle.writelines(bad)
        handle.flush()
        os.fsync(handle.fileno())
    kept = path.with_name(f".{path.name}.{os.getpid()}")
    dropped = set(bad)
    kept.write_bytes(b"".join(line for line in lines if line not in dropped))
    kept.replace(path)
    return len(bad)
