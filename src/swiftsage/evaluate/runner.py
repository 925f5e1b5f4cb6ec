"""The evaluation loop: episodes in parallel over the worker pool, Swift batched across
them, agents' decisions (their LLM calls) overlapping on threads."""

from __future__ import annotations

import logging
import sys
import time
import traceback
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Future
from dataclasses import dataclass, field
from typing import Protocol

from swiftsage.agents.base import Agent, Decision, EpisodeInfo, Retry
from swiftsage.env import EnvPool
from swiftsage.env.session import episode_seed
from swiftsage.evaluate.decisions import Decisions
from swiftsage.evaluate.episode import (
    EnvView,
    EpisodeSpec,
    StepRequest,
    ground_go_to,
    start_episode,
    take_step,
)
from swiftsage.evaluate.progress import EvalProgress
from swiftsage.evaluate.records import (
    EpisodeKey,
    EpisodeLog,
    EpisodeRecord,
    StepLog,
    TrialRecord,
    final_score,
)
from swiftsage.llm.errors import BudgetExceeded
from swiftsage.tasks import get_task

log = logging.getLogger(__name__)


class Proposer(Protocol):
    def propose(self, contexts: Sequence[str], k: int | None = None) -> list[list[str]]: ...


@dataclass(frozen=True)
class EvalSettings:
    """How episodes are run: ``eval/`` with the agent's own limits applied
    (``swiftsage.evaluate.session.eval_settings``)."""

    simplifications: str
    step_limit: int
    resolve_ambiguity: bool
    go_to_as_teleport: bool
    batch_swift: bool
    swift_candidates: int
    step_limits: Mapping[str, int]  # per task, over step_limit
    limit_moves: bool  # the simulator's move counter is held to the limit too

    def limit_for(self, task_id: str) -> int:
        """The step limit of ``task_id``'s episodes: its own, else the protocol's."""
        return self.step_limits.get(task_id, self.step_limit)

    def move_limit_for(self, task_id: str) -> int:
        """The simulator's move limit: the step limit, or none (``sys.maxsize``)."""
        return self.limit_for(task_id) if self.limit_moves else sys.maxsize


@dataclass
class RunSummary:
    planned: int = 0
    skipped: int = 0
    finished: int = 0
    errors: int = 0
    stopped: str | None = None  # why the run stopped early (a budget), if it did
    seconds: float = 0.0
    steps: int = 0
    tokens: int = 0  # LLM tokens of the episodes played in this run
    # where the time went (seconds): simulator steps and loads (valid-action lists
    # included), valid-action lists alone, Swift's batched proposals, agents' own work
    # (Sage's LLM calls included; summed over episodes, which overlap)
    timings: dict[str, float] = field(
        default_factory=lambda: {"simulator": 0.0, "valid_actions": 0.0, "swift": 0.0,
                                 "agent": 0.0}
    )  # fmt: skip


@dataclass
class _Episode:
    task_id: str
    variation: int
    agent: Agent
    view: EnvView | None = None
    decision: Decision | None = None
    executed: str = ""
    steps: list[StepLog] = field(default_factory=list)
    started: float = field(default_factory=time.perf_counter)
    trials: list[TrialRecord] = field(default_factory=list)  # finished trials (retrying agents)
    trial_start: int = 0  # index in ``steps`` where the current trial began
    candidates: tuple[str, ...] = ()  # Swift's ranked candidates for the pending decision
    end_reason: str | None = None  # why the agent ended the current trial, if it did
    end_calls: tuple[dict, ...] = ()  # the LLM calls of the decision that ended it


@dataclass(frozen=True)
class _Closed:
    """A trial's end as the agent saw it: another trial (``again``) or the episode's end."""

    again: Retry | None


