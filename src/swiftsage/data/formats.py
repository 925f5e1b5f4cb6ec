"""Swift's input formats: the K-window context built from an episode's steps so far.

The same functions format training examples (from oracle trajectories) and live contexts
(from an episode being played), so the two can never drift apart.

``V4Formatter`` reproduces the released Swift checkpoint's input byte for byte:

* history = a ``look around`` / ``N/A`` placeholder (score 0, reward 0) followed by every
  executed step except the first; each entry's reward is its score minus the previous
  entry's; scores are 0–1 fractions printed as ``int(x * 100)`` (so 0.29 prints 28);
* the last K entries are written oldest first, labelled ``<extra_id_K>`` downwards;
* visited rooms grow from each previous observation (``… move to the X.``) and each look
  (``This room is called the X.``), in order and without duplicates;
* newlines/tabs become ``" | "``, ``green house`` becomes ``greenhouse``, and the
  ``(that is open)`` / ``(containing nothing)`` remarks are removed.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Protocol

from swiftsage.env import LOOK_AROUND
from swiftsage.errors import ConfigError


class DataFormat(StrEnum):
    """How a Swift example's input is written."""

    v4 = "v4"  # the released Swift checkpoint's format, byte for byte
    readable = "readable"  # one field per line, for people and for other models


class ExecutedStep(Protocol):
    """What a formatter reads from a step (``look``/``inventory``: before the action)."""

    @property
    def action(self) -> str: ...
    @property
    def observation(self) -> str: ...
    @property
    def score(self) -> int: ...
    @property
    def look(self) -> str: ...
    @property
    def inventory(self) -> str: ...


@dataclass(frozen=True)
class HistoryEntry:
    action: str
    observation: str
    score: float  # 0–1, as in the original data files
    reward: float


def sanitise(text: str) -> str:
    """Flatten newlines and tabs to ``" | "`` and spell ``greenhouse`` as one word."""
    text = text.replace("\n\t", " | ").replace("\n", " | ").replace("\t", " | ")
    return text.replace("green house", "greenhouse")


def history(prefix: Sequence[ExecutedStep]) -> list[HistoryEntry]:
    """The action history before step ``len(prefix)``: placeholder, then ``prefix[1:]``."""
    entries = [HistoryEntry(LOOK_AROUND, "N/A", 0.0, 0.0)]
    for step in prefix[1:]:
        score = step.score / 100
        entries.append(
            HistoryEntry(step.action, step.observation, score, score - entries[-1].score)
        )
    return entries


def _room_from_observation(observation: str) -> str | None:
    index = observation.find("move to the")
    return observation[index + 12 : -1].strip() if index != -1 else None


def _room_from_look(look: str) -> str | None:
    start = look.find("This room is called the")
    return look[start + 24 : look.find(".")] if start != -1 else None


def visited_rooms(prefix: Sequence[ExecutedStep], current_look: str) -> list[str]:
    """Rooms seen so far, from each previous observation and each look, in order."""
    looks = [step.look for step in prefix[1:]] + [current_look]
    places: list[str] = []
    for step, look in zip(prefix, looks, strict=True):
        for place in (_room_from_observation(step.observation), _room_from_look(look)):
            if place is not None and place not in places:
                places.append(place)
    return places


def percent(fraction: float) -> int:
    """A 0–1 score written the original way: truncated toward zero."""
    return int(fraction * 100)


class Formatter(Protocol):
    @property
    def k(self) -> int: ...

    def context(
        self, task: str, prefix: Sequence[ExecutedStep], look: str, inventory: str
    ) -> str: ...

    def target(self, action: str) -> str: ...


@dataclass(frozen=True)
class V4Formatter:
    """The released Swift checkpoint's format (K = 10 in the original)."""

    k: int = 10

    def context(self, task: str, prefix: Sequence[ExecutedStep], look: str, inventory: str) -> str:
        """The input for choosing step ``len(prefix)`` (needs at least one executed step)."""
        if not prefix:
            raise ValueError("the v4 format needs at least one executed step")
        return self.render(task, len(prefix), history(prefix), look, inventory,
                           visited_rooms(prefix, look))  # fmt: skip

    def render(self, task: str, time: int, entries: Sequence[HistoryEntry], look: str,
               inventory: str, places: Sequence[str]) -> str:  # fmt: skip
        """The input from a history already built (e.g. cleaned the released way): each
        entry printed with its own reward, the score of the last entry."""
        text = f"{task} </s> Time: {time}; Score: {percent(entries[-1].score)}; </s> "
        text += "Action history: </s>"
        for label, entry in zip(range(self.k, 0, -1), entries[-self.k :], strict=False):
            text += (
                f" <extra_id_{label}> {entry.action} (+{percent(entry.reward)}) "
                f"--> {entry.observation} | "
            )
        text += f" </s> Current environment: {look} </s> Current inventory: {inventory} </s> "
        if places:
            text += f"Visited rooms: {', '.join(places)} </s> "
        text += " What action should you do next? </s> "
        text = sanitise(text)
        return text.replace("(that is open)", "").replace("(containing nothing)", "")

    def target(self, action: str) -> str:
        return sanitise(action)


def _one_line(text: str) -> str:
    return " ".join(sanitise(text).split())


@dataclass(frozen=True)
class ReadableFormatter:
    """One labelled field per line, with plain integer scores; same information as v4."""

    k: int = 10

    def context(self, task: str, prefix: Sequence[ExecutedStep], look: str, inventory: str) -> str:
        if not prefix:
            raise ValueError("the readable format needs at least one executed step")
        entries = history(prefix)
        lines = [
            f"Task: {_one_line(task)}",
            f"Step: {len(prefix)}  Score: {percent(entries[-1].score)}",
            f"Last {min(self.k, len(entries))} actions (oldest first):",
        ]
        for entry in entries[-self.k :]:
            reward = percent(entry.reward)
            lines.append(f"- {entry.action} [{reward:+d}] -> {_one_line(entry.observation)}")
        lines += [f"Current room: {_one_line(look)}", f"Inventory: {_one_line(inventory)}"]
        places = visited_rooms(prefix, look)
        if places:
            lines.append(f"Visited rooms: {', '.join(places)}")
        lines.append("Next action:")
        return "\n".join(lines)

    def target(self, action: str) -> str:
        return sanitise(action)


def make_formatter(data_format: DataFormat | str, k: int) -> Formatter:
    """The formatter for ``data.format`` with a window of ``k`` history entries."""
    if k < 1:
        raise ConfigError(f"data.k must be >= 1, got {k}")
    formats: dict[DataFormat, Callable[[int], Formatter]] = {
        DataFormat.v4: V4Formatter,
        DataFormat.readable: ReadableFormatter,
    }
    try:
        return formats[DataFormat(data_format)](k)
    except ValueError:
        valid = ", ".join(f.value for f in DataFormat)
        raise ConfigError(f"unknown data.format {data_format!r}; choose from {valid}") from None
