"""Rule level: every released rule and composed decision vs ours under ``original``, on
real states recorded along the oracle's gold paths, with perturbed actions.

Functions of the released modules are called as they are; rules written inline in the
released loops (the focus gate, the forcing flags, the buffer's steps, the grounding
answer's parser, the baselines' loop stop) are cut out of the released source by their
first and last lines and run as they stand (:func:`inline`).
"""

from __future__ import annotations

import argparse
import copy
import random
import textwrap
import time
import types
from collections import defaultdict
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

from common import compose_run
from released_code import Released, SageCalled
from released_script import actions_for, perturbed, rooms_of, sage_actions, seeded
from swiftsage.agents.base import EpisodeInfo
from swiftsage.env import open_pool
from swiftsage.env.episode import EpisodeSpec, StepRequest, start_episode, take_step
from swiftsage.env.view import EnvView
from swiftsage.rules import buffer as buf
from swiftsage.rules.history import HistoryEntry, clean_history
from swiftsage.rules.look import clean_look
from swiftsage.rules.repair import try_to_replace
from swiftsage.rules.switching import (
    History,
    arbitrate,
    gate_focus,
    is_failure,
    repair,
    required_focuses,
)
from swiftsage.rules.valid import filter_valid_actions
from swiftsage.rules.world import current_room, focus_targets
from swiftsage.tasks import get_task

REJECTED = "No known action matches that input."


@dataclass
class State:
    """One recorded state before a gold action, with the gold path so far."""

    task_id: str
    variation: int
    view: EnvView
    gold: str
    history: list[tuple[str, str, float, float, str | None]]  # action, obs, score, reward, room


def sampled(length: int, count: int) -> set[int]:
    """``count`` indices spread evenly over ``range(length)`` (all of them when fewer)."""
    if length <= count:
        return set(range(length))
    return {round(i * (length - 1) / (count - 1)) for i in range(count)} if count > 1 else {0}


def record_states(session: Any, job: tuple[str, int, int]) -> list[State]:
    """Up to ``per_path`` states spread along one gold path (a pool job); the valid list is
    computed only there. The path ends where the simulator rejects a gold action."""
    task_id, variation, per_path = job
    spec = EpisodeSpec(task_id, variation, "easy", 10_000, gold_path=True)
    view = start_episode(session, spec)
    gold = list(view.gold_actions or ())
    keep = sampled(len(gold), per_path)
    view = replace(view, gold_actions=None)
    states, history = [], []
    for index, action in enumerate(gold):
        if index in keep:
            states.append(State(task_id, variation, view, action, list(history)))
        room = current_room(view.look)
        before = view.score
        view = take_step(session, StepRequest(action, want_valid=index + 1 in keep))
        if view.observation == REJECTED or view.done:
            break
        history.append(
            (action, view.observation, view.score / 100, (view.score - before) / 100, room)
        )
    return states


def test_variations(session: Any, job: tuple[str, int]) -> tuple[list[int], int]:
    """The first test variations of a task, and its released task number."""
    from released_code import released_task_numbers

    task_id, count = job
    session.load(get_task(task_id), 0, simplifications="easy")
    return session.split_variations("test")[:count], released_task_numbers(session)[task_id]


class FakeEnv:
    """What the released rule functions read of ``env``: the valid list, the inventory."""

    def __init__(self, view: EnvView) -> None:
        self.view = view

    def getValidActionObjectCombinations(self) -> list[str]:
        return list(self.view.valid_actions or ())

    def inventory(self) -> str:
        return self.view.inventory


class Log:
    def __init__(self) -> None:
        self.messages: list[str] = []

    def info(self, message: Any) -> None:
        self.messages.append(str(message))

    warning = debug = info


@dataclass
class Tally:
    cases: int = 0
    agree: int = 0
    classes: dict[str, tuple[int, str]] = field(default_factory=dict)

    def add(self, same: bool, kind: str = "", example: str = "") -> None:
        self.cases += 1
        self.agree += same
        if not same:
            count, first = self.classes.get(kind, (0, example))
            self.classes[kind] = (count + 1, first)


# -- the released inline rules -------------------------------------------------------------


def _block(lines: list[str], first: str, last: str, extra: int = 0) -> str:
    start = next(i for i, line in enumerate(lines) if first in line)
    end = next(i for i in range(start, len(lines)) if last in lines[i]) + extra
    return textwrap.dedent("\n".join(lines[start : end + 1]))


