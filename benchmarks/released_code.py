"""The released SwiftSage code (a checkout the user brings), imported at run time.

:func:`load_released` imports ``eval_utils.py``, ``data_utils/data_utils.py``,
``eval_agent_fast_slow.py`` and the ``baselines/eval_agent_*.py`` scripts from that
checkout, with the imports this machine cannot or should not satisfy replaced by small
stand-ins (``openai``, ``tiktoken``, ``slow_agent.*``, ``transformers``,
``sentence_transformers``, ``editdistance``) for the time of the import only; nothing of
the checkout is copied. :class:`SessionEnv` is the part of the ``ScienceWorldEnv`` API the
released loops call, over this project's deterministic :class:`ScienceWorldSession`, so
the released loop plays the same worlds as our runner.
"""

from __future__ import annotations

import importlib
import os
import sys
import types
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from swiftsage.env.session import AMBIGUITY_PREFIX, ScienceWorldSession
from swiftsage.tasks import TASK_IDS, get_task

RELEASED_FILES = ("eval_utils.py", "data_utils/data_utils.py", "eval_agent_fast_slow.py")
STUBBED = (
    "openai",
    "tiktoken",
    "slow_agent",
    "slow_agent.utils",
    "slow_agent.local_llm",
    "transformers",
    "sentence_transformers",
    "editdistance",
)


class EnoughSteps(BaseException):
    """Raised when the released loop sends one step more than the harness wants."""


class SageCalled(BaseException):
    """Raised where the released arbitration would ask the LLM (``fast_action``: its hint)."""

    def __init__(self, fast_action: str | None) -> None:
        super().__init__(fast_action)
        self.fast_action = fast_action


def _unavailable(name: str) -> Callable[..., Any]:
    def call(*_: Any, **__: Any) -> Any:
        raise RuntimeError(f"released code called {name}, which the harness does not provide")

    return call


