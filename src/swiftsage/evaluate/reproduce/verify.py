"""Replay a bundle offline and check every observation and score against its records.

The agent of the bundle's config plays each recorded episode again through the normal
evaluator, on the deterministic simulator, with two substitutions: Swift's ranked
candidates come from the recorded steps (no model is loaded), and the LLM answers only
from the bundle's responses (``llm.cache_only``: a missing response fails that episode at
the call it stops at). No GPU, no key, no network.
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swiftsage.agents.base import Agent, Decision, EpisodeInfo
from swiftsage.env import EnvConfig, open_pool
from swiftsage.env.view import EnvView
from swiftsage.evaluate.config import EvalSettings
from swiftsage.evaluate.play.records import EpisodeLog, EpisodeRecord, finished_by_key, run_records
from swiftsage.evaluate.play.runner import Evaluator
from swiftsage.evaluate.reproduce.bundle import Bundle, recorded_calls
from swiftsage.evaluate.reproduce.provenance import SIMULATOR_KEY, current_versions
from swiftsage.llm.cache import CachedResponse, ResponseCache
from swiftsage.swift.candidates import Candidates

log = logging.getLogger(__name__)

COMPARED = ("executed", "observation", "score")


class RecordedSwift:
    """An agent whose Swift candidates are the recorded ones of its episode's steps.

    It wraps the real agent: ``observe`` asks the evaluator for no Swift pass, and ``act``
    hands the wrapped agent the candidates recorded for this step whenever it wanted some.
    Everything else (``retry``, ``needs_*``) is the wrapped agent's.
    """

    def __init__(self, agent: Agent, recorded: dict[tuple[str, int], EpisodeRecord]) -> None:
        self._agent = agent
        self._recorded = recorded
        self._steps: Sequence = ()
        self._step = 0
        self._wants = False

    def __getattr__(self, name: str) -> Any:
        return getattr(self._agent, name)

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        if not self._steps:  # later trials continue the episode's step list
            self._steps = self._recorded[episode.task.task_id, episode.variation].steps
        self._agent.reset(episode, view)

    def observe(self, view: EnvView) -> None:
        self._wants = self._agent.observe(view) is not None

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        step = self._steps[self._step] if self._step < len(self._steps) else None
        self._step += 1
        if not self._wants:
            return self._agent.act(view, None)
        if step is None:
            return self._agent.act(view, Candidates())
        probabilities = step.info.get("candidate_probabilities", ())  # kept by agents using them
        return self._agent.act(view, Candidates(step.candidates, probabilities))


def replay_factory(make_agent: Callable[[], Agent], bundle: Bundle) -> Callable[[], Agent]:
    """The bundle's agent (built with Swift's context builder instead of Swift), handed the
    recorded candidates."""
    recorded = {(r.task_id, r.variation): r for r in bundle.records}
    return lambda: RecordedSwift(make_agent(), recorded)


@dataclass(frozen=True)
class EpisodeCheck:
    task_id: str
    variation: int
    matched: bool
    steps: int  # recorded steps
    mismatch: str | None = None  # the first difference, when there is one


def _last_line(error: str) -> str:
    return error.strip().splitlines()[-1] if error.strip() else "an error"


def compare(recorded: EpisodeRecord, replayed: EpisodeRecord | None) -> EpisodeCheck:
    """Step by step: every executed action, observation and score; the first mismatch."""

    def check(mismatch: str | None) -> EpisodeCheck:
        steps = len(recorded.steps)
        return EpisodeCheck(recorded.task_id, recorded.variation, mismatch is None, steps, mismatch)

    if replayed is None:
        return check("the replay produced no record")
    for number, (old, new) in enumerate(zip(recorded.steps, replayed.steps, strict=False), 1):
        for name in COMPARED:
            if getattr(old, name) != getattr(new, name):
                return check(
                    f"step {number}: {name} differs: recorded {getattr(old, name)!r}, "
                    f"replayed {getattr(new, name)!r}"
                )
    if replayed.status == "error":
        number = len(replayed.steps) + 1
        error = _last_line(replayed.error or "")
        where = f"step {number}"
        for step_no, call_no, call in recorded_calls(recorded):
            key = call.get("cache_key")
            if step_no == number and key and key in error:
                where = f"step {number}, LLM call {call_no}"
        return check(f"{where}: the replay failed: {error}")
    if len(recorded.steps) != len(replayed.steps):
        return check(
            f"step {min(len(recorded.steps), len(replayed.steps)) + 1}: the record has "
            f"{len(recorded.steps)} steps, the replay {len(replayed.steps)}"
        )
    if recorded.score != replayed.score:
        return check(f"final score differs: recorded {recorded.score}, replayed {replayed.score}")
    return check(None)


@dataclass(frozen=True)
class VerifyReport:
    checks: list[EpisodeCheck]
    bundle_versions: dict[str, str]
    versions: dict[str, str]
    seconds: float  # the replay's wall time
    episode_seconds: float  # mean seconds per replayed episode (as the records count them)

    @property
    def simulator_differs(self) -> bool:
        return self.bundle_versions.get(SIMULATOR_KEY) != self.versions[SIMULATOR_KEY]

    @property
    def matched(self) -> int:
        return sum(c.matched for c in self.checks)

    def markdown(self) -> str:
        lines = [
            f"### Verification: {self.matched} of {len(self.checks)} episodes replayed exactly",
            "",
        ]
        if self.simulator_differs:
            lines += [
                f"**Warning:** the bundle was made with ScienceWorld "
                f"{self.bundle_versions.get(SIMULATOR_KEY)}, this replay ran "
                f"{self.versions[SIMULATOR_KEY]}; differences below may come from the "
                "simulator, not from the run.",
                "",
            ]
        lines += [
            "| Task | Variation | Steps | Matched | First mismatch |",
            "|---|---:|---:|---|---|",
        ]
        for c in self.checks:
            mismatch = (c.mismatch or "").replace("|", "\\|").replace("\n", " ")
            lines.append(
                f"| {c.task_id} | {c.variation} | {c.steps} | {'yes' if c.matched else 'no'} "
                f"| {mismatch} |"
            )
        return "\n".join(lines) + "\n"


def stage_replay(bundle: Bundle, cache_dir: Path | None, trajectories: Path | None) -> None:
    """Put the bundle's LLM responses into the cache at ``cache_dir`` and its
    demonstrations' trajectories into the oracle store ``trajectories``."""
    if cache_dir is not None:
        cache = ResponseCache(cache_dir)
        for row in bundle.responses:
            response = CachedResponse(
                row["text"], row["prompt_tokens"], row["completion_tokens"], row["cost_usd"]
            )
            cache.put(row["key"], row["model"], response)
    if bundle.demo_shards and trajectories is not None:
        from swiftsage.data.demos import DEMO_SPLIT

        store = trajectories / DEMO_SPLIT
        store.mkdir(parents=True, exist_ok=True)
        for task, data in bundle.demo_shards.items():
            (store / f"{task}.jsonl").write_bytes(data)


