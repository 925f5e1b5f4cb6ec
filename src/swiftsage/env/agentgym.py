"""AgentGym's ScienceWorld item indexing: which (task, variation) an item number names.

AgentGym's ``agentenv-sciworld`` server (``agentenv_sciworld/environment.py``,
``SciWorldEnv.__init__``) numbers its items by walking ScienceWorld's task table in order
(``ScienceWorldEnv.tasks``, our paper order), skipping seven tasks (5-1, 5-2, 9-1, 9-2,
9-3, 10-1, 10-2), and listing every variation of each remaining task (train, dev and test
alike, ``range(getMaxVariations(task))``). ``POST /reset`` with ``data_idx`` loads item
``data_idx`` of that list and AgentEval's ``item_id`` ``sciworld_<n>`` is item ``n``.
2-3 is not skipped, although AgentGym's training data leaves it out (AgentGym issue #49).
"""

from __future__ import annotations

from functools import cache

from swiftsage.tasks import TASKS, TaskSpec

# the tasks AgentGym's server leaves out of its item list
AGENTGYM_SKIPPED = frozenset({"5-1", "5-2", "9-1", "9-2", "9-3", "10-1", "10-2"})

# ScienceWorld 1.2.3's variations per task (``getMaxVariations``; a test checks them
# against the simulator), which fix the item numbering
SCIENCEWORLD_VARIATIONS: dict[str, int] = {
    "1-1": 30, "1-2": 30, "1-3": 30, "1-4": 30, "2-1": 540, "2-2": 436, "2-3": 300,
    "3-1": 20, "3-2": 20, "3-3": 900, "3-4": 600, "4-1": 300, "4-2": 300, "4-3": 300,
    "4-4": 300, "5-1": 126, "5-2": 126, "6-1": 32, "6-2": 36, "6-3": 36, "7-1": 125,
    "7-2": 125, "7-3": 125, "8-1": 14, "8-2": 10, "9-1": 168, "9-2": 1386, "9-3": 162,
    "10-1": 120, "10-2": 480,
}  # fmt: skip


@cache
def agentgym_items() -> tuple[tuple[TaskSpec, int], ...]:
    """Every AgentGym item, in AgentGym's order: ``items[data_idx] = (task, variation)``."""
    return tuple(
        (task, variation)
        for task in TASKS
        if task.task_id not in AGENTGYM_SKIPPED
        for variation in range(SCIENCEWORLD_VARIATIONS[task.task_id])
    )


def agentgym_item(data_idx: int) -> tuple[TaskSpec, int]:
    """The (task, variation) of AgentGym item ``data_idx`` (``IndexError`` outside)."""
    items = agentgym_items()
    if not 0 <= data_idx < len(items):
        raise IndexError(
            f"data_idx {data_idx} is outside AgentGym's ScienceWorld items (0 to {len(items) - 1})"
        )
    return items[data_idx]


def agentgym_index(task_id: str, variation: int) -> int:
    """The AgentGym item number of ``variation`` of ``task_id`` (``KeyError`` if none)."""
    start = 0
    for task in TASKS:
        if task.task_id in AGENTGYM_SKIPPED:
            continue
        count = SCIENCEWORLD_VARIATIONS[task.task_id]
        if task.task_id == task_id:
            if 0 <= variation < count:
                return start + variation
            break
        start += count
    raise KeyError(f"{task_id} variation {variation} is not one of AgentGym's items")
