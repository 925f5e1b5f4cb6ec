"""Sage's few-shot demonstrations: train-split oracle trajectories in formal action style.

Per task type the shortest successful train trajectories (:mod:`swiftsage.data.demos`),
their actions written as formal calls (``pick up x`` → ``PICK(x)``); actions no formal type
covers (``look around``) and the configured ``skip_prefixes`` are left out.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Literal

from swiftsage.data.demos import TaskDemos
from swiftsage.data.trajectories import Trajectory
from swiftsage.sage.actions import ActionTable
from swiftsage.sage.memory import condense


@dataclass(frozen=True)
class Demo:
    task_id: str
    variation: int
    task: str
    actions: tuple[str, ...]  # formal calls
    truncated: bool


class DemoBank(TaskDemos[Demo]):
    """Sage's demonstrations per task type, read lazily from a trajectory store."""

    purpose = "the Sage demonstrations"

    def __init__(self, root: Path, table: ActionTable, cfg: Any) -> None:
        super().__init__(root, cfg.count)
        self.table = table
        self.max_actions = cfg.max_actions
        self.skip_prefixes = tuple(p.lower() for p in cfg.skip_prefixes)

    def build(self, trajectories: list[Trajectory]) -> tuple[Demo, ...]:
        return tuple(map(self.render, trajectories))

    def render(self, trajectory: Trajectory) -> Demo:
        """``trajectory`` in formal style, cut to ``max_actions``."""
        actions = []
        for step in trajectory.steps:
            if step.action.lower().startswith(self.skip_prefixes):
                continue
            formal = self.table.to_formal(step.action)
            if formal is not None:
                actions.append(formal)
        return Demo(
            trajectory.task_id,
            trajectory.variation,
            trajectory.task_description.strip(),
            tuple(actions[: self.max_actions]),
            truncated=len(actions) > self.max_actions,
        )


@dataclass(frozen=True)
class DemoLine:
    """A line of a demonstration with the released structure (docs/released-code.md#c4): a step
    (its room, formal call, ScienceWorld action and observation) or a note that the two
    steps above were done ``count`` more times."""

    kind: Literal["step", "repeat"]
    room: str = ""
    formal: str = ""
    action: str = ""
    observation: str = ""
    count: int = 0


@dataclass(frozen=True)
class StructuredDemo:
    task_id: str
    variation: int
    task: str
    lines: tuple[DemoLine, ...]
    truncated: bool

    @property
    def text(self) -> str:
        """The lines as one text, where the released prompts look for action-type names."""
        return "\n".join(
            f"(in {line.room}) {line.formal} {line.observation}"
            for line in self.lines
            if line.kind == "step"
        )


def collapse_pairs(steps: list[DemoLine]) -> list[DemoLine]:
    """A pair of steps whose formal calls come again right after, once or more, is kept
    once and followed by a repeat line with the number of further times."""
    out: list[DemoLine] = []
    i = 0
    while i < len(steps):
        pair = [s.formal for s in steps[i : i + 2]]
        j = i + 2
        while len(pair) == 2 and [s.formal for s in steps[j : j + 2]] == pair:
            j += 2
        if j > i + 2:
            out += [*steps[i : i + 2], DemoLine("repeat", count=(j - i) // 2 - 1)]
            i = j
        else:
            out.append(steps[i])
            i += 1
    return out


class StructuredDemoBank(TaskDemos[StructuredDemo]):
    """Demonstrations with the released structure, from our own train trajectories: per
    task the ``count`` shortest successes (one for the tasks in ``single``), each step as
    "(in room) FORMAL(args) --> observation", repeated pairs collapsed (``collapse_pairs``).
    """

    purpose = "the Sage demonstrations"

    def __init__(self, root: Path, table: ActionTable, cfg: Any, recover: Any) -> None:
        super().__init__(root, cfg.count)
        self.table = table
        self.cfg = cfg
        self.recover = recover  # formal call → ScienceWorld action (the parser's rules)
        self.skip_prefixes = tuple(p.lower() for p in cfg.skip_prefixes)

    def count_for(self, task_id: str) -> int:
        return min(self.count, 1) if task_id in self.cfg.single else self.count

    def build(self, trajectories: list[Trajectory]) -> tuple[StructuredDemo, ...]:
        return tuple(map(self.render, trajectories))

    def render(self, trajectory: Trajectory) -> StructuredDemo:
        steps = []
        for step in trajectory.steps:
            action = step.action
            if action.lower().startswith(self.skip_prefixes):
                continue
            if self.cfg.go_as_teleport and action.startswith("go to "):
                action = "teleport to " + action[len("go to ") :]
            formal = self.table.to_formal(action)
            natural = None if formal is None else self.recover(formal)
            if formal is None or natural is None:
                continue
            observation = condense(step.observation, self.cfg.observation_chars)
            steps.append(DemoLine("step", step.room, formal, natural, observation))
        lines = collapse_pairs(steps) if self.cfg.collapse_pairs else steps
        return StructuredDemo(
            trajectory.task_id,
            trajectory.variation,
            trajectory.task_description.strip(),
            tuple(lines[: self.cfg.max_actions]),
            truncated=len(lines) > self.cfg.max_actions,
        )
