"""In-context examples for the baselines: whole oracle trajectories of the train split.

Paper §4.2: "the complete trajectories of one or two training variations from the same
task type". Per task type the shortest successful train trajectories
(:mod:`swiftsage.data.demos`): the first always, cut to ``max_steps`` when longer, and a
second one only when both fit in ``max_steps``. With a :class:`SubgoalWriter` (ReAct,
Reflexion) the turns carry the derived subgoal thoughts.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swiftsage.baselines.config import ReActPromptConfig, SayCanPromptConfig
from swiftsage.baselines.original import flatten
from swiftsage.baselines.subgoals import SubgoalWriter
from swiftsage.baselines.turns import Turn, act_turn
from swiftsage.data.demos import TaskDemos
from swiftsage.data.trajectories import Trajectory
from swiftsage.env.records import StepRecord
from swiftsage.templates import TemplateSet, prompt_name


@dataclass(frozen=True)
class Demo:
    task_id: str
    variation: int
    task: str
    turns: tuple[Turn, ...]
    truncated: bool
    start: str = ""  # the look before the first action, newlines and tabs as spaces

    @property
    def actions(self) -> int:
        return sum(1 for t in self.turns if not t.thought)


class TrajectoryDemos(TaskDemos[Demo]):
    """The baselines' demonstrations per task type, read lazily from a trajectory store."""

    def __init__(self, root: Path, cfg: Any, writer: SubgoalWriter | None = None) -> None:
        super().__init__(root, cfg.count)
        self.cfg = cfg
        self.skip = tuple(p.lower() for p in cfg.skip_prefixes)
        self.writer = writer

    def build(self, trajectories: list[Trajectory]) -> tuple[Demo, ...]:
        demos: list[Demo] = []
        limit = self.cfg.max_steps
        for trajectory in trajectories:
            demo = self.render(trajectory)
            used = sum(d.actions for d in demos)
            if demos and limit is not None and used + demo.actions > limit:
                break
            demos.append(demo if demos else self._cut(demo))
        return tuple(demos)

    def render(self, trajectory: Trajectory) -> Demo:
        """``trajectory`` as turns: actions with observations (and thoughts, with a writer)."""
        chars = self.cfg.observation_chars
        turns: list[Turn] = []
        writer = self.writer
        segments = writer.segments(trajectory.steps) if writer else []
        groups: list[tuple[str, Sequence[StepRecord]]] = [("", trajectory.steps)]
        if writer and segments:
            groups = [
                (writer.plan_thought(segments) if i == 0 else
                 writer.next_thought(segments, i), s.steps)
                for i, s in enumerate(segments)
            ]  # fmt: skip
        for thought, steps in groups:
            if thought:
                turns.append(Turn(thought=thought))
            for step in steps:
                if not step.action.lower().startswith(self.skip):
                    turns.append(act_turn(step.action, step.observation, step.score, chars,
                                          self.cfg.condense))  # fmt: skip
        start = flatten(trajectory.steps[0].look) if trajectory.steps else ""
        return Demo(trajectory.task_id, trajectory.variation,
                    trajectory.task_description.strip(), tuple(turns), truncated=False,
                    start=start)  # fmt: skip

    def _cut(self, demo: Demo) -> Demo:
        """The first demonstration, cut after ``max_steps`` actions."""
        limit = self.cfg.max_steps
        if limit is None or demo.actions <= limit:
            return demo
        turns, seen = [], 0
        for turn in demo.turns:
            if not turn.thought:
                if seen == limit:
                    break
                seen += 1
            turns.append(turn)
        return Demo(demo.task_id, demo.variation, demo.task, tuple(turns), truncated=True,
                    start=demo.start)  # fmt: skip


def demos_from_config(
    store: Path, prompt: SayCanPromptConfig | ReActPromptConfig
) -> TrajectoryDemos:
    """Demonstrations for a baseline ``prompt/`` option; with thoughts when it has subgoals."""
    writer = None
    if hasattr(prompt, "subgoals"):  # ReAct's and Reflexion's
        templates = TemplateSet(
            prompt.subgoals, ("plan", "next"), prompt_name(prompt), "prompt.subgoals."
        )
        writer = SubgoalWriter(prompt.subgoals, templates)
    return TrajectoryDemos(store, prompt.demos, writer)
