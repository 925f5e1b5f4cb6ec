"""Validity on gold paths: membership in the valid-action list (old) vs the parser table (new).

    python benchmarks/validity.py [--variations 10] [--tasks 1-1 2-3 ...] [--workers 2]

Steps the gold path of the first ``--variations`` test variations of every task under
``easy`` and, in each state before a gold action, judges with both tests:

- the gold action, and the gold action in upper case (the simulator accepts both);
- probes the simulator rejects: the gold action with one object replaced by an object that
  exists elsewhere in the world, and a sample of valid-list entries that the simulator
  rejects (objects inside closed containers). The simulator's verdict on each probe comes
  from its own parser (``InputParser.parse``, which runs nothing); every probe it rejects
  is then also sent as a step, which must answer "No known action matches that input."
  (0 moves, nothing changes).

A gold action that the simulator itself rejects (a gold path made for a world that came
out differently, e.g. another pollination outcome in 10-1: an object the path names does
not exist, or an action the path expects to run asks which object was meant) is counted
apart and ends that gold path. It also times, per state, the valid list fetched in one
py4j reply (as before), the valid list fetched in pieces (now) and the parser table.
"""

from __future__ import annotations

import argparse
import random
import statistics
import time
from collections import Counter
from dataclasses import dataclass, field

from common import compose_run
from swiftsage.env import ScienceWorldSession, open_pool
from swiftsage.env.validity import ParserTable, simulator_text
from swiftsage.tasks import TASK_IDS, get_task

REJECTED = "No known action matches that input."
NOT_A_CHOICE = "Unknown action."  # the answer to anything but an option number
AMBIGUOUS = "Ambiguous request"


@dataclass
class Tally:
    """Counts of one kind of input: how many, and how many each test judged valid."""

    n: int = 0
    old: int = 0
    new: int = 0

    def add(self, old: bool, new: bool) -> None:
        self.n, self.old, self.new = self.n + 1, self.old + old, self.new + new

    def merge(self, other: Tally) -> None:
        self.n, self.old, self.new = self.n + other.n, self.old + other.old, self.new + other.new


@dataclass
class Measured:
    gold: Tally = field(default_factory=Tally)
    gold_upper: Tally = field(default_factory=Tally)
    wrong_object: Tally = field(default_factory=Tally)  # simulator-rejected probes
    listed_rejected: Tally = field(default_factory=Tally)  # simulator-rejected list entries
    listed_accepted: Tally = field(default_factory=Tally)  # simulator-accepted list entries
    gold_rejected: Tally = field(default_factory=Tally)  # gold actions the simulator rejects
    probes_accepted: int = 0  # wrong-object probes the simulator accepted (not counted)
    missed: list[str] = field(default_factory=list)  # gold actions the new test rejects
    one_reply_ms: list[float] = field(default_factory=list)
    pieces_ms: list[float] = field(default_factory=list)
    table_ms: list[float] = field(default_factory=list)


class SimulatorParser:
    """The simulator's own parser in the current state (nothing runs; ambiguity undone)."""

    def __init__(self, session: ScienceWorldSession) -> None:
        interface = session._server.agentInterface().get()
        self.parser = interface.inputParser()
        agent = interface.agent()
        room = agent.getContainer().get()
        self.args = (room, interface.universe(), agent, interface.objMonitor(),
                     interface.task().goalSequence(), room)  # fmt: skip

    def accepts(self, text: str) -> bool:
        parsed = self.parser.parse(text, *self.args)
        if str(parsed._3()).startswith(AMBIGUOUS):
            self.parser.clearAmbiguousState()
            return True
        return bool(parsed._1())


def valid_in_one_reply(session: ScienceWorldSession) -> list[str]:
    """The valid list as it was fetched before: one joined string in one py4j reply."""
    combos = session._call("getValidActionObjectCombinations")
    with session._jvm() as jvm:
        joined = str(jvm.java.lang.String.join("\n", combos))
    return joined.split("\n") if joined else []


