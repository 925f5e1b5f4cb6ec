"""What Sage knows when it is called: the episode so far, condensed for the prompts.

:class:`SageState` is the raw episode (task, executed steps, current look and inventory);
:func:`build_memory` derives the paper's memory augmentation from it: the rooms visited and
the objects last seen in each, every history line tagged with its room, the current room,
the inventory, what is already focused on, and the recent failed actions.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from swiftsage.env import LOOK_AROUND
from swiftsage.env.records import StepRecord
from swiftsage.phrases import PhraseMatcher

# ScienceWorld's own wording (simulator output, not prompt text)
_ROOM = re.compile(r"^\s*This\b[^.\n]*?\bis called the (.+?)\.")
_ALSO_SEE = "You also see:"
_FOCUS_ACTION = "focus on "
_FOCUS_DONE = "You focus on"


@dataclass(frozen=True)
class SageState:
    """The episode when Sage is called: ``look`` and ``inventory`` are the current ones."""

    task_id: str
    task_description: str
    steps: tuple[StepRecord, ...]
    look: str
    inventory: str
    # what the agent tracks for prompts with the released code's structure (docs/released-code.md
    # #c2, #c3); prompts that do not use them ignore them
    locations: tuple[str | None, ...] = ()  # the room each of ``steps`` was issued in
    room_looks: tuple[tuple[str, str], ...] = ()  # (room, its latest look), first visit first
    failed_messages: tuple[str, ...] = ()  # failures since Sage's last call, oldest first
    swift_hint: str | None = None  # Swift's valid top choice, when it had one
    focused: tuple[str, ...] = ()  # the rewarded ``focus on`` actions so far

    @classmethod
    def before_step(cls, trajectory: Any, index: int) -> SageState:
        """The state just before ``trajectory.steps[index]`` (a recorded episode)."""
        if not 0 <= index < len(trajectory.steps):
            raise IndexError(f"step {index} of a {len(trajectory.steps)}-step trajectory")
        step = trajectory.steps[index]
        return cls(
            trajectory.task_id,
            trajectory.task_description,
            tuple(trajectory.steps[:index]),
            step.look,
            step.inventory,
        )


@dataclass(frozen=True)
class LookView:
    """A ``look around`` text split into its room and the objects listed in it."""

    room: str
    objects: tuple[str, ...]


def parse_look(look: str) -> LookView:
    match = _ROOM.match(look)
    listing = look.split(_ALSO_SEE, 1)[0].splitlines()[1:]
    objects = tuple(line.strip() for line in listing if line.startswith("\t") and line.strip())
    return LookView(match.group(1) if match else "", objects)


def inventory_items(inventory: str) -> list[str]:
    """``In your inventory, you see:\\n\\tan orange`` → ``["an orange"]``."""
    return [line.strip() for line in inventory.splitlines()[1:] if line.strip()]


def condense(text: str, limit: int) -> str:
    """One line of at most ``limit`` characters."""
    line = " ".join(text.split())
    return line if len(line) <= limit else line[: limit - 1].rstrip() + "…"


@dataclass(frozen=True)
class HistoryLine:
    index: int  # 1-based position in the episode
    action: str
    room: str
    observation: str


@dataclass(frozen=True)
class RoomSeen:
    room: str
    objects: tuple[str, ...]


@dataclass(frozen=True)
class Memory:
    """The prompt context of one Sage call."""

    task: str
    step: int  # actions executed so far
    room: str
    look: str
    inventory: tuple[str, ...]
    focused: tuple[str, ...]
    failed: tuple[HistoryLine, ...]
    rooms_seen: tuple[RoomSeen, ...]  # the other rooms, in order of first visit
    history: tuple[HistoryLine, ...]  # for planning (``plan_history``)
    recent: tuple[HistoryLine, ...]  # for grounding (``ground_history``)


def build_memory(state: SageState, cfg: Any) -> Memory:
    """Derive the memory augmentation from ``state`` (``cfg``: the prompt's ``memory``)."""
    failed_action = PhraseMatcher(cfg.failure_phrases)
    ignore = {name.lower() for name in cfg.ignore_objects}
    lines: list[HistoryLine] = []
    seen: dict[str, tuple[str, ...]] = {}
    focused: list[str] = []
    failed: list[HistoryLine] = []

    def remember(look: str) -> None:
        view = parse_look(look)
        if view.room:
            seen[view.room] = tuple(o for o in view.objects if o.lower() not in ignore)

    for index, step in enumerate(state.steps, start=1):
        remember(step.look)
        room = parse_look(step.look).room or step.room
        line = HistoryLine(
            index, step.action, room, condense(step.observation, cfg.observation_chars)
        )
        lines.append(line)
        if step.action.strip().lower() == LOOK_AROUND:
            remember(step.observation)
        if step.action.lower().startswith(_FOCUS_ACTION) and step.observation.startswith(
            _FOCUS_DONE
        ):
            focused.append(step.action[len(_FOCUS_ACTION) :].strip())
        first_line = step.observation.strip().splitlines()[0] if step.observation.strip() else ""
        if failed_action(first_line):
            failed.append(line)

    current = parse_look(state.look).room
    remember(state.look)
    plan_limit = cfg.plan_history
    history = lines if plan_limit is None else lines[-plan_limit:] if plan_limit else []
    recent_lines = lines[-cfg.ground_history :] if cfg.ground_history else []
    return Memory(
        task=state.task_description.strip(),
        step=len(state.steps),
        room=current,
        look="\n".join(line.rstrip() for line in state.look.strip().splitlines()),
        inventory=tuple(inventory_items(state.inventory)),
        focused=tuple(focused),
        failed=tuple(failed[-cfg.failed_actions :]) if cfg.failed_actions else (),
        rooms_seen=tuple(RoomSeen(r, objs) for r, objs in seen.items() if r != current),
        history=tuple(history),
        recent=tuple(recent_lines),
    )
