"""One ScienceWorld simulator (one JVM) with a fast, typed step API.

The ``scienceworld`` package's own ``ScienceWorldEnv.step`` computes the full valid-action
list on every step (25–190 ms, 3–10× the step itself) and offers no JVM options. This
session talks to the same jar through py4j directly: steps read score, completion and
moves only, look/inventory are captured before each action, and the valid-action list is
computed only when :meth:`ScienceWorldSession.valid_actions` is called, and so is the
parser's table for the validity test (:meth:`ScienceWorldSession.parser_table`).

One JVM can host several worlds: ``ScienceWorldSession(host=other)`` opens a second
simulator interface on ``other``'s JVM. The simulator's random generator is JVM-global
(``scala.util.Random``), so a deterministic session owns its own generator, seeded at each
load, and installs it in the JVM before each of its calls: an episode then draws the same
numbers whatever the other worlds of its JVM do between its steps.
"""

from __future__ import annotations

import logging
import re
import shutil
import subprocess
import zlib
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

from swiftsage.env.config import EnvConfig
from swiftsage.env.records import StepRecord
from swiftsage.env.validity import ParserTable, Trigger
from swiftsage.errors import ConfigError, SwiftsageError
from swiftsage.tasks import TaskSpec

log = logging.getLogger(__name__)
logging.getLogger("py4j").setLevel(logging.CRITICAL)  # lost JVMs are reported as SimulatorDied

AMBIGUITY_PREFIX = "Ambiguous request"
LOOK_AROUND = "look around"  # the free action: it shows the room and costs no move
# how long a failed call waits to see whether the JVM has exited (only on the error path)
JVM_EXIT_GRACE_S = 5.0
_ROOM_PATTERN = re.compile(r"This (?:room|outside location) is called the (.+?)\.")
SPLITS = ("train", "dev", "test")  # the simulator's variation splits
# The simulator's simplification labels (``easy`` is a preset of four of them).
SIMPLIFICATIONS = (
    "teleportAction",
    "noElectricalAction",
    "openContainers",
    "openDoors",
    "selfWateringFlowerPots",
)


class SimulatorError(SwiftsageError, RuntimeError):
    """The simulator could not be started or rejected a request."""


class SimulatorDied(SimulatorError):
    """The JVM behind a session went away; the session must be restarted."""


# Constant identity hash codes make the simulator's hash-ordered collections iterate in
# insertion order, so (with the random generator reseeded at every load) an episode no
# longer depends on what the JVM did before it.
DETERMINISTIC_JAVA_OPTS = ("-XX:+UnlockExperimentalVMOptions", "-XX:hashCode=2")
# What a deterministic session fixes; it keys the trajectory store, so gold replays made
# under other rules (or none) are never mixed with these.
DETERMINISTIC_RULES = "constant identity hashes, reseeded random, fresh search plans"


# Strings come back from the JVM in pieces of at most this many characters, joined by a
# character that py4j sends unescaped: py4j writes a reply through an 8,192-character
# buffer, and a reply longer than that waits ~40 ms for the client's delayed TCP ack.
_PIECE_CHARS = 8000
_JOIN = "\x1f"


@dataclass(frozen=True)
class JvmOptions:
    """How to launch the simulator's JVM.

    With ``deterministic`` every load of a (task, variation) gives the same world and the
    same gold path, whatever ran in that JVM before; stock ScienceWorld 1.2.3 draws them
    from JVM-global state, so they change from one load to the next. :func:`jvm_options`
    reads them from ``env/``.
    """

    java_opts: tuple[str, ...]
    quiet: bool  # drop the simulator's debug printing
    deterministic: bool
    jar_path: str | None = None

    def launch_opts(self) -> list[str]:
        extra = DETERMINISTIC_JAVA_OPTS if self.deterministic else ()
        return [*self.java_opts, *extra]


def jvm_options(env: EnvConfig) -> JvmOptions:
    """How ``env/`` launches a simulator's JVM."""
    return JvmOptions(tuple(env.java_opts), env.quiet, env.deterministic)