def wrong_object(action: str, table: ParserTable, rng: random.Random) -> str | None:
    """``action`` with its first object replaced by one the parser cannot see here."""
    reading = next((r for r in table.readings(action) if r.referents and not r.trigger.oracle),
                   None)  # fmt: skip
    if reading is None:
        return None
    elsewhere = sorted(table.world_referents - table.referents)
    if not elsewhere:
        return None
    return simulator_text(action).replace(reading.referents[0], rng.choice(elsewhere), 1)


def confirm_rejected(session: ScienceWorldSession, probe: str) -> None:
    """Send ``probe`` to the simulator as a step: it must be refused (nothing runs)."""
    observation = str(session._call("step", probe))
    if observation != REJECTED:
        raise RuntimeError(f"probe {probe!r} was not rejected: {observation!r}")


def measure(session: ScienceWorldSession, job: tuple[str, int, int, int]) -> Measured:
    """One gold path: judge every gold action and its probes (a pool job)."""
    task_id, variation, listed_per_state, cost_every = job
    session.load(get_task(task_id), variation, simplifications="easy", gold_path=True)
    rng = random.Random(f"{task_id}:{variation}")
    out = Measured()
    for index, action in enumerate(session.gold_actions()):
        if index % cost_every == 0:
            start = time.perf_counter()
            valid_in_one_reply(session)
            out.one_reply_ms.append(1000 * (time.perf_counter() - start))
        start = time.perf_counter()
        valid = session.valid_actions()
        middle = time.perf_counter()
        table = session.parser_table()
        out.pieces_ms.append(1000 * (middle - start))
        out.table_ms.append(1000 * (time.perf_counter() - middle))
        listed = set(valid)
        simulator = None if table.choices else SimulatorParser(session)
        if simulator is not None and not simulator.accepts(action):
            out.gold_rejected.add(action in listed, table.accepts(action))
            confirm_rejected(session, action)
            break
        if simulator is None and not action.isdigit():  # an ambiguity the oracle did not meet
            out.gold_rejected.add(action in listed, table.accepts(action))
            observation = str(session._call("step", action))
            if not observation.startswith(NOT_A_CHOICE):
                raise RuntimeError(f"{action!r} answered an ambiguity with {observation!r}")
            break
        out.gold.add(action in listed, table.accepts(action))
        if not table.accepts(action):
            out.missed.append(f"{task_id}/{variation}: {action}")
        if simulator is not None:
            upper = action.upper()
            out.gold_upper.add(upper in listed, table.accepts(upper))
            probe = wrong_object(action, table, rng)
            if probe is not None and simulator.accepts(probe):
                out.probes_accepted += 1
            elif probe is not None:
                out.wrong_object.add(probe in listed, table.accepts(probe))
                confirm_rejected(session, probe)
            for entry in rng.sample(valid, min(listed_per_state, len(valid))):
                if simulator.accepts(entry):
                    out.listed_accepted.add(True, table.accepts(entry))
                else:
                    out.listed_rejected.add(True, table.accepts(entry))
                    confirm_rejected(session, entry)
        record = session.step(action, resolve_ambiguity=False)
        if record.observation == REJECTED:
            raise RuntimeError(f"{task_id}/{variation}: the simulator's parser accepted the "
                               f"gold action {action!r}, its step rejected it")  # fmt: skip
    return out


def test_variations(session: ScienceWorldSession, job: tuple[str, int]) -> list[int]:
    task_id, count = job
    session.load(get_task(task_id), 0, simplifications="easy")
    return session.split_variations("test")[:count]


def share(part: int, whole: int) -> str:
    return f"{100 * part / whole:6.2f} %" if whole else "     -  "


def ms(values: list[float]) -> str:
    values = sorted(values)
    p90 = values[int(0.9 * (len(values) - 1))]
    return f"{statistics.mean(values):6.1f} ms mean, {p90:6.1f} ms p90"