def _condition(lines: list[str], marker: str) -> str:
    line = next(line for line in lines if marker in line).strip()
    return line.removeprefix("if ").removesuffix(":").strip()


def inline(rel: Released) -> dict[str, Callable[..., Any]]:
    """The inline rules of the released loops as functions (their code as it stands)."""
    loop = (rel.path / "eval_agent_fast_slow.py").read_text().splitlines()
    react = (rel.path / "baselines" / "eval_agent_react.py").read_text().splitlines()
    utils = (rel.path / "eval_utils.py").read_text().splitlines()
    ns: dict[str, Any] = {
        "formalize_action": rel.data_utils.formalize_action,
        "recover_action": rel.data_utils.recover_action,
        "rooms": rel.eval_utils.rooms,
        "clean_obj_name": rel.eval_utils.clean_obj_name,
    }
    force = _block(loop, "force_system_2 = False", 'logger.info("Force to do force_system_1")')
    gate = _block(loop, 'if action.startswith("focus on") and focus_on_done:', "so skip [", 1)
    guess = _block(
        loop, "action_candidate_v2 = obs_buffer[action_ind]", "action_candidate_v2 = None if"
    )
    trials = _block(loop, "action_trials = [action_candidate]", "action_trials.sort(")
    wait = _block(loop, 'if step > 3 and recent_actions[-1] == "wait"', 'action = "wait"')
    parse = _block(
        utils, "def post_process(response_next_actions):", "return real_action_list, guess_obs_list"
    )
    code = f"""
def force(no_action_done, failed_messages, system_2_focused, system_1_focused_trial,
          consecutive_system2, logger):
{textwrap.indent(force, "    ")}
    return force_system_1, force_system_2

def gate(action, focus_on_done, consecutive_system2, system_2_focused,
         system_1_focused_trial, to_focus, logger, useful_focus_on=()):
    allowed = False
    for _once in range(1):
{textwrap.indent(gate, "        ")}
        allowed = True
    return allowed, system_2_focused, system_1_focused_trial

def waits(step, recent_actions, recent_looks_flatten):
    action = None
{textwrap.indent(wait, "    ")}
    return action == "wait"

def stagnates(score, recent_reward):
    return {_condition(loop, "if score < 0 or (len(recent_reward)>=100")}

def guessed(obs_buffer, action_ind, action_candidate):
{textwrap.indent(guess, "    ")}
    return action_candidate_v2

def trials(action_candidate, action_candidate_v2):
{textwrap.indent(trials, "    ")}
    return [t for t in action_trials if t]

def stops(buffer_overall_trail, action_candidate):
    return {_condition(loop, "if buffer_overall_trail >= 2")}

def examined_room(action_candidate):
    return {_condition(loop, 'if action_candidate in ["examine " + r for r in rooms]')}

def loop_stop(recent_actions):
    return {_condition(react, "if len(recent_actions) >= 5 and len(set(")}

def parse(response_next_actions, logger):
{textwrap.indent(parse, "    ")}
    return post_process(response_next_actions)
"""
    exec(compile(code, "released inline rules", "exec"), ns)
    return ns


# -- ours -------------------------------------------------------------------------------


class Ours:
    """Our ``original`` presets' configs and the agents' validity tests."""

    def __init__(self) -> None:
        run = compose_run("agent=swiftsage", "switch=original", "prompt=sage_original")
        self.switch = run.switch.original
        self.prompt = run.prompt
        from swiftsage.sage.original import original_table

        self.table = original_table(run.prompt)  # the grounding prompt's table
        swift_only = compose_run("agent=swift_only", "agent/rules=swift_only_original")
        self.swift_only_agent = swift_only.agent

    def listed(self, state: State) -> list[str]:
        return filter_valid_actions(
            state.view.valid_actions or (), state.task_id, desc(state), self.switch.valid_filter
        )

    def valid(self, state: State, listed: list[str]) -> Callable[[str], bool]:
        """The SwiftSage agent's "∈ V" in this state (``agent.validity`` of the preset), as
        the agent itself builds it."""
        if not hasattr(self, "_swiftsage"):
            from swiftsage.agents.swiftsage import build_swiftsage

            run = compose_run("agent=swiftsage", "switch=original", "prompt=sage_original")
            self._swiftsage = build_swiftsage(
                _NoContexts(), _NoSage(), run.switch, run.agent.stop, validity=run.agent.validity
            )
        agent = self._swiftsage
        agent.view = state.view
        agent.state = types.SimpleNamespace(task_id=state.task_id, task=desc(state))
        return agent._in_v(listed)

    def first_pick(self, state: State, predictions: list[str], recorded: list[str]) -> str | None:
        """The Swift-only agent's decision (agent/rules=swift_only_original) on
        ``predictions`` after ``recorded`` actions (placeholder first)."""
        from swiftsage.agents.factory import agent_factory

        if not hasattr(self, "_make_swift_only"):
            self._make_swift_only = agent_factory(self.swift_only_agent, {}, _NoContexts())
        agent = self._make_swift_only()
        task = get_task(state.task_id)
        agent.reset(EpisodeInfo(task, state.variation, desc(state), 0), state.view)
        agent.recorded.actions = list(recorded)
        decision = agent.act(state.view, predictions)
        return None if decision.end_episode else str(decision.action)


