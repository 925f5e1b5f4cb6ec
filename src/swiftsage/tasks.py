"""The 30 ScienceWorld task types, keyed by the paper's ids (``1-1`` … ``10-2``).

Names, topics, lengths and split sizes come from the SwiftSage paper (Table 1 and the
appendix's Table 2); ``sw_name`` is the simulator's task name.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal

from swiftsage.errors import ConfigError

LengthClass = Literal["S", "M", "L"]
_LENGTH_CLASSES: dict[str, LengthClass] = {"S": "S", "M": "M", "L": "L"}


class UnknownTaskError(ConfigError, KeyError):
    """Raised for a task id or name that is not one of the 30 ScienceWorld tasks."""

    def __str__(self) -> str:
        return str(self.args[0])


@dataclass(frozen=True)
class TaskSpec:
    """One task type: its ids, names and the paper's statistics."""

    task_id: str
    sw_name: str
    topic: str
    title: str
    length_class: LengthClass
    oracle_length: float
    paper_train: int
    paper_dev: int
    paper_test: int
    paper_examples: int


# paper id | ScienceWorld name | topic | title | class | *Len | #vars train/dev/test | #examples
_TABLE = """
1-1  | boil                                             | Matter         | Changes of State (Boiling)                  | L | 107.7 | 14  | 7  | 9  | 694
1-2  | melt                                             | Matter         | Changes of State (Melting)                  | L | 78.6  | 14  | 7  | 9  | 427
1-3  | freeze                                           | Matter         | Changes of State (Freezing)                 | L | 88.9  | 14  | 7  | 9  | 469
1-4  | change-the-state-of-matter-of                    | Matter         | Changes of State (Any)                      | L | 75.2  | 14  | 7  | 9  | 344
2-1  | use-thermometer                                  | Measurement    | Use Thermometer                             | M | 21.4  | 270 | 10 | 10 | 4278
2-2  | measure-melting-point-known-substance            | Measurement    | Measuring Melting Point (known)             | M | 35.2  | 218 | 10 | 10 | 6511
2-3  | measure-melting-point-unknown-substance          | Measurement    | Measuring Melting Point (unknown)           | L | 65.0  | 150 | 10 | 10 | 9768
3-1  | power-component                                  | Electricity    | Create a circuit                            | S | 13.6  | 10  | 5  | 5  | 94
3-2  | power-component-renewable-vs-nonrenewable-energy | Electricity    | Renewable vs Non-renewable Energy           | M | 20.8  | 10  | 5  | 5  | 169
3-3  | test-conductivity                                | Electricity    | Test Conductivity (known)                   | M | 25.6  | 48  | 10 | 10 | 1341
3-4  | test-conductivity-of-unknown-substances          | Electricity    | Test Conductivity (unknown)                 | M | 29.0  | 300 | 10 | 10 | 6974
4-1  | find-living-thing                                | Classification | Find a living thing                         | S | 14.6  | 150 | 10 | 10 | 1606
4-2  | find-non-living-thing                            | Classification | Find a non-living thing                     | S | 8.8   | 150 | 10 | 10 | 756
4-3  | find-plant                                       | Classification | Find a plant                                | S | 12.6  | 150 | 10 | 10 | 1458
4-4  | find-animal                                      | Classification | Find an animal                              | S | 14.6  | 150 | 10 | 10 | 1606
5-1  | grow-plant                                       | Biology        | Grow a plant                                | L | 69.5  | 62  | 10 | 10 | 3675
5-2  | grow-fruit                                       | Biology        | Grow a fruit                                | L | 79.6  | 62  | 10 | 10 | 4283
6-1  | chemistry-mix                                    | Chemistry      | Mixing (generic)                            | M | 33.6  | 16  | 8  | 8  | 347
6-2  | chemistry-mix-paint-secondary-color              | Chemistry      | Mixing paints (secondary colours)           | S | 15.1  | 18  | 9  | 9  | 224
6-3  | chemistry-mix-paint-tertiary-color               | Chemistry      | Mixing paints (tertiary colours)            | M | 23.0  | 18  | 9  | 9  | 350
7-1  | lifespan-longest-lived                           | Biology        | Identify longest-lived animal               | S | 7.0   | 62  | 10 | 10 | 298
7-2  | lifespan-shortest-lived                          | Biology        | Identify shortest-lived animal              | S | 7.0   | 62  | 10 | 10 | 298
7-3  | lifespan-longest-lived-then-shortest-lived       | Biology        | Identify longest-then-shortest-lived animal | S | 8.0   | 62  | 10 | 10 | 360
8-1  | identify-life-stages-1                           | Biology        | Identify life stages (plant)                | M | 40.0  | 6   | 3  | 5  | 165
8-2  | identify-life-stages-2                           | Biology        | Identify life stages (animal)               | S | 16.3  | 4   | 2  | 4  | 31
9-1  | inclined-plane-determine-angle                   | Forces         | Inclined Planes (determine angle)           | L | 97.0  | 24  | 10 | 10 | 2733
9-2  | inclined-plane-friction-named-surfaces           | Forces         | Friction (known surfaces)                   | L | 84.9  | 26  | 10 | 9  | 3644
9-3  | inclined-plane-friction-unnamed-surfaces         | Forces         | Friction (unknown surfaces)                 | L | 123.1 | 23  | 10 | 10 | 3284
10-1 | mendelian-genetics-known-plant                   | Biology        | Mendelian Genetics (known plants)           | L | 130.1 | 26  | 10 | 10 | 3043
10-2 | mendelian-genetics-unknown-plant                 | Biology        | Mendelian Genetics (unknown plants)         | L | 132.1 | 24  | 10 | 10 | 2853
"""


def _parse(row: str) -> TaskSpec:
    task_id, sw_name, topic, title, cls, length, train, dev, test, examples = (
        cell.strip() for cell in row.split("|")
    )
    return TaskSpec(
        task_id, sw_name, topic, title, _LENGTH_CLASSES[cls], float(length), int(train), int(dev), int(test),
        int(examples),
    )  # fmt: skip


TASKS: tuple[TaskSpec, ...] = tuple(_parse(row) for row in _TABLE.strip().splitlines())
TASK_IDS: tuple[str, ...] = tuple(task.task_id for task in TASKS)
_BY_KEY: dict[str, TaskSpec] = {t.task_id: t for t in TASKS} | {t.sw_name: t for t in TASKS}


def get_task(id_or_name: str) -> TaskSpec:
    """Look a task up by paper id (``"4-2"``) or ScienceWorld name (``"find-non-living-thing"``)."""
    try:
        return _BY_KEY[str(id_or_name).strip()]
    except KeyError:
        raise UnknownTaskError(
            f"unknown task {id_or_name!r}; valid task ids are: {', '.join(TASK_IDS)} "
            "(ScienceWorld names such as 'boil' are accepted too)"
        ) from None


def resolve_tasks(ids_or_names: Iterable[str] | str) -> list[TaskSpec]:
    """Resolve a list of ids/names (or the string ``"all"``) to task specs, in paper order."""
    if isinstance(ids_or_names, str):
        if ids_or_names != "all":
            return [get_task(ids_or_names)]
        return list(TASKS)
    wanted = {get_task(key).task_id for key in ids_or_names}
    return [task for task in TASKS if task.task_id in wanted]