def episode_seed(task: TaskSpec, variation: int) -> int:
    """The random seed a deterministic session uses for ``variation`` of ``task``."""
    return zlib.crc32(f"{task.task_id}:{variation}".encode())


def validate_simplifications(spec: str, task: TaskSpec) -> str:
    """Check a simplification string for ``task`` and return it normalised.

    ``easy`` is expanded by the simulator only when it is the whole string; combined with
    other labels it leaves the simulator in an error state, so it is refused here.
    """
    labels = [label.strip() for label in spec.split(",") if label.strip()]
    if "easy" in labels and len(labels) > 1:
        raise ConfigError(
            f"simplifications {spec!r}: 'easy' must be used alone (it already means "
            "teleportAction,openDoors,selfWateringFlowerPots and, outside electrical tasks, "
            "noElectricalAction); list the individual labels instead"
        )
    unknown = [label for label in labels if label != "easy" and label not in SIMPLIFICATIONS]
    if unknown:
        raise ConfigError(
            f"unknown simplification(s) {unknown}; choose from 'easy' or "
            f"{', '.join(SIMPLIFICATIONS)}"
        )
    electrical = "power-component" in task.sw_name or "conductivity" in task.sw_name
    if electrical and "noElectricalAction" in labels:
        raise ConfigError(f"task {task.task_id} needs electrical actions: drop noElectricalAction")
    return ",".join(labels)


def room_of(look: str) -> str:
    """The room named in a ``look around`` text (empty when there is none)."""
    match = _ROOM_PATTERN.search(look)
    return match.group(1) if match else ""


@dataclass
class EpisodeState:
    """What the session tracks about the loaded episode."""

    task: TaskSpec
    variation: int
    simplifications: str
    step_limit: int
    gold_path: bool
    score: int = 0
    done: bool = False
    history: list[StepRecord] = field(default_factory=list)


class _SharedJvm:
    """What the worlds of one JVM share: the gateway, the random generator's slot, the
    oracle's search-plan cache, and which world's generator is installed."""

    def __init__(self, gateway: Any, deterministic: bool) -> None:
        self.gateway = gateway
        # JVM proxies, set only for a deterministic JVM
        self.random_module: Any = None
        self.random_slot: Any = None
        self.search_paths: Any = None
        self.active: ScienceWorldSession | None = None
        if deterministic:
            jvm = gateway.jvm
            self.random_module = _scala_object(jvm, "scala.util.Random$")
            self.random_slot = jvm.java.lang.Class.forName("scala.util.Random").getDeclaredField(
                "self"
            )
            self.random_slot.setAccessible(True)
            paths = _scala_object(jvm, "scienceworld.goldagent.PathFinder$")
            self.search_paths = paths.precomputedExhaustivePaths()


def _scala_object(jvm: Any, class_name: str) -> Any:
    """The JVM's instance of a Scala ``object`` (its ``MODULE$`` field)."""
    return jvm.java.lang.Class.forName(class_name).getField("MODULE$").get(None)


def _chain(err: BaseException) -> Iterator[BaseException]:
    """``err`` and every exception it was raised from or while handling, once each."""
    seen: set[int] = set()
    todo: list[BaseException] = [err]
    while todo:
        current = todo.pop()
        if id(current) in seen:
            continue
        seen.add(id(current))
        yield current
        todo += [e for e in (current.__cause__, current.__context__) if e is not None]