class _NoSage:
    prompt = types.SimpleNamespace(select="unused")


class _NoContexts:
    def render(self, *_: Any, **__: Any) -> str:
        return ""


def desc(state: State) -> str:
    return state.view.task_description


# -- the comparisons --------------------------------------------------------------------


def probes(state: State, rng: random.Random, count: int) -> list[str]:
    """The gold action, perturbations of it and of other actions of this state."""
    rooms = rooms_of(state.view.look)
    pool = actions_for(state.view.look, state.view.inventory, rng)[: count * 2]
    listed = sorted(state.view.valid_actions or ())
    picks = rng.sample(listed, min(count, len(listed)))
    out = [state.gold, state.gold.upper(), f"{state.gold} in inventory"]
    out += [perturbed(state.gold, rng, rooms) for _ in range(3)]
    out += pool[:count] + picks + [perturbed(a, rng, rooms) for a in pool[count:] + picks]
    if state.gold.startswith("teleport to"):
        out.append(state.gold.replace("teleport to", "go to"))
    return list(dict.fromkeys(out))


def compare_state(
    rel: Released,
    ns: dict[str, Any],
    ours: Ours,
    state: State,
    tallies: defaultdict[str, Tally],
    numbers: dict[str, int],
) -> None:
    eu, view, sw = rel.eval_utils, state.view, ours.switch
    rng = seeded("rules", state.task_id, state.variation, len(state.history))
    num, task = numbers[state.task_id], desc(state)
    look, inventory = view.look, view.inventory
    env = FakeEnv(view)
    theirs_v = eu.getFilteredValidActions(env, look, task_id=num, task_desc=task)
    listed = ours.listed(state)
    tallies["B1 focus-filtered valid list"].add(
        set(theirs_v) == set(listed),
        "different list",
        f"{state.task_id}: released-only {sorted(set(theirs_v) - set(listed))[:3]}, "
        f"ours-only {sorted(set(listed) - set(theirs_v))[:3]}",
    )
    valid = ours.valid(state, listed)
    actions = probes(state, rng, 8)
    for action in actions:
        released = eu.try_to_replace(action, theirs_v, look, inventory)
        same_v = try_to_replace(
            action,
            theirs_v.__contains__,
            look,
            inventory,
            container_slice=sw.pick_up_container_slice,
        )
        tallies["try_to_replace, same V"].add(
            released == same_v, "different repair", f"{action!r}: {released!r} vs {same_v!r}"
        )
        mine = repair(action, valid, look, inventory, sw)
        ok_released, ok_mine = released in theirs_v, valid(mine)
        kind = "accept/reject flip" if ok_released != ok_mine else "different repair"
        tallies["try_to_replace + accept (as run)"].add(
            (released, ok_released) == (mine, ok_mine),
            kind,
            f"{state.task_id} {action!r}: released {released!r} "
            f"{'accepted' if ok_released else 'rejected'}, ours {mine!r} "
            f"{'accepted' if ok_mine else 'rejected'}",
        )
        tallies["D5 examine a room"].add(ns["examined_room"](action) == buf.examines_a_room(action))
        ranked = eu.rank_candidates_by_common_words(action, theirs_v)[:30] if action else []
        tallies["D11 same-verb candidates, same V"].add(
            ranked == buf.same_verb_candidates(action, sorted(theirs_v), 30),
            "different ranking",
            f"{action!r}",
        )
        for guess in (rng.choice(actions), state.view.observation, "None", action.upper()):
            theirs_g = ns["guessed"]([guess], 0, action)
            mine_g = buf.guessed_action(guess, action, ours.table.to_formal)
            tallies["D9 guessed observation as action"].add(
                theirs_g == mine_g,
                "different guess",
                f"{guess!r} for {action!r}: {theirs_g!r} vs {mine_g!r}",
            )
            tallies["D10 blind trials"].add(
                ns["trials"](action, theirs_g) == buf.blind_trials(action, mine_g)
            )
        for position in (0, 1, 2):
            tallies["D1 buffer stop"].add(
                ns["stops"](position, action)
                == buf.stops_before(
                    position, action, sw.buffer_tries_per_step, sw.focus_only_at_head
                )
            )
        formal = rel.data_utils.formalize_action(action)
        mine_f = ours.table.to_formal(action)
        tallies["formalize_action"].add(
            formal == mine_f, "different form", f"{action!r}: {formal!r} vs {mine_f!r}"
        )
    # the focus gate (B11) on focus actions
    targets = focus_targets(task)
    focuses = [a for a in actions if a.startswith("focus on")] or [f"focus on {state.gold}"]
    for action in focuses[:3]:
        for done, consecutive, sage_focused, attempts in _grid(
            (False, True), (0, 1), (False, True), (0, 1, 2)
        ):
            released_g = ns["gate"](
                action, done, consecutive, sage_focused, attempts, eu_to_focus(task), Log()
            )
            g = gate_focus(action, done, consecutive > 0, sage_focused, attempts, targets, sw)
            tallies["B11 focus gate"].add(
                released_g == (g.allowed, g.sage_focused, g.swift_attempts)
            )
    # the history rules on the gold path so far
    entries = [HistoryEntry("look around", "N/A", 0.0, 0.0, current_room(look))]
    entries += [HistoryEntry(a, o, s, r, loc) for a, o, s, r, loc in state.history]
    for scores in (None, [-1.0] * len(entries)):
        lists = [
            [e.action for e in entries],
            [e.observation for e in entries],
            [e.score for e in entries] if scores is None else list(scores),
            [e.reward for e in entries] if scores is None else list(scores),
            [e.location for e in entries],
        ]
        rewritten = copy.deepcopy(lists)
        theirs_h = eu.clean_history(*rewritten)
        cleaned = clean_history(entries, scores)
        kept = cleaned.kept_entries
        same = (
            theirs_h[0] == [e.action for e in kept]
            and theirs_h[1] == [e.observation for e in kept]
            and rewritten[0] == [e.action for e in cleaned.entries]
        )
        tallies["clean_history (kept and rewritten)"].add(
            same, "different history", f"{state.task_id} step {len(entries)}"
        )
    recorded = ["look around", *(h[0] for h in state.history)]
    counts = dict(sw.focus_target_counts)
    tallies["A4.3 focuses needed"].add(
        max(eu.focus_on_count[str(num)], task.count("focus"))
        == required_focuses(counts, state.task_id, task)
    )
    tallies["F1 loop stop"].add(ns["loop_stop"](recorded) == _loop_stop(recorded))
    tallies["is_action_failed"].add(
        eu.is_action_failed(view.observation)
        == is_failure(view.observation, sw.failure_exact, sw.failure_substrings)
    )
    for lite in (False, True):
        theirs_l = eu.clean_look(look, "lite" if lite else "not_lite")
        tallies["clean_look"].add(
            theirs_l == clean_look(look, ours.prompt.original.look, lite=lite)
        )
    _compare_arbitration(rel, ours, state, tallies, num, theirs_v, valid, actions, rng)
    _compare_first_pick(rel, ours, state, tallies, recorded, actions, rng)
    _compare_parse(rel, ns, ours, state, tallies)


