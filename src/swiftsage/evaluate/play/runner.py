"""The evaluation loop: episodes in parallel over the worker pool, Swift batched across
them, agents' decisions (their LLM calls) overlapping on threads."""

from __future__ import annotations

import logging
import time
import traceback
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import Future
from dataclasses import dataclass, field
from typing import Protocol

from swiftsage.agents.base import Agent, Decision, EpisodeInfo, Retry
from swiftsage.env import EnvPool
from swiftsage.env.episode import EpisodeSpec, StepRequest, start_episode, take_step
from swiftsage.env.grounding import ground_go_to
from swiftsage.env.session import episode_seed
from swiftsage.env.view import EnvView
from swiftsage.evaluate.config import EvalSettings
from swiftsage.evaluate.play.decisions import Decisions
from swiftsage.evaluate.play.progress import EvalProgress
from swiftsage.evaluate.play.records import (
    EpisodeKey,
    EpisodeLog,
    EpisodeRecord,
    StepLog,
    TrialRecord,
    final_score,
    unfinished,
)
from swiftsage.llm.errors import BudgetExceeded
from swiftsage.swift.candidates import Candidates
from swiftsage.tasks import get_task

log = logging.getLogger(__name__)


class Proposer(Protocol):
    """What ranks Swift's contexts (:class:`~swiftsage.swift.policy.SwiftPolicy`)."""

    def rank(self, contexts: Sequence[str], k: int | None = None) -> list[Candidates]: ...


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

    @property
    def loaded(self) -> EnvView:
        """The latest view (there is one once the trial's load has come back)."""
        assert self.view is not None, "the episode's trial is not loaded yet"
        return self.view

    @property
    def wants_valid(self) -> bool:
        """Whether the agent reads the valid-action list (computed only when it does)."""
        return self.agent.needs_valid_actions

    @property
    def wants_gold(self) -> bool:
        """Whether the agent reads the episode's gold path (the oracle)."""
        return self.agent.needs_gold_path


@dataclass(frozen=True)
class _Closed:
    """A trial's end as the agent saw it: another trial (``again``) or the episode's end."""

    again: Retry | None


@dataclass
class _Run:
    """The state of one :meth:`Evaluator.run` call."""

    todo: deque[tuple[str, int]]  # episodes not started yet
    summary: RunSummary
    bar: EvalProgress
    scores: list[int]  # finished episodes' scores (earlier runs' too), for the bar's mean
    decisions: Decisions
    running: dict[int, _Episode] = field(default_factory=dict)  # by pool slot

    @property
    def stopped(self) -> bool:
        """Whether a budget stopped the run: no episode, step or trial starts any more."""
        return self.summary.stopped is not None

    def drop(self, index: int) -> None:
        """Let the episode in slot ``index`` go unrecorded (a stopped run; a rerun plays it)."""
        del self.running[index]

    def show(self, *, force: bool = False) -> None:
        self.bar.show(self.scores, self.summary.errors, force=force)

    def close(self) -> None:
        """Let go of the decision threads; show the last figures and close the bar."""
        self.decisions.close()
        self.show(force=True)
        self.bar.close()


