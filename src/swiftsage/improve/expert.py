"""The gold-path expert: a stand-in for Sage's LLM that answers from the oracle's paths.

It is the expert of an imitation loop, not a model. Given Sage's plan prompt it finds the
episode's task variation among the prepared gold trajectories (the prompt's task
description, then the action history matched against each candidate's gold path; the
variations that share a description are told apart by how many of their looks' words the
prompt uses), works out how far along the gold path the episode is, and answers with the
gold path's next actions. Given the grounding prompt, it writes those actions (carried in
its own plan text) as ``Action i:`` lines. So the offline loop can show Swift learning
what an expert Sage does, with no LLM and no network. It reads the ``sage_paper`` prompt
layout (``Task:`` line, numbered ``[location: …]`` history lines); the gold paths are
those of ``recipe=prepare`` (no simplifications), so it assumes the evaluation's ``easy``
setting (open doors, teleports): door actions and ``look around`` are skipped, and a walk
through several rooms becomes one teleport.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from swiftsage.data.selection import SPLITS
from swiftsage.data.trajectories import Trajectory, TrajectoryStore
from swiftsage.env import LOOK_AROUND

PLAN_MARK = "Answer these five questions"
GROUND_MARK = "Your analysis so far"
_TASK = re.compile(r"^Task: (.+)$", re.MULTILINE)
_HISTORY = re.compile(r"^\s*\d+\. (.+?) \[location: [^\]]*\] --> ", re.MULTILINE)
_NEXT = re.compile(r"^\s*next: (.+)$", re.MULTILINE)
SKIPPED_PREFIXES = (LOOK_AROUND, "open door", "close door")


def normalise(action: str) -> str:
    """One spelling for a move: ``go to X`` is ``teleport to X`` in the easy setting."""
    action = " ".join(action.strip().split())
    return "teleport to " + action[len("go to ") :] if action.startswith("go to ") else action


def expert_path(trajectory: Trajectory) -> list[str]:
    """The gold actions an easy-setting episode needs: no door or look actions, and a
    walk through several rooms as one teleport to the last."""
    path: list[str] = []
    for step in trajectory.steps:
        action = normalise(step.action)
        if action.startswith(SKIPPED_PREFIXES):
            continue
        if path and action.startswith("teleport to ") and path[-1].startswith("teleport to "):
            path[-1] = action
        else:
            path.append(action)
    return path


def words(text: str) -> frozenset[str]:
    return frozenset(re.findall(r"[a-z]+", text.lower()))


def overlap(prompt: frozenset[str], seen: frozenset[str]) -> float:
    """The share of the words a gold path's looks use that the prompt uses too."""
    return len(prompt & seen) / max(len(seen), 1)


def progress(path: Sequence[str], history: Iterable[str]) -> int:
    """How many gold actions the history has done: each executed action that appears later
    on the path moves the position past its first such appearance."""
    position = 0
    for action in history:
        try:
            position = path.index(normalise(action), position) + 1
        except ValueError:
            continue
    return position


@dataclass(frozen=True)
class GoldLookup:
    """The next gold actions for a prompt's task and history."""

    variation: int
    position: int
    length: int
    actions: tuple[str, ...]


class GoldPathExpert:
    """Answers Sage's prompts from the gold trajectories stored under ``trajectories``
    (``<artifacts>/trajectories``: every store in it, or one store)."""

    def __init__(self, trajectories: str | Path, actions_per_plan: int = 5) -> None:
        self.root = Path(trajectories)
        self.actions_per_plan = actions_per_plan
        self._paths: dict[str, list[tuple[int, list[str], frozenset[str]]]] | None = None

    def _stores(self) -> list[Path]:
        if any(any(self.root.glob(f"{split}/*.jsonl")) for split in SPLITS):
            return [self.root]
        return sorted(p for p in self.root.iterdir() if p.is_dir()) if self.root.is_dir() else []

    @property
    def paths(self) -> dict[str, list[tuple[int, list[str], frozenset[str]]]]:
        """Each task description's ``(variation, expert path, words of its looks)``
        (solved replays only)."""
        if self._paths is None:
            found: dict[str, dict[tuple[str, int], tuple[list[str], frozenset[str]]]] = {}
            for store in self._stores():
                for trajectory in TrajectoryStore(store):
                    if trajectory.status == "success":
                        by_key = found.setdefault(trajectory.task_description.strip(), {})
                        key = (trajectory.task_id, trajectory.variation)
                        looks = words(" ".join(step.look for step in trajectory.steps))
                        by_key.setdefault(key, (expert_path(trajectory), looks))
            self._paths = {
                task: [(v, path, looks) for (_, v), (path, looks) in sorted(paths.items())]
                for task, paths in found.items()
            }
        return self._paths

    def lookup(self, task: str, history: Sequence[str], prompt: str = "") -> GoldLookup | None:
        """The candidate whose gold path the history follows furthest (then: whose world
        the prompt describes best), and its next actions."""
        candidates = self.paths.get(task.strip(), [])
        if not candidates:
            return None
        text = words(prompt)
        scored = [(progress(path, history), overlap(text, looks), -v, path)
                  for v, path, looks in candidates]  # fmt: skip
        position, _, negative, path = max(scored, key=lambda c: c[:3])
        variation = -negative
        upcoming = path[position : position + self.actions_per_plan]
        return GoldLookup(variation, position, len(path), tuple(upcoming))

    def answer(self, messages: Sequence[dict]) -> str:
        """The reply to a plan prompt, or to a grounding prompt (and its re-prompt)."""
        texts = [str(m.get("content") or "") for m in messages if m.get("role") == "user"]
        ground = next((t for t in texts if GROUND_MARK in t), None)
        if ground is not None:
            actions = _NEXT.findall(ground.split(GROUND_MARK, 1)[1])
            if not actions:
                return "(the expert knows no gold action for this state)"
            return "\n".join(f"Action {i}: {a}" for i, a in enumerate(actions, start=1))
        prompt = next((t for t in texts if PLAN_MARK in t), texts[-1] if texts else "")
        return self.plan(prompt)

    def plan(self, prompt: str) -> str:
        task = _TASK.search(prompt)
        found = self.lookup(task.group(1), _HISTORY.findall(prompt), prompt) if task else None
        if found is None:
            return ("A1: (gold-path expert) no prepared gold path matches this task.\n"
                    "A2: unknown.\nA3: unknown.\nA4: no next action known.\nA5: none.")  # fmt: skip
        lines = [
            f"A1: (gold-path expert) the gold path of variation {found.variation} has "
            f"{found.length} actions in the easy setting.",
            f"A2: {found.length - found.position} gold actions remain.",
            "A3: follow the gold path.",
            f"A4: the gold path's next actions, from its action {found.position + 1}:",
            *(f"next: {action}" for action in found.actions),
            "A5: none.",
        ]
        return "\n".join(lines)
