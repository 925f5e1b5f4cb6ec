"""Sequence level: the released evaluation loops themselves vs our ``original`` agents,
driven by the same scripted Swift and Sage through the same deterministic worlds.

The released side runs ``eval_agent_fast_slow.eval(args, task_num, logger)`` (and the
ReAct script's ``eval``) with its environment, Swift model and LLM client replaced
(:mod:`released_code`, :mod:`released_script`); the module of each step it sends is read
from its log messages. Our side runs the real evaluator (``Evaluator``) over a worker
pool, Swift replaced by the scripted proposer, Sage talking through the real litellm
client to the scripted OpenAI-compatible server.
"""

from __future__ import annotations

import tempfile
import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from released_code import EnoughSteps, Released, SessionEnv
from released_script import first_difference, react_reply, sage_reply, swift_beams

if TYPE_CHECKING:
    from swiftsage.swift.candidates import Candidates

STEP_HEADER = "-" * 50 + "Variation: "
SWIFT_PATH = "Buffer is not useful. Switch to Fast Agent."


@dataclass
class Played:
    """One episode as played: the steps sent to the simulator and Swift's inputs."""

    steps: list[tuple[str, str]] = field(default_factory=list)  # (action sent, module)
    swift_inputs: list[str] = field(default_factory=list)
    sage_calls: int = 0
    error: str | None = None
    notes: list[str] = field(default_factory=list)  # the released log, our steps' info


@dataclass
class Compared:
    task_id: str
    variation: int
    released: Played
    ours: Played

    @property
    def first_step(self) -> int | None:
        return first_difference(self.ours.steps, self.released.steps)

    @property
    def first_swift_input(self) -> int | None:
        """The first differing Swift input; an input asked again with no step between
        counts once (our agent reuses the beams; the released loop asks the model again)."""
        return first_difference(_once(self.ours.swift_inputs), _once(self.released.swift_inputs))

    @property
    def identical(self) -> int:
        first = self.first_step
        return len(self.ours.steps) if first is None else first


def _once(inputs: list[str]) -> list[str]:
    return [x for i, x in enumerate(inputs) if i == 0 or inputs[i - 1] != x]


class _Current:
    """The state the scripted Sage answers from (one episode runs at a time)."""

    look = ""
    inventory = ""
    score = 0
    calls = 0  # LLM calls in the episode so far


CURRENT = _Current()


class ModuleLog:
    """A logger for the released loop: it reads which module each sent step came from.

    An iteration starts with the "Variation: …, Step: …" banner; "Buffer is not useful.
    Switch to Fast Agent." marks the Swift path; otherwise a step sent in that iteration
    comes from Sage's buffer, except the double wait (B3), computed here as the loop does.
    """

    def __init__(self, env: SessionEnv) -> None:
        self.env = env
        self.recorded = ["look around"]
        self.looks: list[str] = []
        self.step = 0
        self.buffer = False
        self.swift = False
        self.double_wait = False
        self.messages: list[str] = []

    def info(self, message: Any) -> None:
        text = str(message)
        self.messages.append(text)
        if text.startswith(STEP_HEADER):
            self.looks.append(self.env.look_now)
            r, looks = self.recorded, self.looks
            self.double_wait = (
                self.step > 3 and r[-1] == "wait" and r[-2] != "wait" and looks[-1] == looks[-2]
            )
            self.swift = False
        elif text.startswith("Action Buffer: "):
            self.buffer = text != "Action Buffer: []"
        elif text == SWIFT_PATH:
            self.swift = True
        elif text.startswith("Action: "):
            self.recorded.append(text.removeprefix("Action: "))
            self.step += 1

    def module(self) -> str:
        return "swift" if self.swift or not self.buffer or self.double_wait else "sage"

    warning = debug = info


def _released_args(rel: Released, variation: int, step_limit: int, out: str) -> dict[str, Any]:
    return {
        "compose_mode": "v4",
        "demo_file": str(rel.path / "data_utils" / "demos.json"),
        "jar_path": None,
        "env_step_limit": step_limit,
        "simplification_str": "easy",
        "mode": "fast_system",
        "slow_agent": True,
        "gpt_version": "gpt-4",
        "debug_var": variation,
        "lm_path": "scripted",
        "output_path": out,
        "max_episode_per_file": 9999,
        "sbert": True,
        "local_llm": "none",
        "beams": 5,
        "max_input_len": 1024,
        "set": "test",
        "cut_off": True,
        "no_stop": True,
        "seed": 42,
    }


def _completion(env: SessionEnv, played: Played) -> Any:
    def complete(**kwargs: Any) -> dict[str, Any]:
        played.sage_calls += 1
        prompt = str(kwargs["messages"][-1]["content"])
        text = sage_reply(prompt, env.look_now, env.inventory_now, env._last_score)
        return {"choices": [{"message": {"content": text}}]}

    return complete


def run_released_swiftsage(
    rel: Released,
    env: SessionEnv,
    task_num: int,
    variation: int,
    step_limit: int,
    sentence_model: Any,
) -> Played:
    """One episode of the released SwiftSage loop on ``env``."""
    played = Played()
    log = ModuleLog(env)
    env.on_step = lambda action, _obs: played.steps.append((action, log.module()))

    def beams(_args: Any, input_str: str, *_: Any) -> list[str]:
        played.swift_inputs.append(input_str)
        return swift_beams(input_str)

    fs, eu = rel.fast_slow, rel.eval_utils
    fs.MyScienceWorldEnv = lambda *_a, **_k: env
    fs.load_model = lambda _args, _device: (None, None, sentence_model, None)
    fs.load_variation = lambda *_a: [variation]
    fs.get_model_output = beams
    eu.completion_with_backoff = _completion(env, played)
    with tempfile.TemporaryDirectory() as out:
        try:
            fs.eval(_released_args(rel, variation, step_limit, out), task_num, log)
            played.notes = log.messages
        except EnoughSteps:
            pass
        except Exception as err:  # reported with the episode, the others go on
            played.error = f"{type(err).__name__}: {err}"
        played.notes = log.messages
    return played