def eu_to_focus(task: str) -> list[str]:
    """The released loop's ``to_focus`` (its own regex, eval_agent_fast_slow.py)."""
    import re

    pattern = r"focus on\s+(\b\w+\b(\s+\b\w+\b)*)"
    return [m[0].replace("the ", " ").strip() for m in re.findall(pattern, task)]


def _loop_stop(recorded: list[str]) -> bool:
    from swiftsage.baselines.original import loop_detected

    return loop_detected(recorded, 5, 2)


def _grid(*axes: tuple[Any, ...]) -> list[tuple[Any, ...]]:
    import itertools

    return list(itertools.product(*axes))


def _released_arbitration(
    rel: Released,
    beams: list[str],
    state: State,
    num: int,
    recent: list[str],
    rewards: list[float],
    step: int,
    last_sage: int,
    focus_done: bool,
    force1: bool,
    force2: bool,
) -> tuple[str, str | None]:
    eu = rel.eval_utils
    log = Log()

    def called(*args: Any, **_: Any) -> str:
        raise SageCalled(args[10])  # compose_prompt_to_plan(..., fast_action, version)

    eu.compose_prompt_to_plan = called
    n = len(recent)
    try:
        used, result = eu.findValidActionWithSystem2(
            beams,
            FakeEnv(state.view),
            num,
            desc(state),
            state.view.look,
            list(recent),
            list(rewards),
            ["N/A"] * n,
            [None] * n,
            {},
            [],
            {str(num): [["", ""]]},
            log,
            None,
            step,
            [-1, last_sage] if last_sage >= 0 else [-1],
            [],
            focus_done,
            force1,
            force2,
        )
    except SageCalled as call:
        return "sage", call.fast_action
    assert not used
    return ("swift" if "Using Fast System output." in log.messages else "fallback"), result


