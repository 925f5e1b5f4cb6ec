"""Evaluation records: one JSON line per finished (or failed) episode in ``episodes.jsonl``
(``episodes.shard-I-of-N.jsonl`` for each shard of a sharded run)."""

from __future__ import annotations

import json
import logging
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any, Literal

from swiftsage import jsonl

log = logging.getLogger(__name__)

EpisodeKey = tuple[str, int, str, str]  # task id, variation, agent, config hash


def call_tokens(calls: tuple[dict[str, Any], ...]) -> int:
    """Prompt plus completion tokens of recorded LLM calls."""
    return sum(int(c.get("prompt_tokens", 0)) + int(c.get("completion_tokens", 0)) for c in calls)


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
    candidates: tuple[str, ...] = ()  # Swift's ranked candidates the agent chose from

    @property
    def tokens(self) -> int:
        return call_tokens(self.llm_calls)

    @property
    def switch_reason(self) -> Any:
        """Why the switch handed this step to Sage, as recorded (``reason`` in older records)."""
        return self.info.get("switch_reason", self.info.get("reason"))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready; a step without Swift candidates keeps the original layout."""
        data = asdict(self)
        if not self.candidates:
            del data["candidates"]
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> StepLog:
        return cls(
            **{
                **data,
                "llm_calls": tuple(data.get("llm_calls", ())),
                "candidates": tuple(data.get("candidates", ())),
            }
        )


@dataclass(frozen=True)
class TrialRecord:
    """One trial of an agent that replays its episode (Reflexion): its score, how many of
    the episode's steps it took, and the LLM calls made after it (the reflection)."""

    score: int
    steps: int
    llm_calls: tuple[dict[str, Any], ...] = ()
    info: dict[str, Any] = field(default_factory=dict)

    @property
    def tokens(self) -> int:
        return call_tokens(self.llm_calls)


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
    # one entry per trial for agents that replay the episode (``steps`` holds every trial's
    # steps in order; ``score`` is the best trial's, the paper's Reflexion convention)
    trials: tuple[TrialRecord, ...] = ()
    end_reason: str | None = None  # the agent's own reason for ending the episode, if any
    end_calls: tuple[dict[str, Any], ...] = ()  # the LLM calls of the decision that ended it

    @property
    def key(self) -> EpisodeKey:
        return (self.task_id, self.variation, self.agent, self.config_hash)

    @property
    def tokens(self) -> int:
        steps = sum(step.tokens for step in self.steps)
        return steps + sum(t.tokens for t in self.trials) + call_tokens(self.end_calls)

    @property
    def reported_steps(self) -> tuple[StepLog, ...]:
        """The steps of the trial the score comes from (the first best one), or all steps."""
        if not self.trials:
            return self.steps
        best = max(range(len(self.trials)), key=lambda i: (self.trials[i].score, -i))
        start = sum(t.steps for t in self.trials[:best])
        return self.steps[start : start + self.trials[best].steps]

    def to_dict(self) -> dict[str, Any]:
        data = asdict(self)
        data["steps"] = [step.to_dict() for step in self.steps]
        if not self.trials:  # agents that play one trial keep the original layout
            del data["trials"]
        if self.end_reason is None:
            del data["end_reason"]
        if not self.end_calls:
            del data["end_calls"]
        return data

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> EpisodeRecord:
        steps = tuple(StepLog.from_dict(s) for s in data["steps"])
        trials = tuple(
            TrialRecord(**{**t, "llm_calls": tuple(t.get("llm_calls", ()))})
            for t in data.get("trials", ())
        )
        end_calls = tuple(data.get("end_calls", ()))
        return cls(**{**data, "steps": steps, "trials": trials, "end_calls": end_calls})