class _Quiet:
    def info(self, *_: Any) -> None:
        return None

    warning = debug = info


def run_released_react(
    rel: Released, env: SessionEnv, task_num: int, variation: int, step_limit: int
) -> Played:
    """One episode of the released ReAct loop on ``env`` (its LLM scripted)."""
    played = Played()
    module = rel.baselines["react"]
    env.on_step = lambda action, _obs: played.steps.append((action, ""))

    def complete(**_: Any) -> dict[str, Any]:
        played.sage_calls += 1
        text = react_reply(env.look_now, env.inventory_now, env._last_score, played.sage_calls)
        return {"choices": [{"message": {"content": text}}]}

    module.ScienceWorldEnv = lambda *_a, **_k: env
    module.load_variation = lambda *_a: [variation]
    module.completion_with_backoff = complete
    with tempfile.TemporaryDirectory() as out:
        args = {
            "jar_path": None,
            "env_step_limit": step_limit,
            "simplification_str": "easy",
            "max_episode_per_file": 9999,
            "set": "test",
            "output_path": out,
            "no_stop": True,
            "model_name": "gpt-4",
            "prompt_file": str(rel.path / "baselines" / "ReAct_baseline" / "prompt.jsonl"),
        }
        try:
            module.eval(args, task_num, _Quiet())
        except EnoughSteps:
            pass
        except Exception as err:
            played.error = f"{type(err).__name__}: {err}"
    return played


class ScriptedSwift:
    """The proposer our evaluator ranks Swift inputs with: :func:`swift_beams`."""

    def __init__(self) -> None:
        self.inputs: list[str] = []

    def rank(self, contexts: list[str], k: int | None = None) -> list[Candidates]:
        from swiftsage.swift.candidates import Candidates

        self.inputs += contexts
        return [Candidates(swift_beams(c, k or 5)) for c in contexts]


class Watched:
    """Our agent, its latest view noted for the scripted Sage."""

    def __init__(self, agent: Any) -> None:
        self.agent = agent
        self.needs_valid_actions = agent.needs_valid_actions
        self.needs_gold_path = agent.needs_gold_path

    def _note(self, view: Any) -> None:
        CURRENT.look, CURRENT.inventory, CURRENT.score = view.look, view.inventory, view.score

    def reset(self, episode: Any, view: Any) -> None:
        CURRENT.calls = 0
        self._note(view)
        self.agent.reset(episode, view)

    def observe(self, view: Any) -> str | None:
        self._note(view)
        return self.agent.observe(view)

    def act(self, view: Any, candidates: Any) -> Any:
        return self.agent.act(view, candidates)


def scripted_responder(counter: list[int]) -> Any:
    """The scripted LLM server's answers: Sage's (plan, grounding, select) or, for a
    ReAct transcript, ReAct's next line; from the state ``CURRENT`` holds."""
    from helpers.llm_server import Reply

    lock = threading.Lock()

    def respond(body: dict) -> Reply:
        with lock:
            counter[0] += 1
            CURRENT.calls += 1
        prompt = str(body["messages"][-1]["content"])
        if counter[1]:
            return Reply(react_reply(CURRENT.look, CURRENT.inventory, CURRENT.score, CURRENT.calls))
        return Reply(sage_reply(prompt, CURRENT.look, CURRENT.inventory, CURRENT.score))

    return respond


def run_ours(
    make_agent: Any, cfg: Any, episodes: list[tuple[str, int]], name: str, llm_calls: list[int]
) -> dict[tuple[str, int], Played]:
    """Our episodes through the real evaluator, one at a time, Swift scripted."""
    from swiftsage.env import open_pool
    from swiftsage.evaluate.play.records import EpisodeLog
    from swiftsage.evaluate.play.runner import Evaluator

    settings = cfg.eval.settings_for(cfg.env, cfg.agent)
    played: dict[tuple[str, int], Played] = {}
    with (
        tempfile.TemporaryDirectory() as tmp,
        open_pool(cfg.env, workers=1, worlds_per_jvm=1) as pool,
    ):
        for task_id, variation in episodes:
            swift = ScriptedSwift()
            log = EpisodeLog(Path(tmp) / f"{task_id}-{variation}.jsonl")
            evaluator = Evaluator(
                pool,
                lambda: Watched(make_agent()),
                agent_name=name,
                config_hash=name,
                episode_log=log,
                settings=settings,
                policy=swift,
                progress=False,
            )
            before = llm_calls[0]
            evaluator.run([(task_id, variation)])
            (record,) = list(log)
            modules = name != "react"
            p = Played(
                [(s.executed, s.module if modules else "") for s in record.steps], swift.inputs
            )
            p.sage_calls = llm_calls[0] - before
            p.notes = [f"{s.executed} {s.info}" for s in record.steps]
            p.error = record.error.strip().splitlines()[-1] if record.error else None
            played[(task_id, variation)] = p
    return played
