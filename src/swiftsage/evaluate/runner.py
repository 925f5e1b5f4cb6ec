"""The evaluation loop: episodes in parallel over the worker pool, Swift batched across them."""

from __future__ import annotations

import logging
import statistics
import sys
import time
import traceback
from collections import deque
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Protocol

from tqdm.auto import tqdm

from swiftsage.agents.base import Agent, Decision, EpisodeInfo
from swiftsage.env import EnvPool
from swiftsage.env.session import episode_seed
from swiftsage.evaluate.episode import (
    EnvView,
    EpisodeSpec,
    StepRequest,
    ground_go_to,
    start_episode,
    take_step,
)
from swiftsage.evaluate.records import (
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
    """How episodes are run (the paper: ``easy``, 300 steps for every agent)."""

    simplifications: str = "easy"
    step_limit: int = 300
    resolve_ambiguity: bool = True
    go_to_as_teleport: bool = True
    batch_swift: bool = True
    swift_candidates: int = 5
    step_limits: Mapping[str, int] = field(default_factory=dict)  # per task, over step_limit
    limit_moves: bool = True  # the simulator's move counter is held to the limit too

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
    # (Sage's LLM calls included)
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


class Evaluator:
    """Runs ``(task_id, variation)`` episodes of one agent and appends them to the log."""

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
        probe = make_agent()
        self._want_valid = probe.needs_valid_actions
        self._want_gold = probe.needs_gold_path

    def run(self, episodes: Sequence[tuple[str, int]]) -> RunSummary:
        summary = RunSummary(planned=len(episodes))
        start = time.perf_counter()
        done = self.log.finished()
        todo = deque(e for e in episodes if (*e, self.agent_name, self.config_hash) not in done)
        summary.skipped = summary.planned - len(todo)
        scores = [done[k].score for k in done if k[2:] == (self.agent_name, self.config_hash)]
        bar = tqdm(
            total=summary.planned,
            initial=summary.skipped,
            desc=f"evaluate {self.agent_name}",
            unit="ep",
            disable=not self.progress,
            dynamic_ncols=True,
        )
        running: dict[int, _Episode] = {}
        try:
            while todo or running:
                if summary.stopped is None:
                    self._start(todo, running)
                if not running:
                    break
                ready = self._advance(running, summary, bar, scores)
                if ready and summary.stopped is None:
                    self._decide(ready, running, summary, bar, scores)
                elif summary.stopped is not None:
                    for index, _ in ready:  # in-flight episodes have finished their step
                        del running[index]
        finally:
            bar.close()
        summary.seconds = time.perf_counter() - start
        return summary

    # -- the loop's three phases -----------------------------------------------------------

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

    def _advance(self, running, summary, bar, scores) -> list[tuple[int, _Episode]]:
        """Collect step results: those that came back, or with ``batch_swift`` all in flight,
        so that Swift sees every running episode's context in one pass."""
        finished = self.pool.gather()
        while self.settings.batch_swift and self.pool.busy():
            finished += self.pool.gather()
        ready = []
        for index, result in finished:
            episode = running[index]
            if not result.ok:
                self._finish(episode, summary, bar, scores, error=result.error)
                del running[index]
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
                    self._finish(episode, summary, bar, scores, error=traceback.format_exc(limit=6))
                    del running[index]
                    continue
            else:
                episode.steps.append(_step_log(episode, view))
                summary.steps += 1
            episode.view = view
            trial_steps = len(episode.steps) - episode.trial_start
            if not view.done and trial_steps < self.settings.limit_for(episode.task_id):
                ready.append((index, episode))
                continue
            self._end_trial(index, episode, running, summary, bar, scores)
        return ready

    def _end_trial(self, index: int, episode: _Episode, running, summary, bar, scores) -> None:
        """The trial is over: start the agent's next trial, or finish the episode."""
        try:
            if self._next_trial(index, episode):
                return
            self._finish(episode, summary, bar, scores)
        except BudgetExceeded as err:
            summary.stopped = str(err)
            log.warning("stopping: %s (finished episodes are saved; rerun to resume)", err)
            self._finish(episode, summary, bar, scores, error=f"BudgetExceeded: {err}")
        except Exception:
            self._finish(episode, summary, bar, scores, error=traceback.format_exc(limit=6))
        del running[index]

    def _next_trial(self, index: int, episode: _Episode) -> bool:
        """Close a retrying agent's trial; reload the episode when it asks for another."""
        retry = getattr(episode.agent, "retry", None)
        if retry is None:
            return False
        steps = episode.steps[episode.trial_start :]
        score = final_score([s.score for s in steps])
        again = retry(score)
        calls, info = (again.llm_calls, dict(again.info)) if again else ((), {})
        if episode.end_reason is not None:
            info["end_episode"] = episode.end_reason
        episode.trials.append(TrialRecord(score, len(steps), tuple(calls), info))
        if again is None:
            return False
        episode.trial_start, episode.view, episode.end_reason = len(episode.steps), None, None
        self._load(index, episode)
        return True

    def _decide(self, ready, running, summary, bar, scores) -> None:
        contexts = {}
        for index, episode in list(ready):
            try:
                context = episode.agent.observe(episode.view)
            except Exception:
                self._finish(episode, summary, bar, scores, error=traceback.format_exc(limit=6))
                del running[index]
                ready.remove((index, episode))
                continue
            if context is not None:
                contexts[index] = context
        start = time.perf_counter()
        candidates = self._propose(contexts)
        summary.timings["swift"] += time.perf_counter() - start
        for index, episode in ready:
            start = time.perf_counter()
            try:
                decision = episode.agent.act(episode.view, candidates.get(index))
            except BudgetExceeded as err:
                summary.stopped = str(err)
                log.warning("stopping: %s (finished episodes are saved; rerun to resume)", err)
                self._finish(episode, summary, bar, scores, error=f"BudgetExceeded: {err}")
                del running[index]
                continue
            except Exception:
                self._finish(episode, summary, bar, scores, error=traceback.format_exc(limit=6))
                del running[index]
                continue
            summary.timings["agent"] += time.perf_counter() - start
            episode.decision = decision
            episode.candidates = tuple(candidates.get(index, ()))
            if decision.end_episode is not None:
                episode.end_reason = decision.end_episode
                self._end_trial(index, episode, running, summary, bar, scores)
                continue
            episode.executed = (
                ground_go_to(decision.action, episode.view)
                if self.settings.go_to_as_teleport
                else decision.action
            )
            request = StepRequest(
                episode.executed, self.settings.resolve_ambiguity, want_valid=self._want_valid
            )
            self.pool.submit(index, (episode.task_id, episode.variation), take_step, request)

    def _propose(self, contexts: dict[int, str]) -> dict[int, list[str]]:
        if not contexts:
            return {}
        if self.policy is None:
            raise RuntimeError("an agent asked for Swift candidates but no policy is loaded")
        ranked = self.policy.propose(list(contexts.values()), self.settings.swift_candidates)
        return dict(zip(contexts, ranked, strict=True))

    def _finish(self, episode: _Episode, summary, bar, scores, *, error: str | None = None) -> None:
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
            scores.append(record.score)
        if self.on_episode is not None:
            self.on_episode(record)
        bar.update(1)
        bar.set_postfix(
            mean_score=f"{statistics.mean(scores):.1f}" if scores else "-",
            tokens=f"{summary.tokens:,}",
            errors=summary.errors,
            refresh=False,
        )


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
