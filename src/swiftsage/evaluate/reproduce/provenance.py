"""What a run was made with: the versions of the package, Python, ScienceWorld and Java.

Every run folder keeps them in ``provenance.json``. Records made under one ScienceWorld
version are never mixed with another's: a run folder whose records came from a different
simulator version refuses to take more.
"""

from __future__ import annotations

import functools
import json
import platform
import subprocess
from importlib.metadata import PackageNotFoundError, version
from pathlib import Path

from swiftsage.errors import ConfigError

PROVENANCE_FILE = "provenance.json"
SIMULATOR_KEY = "scienceworld"


def _package_version(name: str) -> str:
    try:
        return version(name)
    except PackageNotFoundError:
        return "unknown"


@functools.cache
def java_version() -> str:
    """The first line of ``java -version`` (``unknown`` when there is no java)."""
    try:
        done = subprocess.run(["java", "-version"], capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return "unknown"
    lines = (done.stderr or done.stdout).strip().splitlines()
    return lines[0].strip() if lines else "unknown"


def current_versions() -> dict[str, str]:
    """The versions this process runs with."""
    return {
        "swiftsage": _package_version("swiftsage"),
        "python": platform.python_version(),
        SIMULATOR_KEY: _package_version("scienceworld"),
        "java": java_version(),
    }


def read_provenance(folder: Path) -> dict[str, str] | None:
    path = Path(folder) / PROVENANCE_FILE
    return json.loads(path.read_text())["versions"] if path.exists() else None


def record_provenance(folder: Path, *, has_records: bool) -> dict[str, str]:
    """Write the current versions to ``folder``; refuse a folder of another simulator's records.

    Other differences (a newer package, another Python or Java) are kept in the file's
    ``history`` so that a reader sees every setup that wrote to the folder.
    """
    path = Path(folder) / PROVENANCE_FILE
    versions = current_versions()
    previous = json.loads(path.read_text()) if path.exists() else None
    if previous and has_records and previous["versions"][SIMULATOR_KEY] != versions[SIMULATOR_KEY]:
        raise ConfigError(
            f"the run folder {folder} holds records made with ScienceWorld "
            f"{previous['versions'][SIMULATOR_KEY]}, but this is ScienceWorld "
            f"{versions[SIMULATOR_KEY]}; one run folder never mixes simulator versions: "
            "evaluate into another paths.outputs (or move the folder away)"
        )
    history = list(previous.get("history", [])) if previous else []
    if previous and previous["versions"] != versions:
        history.append(previous["versions"])
    path.write_text(json.dumps({"versions": versions, "history": history}, indent=1) + "\n")
    return versions


def provenance_line(versions: dict[str, str]) -> str:
    """One sentence for results.md."""
    return (
        f"Made with swiftsage {versions['swiftsage']}, Python {versions['python']}, "
        f"ScienceWorld {versions[SIMULATOR_KEY]}, {versions['java']}."
    )