def _compare_arbitration(
    rel: Released,
    ours: Ours,
    state: State,
    tallies: Any,
    num: int,
    theirs_v: Any,
    valid: Callable[[str], bool],
    actions: list[str],
    rng: random.Random,
) -> None:
    sw = ours.switch
    recent = ["look around", *(h[0] for h in state.history)]
    rewards = [0.0, *(h[3] for h in state.history)]
    step = len(state.history)
    for _ in range(4):
        beams = rng.sample(actions, min(5, len(actions)))
        last_sage = max(-1, rng.choice([-1, step - 1, step - 3, step - 6]))
        focus_done = rng.random() < 0.2
        force1, force2 = rng.choice([(False, False), (False, False), (True, False), (False, True)])
        theirs = _released_arbitration(
            rel, beams, state, num, recent, rewards, step, last_sage, focus_done, force1, force2
        )
        from swiftsage.rules.switching import Forcing

        forcing = Forcing(force2, force1, None)
        history = History(step, last_sage, recent, rewards)
        choice = arbitrate(
            beams, history, focus_done, valid, state.view.look, state.view.inventory, forcing, sw
        )
        mine = (choice.source, choice.action)
        kind = "other module" if theirs[0] != mine[0] else "other action"
        inputs = (
            f"{state.task_id} step {step}, last Sage {last_sage}, focus done "
            f"{focus_done}, forced swift/sage {force1}/{force2}, beams {beams[:3]}"
        )
        tallies["arbitration (as run)"].add(
            theirs == mine, kind, f"{inputs}: released {theirs}, ours {mine}"
        )
        same_v = arbitrate(
            beams,
            history,
            focus_done,
            theirs_v.__contains__,
            state.view.look,
            state.view.inventory,
            forcing,
            sw,
        )
        tallies["arbitration, same V"].add(
            theirs == (same_v.source, same_v.action),
            "other decision",
            f"{inputs}: released {theirs}, ours {(same_v.source, same_v.action)}",
        )


def _compare_first_pick(
    rel: Released,
    ours: Ours,
    state: State,
    tallies: Any,
    recorded: list[str],
    actions: list[str],
    rng: random.Random,
) -> None:
    for _ in range(2):
        predictions = rng.sample(actions, min(5, len(actions)))
        theirs = rel.eval_utils.findValidActionNew(
            predictions, FakeEnv(state.view), state.view.look, list(recorded), None, Log()
        )
        mine = ours.first_pick(state, predictions, recorded)
        if mine is None:  # our loop stop ended the episode first
            continue
        kind = "different pick"
        words = set(predictions[0].split(" "))
        shared = [len(words & set(x.split(" "))) for x in (theirs, mine)]
        if len(theirs) == len(mine) and shared[0] == shared[1]:
            kind = "tie: equal length and shared words (set order)"
        tallies["baselines' first pick (findValidActionNew)"].add(
            theirs == mine,
            kind,
            f"{state.task_id} {predictions[:2]}: released {theirs!r}, ours {mine!r}",
        )


