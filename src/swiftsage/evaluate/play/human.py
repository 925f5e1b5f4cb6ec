"""Human play: a person plays one episode in a terminal UI, recorded as ``agent=human``.

The episode runs in a :class:`~swiftsage.env.gym.ScienceWorldEnv`; the terminal shows the
task, each observation, the score and the move count, completes input from the valid
actions, and takes a few commands of its own (:data:`HELP`). ``undo`` reloads the world
and replays every step but the last (worlds are deterministic, so the replay lands in the
same state). The played steps become an ordinary :class:`EpisodeRecord`.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, Protocol

from swiftsage.env.gym import ScienceWorldEnv
from swiftsage.errors import SwiftsageError
from swiftsage.evaluate.play.records import EpisodeRecord, StepLog, final_score

MODULE = "human"  # the module of every step a person chose
QUIT = "the player quit"

HELP = """Type an action (Tab completes from the valid actions), or a command:
  help       this text
  look       the room's description (no move taken)
  inventory  what you carry (no move taken)
  valid      the valid actions here
  undo       take back the last action (the world is replayed to the step before)
  quit       end the episode here (it is recorded with the score reached)"""


class Terminal(Protocol):
    """Where the player reads and types."""

    def read(self, completions: Sequence[str]) -> str:
        """One line of input; ``EOFError`` (Ctrl-D) or ``KeyboardInterrupt`` to stop."""
        ...

    def write(self, text: str) -> None: ...


class PromptTerminal:
    """The terminal through ``prompt_toolkit``: line editing, history, Tab completion."""

    def __init__(self) -> None:
        from prompt_toolkit import PromptSession

        self._session: Any = PromptSession()

    def read(self, completions: Sequence[str]) -> str:
        from prompt_toolkit.completion import WordCompleter

        completer = WordCompleter(list(completions), sentence=True)
        return str(self._session.prompt("> ", completer=completer, complete_while_typing=False))

    def write(self, text: str) -> None:
        print(text, flush=True)


class UndoFailed(SwiftsageError, RuntimeError):
    """Replaying the steps before the last did not reproduce them (a non-deterministic
    world)."""


@dataclass
class PlayedEpisode:
    """The steps kept (undone ones left out) and why play ended."""

    steps: list[StepLog] = field(default_factory=list)
    end_reason: str | None = None  # set when the player quit
    seconds: float = 0.0

    @property
    def score(self) -> int:
        return final_score([step.score for step in self.steps])


def _step_log(action: str, observation: str, info: dict[str, Any]) -> StepLog:
    record = info["step"]
    extra = {}
    if record.ambiguity is not None:
        extra = {"ambiguity": record.ambiguity, "ambiguity_choice": record.ambiguity_choice}
    return StepLog(action=action, executed=action, observation=observation, score=record.score,
                   reward=record.reward, module=MODULE, info=extra)  # fmt: skip


class HumanPlay:
    """One episode of ``env`` (its ``variation``) played through ``terminal``."""

    def __init__(self, env: ScienceWorldEnv, variation: int, terminal: Terminal) -> None:
        self.env, self.variation, self.terminal = env, variation, terminal
        self.played = PlayedEpisode()
        self.info: dict[str, Any] = {}

    def run(self) -> PlayedEpisode:
        start = time.perf_counter()
        observation, self.info = self.env.reset(options={"variation": self.variation})
        task = self.env.task
        self.terminal.write(
            f"Task {task.task_id} ({task.title}), variation {self.variation}\n"
            f"{self.info['task_description']}\n\n{observation}\nType `help` for the commands."
        )
        self._status()
        while not self._turn():
            pass
        self.played.seconds = time.perf_counter() - start
        return self.played

    def _status(self) -> None:
        self.terminal.write(f"Score: {self.info['score']}  Moves: {self.info['moves']}  "
                            f"Step: {len(self.played.steps)}/{self.env.step_limit}")  # fmt: skip

    def _turn(self) -> bool:
        """Read and carry out one line; ``True`` once the episode is over."""
        try:
            line = self.terminal.read(self.info["valid"]).strip()
        except (EOFError, KeyboardInterrupt):
            line = "quit"
        commands = {
            "help": lambda: self.terminal.write(HELP),
            "look": lambda: self.terminal.write(self.info["look"]),
            "inventory": lambda: self.terminal.write(self.info["inventory"]),
            "valid": lambda: self.terminal.write("\n".join(self.info["valid"])),
            "undo": self._undo,
        }
        if not line:
            return False
        if line == "quit":
            self.played.end_reason = QUIT
            return True
        if line in commands:
            commands[line]()
            return False
        observation, _, terminated, truncated, self.info = self.env.step(line)
        self.played.steps.append(_step_log(line, observation, self.info))
        self.terminal.write(observation)
        self._status()
        if terminated or truncated:
            why = "the task is done" if self.info["score"] == 100 else (
                "a fatal mistake" if terminated else "the step limit"
            )  # fmt: skip
            self.terminal.write(f"Episode over ({why}): score {self.played.score}.")
        return terminated or truncated

    def _undo(self) -> None:
        steps = self.played.steps
        if not steps:
            self.terminal.write("Nothing to undo.")
            return
        undone = steps.pop()
        observation, self.info = self.env.reset(options={"variation": self.variation})
        for step in steps:
            observation, *_, self.info = self.env.step(step.executed)
            if observation != step.observation:
                raise UndoFailed(
                    f"undo: replaying {step.executed!r} gave another observation than the "
                    "first time; undo needs deterministic worlds (env.deterministic=true)"
                )
        self.terminal.write(f"Undid {undone.action!r}.\n{observation}")
        self._status()


def human_record(
    played: PlayedEpisode, task_id: str, variation: int, config_hash: str
) -> EpisodeRecord:
    """The played episode as the run folder's record of ``agent=human``."""
    return EpisodeRecord(task_id=task_id, variation=variation, agent=MODULE,
                         config_hash=config_hash, status="finished", score=played.score,
                         steps=tuple(played.steps), seconds=played.seconds,
                         end_reason=played.end_reason)  # fmt: skip