class Evaluator:
    """Runs ``(task_id, variation)`` episodes of one agent and appends them to the log.

    One episode per pool slot is in flight. An episode alternates between the simulator
    (a load or a step in its slot) and its agent (``act``, or ``retry`` at a trial's end,
    on a thread of :class:`Decisions`), so while one waits on its LLM the others step.
    """

    def __init__(
        self,
        pool: EnvPool,
        make_agent: Callable[[], Agent],
        *,
        agent_name: str,
        config_hash: str,
        episode_log: EpisodeLog,
        settings: EvalSettings,
        policy: Proposer | None = None,
        on_episode: Callable[[EpisodeRecord], None] | None = None,
        progress: bool = True,
        done: Mapping[EpisodeKey, EpisodeRecord] | None = None,
    ) -> None:
        self.pool = pool
        self.make_agent = make_agent
        self.agent_name = agent_name
        self.config_hash = config_hash
        self.log = episode_log
        self.settings = settings
        self.policy = policy
        self.on_episode = on_episode
        self.progress = progress
        self._done = done  # finished episodes known elsewhere (other shards); else the log's
        probe = make_agent()
        self._want_valid = probe.needs_valid_actions
        self._want_gold = probe.needs_gold_path

    def run(self, episodes: Sequence[tuple[str, int]]) -> RunSummary:
        summary = RunSummary(planned=len(episodes))
        start = time.perf_counter()
        done = self.log.finished() if self._done is None else self._done
        todo = deque(e for e in episodes if (*e, self.agent_name, self.config_hash) not in done)
        summary.skipped = summary.planned - len(todo)
        scores = [done[k].score for k in done if k[2:] == (self.agent_name, self.config_hash)]
        bar = EvalProgress(total=summary.planned, done=summary.skipped, agent=self.agent_name,
                           enabled=self.progress)  # fmt: skip
        self._run = _RunState(summary, bar, scores, Decisions(self.pool.slots))
        running: dict[int, _Episode] = {}
        try:
            while todo or running:
                if summary.stopped is None:
                    self._start(todo, running)
                if not running:
                    break
                ready = self._advance(running)
                for index, job in self._run.decisions.collect():
                    self._decided(index, running.pop(index), job, running)
                if summary.stopped is None:
                    self._decide(ready, running)
                else:
                    for index, _ in ready:  # a stopped run lets its episodes go unrecorded
                        del running[index]
                bar.show(scores, summary.errors)
        finally:
            self._run.decisions.close()
            bar.show(scores, summary.errors, force=True)
            bar.close()
        summary.seconds = time.perf_counter() - start
        return summary

    # -- the loop's phases -------------------------------------------------------------

    def _start(self, todo: deque, running: dict[int, _Episode]) -> None:
        for index in self.pool.idle():
            if index in running or not todo:
                continue
            task_id, variation = todo.popleft()
            running[index] = _Episode(task_id, variation, self.make_agent())
            self._load(index, running[index])

    def _load(self, index: int, episode: _Episode) -> None:
        spec = EpisodeSpec(
            episode.task_id,
            episode.variation,
            self.settings.simplifications,
            self.settings.move_limit_for(episode.task_id),
            gold_path=self._want_gold,
            want_valid=self._want_valid,
        )
        self.pool.submit(index, (episode.task_id, episode.variation), start_episode, spec)

    def _wait(self) -> list:
        """Simulator results that came back (or with ``batch_swift``, all in flight, so
        that Swift sees every stepping episode's context in one pass); returns early, maybe
        empty-handed, when a decision finishes."""
        decisions = self._run.decisions
        if not self.pool.busy():
            if decisions.in_flight:
                decisions.wait()
            return []
        finished = self.pool.gather(wake=decisions.wake if decisions.in_flight else None)
        while finished and self.settings.batch_swift and self.pool.busy():
            finished += self.pool.gather()
        return finished

    def _advance(self, running: dict[int, _Episode]) -> list[tuple[int, _Episode]]:
        """Take in the simulator results; return the episodes ready for a decision."""
        summary = self._run.summary
        ready = []
        for index, result in self._wait():
            episode = running[index]
            if not result.ok:
                self._finish(running.pop(index), error=result.error)
                continue
            view = result.value
            summary.timings["simulator"] += view.simulator_s
            summary.timings["valid_actions"] += view.valid_s
            if episode.view is None:
                task = get_task(episode.task_id)
                info = EpisodeInfo(
                    task,
                    episode.variation,
                    view.task_description,
                    episode_seed(task, episode.variation),
                )
                try:
                    episode.agent.reset(info, view)
                except Exception:
                    self._finish(running.pop(index), error=traceback.format_exc(limit=6))
                    continue
            else:
                episode.steps.append(_step_log(episode, view))
                summary.steps += 1
            episode.view = view
            trial_steps = len(episode.steps) - episode.trial_start
            if not view.done and trial_steps < self.settings.limit_for(episode.task_id):
                ready.append((index, episode))
            else:
                self._end_trial(index, running.pop(index), running)
        return ready

    def _end_trial(self, index: int, episode: _Episode, running: dict[int, _Episode]) -> None:
        """The trial is over: ask a retrying agent for another trial, or finish."""
        if getattr(episode.agent, "retry", None) is None:
            self._finish(episode)
        elif self._run.summary.stopped is None:
            running[index] = episode
            self._run.decisions.submit(index, self._close_trial, episode)

    def _close_trial(self, episode: _Episode) -> _Closed:
        """(On a decision thread.) A retrying agent's verdict on the trial that ended."""
        steps = episode.steps[episode.trial_start :]
        score = final_score([s.score for s in steps])
        again = episode.agent.retry(score)
        calls, info = (again.llm_calls, dict(again.info)) if again else ((), {})
        if episode.end_reason is not None:
            info["end_episode"] = episode.end_reason
        calls = (*episode.end_calls, *calls)
        episode.trials.append(TrialRecord(score, len(steps), calls, info))
        episode.end_reason, episode.end_calls = None, ()
        return _Closed(again)

    def _decide(self, ready: list[tuple[int, _Episode]], running: dict[int, _Episode]) -> None:
        """Observe, rank every Swift context in one batch, then hand out the ``act`` calls."""
        contexts = {}
        for index, episode in list(ready):
            try:
                context = episode.agent.observe(episode.view)
            except Exception:
                self._finish(running.pop(index), error=traceback.format_exc(limit=6))
                ready.remove((index, episode))
                continue
            if context is not None:
                contexts[index] = context
        start = time.perf_counter()
        candidates = self._propose(contexts)
        self._run.summary.timings["swift"] += time.perf_counter() - start
        for index, episode in ready:
            episode.candidates = tuple(candidates.get(index) or ())
            self._run.decisions.submit(index, _timed_act, episode, candidates.get(index))

    def _decided(self, index: int, episode: _Episode, job: Future, running: dict) -> None:
        """A decision thread came back: step, reload for another trial, or finish."""
        summary = self._run.summary
        try:
            outcome = job.result()
        except BudgetExceeded as err:
            if summary.stopped is None:
                summary.stopped = str(err)
                log.warning("stopping: %s (finished episodes are saved; rerun to resume)", err)
            self._finish(episode, error=f"BudgetExceeded: {err}")  # retried by a rerun
            return
        except Exception:
            self._finish(episode, error=_format(job.exception()))
            return
        if isinstance(outcome, _Closed):
            if outcome.again is None:
                self._finish(episode)
            elif summary.stopped is None:
                episode.trial_start, episode.view = len(episode.steps), None
                running[index] = episode
                self._load(index, episode)
            return
        decision, seconds = outcome
        summary.timings["agent"] += seconds
        if summary.stopped is not None:
            return
        if decision.end_episode is not None:
            episode.end_reason, episode.end_calls = decision.end_episode, decision.llm_calls
            self._end_trial(index, episode, running)
            return
        episode.decision = decision
        episode.executed = (
            ground_go_to(decision.action, episode.view)
            if self.settings.go_to_as_teleport
            else decision.action
        )
        request = StepRequest(
            episode.executed, self.settings.resolve_ambiguity, want_valid=self._want_valid
        )
        running[index] = episode
        self.pool.submit(index, (episode.task_id, episode.variation), take_step, request)

    def _propose(self, contexts: dict[int, str]) -> dict[int, list[str]]:
        if not contexts:
            return {}
        if self.policy is None:
            raise RuntimeError("an agent asked for Swift candidates but no policy is loaded")
        ranked = self.policy.propose(list(contexts.values()), self.settings.swift_candidates)
        return dict(zip(contexts, ranked, strict=True))

    def _finish(self, episode: _Episode, *, error: str | None = None) -> None:
        summary = self._run.summary
        scores_seen = [s.score for s in episode.steps]
        trial_scores = [t.score for t in episode.trials]
        record = EpisodeRecord(
            task_id=episode.task_id,
            variation=episode.variation,
            agent=self.agent_name,
            config_hash=self.config_hash,
            status="error" if error else "finished",
            score=max(trial_scores) if trial_scores else final_score(scores_seen),
            steps=tuple(episode.steps),
            error=error,
            seconds=time.perf_counter() - episode.started,
            trials=tuple(episode.trials),
            end_reason=None if episode.trials else episode.end_reason,
            end_calls=() if episode.trials else tuple(episode.end_calls),
        )
        self.log.append(record)
        if error:
            summary.errors += 1
            log.warning(
                "episode %s/%s failed (retried on the next run): %s",
                episode.task_id,
                episode.variation,
                error.strip().splitlines()[-1],
            )
        else:
            summary.finished += 1
            summary.tokens += record.tokens
            self._run.scores.append(record.score)
        if self.on_episode is not None:
            self.on_episode(record)
        self._run.bar.episode_done()


