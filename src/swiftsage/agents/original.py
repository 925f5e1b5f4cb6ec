"""SwiftSage as the released code runs it (``switch=original``; docs/released-code.md#a4, B, C8, D).

The released loop has iterations that send nothing to the simulator (Sage calls, vetoed
focuses, buffer entries removed unused) and buffer trials that it sends but does not record
[Q-25]. Here the loop is a generator, :meth:`OriginalSwiftSage._iterations`, that yields
what the evaluator must do next: rank a Swift input, or execute one action. ``observe`` and
``act`` drive it, so every action the simulator receives is one ``act``; a blind buffer
trial is such a step, flagged ``buffer_event: blind``, and when its observation is a failure
it stays out of the agent's own history, as in the released code. The rules themselves are
the pure functions of :mod:`swiftsage.rules`; the thresholds are ``switch.original`` and the
stop rules ``agent.stop``.
"""

from __future__ import annotations

from collections import defaultdict
from collections.abc import Callable, Generator, Sequence
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

from swiftsage.agents.base import Decision, EpisodeInfo
from swiftsage.agents.config import StopConfig, SwitchConfig
from swiftsage.agents.swiftsage import SwiftSageLoop, SwiftSageParts
from swiftsage.data.formats import visited_rooms
from swiftsage.env import LOOK_AROUND
from swiftsage.env.grounding import Validity, ground_go_to, is_valid, validity_info
from swiftsage.env.records import StepRecord
from swiftsage.env.view import EnvView
from swiftsage.errors import ConfigError
from swiftsage.rules import buffer as buf
from swiftsage.rules.history import HistoryEntry, clean_history
from swiftsage.rules.switching import (
    FOCUS,
    Arbitration,
    History,
    arbitrate,
    force_flags,
    gate_focus,
    is_failure,
    repair,
    required_focuses,
    stagnated,
    waits_again,
)  # fmt: skip
from swiftsage.rules.valid import filter_valid_actions
from swiftsage.rules.world import current_room, focus_targets
from swiftsage.sage.memory import SageState

if TYPE_CHECKING:
    from swiftsage.baselines.rerank import SentenceReranker
    from swiftsage.sage.sage import Sage
    from swiftsage.swift.context import ContextBuilder


def in_v(
    listed: Sequence[str], view: EnvView, keeps: Callable[[str], bool]
) -> Callable[[str], bool]:
    """The released code's "∈ V" under ``validity: accepted``: an action of the filtered
    list ``listed``, or one the simulator accepts whose listed spelling the filter kept; an
    accepted action the list spells no way is judged by the filter (``keeps``)."""
    members = set(listed)

    def valid(action: str) -> bool:
        if action in members:
            return True
        if not is_valid(action, view):
            return False
        spelled = view.canonical(ground_go_to(action, view))
        return spelled in members if spelled is not None else keeps(action)

    return valid


def _first_answer(view: EnvView) -> str:
    """The simulator's first answer to the step: its "Ambiguous request" prompt when it asked
    one (the released buffer judged a blind trial by it, EA:292-317, before answering 0)."""
    step = view.step
    return step.ambiguity if step is not None and step.ambiguity else view.observation


@dataclass
class _Swift:
    context: str


@dataclass
class _Send:
    decision: Decision


@dataclass
class _Episode:
    """The released code's per-episode state (A4.6)."""

    task_id: str
    task: str
    targets: list[str]
    focuses_needed: int
    entries: list[HistoryEntry] = field(default_factory=list)  # placeholder first
    records: list[StepRecord] = field(default_factory=list)  # the recorded steps
    looks: list[str] = field(default_factory=list)  # one per iteration
    room_looks: dict[str, str] = field(default_factory=dict)
    buffer: list[str] = field(default_factory=list)
    guesses: list[str | None] = field(default_factory=list)
    failed_counts: defaultdict[str, int] = field(default_factory=lambda: defaultdict(int))
    failed_messages: list[str] = field(default_factory=list)
    sage_steps: list[int] = field(default_factory=lambda: [-1])
    consecutive_sage: int = 0
    useful_focus: list[str] = field(default_factory=list)
    idle: int = 0  # iterations since the last recorded step (no_action_done)
    sage_focused: bool = False
    swift_focus_attempts: int = 0
    last_score: int = 0  # the simulator's score after the last recorded step

    @property
    def step(self) -> int:
        return len(self.records)

    @property
    def focus_done(self) -> bool:
        return len(self.useful_focus) >= self.focuses_needed