class EpisodeLog:
    """``episodes.jsonl``: appended one fsynced line per episode, never rewritten.

    A finished episode is final; an errored one is retried by the next run (its error line
    stays as a record of what happened).
    """

    def __init__(self, path: Path) -> None:
        self.path = Path(path)
        jsonl.track(self.path)
        jsonl.repair(self.path)
        moved = jsonl.quarantine(self.path)
        if moved:
            log.warning(
                "%s: %d malformed line(s) moved to %s; every other record is kept",
                self.path, moved, jsonl.quarantine_path(self.path),
            )  # fmt: skip

    def append(self, record: EpisodeRecord) -> None:
        jsonl.append_line(self.path, record.to_dict())

    def __iter__(self) -> Iterator[EpisodeRecord]:
        yield from map(EpisodeRecord.from_dict, jsonl.read_lines(self.path))

    def finished(self) -> dict[EpisodeKey, EpisodeRecord]:
        """The finished episode of each key (the first one, should a key repeat)."""
        return finished_by_key(self)

    def note_goal(self, task_id: str, variation: int, goal: str) -> None:
        """Keep the episode's task description beside the records (``goals.jsonl``, for the
        explorer; the records' format stays as it is)."""
        line = json.dumps({"task_id": task_id, "variation": variation, "goal": goal})
        self.path.parent.mkdir(parents=True, exist_ok=True)  # a replay notes before it records
        # not a record file (it is no episode kept): one short append, whole beside other shards
        with (self.path.parent / GOALS_FILE).open("a", encoding="utf-8") as handle:
            handle.write(line + "\n")


GOALS_FILE = "goals.jsonl"


def read_goals(folder: Path) -> dict[tuple[str, int], str]:
    """The task description of each episode of the run in ``folder`` that noted one."""
    return {
        (g["task_id"], int(g["variation"])): str(g["goal"])
        for g in jsonl.read_lines(Path(folder) / GOALS_FILE)
        if {"task_id", "variation", "goal"} <= set(g)
    }


RECORDS_FILE = "episodes.jsonl"
CONFIG_FILE = "config.yaml"  # the resolved config (secrets removed) beside the records


class RunRecords:
    """Every records file of a run folder (one per shard), read as one log.

    The files are only read (a torn last line, from a shard still writing or killed, is
    skipped), so this is safe beside running shards.
    """

    PATTERN = "episodes*.jsonl"

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)

    @classmethod
    def is_run(cls, folder: Path) -> bool:
        return any(Path(folder).glob(cls.PATTERN))

    @property
    def paths(self) -> list[Path]:
        return sorted(self.folder.glob(self.PATTERN))

    def __iter__(self) -> Iterator[EpisodeRecord]:
        for path in self.paths:
            yield from map(EpisodeRecord.from_dict, jsonl.read_lines(path))

    def finished(self) -> dict[EpisodeKey, EpisodeRecord]:
        """The finished episode of each key, whichever shard played it."""
        return finished_by_key(self)

    def outcomes(self) -> list[EpisodeRecord]:
        """Each key's finished record, or else its latest error (what results count)."""
        done = self.finished()
        failed = {r.key: r for r in self if r.status == "error" and r.key not in done}
        return [*done.values(), *failed.values()]


def finished_by_key(records: Iterable[EpisodeRecord]) -> dict[EpisodeKey, EpisodeRecord]:
    """The finished episode of each key (the first one, should a key repeat)."""
    done: dict[EpisodeKey, EpisodeRecord] = {}
    for record in records:
        if record.status == "finished":
            done.setdefault(record.key, record)
    return done


def unfinished(
    episodes: Iterable[tuple[str, int]],
    done: Mapping[EpisodeKey, EpisodeRecord],
    agent: str,
    config_hash: str,
) -> list[tuple[str, int]]:
    """The ``(task id, variation)`` pairs of ``episodes`` that ``done`` holds no finished
    record of for this agent and config, in order."""
    return [e for e in episodes if (*e, agent, config_hash) not in done]


def run_records(folder: Path) -> list[EpisodeRecord]:
    """Every record of the run in ``folder``, every shard's file, in the order written: the
    one place that reads a run folder's records (metrics, reports, bundles and
    verification use it)."""
    return list(RunRecords(folder))