@dataclass
class _RunState:
    """What one :meth:`Evaluator.run` call accumulates."""

    summary: RunSummary
    bar: EvalProgress
    scores: list[int]
    decisions: Decisions


def _timed_act(episode: _Episode, candidates: list[str] | None) -> tuple[Decision, float]:
    """(On a decision thread.) The agent's decision and the seconds it took."""
    start = time.perf_counter()
    decision = episode.agent.act(episode.view, candidates)
    return decision, time.perf_counter() - start


def _format(err: BaseException | None) -> str:
    """An exception raised on a decision thread, as the loop would have printed it."""
    return "".join(traceback.format_exception(err, limit=6))


def _step_log(episode: _Episode, view: EnvView) -> StepLog:
    decision = episode.decision
    return StepLog(
        action=decision.action,
        executed=episode.executed,
        observation=view.observation,
        score=view.score,
        reward=view.step.reward if view.step else 0,
        module=decision.module,
        llm_calls=tuple(decision.llm_calls),
        info={**decision.info, **_ambiguity(view)},
        candidates=episode.candidates,
    )


def _ambiguity(view: EnvView) -> dict[str, str]:
    """The simulator's "Ambiguous request" prompt and the answer sent, when there was one."""
    step = view.step
    if step is None or step.ambiguity is None:
        return {}
    return {"ambiguity": step.ambiguity, "ambiguity_choice": step.ambiguity_choice or ""}