class ScienceWorldSession:
    """One simulated world, on its own JVM or (``host``) on another session's JVM.

    Not thread-safe: the worlds of one JVM are driven from one thread, one call at a time.
    """

    def __init__(
        self, options: JvmOptions | None = None, *, host: ScienceWorldSession | None = None
    ) -> None:
        self.options: JvmOptions
        if host is not None:
            self.options = host.options
        elif options is not None:
            self.options = options
        else:
            raise ValueError("a session needs the JvmOptions of its own JVM, or a host's JVM")
        self._gateway: Any = None  # py4j's JavaGateway while the JVM is open
        self._server: Any = None  # this world's simulator interface (a JVM proxy)
        self._shared: _SharedJvm  # set by _start or _join
        self._random: Any = None  # this world's generator (deterministic sessions, once loaded)
        self._owns_jvm = host is None
        self._triggers: dict[str, tuple[Trigger, ...]] = {}  # by simplifications in use
        self._scala: tuple[Any, Any] | None = None  # Scala classes used to fetch strings
        self.episode: EpisodeState | None = None
        if host is None:
            self._start()
        else:
            self._join(host)

    # -- lifecycle ---------------------------------------------------------------------

    def _start(self) -> None:
        from py4j.java_gateway import GatewayParameters, JavaGateway, launch_gateway
        from scienceworld.constants import BASEPATH, JAR_PATH

        if shutil.which("java") is None:
            raise SimulatorError(
                "Java was not found on PATH; ScienceWorld needs a JRE (Java 11+). "
                "Install one, e.g. `apt-get install -y default-jre-headless`."
            )
        try:
            port, proc = launch_gateway(
                classpath=self.options.jar_path or JAR_PATH,
                die_on_exit=True,
                cwd=BASEPATH,
                javaopts=self.options.launch_opts(),
                return_proc=True,
            )
        except (ValueError, OSError) as err:
            raise SimulatorError(
                f"the ScienceWorld JVM failed to start with java options "
                f"{self.options.launch_opts()}: {err}"
            ) from err
        self._gateway = JavaGateway(
            gateway_parameters=GatewayParameters(auto_field=True, port=port), java_process=proc
        )
        self._server = self._gateway.jvm.scienceworld.runtime.pythonapi.PythonInterface()
        if self.options.quiet:
            self._silence_jvm()
        self._shared = _SharedJvm(self._gateway, self.options.deterministic)

    def _join(self, host: ScienceWorldSession) -> None:
        """Open another world on ``host``'s JVM."""
        if host._gateway is None:
            raise SimulatorDied("the host session is closed")
        self._gateway, self._shared = host._gateway, host._shared
        with self._jvm() as jvm:
            self._server = jvm.scienceworld.runtime.pythonapi.PythonInterface()

    def _silence_jvm(self) -> None:
        """Send the simulator's debug printing (~75 KB per step) to a null stream."""
        jvm = self._gateway.jvm
        null = jvm.java.io.PrintStream(jvm.java.io.OutputStream.nullOutputStream())
        jvm.java.lang.System.setOut(null)
        jvm.scala.Console.setOut(null)

    def close(self) -> None:
        """Shut the JVM down (idempotent); a guest world only lets go of it."""
        gateway, self._gateway, self._server = self._gateway, None, None
        if gateway is None or not self._owns_jvm:
            return
        proc = gateway.java_process
        try:
            gateway.shutdown()
        except Exception:  # the JVM may already be gone
            log.debug("gateway shutdown failed", exc_info=True)
        if proc is not None and proc.poll() is None:
            proc.kill()
            proc.wait(timeout=5)

    def __enter__(self) -> ScienceWorldSession:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def alive(self) -> bool:
        """Whether the JVM runs, as far as is known now (cheap; may lag a fresh exit)."""
        proc = self._gateway.java_process if self._gateway is not None else None
        return proc is not None and proc.poll() is None

    def _exited(self) -> bool:
        """Whether the JVM has exited, waiting up to ``JVM_EXIT_GRACE_S`` to find out.

        ``alive`` can still say yes just after the JVM was killed: py4j's own thread
        waits on the process and holds it until it records the exit, and meanwhile
        ``poll()`` answers "running". A call the dying JVM cut off lands in that gap.
        """
        proc = self._gateway.java_process if self._gateway is not None else None
        if proc is None:
            return True
        try:
            proc.wait(timeout=JVM_EXIT_GRACE_S)
        except subprocess.TimeoutExpired:
            return False
        return True

    @contextmanager
    def _jvm(self) -> Iterator[Any]:
        """The JVM view; a lost JVM surfaces as :class:`SimulatorDied`."""
        from py4j.protocol import Py4JError, Py4JJavaError, Py4JNetworkError

        if self._gateway is None:
            raise SimulatorDied("the simulator session is closed")
        try:
            yield self._gateway.jvm
        except Py4JJavaError:  # the JVM answered with an exception: it is alive
            raise
        except Py4JError as err:  # a call cut off by a dead JVM can be a plain Py4JError
            if any(isinstance(e, Py4JNetworkError) for e in _chain(err)) or self._exited():
                raise SimulatorDied(f"the ScienceWorld JVM stopped responding: {err}") from err
            raise

    def _call(self, method: str, *args: object) -> Any:
        """Call a method of this world's simulator interface (its generator installed)."""
        with self._jvm():
            self._activate()
            return getattr(self._server, method)(*args)

    def _activate(self) -> None:
        """Install this world's random generator in the JVM, unless it already is."""
        shared = self._shared
        if self._random is not None and shared.active is not self:
            shared.random_slot.set(shared.random_module, self._random)
            shared.active = self

    # -- episodes ----------------------------------------------------------------------

    def load(
        self,
        task: TaskSpec,
        variation: int,
        *,
        simplifications: str = "",
        step_limit: int = 300,
        gold_path: bool = False,
    ) -> str:
        """Load ``variation`` of ``task`` and return the initial ``look around`` text.

        A deterministic session first gives its world a random generator seeded from
        (task, variation) and empties the oracle's cache of room-search plans (stock 1.2.3
        keeps the plan made in the first world that needed one and reuses it in every later
        world, so a gold path depended on what was loaded before). ``reset()`` is never
        used: after a gold-path load it regenerates the gold path on every call (seconds on
        long tasks).
        """
        simplifications = validate_simplifications(simplifications, task)
        if self._shared.random_slot is not None:
            with self._jvm() as jvm:
                self._random = jvm.java.util.Random(episode_seed(task, variation))
                self._shared.active = None
                self._shared.search_paths.clear()
        self._call("load", task.sw_name, int(variation), simplifications, bool(gold_path))
        look = str(self._call("freeActionLook"))
        if look.startswith("ERROR"):
            raise SimulatorError(f"{task.task_id} variation {variation}: {look}")
        self.episode = EpisodeState(task, int(variation), simplifications, step_limit, gold_path)
        return look

    def _require_episode(self) -> EpisodeState:
        if self.episode is None:
            raise SimulatorError("no episode loaded: call load() first")
        return self.episode

    def gold_actions(self) -> list[str]:
        """The oracle's action sequence for the loaded episode (needs ``gold_path=True``)."""
        if not self._require_episode().gold_path:
            raise SimulatorError("the gold path was not generated: load with gold_path=True")
        return [str(action) for action in self._call("getGoldActionSequence")]

    def simplifications_in_use(self) -> list[str]:
        """The simplification labels the simulator applied to the loaded episode."""
        used = str(self._call("getSimplificationsUsed"))
        return [label.strip() for label in used.split(",") if label.strip()]

    def task_description(self) -> str:
        """The task's goal text, without the ``Task Description:`` heading."""
        return str(self._call("getTaskDescription"))

    def look(self) -> str:
        return str(self._call("freeActionLook"))

    def inventory(self) -> str:
        return str(self._call("freeActionInventory"))

    def valid_actions(self) -> list[str]:
        """All valid action strings in the current state (costly: 15–100 ms)."""
        return self._strings(self._call("getValidActionObjectCombinations").toArray())

    def _strings(self, array: Any) -> list[str]:
        """A JVM-side array of strings, fetched in a few short replies."""
        with self._jvm() as jvm:
            if self._scala is None:
                mutable = jvm.scala.collection.mutable
                self._scala = (mutable.WrappedArray, mutable.StringBuilder)
            arrays, builder = self._scala
            joined = arrays.make(array).addString(builder(), _JOIN)
            size = joined.length()
            text = "".join(
                joined.substring(i, min(i + _PIECE_CHARS, size))
                for i in range(0, size, _PIECE_CHARS)
            )
        return text.split(_JOIN) if text else []

    def parser_table(self) -> ParserTable:
        """What the simulator's input parser matches against now (see
        :mod:`swiftsage.env.validity`): its triggers and the referents of the objects it
        sees (every object's too, when an oracle action such as ``teleport to`` exists)."""
        self._require_episode()
        with self._jvm():
            interface = self._server.agentInterface().get()
            parser = interface.inputParser()
            if parser.isInAmbiguousState():
                return ParserTable(choices=int(parser.getNumAmbiguousMatches()))
            triggers = self._action_triggers(interface)
            agent = interface.agent()
            room = agent.getContainer().get()
            seen = self._strings(parser.getAllReferents(room, True))
            seen += self._strings(parser.getAllReferents(agent, True))
            world: list[str] = []
            if any(trigger.oracle for trigger in triggers):
                world = self._strings(parser.getAllReferents(interface.universe(), True))
        return ParserTable.from_raw(triggers, seen, world)

    def _action_triggers(self, interface: Any) -> tuple[Trigger, ...]:
        """The parser's triggers; they depend only on the simplifications in use."""
        key = str(self._call("getSimplificationsUsed"))
        if key not in self._triggers:
            self._triggers[key] = tuple(_read_triggers(interface.actionHandler().getActions()))
        return self._triggers[key]

    def split_variations(self, split: str) -> list[int]:
        """Variation ids of ``split`` (train/dev/test) for the loaded task."""
        getters = {
            "train": "getVariationsTrain",
            "dev": "getVariationsDev",
            "test": "getVariationsTest",
        }
        if split not in getters:
            raise ConfigError(f"unknown split {split!r}; choose from {', '.join(SPLITS)}")
        self._require_episode()
        return [int(v) for v in self._call(getters[split])]

    def num_variations(self, task: TaskSpec) -> int:
        return int(self._call("getTaskMaxVariations", task.sw_name))

    def step(self, action: str, *, resolve_ambiguity: bool = True) -> StepRecord:
        """Execute ``action`` and return its record.

        With ``resolve_ambiguity`` an "Ambiguous request" prompt is answered with option
        ``0`` (the simulator's first reading) and recorded on the step.
        """
        episode = self._require_episode()
        look, inventory = self.look(), self.inventory()
        observation = str(self._call("step", action))
        ambiguity = choice = None
        if resolve_ambiguity and observation.startswith(AMBIGUITY_PREFIX):
            ambiguity, choice = observation, "0"
            observation = str(self._call("step", choice))
        score = round(100 * float(self._call("getScore")))
        moves = int(self._call("getNumMoves"))
        done = bool(self._call("getCompleted")) or score < 0 or moves > episode.step_limit
        record = StepRecord(
            action=action,
            observation=observation,
            reward=score - episode.score,
            score=score,
            done=done or episode.done,
            moves=moves,
            room=room_of(look),
            look=look,
            inventory=inventory,
            ambiguity=ambiguity,
            ambiguity_choice=choice,
        )
        episode.score, episode.done = score, record.done
        episode.history.append(record)
        return record


def _scala_list(items: Any) -> list[Any]:
    return [items.apply(i) for i in range(items.size())]


def _read_triggers(definitions: Any) -> Iterator[Trigger]:
    """The triggers of the simulator's action definitions, as :class:`Trigger` values."""
    for definition in definitions:
        for trigger in _scala_list(definition.triggers()):
            parts = [
                tuple(_scala_list(part.orElements()))
                if part.getClass().getSimpleName() == "ActionExprOR"
                else None
                for part in _scala_list(trigger.pattern())
            ]
            yield Trigger(str(definition.name()), tuple(parts), bool(definition.isOracleAction()))
