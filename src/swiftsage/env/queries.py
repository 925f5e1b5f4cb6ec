"""Read-only questions to a session's loaded world that the step API does not need:
the goal progress text, the action templates and visible objects, and the object tree.
Each is one call of the simulator interface (``scienceworld.ScienceWorldEnv`` offers the
same ones); none of them costs a move.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path
from typing import Any

from swiftsage.env.session import ScienceWorldSession, SimulatorError


def goal_progress(session: ScienceWorldSession) -> str:
    """The simulator's goal checklist for the loaded episode."""
    session._require_episode()
    return str(session._call("getGoalProgressStr"))


def possible_actions(session: ScienceWorldSession) -> list[str]:
    """The action templates (``open OBJ``, ``pour OBJ into OBJ``, …)."""
    session._require_episode()
    return [str(action) for action in session._call("getPossibleActions")]


def possible_objects(session: ScienceWorldSession) -> list[str]:
    """The names of the objects the agent can refer to now."""
    session._require_episode()
    return [str(name) for name in session._call("getPossibleObjects")]


def object_tree(session: ScienceWorldSession) -> Any:
    """The world's object tree as JSON (the simulator writes it to a file)."""
    session._require_episode()
    with tempfile.TemporaryDirectory(prefix="sw-tree-") as folder:
        message = str(session._call("getObjectTree", folder) or "")
        if message:
            raise SimulatorError(f"the object tree is not available: {message}")
        return json.loads((Path(folder) / "objectTree.json").read_text())


def task_text(session: ScienceWorldSession) -> str:
    """The ``task`` command's answer (``Task Description:`` and the goal), free of moves."""
    session._require_episode()
    return str(session._call("freeActionTaskDesc"))