class _Encoding:
    """``tiktoken``'s encoding stand-in: one token per 4 characters."""

    def encode(self, text: str) -> list[int]:
        return [0] * (len(text) // 4)


def _stub_modules() -> dict[str, types.ModuleType]:
    modules = {name: types.ModuleType(name) for name in STUBBED}
    modules["openai"].ChatCompletion = types.SimpleNamespace(  # type: ignore[attr-defined]
        create=_unavailable("openai.ChatCompletion.create")
    )
    modules["tiktoken"].encoding_for_model = lambda _model: _Encoding()  # type: ignore[attr-defined]
    slow = modules["slow_agent"]
    slow.__path__ = []  # type: ignore[attr-defined]
    slow.utils = modules["slow_agent.utils"]  # type: ignore[attr-defined]
    slow.local_llm = modules["slow_agent.local_llm"]  # type: ignore[attr-defined]
    modules["slow_agent.utils"].completion_with_backoff = _unavailable(  # type: ignore[attr-defined]
        "completion_with_backoff"
    )
    local = modules["slow_agent.local_llm"]
    local.llm_model = local.llm_tokenizer = None  # type: ignore[attr-defined]
    local.load = local.generate = _unavailable("local_llm")  # type: ignore[attr-defined]
    for name in ("AutoTokenizer", "AutoModelForSeq2SeqLM", "AutoConfig"):
        setattr(
            modules["transformers"],
            name,
            types.SimpleNamespace(from_pretrained=_unavailable(f"transformers.{name}")),
        )
    modules["sentence_transformers"].SentenceTransformer = _unavailable(  # type: ignore[attr-defined]
        "SentenceTransformer"
    )
    modules["editdistance"].eval = _unavailable("editdistance.eval")  # type: ignore[attr-defined]
    return modules


@contextmanager
def _stubbed(path: Path) -> Iterator[None]:
    """The stand-ins and ``path`` on ``sys.path`` while the released modules import."""
    saved = {name: sys.modules.get(name) for name in STUBBED}
    sys.modules.update(_stub_modules())
    sys.path.insert(0, str(path))
    had_key = "OPENAI_API_KEY" in os.environ
    os.environ.setdefault("OPENAI_API_KEY", "unused-by-the-harness")  # read at import
    try:
        yield
    finally:
        sys.path.remove(str(path))
        if not had_key:
            del os.environ["OPENAI_API_KEY"]
        for name, module in saved.items():
            if module is None:
                sys.modules.pop(name, None)
            else:
                sys.modules[name] = module


@dataclass
class Released:
    """The released modules, by their file names."""

    path: Path
    eval_utils: Any
    data_utils: Any
    fast_slow: Any
    baselines: dict[str, Any] = field(default_factory=dict)  # "react", "fast_only", …


def load_released(path: str | Path, baselines: tuple[str, ...] = ("react",)) -> Released:
    """Import the released modules from the checkout at ``path`` (one clear error if a file
    is missing)."""
    root = Path(path).resolve()
    missing = [f for f in RELEASED_FILES if not (root / f).is_file()]
    if missing:
        raise SystemExit(
            f"--released {path}: not a checkout of yuchenlin/SwiftSage "
            f"(missing {', '.join(missing)}); clone it and pass its folder"
        )
    with _stubbed(root):
        eval_utils = importlib.import_module("eval_utils")
        data_utils = importlib.import_module("data_utils.data_utils")
        fast_slow = importlib.import_module("eval_agent_fast_slow")
        loaded = {}
        for name in baselines:
            spec = importlib.util.spec_from_file_location(
                f"released_{name}", root / "baselines" / f"eval_agent_{name}.py"
            )
            assert spec is not None and spec.loader is not None
            module = importlib.util.module_from_spec(spec)
            spec.loader.exec_module(module)
            loaded[name] = module
    for module in (eval_utils, fast_slow, *loaded.values()):
        if hasattr(module, "time"):
            module.time = types.SimpleNamespace(  # no 10 s / 2 s sleeps
                sleep=lambda _s: None,
                time=module.time.time,
                strftime=module.time.strftime,
                localtime=module.time.localtime,
            )
    return Released(root, eval_utils, data_utils, fast_slow, loaded)


def released_task_numbers(session: ScienceWorldSession) -> dict[str, int]:
    """Our task ids by the released code's task number (the index in the simulator's list)."""
    names = [str(n) for n in session._call("getTaskNames")]
    return {task_id: names.index(get_task(task_id).sw_name) for task_id in TASK_IDS}


class SessionEnv:
    """What the released loops call of ``ScienceWorldEnv``, over one of our sessions.

    Loads as our runner loads (deterministic world, no gold path generated, since the
    oracle's search would draw from the world's random generator), and ``reset`` returns
    the loaded look without stepping ``look around`` (our runner does not step it either).
    Every step sent is kept in :attr:`sent` (an ambiguity's ``0`` folded into its step);
    the step after ``max_sent`` raises :class:`EnoughSteps`.
    """

    def __init__(
        self,
        session: ScienceWorldSession,
        step_limit: int,
        on_step: Callable[[str, str], None] | None = None,
        max_sent: int | None = None,
    ) -> None:
        self.session = session
        self.envStepLimit = step_limit
        self.max_sent = max_sent
        self.on_step = on_step
        self.sent: list[tuple[str, str]] = []  # (action, observation)
        self._names = [str(n) for n in session._call("getTaskNames")]
        self._last_score = 0
        self.look_now = ""
        self.inventory_now = ""

    def getTaskNames(self) -> list[str]:
        return list(self._names)

    def load(
        self, name: str, variation: int, simplifications: str = "", generateGoldPath: bool = False
    ) -> None:
        task = next(get_task(t) for t in TASK_IDS if get_task(t).sw_name == name)
        self.look_now = self.session.load(
            task, int(variation), simplifications=simplifications, step_limit=self.envStepLimit
        )
        self.inventory_now = self.session.inventory()
        self._last_score = 0
        self.sent = []

    def taskdescription(self) -> str:
        return "Task Description:\n" + self.session.task_description()

    def reset(self) -> tuple[str, dict[str, Any]]:
        return self.look_now, self._info(0, 0)

    def _info(self, score: int, moves: int) -> dict[str, Any]:
        return {
            "look": self.look_now,
            "inv": self.inventory_now,
            "score": score,
            "moves": moves,
            "reward": 0,
        }

    def step(self, action: str) -> tuple[str, int, bool, dict[str, Any]]:
        folded = action == "0" and self.sent and self.sent[-1][1].startswith(AMBIGUITY_PREFIX)
        if not folded and self.max_sent is not None and len(self.sent) >= self.max_sent:
            raise EnoughSteps
        record = self.session.step(action, resolve_ambiguity=False)
        if folded:
            self.sent[-1] = (self.sent[-1][0], record.observation)
        else:
            self.sent.append((action, record.observation))
            if self.on_step is not None:
                self.on_step(action, record.observation)
        self.look_now, self.inventory_now = self.session.look(), self.session.inventory()
        reward, self._last_score = record.score - self._last_score, record.score
        done = record.done or record.moves > self.envStepLimit or record.score < 0
        return (
            record.observation,
            reward,
            done,
            {**self._info(record.score, record.moves), "reward": reward},
        )

    def getValidActionObjectCombinations(self) -> list[str]:
        return self.session.valid_actions()

    def inventory(self) -> str:
        return self.inventory_now

    def look(self) -> str:
        return self.look_now

    def storeRunHistory(self, *_: Any, **__: Any) -> None:
        return None

    def saveRunHistoriesBufferIfFull(self, *_: Any, **__: Any) -> None:
        return None
