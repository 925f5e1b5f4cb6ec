"""Evaluation records: one JSON line per finished (or failed) episode in ``episodes.jsonl``."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal

from swiftsage import jsonl

EpisodeKey = tuple[str, int, str, str]  # task id, variation, agent, config hash


@dataclass(frozen=True)
class StepLog:
    """One agent step: what it chose, what ran, what came back, and what it cost."""

    action: str
    executed: str
    observation: str
    score: int
    reward: int
    module: str
    llm_calls: tuple[dict[str, Any], ...] = ()
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def tokens(self) -> int:
        return sum(
            int(c.get("prompt_tokens", 0)) + int(c.get("completion_tokens", 0))
            for c in self.llm_calls
        )


def final_score(scores: list[int]) -> int:
    """The paper's episode score: the last non-negative score (a fatal −100 is undone)."""
    return next((s for s in reversed(scores) if s >= 0), 0)


@dataclass(frozen=True)
class EpisodeRecord:
    task_id: str
    variation: int
    agent: str
    config_hash: str
    status: Literal["finished", "error"]
    score: int
    steps: tuple[StepLog, ...]
    error: str | None = None
    seconds: float = 0.0

    @property
    def key(self) -> EpisodeKey:
        return (self.task_id, self.variation, self.agent, self.config_hash)

    @property
    def tokens(self) -> int:
        return sum(step.tokens for step in self.steps)

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        data["steps"] = [asdict(step) for step in self.steps]
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> EpisodeRecord:
        steps = tuple(
            StepLog(**{**s, "llm_calls": tuple(s.get("llm_calls", ()))}) for s in data["steps"]
        )
        return cls(**{**data, "steps": steps})


class EpisodeLog:
    """``episodes.jsonl``: appended one fsynced line per episode, never rewritten.

    A finished episode is final; an errored one is retried by the next run (its error line
    stays as a record of what happened).
    """

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        jsonl.repair(self.path)

    def append(self, record: EpisodeRecord) -> None:
        jsonl.append_line(self.path, record.to_dict())

    def __iter__(self) -> Iterator[EpisodeRecord]:
        yield from map(EpisodeRecord.from_dict, jsonl.read_lines(self.path))

    def finished(self) -> dict[EpisodeKey, EpisodeRecord]:
        """The finished episode of each key (the first one, should a key repeat)."""
        done: dict[EpisodeKey, EpisodeRecord] = {}
        for record in self:
            if record.status == "finished":
                done.setdefault(record.key, record)
        return done