class Evaluator:
    """Runs ``(task_id, variation)`` episodes of one agent and appends them to the log.

    One episode per pool slot is in flight. An episode alternates between the simulator
    (a load or a step in its slot) and its agent (``act``, or ``retry`` at a trial's end,
    on a thread of :class:`Decisions`), so while one waits on its LLM the others step.
    Each episode's agent says what its episodes need (``needs_valid_actions``,
    ``needs_gold_path``); an episode whose agent or simulator fails, in any phase, is
    recorded as an error and the others go on (:meth:`_fail`). ``pool`` may be None when
    every episode asked for is recorded already.
    """

    _run: _Run  # the run in progress (set by :meth:`run`)

    def __init__(
        self,
        pool: EnvPool | None,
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
        self._pool = pool  # None: every episode is recorded already (a rerun)
        self.make_agent = make_agent
        self.agent_name = agent_name
        self.config_hash = config_hash
        self.log = episode_log
        self.settings = settings
        self.policy = policy
        self.on_episode = on_episode
        self.progress = progress
        self._done = done  # finished episodes known elsewhere (other shards); else the log's

    def run(self, episodes: Sequence[tuple[str, int]]) -> RunSummary:
        start = time.perf_counter()
        run = self._run = self._plan(episodes)
        try:
            while run.todo or run.running:
                if not run.stopped:
                    self._start()
                if not run.running:
                    break
                ready = self._advance()
                for index, job in run.decisions.collect():
                    self._decided(index, job)
                self._decide(ready)
                run.show()
        finally:
            run.close()
        run.summary.seconds = time.perf_counter() - start
        return run.summary

    def _plan(self, episodes: Sequence[tuple[str, int]]) -> _Run:
        """The run's state: the episodes not finished yet, the finished ones' scores."""
        done = self.log.finished() if self._done is None else self._done
        ours = (self.agent_name, self.config_hash)
        todo = deque(unfinished(episodes, done, *ours))
        summary = RunSummary(planned=len(episodes), skipped=len(episodes) - len(todo))
        scores = [record.score for key, record in done.items() if key[2:] == ours]
        budget = sum(self.settings.limit_for(task) for task, _ in episodes)
        left = sum(self.settings.limit_for(task) for task, _ in todo)
        bar = EvalProgress(total_steps=budget, done_steps=budget - left, episodes=summary.planned,
                           done=summary.skipped, agent=self.agent_name,
                           enabled=self.progress)  # fmt: skip
        if todo and self._pool is None:
            raise ValueError(f"{len(todo)} episode(s) to play and no simulator pool")
        slots = 1 if self._pool is None else self._pool.slots
        return _Run(todo, summary, bar, scores, Decisions(slots))

    @property
    def pool(self) -> EnvPool:
        """The simulators the episodes play in."""
        if self._pool is None:
            raise ValueError("this evaluator has no simulator pool: every episode is recorded")
        return self._pool

    # -- the loop's phases -------------------------------------------------------------

    def _start(self) -> None:
        run = self._run
        for index in self.pool.idle():
            if index in run.running or not run.todo:
                continue
            task_id, variation = run.todo.popleft()
            run.running[index] = _Episode(task_id, variation, self.make_agent())
            self._load(index)

    def _load(self, index: int) -> None:
        episode = self._run.running[index]
        spec = EpisodeSpec(
            episode.task_id,
            episode.variation,
            self.settings.simplifications,
            self.settings.move_limit_for(episode.task_id),
            gold_path=episode.wants_gold,
            want_valid=episode.wants_valid,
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

    def _advance(self) -> list[int]:
        """Take in the simulator results; return the slots whose episode awaits a decision."""
        run = self._run
        ready = []
        for index, result in self._wait():
            episode = run.running[index]
            if result.error is not None:
                self._fail(index, result.error)
                continue
            view = result.value
            run.summary.timings["simulator"] += view.simulator_s
            run.summary.timings["valid_actions"] += view.valid_s
            if episode.view is None:
                if episode.trial_start == 0:
                    self.log.note_goal(episode.task_id, episode.variation, view.task_description)
                try:
                    episode.agent.reset(_info(episode, view), view)
                except Exception as err:
                    self._fail(index, err)
                    continue
            else:
                episode.steps.append(_step_log(episode, view))
                run.summary.steps += 1
                if len(episode.steps) <= self.settings.limit_for(episode.task_id):
                    run.bar.step()  # (a replaying agent's later trials are not budgeted)
            episode.view = view
            trial_steps = len(episode.steps) - episode.trial_start
            if not view.done and trial_steps < self.settings.limit_for(episode.task_id):
                ready.append(index)
            else:
                self._end_trial(index)
        return ready

    def _end_trial(self, index: int) -> None:
        """The trial is over: ask a retrying agent for another trial, or finish."""
        run = self._run
        episode = run.running[index]
        retry = getattr(episode.agent, "retry", None)  # agents playing several trials
        if retry is None:
            self._finish(index)
        elif run.stopped:
            run.drop(index)
        else:
            run.decisions.submit(index, _close_trial, episode, retry)

    def _decide(self, ready: list[int]) -> None:
        """Observe, rank every Swift context in one batch, then hand out the ``act`` calls
        (a stopped run lets the ready episodes go instead)."""
        run = self._run
        contexts = {}
        for index in ready:
            if run.stopped:
                break
            episode = run.running[index]
            try:
                context = episode.agent.observe(episode.loaded)
            except Exception as err:
                self._fail(index, err)
                continue
            if context is not None:
                contexts[index] = context
        ready = [index for index in ready if index in run.running]
        if run.stopped:
            for index in ready:
                run.drop(index)
            return
        start = time.perf_counter()
        candidates = self._propose(contexts)
        run.summary.timings["swift"] += time.perf_counter() - start
        for index in ready:
            episode = run.running[index]
            episode.candidates = tuple(candidates.get(index) or ())
            run.decisions.submit(index, _timed_act, episode, candidates.get(index))

    def _decided(self, index: int, job: Future) -> None:
        """A decision thread came back: step, reload for another trial, or finish."""
        run = self._run
        episode = run.running[index]
        try:
            outcome = job.result()
        except Exception as err:
            self._fail(index, err)
            return
        if isinstance(outcome, _Closed):
            if outcome.again is None:
                self._finish(index)
            elif run.stopped:
                run.drop(index)
            else:
                episode.trial_start, episode.view = len(episode.steps), None
                self._load(index)
            return
        decision, seconds = outcome
        run.summary.timings["agent"] += seconds
        if run.stopped:
            run.drop(index)
            return
        if decision.end_episode is not None:
            episode.end_reason, episode.end_calls = decision.end_episode, decision.llm_calls
            self._end_trial(index)
            return
        episode.decision = decision
        episode.executed = (
            ground_go_to(decision.action, episode.loaded)
            if self.settings.go_to_as_teleport
            else decision.action
        )
        request = StepRequest(
            episode.executed, self.settings.resolve_ambiguity, want_valid=episode.wants_valid
        )
        self.pool.submit(index, (episode.task_id, episode.variation), take_step, request)

    def _propose(self, contexts: dict[int, str]) -> dict[int, Candidates]:
        if not contexts:
            return {}
        if self.policy is None:
            raise RuntimeError("an agent asked for Swift candidates but no policy is loaded")
        ranked = self.policy.rank(list(contexts.values()), self.settings.swift_candidates)
        return dict(zip(contexts, ranked, strict=True))

    # -- an episode's end ----------------------------------------------------------------

    def _finish(self, index: int) -> None:
        """Record the episode in slot ``index`` as played out, and drop it."""
        record = self._record(index, error=None)
        summary = self._run.summary
        summary.finished += 1
        summary.tokens += record.tokens
        self._run.scores.append(record.score)
        self._announce(record)

    def _fail(self, index: int, failure: str | Exception) -> None:
        """Record the episode in slot ``index`` as an error (a rerun plays it again) and
        drop it; the other episodes go on. From every phase: the simulator's error text,
        or what the agent raised (an exhausted budget also stops the run: :meth:`_stop`)."""
        if isinstance(failure, BudgetExceeded):
            self._stop(failure)
            error = f"BudgetExceeded: {failure}"
        elif isinstance(failure, Exception):
            error = "".join(traceback.format_exception(failure, limit=6))
        else:
            error = failure
        record = self._record(index, error=error)
        self._run.summary.errors += 1
        log.warning(
            "episode %s/%s failed (retried on the next run): %s",
            record.task_id,
            record.variation,
            error.strip().splitlines()[-1],
        )
        self._announce(record)

    def _stop(self, err: BudgetExceeded) -> None:
        """The first exhausted budget stops the run: finished episodes stay saved, the
        running ones go unrecorded, and a rerun resumes."""
        summary = self._run.summary
        if summary.stopped is None:
            summary.stopped = str(err)
            log.warning("stopping: %s (finished episodes are saved; rerun to resume)", err)

    def _record(self, index: int, *, error: str | None) -> EpisodeRecord:
        """Drop the episode in slot ``index`` and append its record to the log."""
        episode = self._run.running.pop(index)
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
        return record

    def _announce(self, record: EpisodeRecord) -> None:
        if self.on_episode is not None:
            self.on_episode(record)
        limit = self.settings.limit_for(record.task_id)
        self._run.bar.episode_done(unplayed_steps=max(limit - len(record.steps), 0))


def _info(episode: _Episode, view: EnvView) -> EpisodeInfo:
    """What the agent is reset with for the episode ``view`` opens."""
    task = get_task(episode.task_id)
    seed = episode_seed(task, episode.variation)
    return EpisodeInfo(task, episode.variation, view.task_description, seed)


def _close_trial(episode: _Episode, retry: Callable[[int], Retry | None]) -> _Closed:
    """(On a decision thread.) A retrying agent's verdict on the trial that ended."""
    steps = episode.steps[episode.trial_start :]
    score = final_score([s.score for s in steps])
    again = retry(score)
    calls, info = (again.llm_calls, dict(again.info)) if again else ((), {})
    if episode.end_reason is not None:
        info["end_episode"] = episode.end_reason
    calls = (*episode.end_calls, *calls)
    episode.trials.append(TrialRecord(score, len(steps), calls, info))
    episode.end_reason, episode.end_calls = None, ()
    return _Closed(again)


def _timed_act(episode: _Episode, candidates: Candidates | None) -> tuple[Decision, float]:
    """(On a decision thread.) The agent's decision and the seconds it took."""
    start = time.perf_counter()
    decision = episode.agent.act(episode.loaded, candidates)
    return decision, time.perf_counter() - start


def _step_log(episode: _Episode, view: EnvView) -> StepLog:
    decision = episode.decision
    assert decision is not None, "a step follows a decision"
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