def summarize(results: list, args: argparse.Namespace, seconds: float) -> None:
    """Print the figures of the gold paths measured so far."""
    failed = [(r.key, r.error) for r in results if not r.ok]
    total, per_task = Measured(), {t: Tally() for t in args.tasks}
    for result in results:
        if not result.ok:
            continue
        m = result.value
        per_task[result.key[0]].merge(m.gold)
        for name in (
            "gold", "gold_upper", "wrong_object", "listed_rejected", "listed_accepted",
            "gold_rejected",
        ):  # fmt: skip
            getattr(total, name).merge(getattr(m, name))
        total.probes_accepted += m.probes_accepted
        total.missed += m.missed
        total.one_reply_ms += m.one_reply_ms
        total.pieces_ms += m.pieces_ms
        total.table_ms += m.table_ms
    paths = Counter(r.key[0] for r in results if r.ok)
    print(f"{sum(paths.values())} gold paths (up to {args.variations} test variations of "
          f"{len(paths)} tasks, easy), {total.gold.n:,} states, {seconds:.0f} s\n")  # fmt: skip
    print(f"{'input':50} {'count':>7}   {'old: in list':>12}   {'new: parser':>12}")
    rows = [
        ("gold actions, judged valid", total.gold, False),
        ("gold actions in upper case, judged valid", total.gold_upper, False),
        ("rejected: gold with a wrong object, judged invalid", total.wrong_object, True),
        ("rejected: listed entries, judged invalid", total.listed_rejected, True),
        ("accepted: listed entries, judged valid", total.listed_accepted, False),
        ("rejected: gold actions (path ends), judged invalid", total.gold_rejected, True),
    ]
    for label, tally, invert in rows:
        old, new = (tally.n - tally.old, tally.n - tally.new) if invert else (tally.old, tally.new)
        print(f"{label:50} {tally.n:7,}   {share(old, tally.n):>12}   {share(new, tally.n):>12}")
    print(f"\nwrong-object probes the simulator accepted (left out): {total.probes_accepted}")
    print(f"gold actions the new test rejects: {len(total.missed)}")
    for line in total.missed[:20]:
        print(f"  {line}")
    misses = Counter({t: tally.n - tally.old for t, tally in per_task.items()})
    print("gold actions not in the list, by task: " + ", ".join(
        f"{t} {n}/{per_task[t].n}" for t, n in misses.most_common() if n))  # fmt: skip
    if total.pieces_ms:
        print("\ncost per state:")
        print(f"  valid list, one py4j reply (before)   {ms(total.one_reply_ms)}")
        print(f"  valid list, in pieces (now)           {ms(total.pieces_ms)}")
        print(f"  parser table (the new test)           {ms(total.table_ms)}")
    if failed:
        print(f"\n{len(failed)} gold paths failed:")
        for key, error in failed:
            print(f"  {key}: {error.strip().splitlines()[-1]}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--variations", type=int, default=10, help="test variations per task")
    parser.add_argument("--tasks", nargs="*", default=list(TASK_IDS))
    parser.add_argument("--workers", type=int, help="simulator workers (env.num_workers)")
    parser.add_argument(
        "--listed-per-state",
        type=int,
        default=1,
        help="valid-list entries sampled per state for the simulator's verdict",
    )
    parser.add_argument(
        "--cost-every",
        type=int,
        default=10,
        help="time the one-reply valid list on every n-th state",
    )
    parser.add_argument("--report-every", type=int, default=30,
                        help="print the figures so far after this many gold paths")  # fmt: skip
    args = parser.parse_args()

    start = time.perf_counter()
    results = []
    with open_pool(compose_run().env, workers=args.workers, worlds_per_jvm=1) as pool:
        lookups = [(t, (t, args.variations)) for t in args.tasks]
        variations = {r.key: r.value for r in pool.map_unordered(test_variations, lookups)}
        jobs = [
            ((t, v), (t, v, args.listed_per_state, args.cost_every))
            for t in args.tasks
            for v in variations[t]
        ]  # the first variation of every task first, so interim figures cover every task
        jobs.sort(key=lambda job: (variations[job[0][0]].index(job[0][1]),
                                   -get_task(job[0][0]).oracle_length))  # fmt: skip
        for result in pool.map_unordered(measure, jobs):
            results.append(result)
            if len(results) % args.report_every == 0 and len(results) < len(jobs):
                print(f"--- after {len(results)} of {len(jobs)} gold paths ---", flush=True)
                summarize(results, args, time.perf_counter() - start)
                print(flush=True)
    summarize(results, args, time.perf_counter() - start)


if __name__ == "__main__":
    main()