class OriginalSwiftSage(SwiftSageLoop):
    """The released code's SwiftSage (``switch=original``)."""

    @classmethod
    def from_parts(cls, parts: SwiftSageParts) -> OriginalSwiftSage:
        return cls(parts.contexts, parts.sage, parts.switch, parts.stop, parts.fallback_ranker,
                   validity=parts.validity)  # fmt: skip

    def __init__(self, contexts: ContextBuilder, sage: Sage, switch: SwitchConfig,
                 stop: StopConfig, fallback_ranker: SentenceReranker | None = None, *,
                 validity: Validity) -> None:  # fmt: skip
        if switch.original is None:
            raise ConfigError("the released SwiftSage needs switch=original (switch.original)")
        self.contexts = contexts
        self.sage = sage
        self.rules = switch.original
        self.validity = Validity(validity)
        self.stop = stop
        self.ranker = fallback_ranker
        if self.rules.reselect_candidates > 0 and not getattr(sage.prompt, "select", None):
            raise ConfigError(
                "switch.original.reselect_candidates needs a Sage prompt with a select "
                "template (prompt=sage_original), or set switch.original.reselect_candidates=0"
            )
        self._pending: _Swift | _Send | None = None
        self._calls: list[dict[str, Any]] = []
        self._info: dict[str, Any] = {}

    # -- the evaluator's protocol ------------------------------------------------------------

    def reset(self, episode: EpisodeInfo, view: EnvView) -> None:
        task = episode.task_description
        targets = focus_targets(task)
        counts = dict(self.rules.focus_target_counts)
        self.state = _Episode(episode.task.task_id, task, targets,
                              required_focuses(counts, episode.task.task_id, task))  # fmt: skip
        self.state.entries.append(
            HistoryEntry(LOOK_AROUND, "N/A", 0.0, 0.0, current_room(view.look))
        )
        self.view = view
        self._loop = self._iterations()
        self._pending = None

    def observe(self, view: EnvView) -> str | None:
        self.view = view
        request = next(self._loop) if self._pending is None else self._loop.send(view)
        self._pending = request
        return request.context if isinstance(request, _Swift) else None

    def act(self, view: EnvView, candidates: Sequence[str] | None) -> Decision:
        request = self._pending
        beams = list(candidates or ())
        while isinstance(request, _Swift):  # again without a step between: the same input
            request = self._loop.send(beams)
        self._pending = request
        assert request is not None  # act follows observe, which set a request
        return request.decision

    # -- the released loop ---------------------------------------------------------------------

    def _valid_list(self) -> list[str]:
        return filter_valid_actions(self.view.valid_actions or (), self.state.task_id,
                                    self.state.task, self.rules.valid_filter)  # fmt: skip

    def _filter_keeps(self, action: str) -> bool:
        """Whether the B1 filter would keep ``action`` had the list spelt it so."""
        return action in filter_valid_actions([action], self.state.task_id, self.state.task,
                                              self.rules.valid_filter)  # fmt: skip

    def _in_v(self, listed: list[str]) -> Callable[[str], bool]:
        """What "∈ V" means in this state: membership in the filtered list (``listed``, as
        released) or the simulator's parser over it (``accepted``, :func:`in_v`)."""
        if self.validity is Validity.listed:
            return frozenset(listed).__contains__
        return in_v(listed, self.view, self._filter_keeps)

    def _decision(self, action: str, module: str, **info: Any) -> Decision:
        merged = {**self._info, **info, **validity_info(self.validity)}
        calls, self._calls, self._info = tuple(self._calls), [], {}
        return Decision(action, module, calls, merged)

    def _end(self, reason: str) -> _Send:
        return _Send(replace(self._decision("", "swift"), end_episode=reason))

    def _iterations(self) -> Generator[_Swift | _Send, Any, None]:
        s, rules = self.state, self.rules
        while True:
            s.idle += 1
            if s.idle > self.stop.max_idle_iterations:
                yield self._end("idle")
                return
            listed = self._valid_list()
            valid = self._in_v(listed)
            room = current_room(self.view.look)
            s.room_looks[room or ""] = self.view.look
            s.looks.append(self.view.look)
            action, executed, module = None, False, "swift"
            if rules.double_wait and waits_again(s.step, [e.action for e in s.entries], s.looks):
                action, module = "wait", "swift"
                self._info["double_wait"] = True
            if action is None and s.buffer:
                found = yield from self._run_buffer(valid, listed, room)
                if found is not None:
                    action, executed, module = found, self._buffer_executed, "sage"
            if action is None:
                action = yield from self._swift_path(valid, listed)
                if action is None:
                    continue
            gate = gate_focus(action, s.focus_done, s.consecutive_sage > 0, s.sage_focused,
                              s.swift_focus_attempts, s.targets, rules)  # fmt: skip
            s.sage_focused, s.swift_focus_attempts = gate.sage_focused, gate.swift_attempts
            if not gate.allowed:
                self._info.setdefault("focus_skipped", []).append(action)
                continue
            view = self.view if executed else (yield _Send(self._decision(action, module)))
            self._record(action, view, room)
            rewards = [e.reward for e in s.entries]
            if stagnated(rewards, self.stop.min_entries, self.stop.zero_reward_window):
                yield self._end("stagnation")
                return
            if self.stop.max_steps is not None and s.step >= self.stop.max_steps:
                yield self._end("max_steps")
                return

    def _record(self, action: str, view: EnvView, room: str | None) -> None:
        """B12.3–B13: append the step (issued in ``room``) as it was sent, note a failure,
        count focuses."""
        s = self.state
        s.idle = 0
        if view.step is not None:
            action = view.step.action
        reward = (view.score - s.last_score) / 100
        s.last_score = view.score
        s.entries.append(HistoryEntry(action, view.observation, view.score / 100, reward, room))
        s.records.append(view.step or StepRecord(action, view.observation, 0, view.score,
                                                 view.done, view.moves, "", "", ""))  # fmt: skip
        if self._failed(view.observation):
            s.failed_messages.append(f"(in {room}) [{action}] --> {view.observation}")
        if reward > 0 and action.startswith(FOCUS):
            s.useful_focus.append(action)

    def _failed(self, observation: str) -> bool:
        return is_failure(observation, self.rules.failure_exact, self.rules.failure_substrings)

    # -- Swift, arbitration, Sage (B5–B10) ---------------------------------------------------

    def _swift_input(self) -> str:
        s = self.state
        cleaned = clean_history(s.entries)
        if self.rules.rewritten_history:  # the rewrite stays in the lists
            s.entries = list(cleaned.entries)
        entries = cleaned.kept_entries if self.rules.clean_history_for_swift else cleaned.entries
        places = visited_rooms([StepRecord("(start)", "", 0, 0, False, 0, "", "", ""),
                                *s.records], self.view.look)  # fmt: skip
        return self.contexts.render(s.task, s.step + 1, entries, self.view.look,
                                    self.view.inventory, places)  # fmt: skip

    def _swift_path(
        self, valid: Callable[[str], bool], listed: list[str]
    ) -> Generator[_Swift, Any, str | None]:
        s, rules = self.state, self.rules
        beams = yield _Swift(self._swift_input())
        self._info["candidates_valid"] = [valid(b) for b in beams]
        forcing = force_flags(s.idle, len(s.failed_messages), s.sage_focused,
                              s.swift_focus_attempts, s.consecutive_sage, rules)  # fmt: skip
        history = History(s.step, s.sage_steps[-1], [e.action for e in s.entries],
                          [e.reward for e in s.entries])  # fmt: skip
        choice = arbitrate(beams, history, s.focus_done, valid, self.view.look,
                           self.view.inventory, forcing, rules)  # fmt: skip
        if choice.source == "sage":
            if self._call_sage(choice, beams, valid, listed):
                return None
            action = self._fallback(beams, valid, listed)
            self._info["sbert_fallback"] = action
        else:
            action = choice.action
            if choice.source == "fallback":
                self._info["switch_reason"] = choice.reason
        s.consecutive_sage = 0
        if action is not None and not valid(action) and rules.invalid_swift_becomes_wait:
            self._info["became_wait"] = action
            s.buffer.append("wait")
            s.guesses.append("wait")
            return None
        return action

    def _call_sage(self, choice: Arbitration, beams: Sequence[str], valid: Callable[[str], bool],
                   listed: list[str]) -> bool:  # fmt: skip
        """B10.1 / C8: install Sage's buffer (``True``), or pick the SBERT fallback."""
        s = self.state
        state = SageState(
            s.task_id, s.task, tuple(s.records), self.view.look, self.view.inventory,
            locations=tuple(e.location for e in s.entries[1:]),
            room_looks=tuple((r, look) for r, look in s.room_looks.items() if r),
            failed_messages=tuple(s.failed_messages), swift_hint=choice.action,
            focused=tuple(s.useful_focus),
        )  # fmt: skip
        plan = self.sage.plan(state)
        grounding = self.sage.ground(state, plan)
        self._calls += [plan.usage.to_dict(), *(u.to_dict() for u in grounding.usage)]
        self._info.update(
            sage_call=True, switch_reason=choice.reason, reason=choice.reason, plan=plan.text,
            buffer_actions=list(grounding.actions), buffer=len(grounding.actions),
            dropped=len(grounding.dropped),
            sage_calls=self._info.get("sage_calls", 0) + 1,
        )  # fmt: skip
        if grounding.actions:
            s.buffer = list(grounding.actions)
            s.guesses = list(grounding.observations)
            s.failed_messages, s.failed_counts = [], defaultdict(int)
            s.sage_steps.append(s.step)
            s.consecutive_sage += 1
            return True
        return False

    def _fallback(
        self, beams: Sequence[str], valid: Callable[[str], bool], listed: list[str]
    ) -> str | None:
        """C8: the valid action most similar to the repaired first beam."""
        if not beams or not listed:
            return None
        if self.ranker is None:
            raise ConfigError(
                "switch.original needs a fallback model (agent.parts: fallback_ranker)"
            )
        query = repair(beams[0], valid, self.view.look, self.view.inventory, self.rules)
        return self.ranker.rank([query], listed)[0].action

    # -- the buffer (D) ------------------------------------------------------------------------

    def _run_buffer(self, valid: Callable[[str], bool], listed: list[str],
                    room: str | None) -> Generator[_Send, Any, str | None]:  # fmt: skip
        """D1–D12: at most two entries; the action to take, or ``None`` (buffer spent)."""
        s, rules = self.state, self.rules
        self._buffer_executed = False
        removed: list[int] = []
        position = 0
        for index, entry in enumerate(list(s.buffer)):
            if buf.stops_before(
                position, entry, rules.buffer_tries_per_step, rules.focus_only_at_head
            ):
                self._info["buffer_dropped"] = self._info.get("buffer_dropped", []) + s.buffer
                s.buffer, s.guesses = [], []
                return None
            position += 1
            if (entry.startswith(FOCUS) and s.focus_done) or buf.examines_a_room(entry):
                removed.append(index)
                continue
            action = repair(entry, valid, self.view.look, self.view.inventory, rules)
            if s.failed_counts[action] >= rules.max_action_failures:
                removed.append(index)
                continue
            if valid(action):
                return self._take(
                    index, removed, entry, action, "ran" if action == entry else "repaired"
                )
            guess = s.guesses[index] if index < len(s.guesses) else None
            formal = self.sage.table.to_formal
            guessed = (
                buf.guessed_action(guess, action, formal)
                if rules.guessed_observation_as_action
                else None
            )
            if guessed is not None and valid(guessed):
                return self._take(index, removed, entry, guessed, "guessed_observation")
            if rules.blind_trials:
                for trial in buf.blind_trials(action, guessed):
                    event = self._event(entry, trial, "blind")
                    view = yield _Send(self._decision(trial, "sage", **event))
                    self.view = view
                    answer = _first_answer(view)
                    if not self._failed(answer):
                        self._buffer_executed = True
                        return self._take(index, removed, entry, trial, None)
                    if trial == action:
                        s.failed_messages.append(f"(in {room}) [{trial}] --> {answer}")
                s.failed_counts[action] += 1
            picked = self._reselect(action, guess, valid, listed)
            if picked is not None:
                return self._take(index, removed, entry, picked, "llm_selected")
            removed.append(index)
        self._drop(removed)
        return None

    def _event(self, entry: str, action: str, event: str) -> dict[str, Any]:
        info: dict[str, Any] = {"buffer_event": event}
        if action != entry:
            info["buffer_from"] = entry
        return info

    def _take(self, index: int, removed: list[int], entry: str, action: str,
              event: str | None) -> str:  # fmt: skip
        s = self.state
        del s.buffer[index]
        if index < len(s.guesses):
            del s.guesses[index]
        self._drop(removed)
        if event is not None:
            self._info.update(self._event(entry, action, event))
        return action

    def _drop(self, removed: list[int]) -> None:
        s = self.state
        if removed:
            self._info["buffer_dropped"] = self._info.get("buffer_dropped", []) + [
                s.buffer[i] for i in removed
            ]
        s.buffer = [a for i, a in enumerate(s.buffer) if i not in removed]
        s.guesses = [g for i, g in enumerate(s.guesses) if i not in removed]

    def _reselect(self, action: str, guess: str | None, valid: Callable[[str], bool],
                  listed: list[str]) -> str | None:  # fmt: skip
        """D11: let the LLM choose among the same-verb valid actions (not for a focus)."""
        s, rules = self.state, self.rules
        if action.startswith(FOCUS) or rules.reselect_candidates <= 0:
            return None
        candidates = buf.same_verb_candidates(action, listed, rules.reselect_candidates)
        if not candidates:
            s.failed_counts[action] += 1
            return None
        if len(candidates) == 1:  # written back, then removed with the entry
            return candidates[0] if rules.reselect_single else None
        selection = self.sage.select_valid(action, candidates, guess, self.view.look,
                                           self.view.inventory)  # fmt: skip
        self._calls.append(selection.usage.to_dict())
        return (
            selection.action if selection.action is not None and valid(selection.action) else None
        )