def verify_bundle(
    bundle: Bundle,
    workdir: Path,
    make_agent: Callable[[], Agent],
    *,
    env: EnvConfig,
    settings: EvalSettings,
) -> VerifyReport:
    """Replay every episode of ``bundle`` with agents of ``make_agent`` (its agent, staged
    by :func:`stage_replay`) in the pool ``env`` describes; compare each with its record."""
    versions = current_versions()
    bundle_versions = bundle.manifest.versions
    if bundle_versions.get(SIMULATOR_KEY) != versions[SIMULATOR_KEY]:
        log.warning(
            "the bundle was made with ScienceWorld %s, this is %s: reporting what differs",
            bundle_versions.get(SIMULATOR_KEY),
            versions[SIMULATOR_KEY],
        )
    replay_log = Path(workdir) / "replay" / "episodes.jsonl"
    replay_log.unlink(missing_ok=True)
    replaying = replay_factory(make_agent, bundle)
    by_hash: dict[str, list[EpisodeRecord]] = {}
    for record in bundle.records:
        by_hash.setdefault(record.config_hash, []).append(record)
    seconds = 0.0
    with open_pool(env, worlds_per_jvm=1) as pool:
        for digest, records in by_hash.items():
            evaluator = Evaluator(
                pool,
                replaying,
                agent_name=bundle.manifest.agent,
                config_hash=digest,
                episode_log=EpisodeLog(replay_log),
                settings=settings,
                progress=False,
            )
            summary = evaluator.run([(r.task_id, r.variation) for r in records])
            seconds += summary.seconds
    replayed_all = run_records(replay_log.parent)
    finished = finished_by_key(replayed_all)
    errors = {r.key: r for r in replayed_all if r.status == "error"}
    checks = [
        compare(record, finished.get(record.key) or errors.get(record.key))
        for record in bundle.records
    ]
    durations = [r.seconds for r in finished.values()]
    mean = sum(durations) / len(durations) if durations else 0.0
    return VerifyReport(checks, bundle_versions, versions, seconds, mean)
