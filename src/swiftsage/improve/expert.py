"""The gold-path expert: a stand-in for Sage's LLM that answers from the oracle's paths.

It is the expert of an imitation loop, not a model. Given Sage's plan prompt it finds the
episode's task variation among the prepared gold trajectories (the prompt's task
description; then the start room, the action history matched against each candidate's
gold path, and how many of its looks' words the prompt uses, in that order), works out how
far along the gold path the episode is, and answers with the gold path's next actions,
from where the episode is: when the next gold action was taken in another room than the
prompt's current one, the answer teleports there first (DAgger's expert acts in the
learner's states). Given the grounding prompt, it writes those actions (carried in its own
plan text) as ``Action i:`` lines, a pour between two objects named by where they stand
as a ``POUR(a, b)`` call (:func:`grounding_line`). So the offline loop can show Swift
learning what an expert Sage does, with no LLM and no network. It reads the
``sage_paper`` prompt layout (``Task:`` line, numbered ``[location: …]`` history lines,
``Current location:``); the gold paths are those of ``recipe=prepare`` (no
simplifications), so it assumes the evaluation's ``easy`` setting (open doors,
teleports): door actions and ``look around`` are skipped, and a walk through several
rooms becomes one teleport.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from swiftsage.data.selection import SPLITS
from swiftsage.data.trajectories import Trajectory, TrajectoryStore
from swiftsage.env import LOOK_AROUND
from swiftsage.rules.world import ROOMS

PLAN_MARK = "Answer these five questions"
GROUND_MARK = "Your analysis so far"
_TASK = re.compile(r"^Task: (.+)$", re.MULTILINE)
_HISTORY = re.compile(r"^\s*\d+\. (.+?) \[location: [^\]]*\] --> ", re.MULTILINE)
NEXT_ACTION = re.compile(r"^\s*next: (.+)$", re.MULTILINE)
_FIRST_ROOM = re.compile(r"^\s*1\. .+? \[location: ([^\]]*)\] --> ", re.MULTILINE)
_ROOM = re.compile(r"^Current location: (.+)$", re.MULTILINE)
SKIPPED_PREFIXES = (LOOK_AROUND, "open door", "close door")
_POUR = "pour "
_IN = " in "
_INTO = " into "


def normalise(action: str) -> str:
    """One spelling per action: ``go to X`` is ``teleport to X`` in the easy setting, and
    ``pour A into B`` (how Sage's action table writes ``POUR(A, B)``) is the gold path's
    ``pour A in B``; the simulator accepts both."""
    action = " ".join(action.strip().split())
    if action.startswith("go to "):
        return "teleport to " + action[len("go to ") :]
    if action.startswith(_POUR) and _INTO in action:
        head, _, container = action.rpartition(_INTO)
        return f"{head}{_IN}{container}"
    return action


def expert_steps(trajectory: Trajectory) -> list[tuple[str, str]]:
    """The gold actions an easy-setting episode needs, each with the room it is taken in:
    no door or look actions, and a walk through several rooms as one teleport to the last."""
    path: list[tuple[str, str]] = []
    for step in trajectory.steps:
        action = normalise(step.action)
        if action.startswith(SKIPPED_PREFIXES):
            continue
        if path and action.startswith("teleport to ") and path[-1][0].startswith("teleport to "):
            path[-1] = (action, path[-1][1])
        else:
            path.append((action, step.room))
    return path


def expert_path(trajectory: Trajectory) -> list[str]:
    """The actions of :func:`expert_steps`."""
    return [action for action, _ in expert_steps(trajectory)]


def from_room(upcoming: Sequence[tuple[str, str]], room: str) -> list[str]:
    """The upcoming gold actions as taken from ``room``: a teleport to the room of the
    first one first, when it is not a move and was taken elsewhere."""
    actions = [action for action, _ in upcoming]
    gold_room = upcoming[0][1] if upcoming else ""
    if room and gold_room and gold_room != room and not actions[0].startswith("teleport to "):
        return [f"teleport to {gold_room}", *actions]
    return actions


def _names_a_thing(name: str) -> bool:
    """Whether ``name`` can be a ScienceWorld object's name: a thing, at most once qualified
    by where it stands (``cup containing nothing in table``), and never a room."""
    base, *where = name.split(_IN)
    return len(where) <= 1 and base not in ROOMS


def pour_objects(action: str) -> tuple[str, str] | None:
    """The two objects of a ``pour a in b`` with more than one ``in``, split where both
    halves can name objects; where several splits can, at the last ``in`` (the reading of
    the plain phrase). ``None`` for any other action."""
    if not action.startswith(_POUR):
        return None
    parts = action[len(_POUR) :].split(_IN)
    if len(parts) < 3:
        return None
    splits = [(_IN.join(parts[:k]), _IN.join(parts[k:])) for k in range(1, len(parts))]
    fitting = [pair for pair in splits if all(_names_a_thing(name) for name in pair)]
    return fitting[0] if len(fitting) == 1 else splits[-1]


def grounding_line(action: str) -> str:
    """A gold action as the expert writes it for Sage's parser: as plain text, but a pour
    whose objects are named by where they stand (``pour cup containing red paint in art
    studio in cup containing nothing in table``) as ``POUR(a, b)``. A plain reading of
    ``pour {0} in {1}`` cannot tell which ``in`` joins the two, and splits at the last."""
    objects = pour_objects(action)
    return action if objects is None else f"POUR({objects[0]}, {objects[1]})"


def words(text: str) -> frozenset[str]:
    return frozenset(re.findall(r"[a-z]+", text.lower()))


def overlap(prompt: frozenset[str], seen: frozenset[str]) -> float:
    """The share of the words a gold path's looks use that the prompt uses too."""
    return len(prompt & seen) / max(len(seen), 1)


def progress(path: Sequence[str], history: Iterable[str]) -> int:
    """How many gold actions the history has done, in order: an executed action that is the
    next gold action moves past it; one that is a later gold action moves past that only
    when every gold action it skips is a teleport (a move says where the episode is, not
    what it has done: skipping a ``focus on`` because a later ``wait1`` was done would
    leave the expert nothing to say)."""
    position = 0
    for action in history:
        try:
            found = path.index(normalise(action), position)
        except ValueError:
            continue
        if all(skipped.startswith("teleport to ") for skipped in path[position:found]):
            position = found + 1
    return position


@dataclass(frozen=True)
class Candidate:
    """One prepared variation of a task: where it starts, its gold steps, its looks' words."""

    variation: int
    start_room: str
    steps: list[tuple[str, str]]  # (action, room it is taken in), as expert_steps gives
    looks: frozenset[str]


def candidate(trajectory: Trajectory) -> Candidate:
    looks = words(" ".join(step.look for step in trajectory.steps))
    return Candidate(trajectory.variation, trajectory.steps[0].room, expert_steps(trajectory),
                     looks)  # fmt: skip


@dataclass(frozen=True)
class GoldLookup:
    """The next gold actions for a prompt's task, history and current room."""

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
        self._paths: dict[str, list[Candidate]] | None = None

    def _stores(self) -> list[Path]:
        if any(any(self.root.glob(f"{split}/*.jsonl")) for split in SPLITS):
            return [self.root]
        return sorted(p for p in self.root.iterdir() if p.is_dir()) if self.root.is_dir() else []

    @property
    def paths(self) -> dict[str, list[Candidate]]:
        """Each task description's candidate variations (solved replays only)."""
        if self._paths is None:
            found: dict[str, dict[tuple[str, int], Candidate]] = {}
            for store in self._stores():
                for trajectory in TrajectoryStore(store):
                    if trajectory.status == "success" and trajectory.steps:
                        by_key = found.setdefault(trajectory.task_description.strip(), {})
                        key = (trajectory.task_id, trajectory.variation)
                        by_key.setdefault(key, candidate(trajectory))
            self._paths = {task: [c for _, c in sorted(by_key.items())]
                           for task, by_key in found.items()}  # fmt: skip
        return self._paths

    def lookup(self, task: str, history: Sequence[str], prompt: str = "", *,
               start_room: str = "", room: str = "") -> GoldLookup | None:  # fmt: skip
        """The candidate that starts in ``start_room`` (when known), whose gold path the
        history follows furthest (then: whose world the prompt describes best), and its
        next actions as taken from ``room`` (when known)."""
        candidates = self.paths.get(task.strip(), [])
        if not candidates:
            return None
        text = words(prompt)
        scored = [(bool(start_room) and c.start_room == start_room,
                   progress([a for a, _ in c.steps], history), overlap(text, c.looks),
                   -c.variation, c) for c in candidates]  # fmt: skip
        _, position, _, _, best = max(scored, key=lambda s: s[:4])
        upcoming = best.steps[position : position + self.actions_per_plan]
        planned = from_room(upcoming, room)[: self.actions_per_plan]
        return GoldLookup(best.variation, position, len(best.steps), tuple(planned))

    def answer(self, messages: Sequence[dict]) -> str:
        """The reply to a plan prompt, or to a grounding prompt (and its re-prompt)."""
        texts = [str(m.get("content") or "") for m in messages if m.get("role") == "user"]
        ground = next((t for t in texts if GROUND_MARK in t), None)
        if ground is not None:
            actions = NEXT_ACTION.findall(ground.split(GROUND_MARK, 1)[1])
            if not actions:
                return "(the expert knows no gold action for this state)"
            lines = (grounding_line(a) for a in actions)
            return "\n".join(f"Action {i}: {line}" for i, line in enumerate(lines, start=1))
        prompt = next((t for t in texts if PLAN_MARK in t), texts[-1] if texts else "")
        return self.plan(prompt)

    def plan(self, prompt: str) -> str:
        task = _TASK.search(prompt)
        found = None
        if task:
            history = _HISTORY.findall(prompt)
            room = _ROOM.search(prompt)
            first = _FIRST_ROOM.search(prompt)
            current = room.group(1).strip() if room else ""
            # the room line 1 was taken in; with no action yet, the room the episode is in
            start = first.group(1).strip() if first else ("" if history else current)
            found = self.lookup(task.group(1), history, prompt, start_room=start, room=current)
        if found is None:
            return ("A1: (gold-path expert) no prepared gold path matches this task.\n"
                    "A2: unknown.\nA3: unknown.\nA4: no next action known.\nA5: none.")  # fmt: skip
        lines = [
            f"A1: (gold-path expert) the gold path of variation {found.variation} has "
            f"{found.length} actions in the easy setting.",
            f"A2: {found.length - found.position} gold actions remain.",
            "A3: follow the gold path.",
            f"A4: the gold path's next actions, from its action {found.position + 1}, taken "
            "from the current location:",
            *(f"next: {action}" for action in found.actions),
            "A5: none.",
        ]
        return "\n".join(lines)