def _compare_parse(
    rel: Released, ns: dict[str, Any], ours: Ours, state: State, tallies: Any
) -> None:
    from swiftsage.sage.answers import parse_released

    text = sage_actions(state.view.look, state.view.inventory, state.view.score)
    lines = text.split("\n")
    for answer in (
        text,
        "\n".join([*lines, "Repeat the above until done."]),
        "\n".join([lines[0], "repeat twice", *lines[1:]]),
    ):
        try:
            theirs = ns["parse"](answer, Log())
        except Exception:  # the released parser raises on a leading repeat line
            theirs = ([], [])
        parsed = parse_released(answer, ours.table, ours.prompt.original.answer)
        mine = (
            parsed.actions,
            [p.observation if p.observation is not None else "None" for p in parsed.parsed],
        )
        # the released guesses may run past its actions (a repeat repeats three guesses
        # for two actions); the loop reads a guess only at its action's index
        core = (list(theirs[0]), list(theirs[1])[: len(theirs[0])])
        tallies["grounding answer parse (actions, guesses)"].add(
            core == mine, "different parse", f"{answer!r}: {core} vs {mine}"
        )


def _compare_counters(ns: dict[str, Any], ours: Ours, tallies: Any) -> None:
    """The rules of the loop's counters, on every combination of small values."""
    from swiftsage.rules.switching import force_flags, stagnated, waits_again

    sw = ours.switch
    for idle, failed, focused, attempts, consecutive in _grid(
        (0, 1, 2, 3), (0, 1, 2, 3), (False, True), (0, 1, 2), (0, 1, 2, 3)
    ):
        theirs = ns["force"](idle, ["x"] * failed, focused, attempts, consecutive, Log())
        f = force_flags(idle, failed, focused, attempts, consecutive, sw)
        tallies["B7 force flags"].add(
            theirs == (f.swift, f.sage),
            "different flags",
            f"idle {idle}, failed {failed}, sage focused {focused}, swift focus attempts "
            f"{attempts}, consecutive Sage {consecutive}: released {theirs}, ours "
            f"{(f.swift, f.sage)}",
        )
    for step, last, before, same_look in _grid(
        range(7), ("wait", "wait1", "look around"), ("wait", "open door"), (False, True)
    ):
        actions = ["look around", before, last]
        looks = ["a", "a" if same_look else "b"]
        tallies["B3 double wait"].add(
            ns["waits"](step, actions, looks) == waits_again(step, actions, looks)
        )
    for length in (50, 99, 100, 101, 150):
        for zeros in (10, 29, 30, 31, 60):
            rewards = [0.0] * length
            if zeros < length:
                rewards[length - zeros - 1] = 0.1
            tallies["B14 stagnation stop"].add(
                ns["stagnates"](0, rewards) == stagnated(rewards, 100, 30)
            )


def print_table(tallies: dict[str, Tally], states: int, seconds: float) -> None:
    print(f"\nRule level: {states:,} recorded states ({seconds:.0f} s)\n")
    print("| rule | cases | agree |\n|---|---:|---:|")
    for name, t in tallies.items():
        print(f"| {name} | {t.cases:,} | {100 * t.agree / max(t.cases, 1):.1f}% |")
    print("\nDifferences, one example per class:")
    for name, t in tallies.items():
        for kind, (count, example) in t.classes.items():
            print(f"- {name}: {kind} ({count:,}): {example}")


def rules(rel: Released, args: argparse.Namespace) -> None:
    start = time.perf_counter()
    ns, ours = inline(rel), Ours()
    env = compose_run().env
    tallies: defaultdict[str, Tally] = defaultdict(Tally)
    states = 0
    with open_pool(env, workers=args.workers, worlds_per_jvm=1) as pool:
        lookups = [(t, (t, args.variations)) for t in args.tasks]
        found = {r.key: r.value for r in pool.map_unordered(test_variations, lookups)}
        variations = {t: v for t, (v, _) in found.items()}
        numbers = {t: n for t, (_, n) in found.items()}
        jobs = [
            ((t, v), (t, v, args.states_per_path)) for t in args.tasks for v in variations[t] or ()
        ]
        for result in pool.map_unordered(record_states, jobs):
            if not result.ok:
                print(f"  gold path {result.key} failed: {result.error.strip().splitlines()[-1]}")
                continue
            for state in result.value:
                compare_state(rel, ns, ours, state, tallies, numbers)
                states += 1
            print(
                f"  {result.key[0]}/{result.key[1]}: {len(result.value)} states "
                f"({time.perf_counter() - start:.0f} s)",
                flush=True,
            )
    _compare_counters(ns, ours, tallies)
    print_table(dict(tallies), states, time.perf_counter() - start)
