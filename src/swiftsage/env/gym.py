"""ScienceWorld as a Gymnasium environment: ``gymnasium.make("swiftsage/ScienceWorld-v0")``.

The worlds are this project's (:mod:`swiftsage.env.session`): deterministic by default (the
same variation gives the same world and gold path on every load), and several of them can
share one JVM (:class:`ScienceWorldVectorEnv`, or ``host=`` another env). Observations and
actions are text (:class:`gymnasium.spaces.Text`); the reward is the score's change, the
episode terminates when the task is done or a fatal mistake scores −100, and is truncated
at ``step_limit`` agent actions or simulator moves (whichever comes first, as the
evaluation runner counts them).

``info`` holds the score, the move count, the look and inventory texts after the step
and, with ``valid_actions`` (default), the valid-action list (``"valid"``) and
``"is_valid"``, an :class:`ActionValidity`: ``info["is_valid"](action)`` is the simulator's
own parser test (``accepted``), ``info["is_valid"](action, "listed")`` membership in the
list.
"""

from __future__ import annotations

import string
import sys
from collections.abc import Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, SupportsFloat

import gymnasium
import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from swiftsage.env.session import (
    SPLITS,
    JvmOptions,
    ScienceWorldSession,
    validate_simplifications,
)
from swiftsage.env.validity import ParserTable
from swiftsage.errors import ConfigError, SwiftsageError
from swiftsage.tasks import TaskSpec, get_task

ENV_ID = "swiftsage/ScienceWorld-v0"
# what ScienceWorld writes and reads: printable ASCII, newlines and tabs included
CHARSET = string.printable
MAX_OBSERVATION_CHARS = 1 << 20
MAX_ACTION_CHARS = 256
DEFAULT_JAVA_OPTS = ("-Xmx1g",)


class EpisodeOver(SwiftsageError, RuntimeError):
    """``step`` was called after the episode terminated or was truncated."""


class ValidityTest(StrEnum):
    """Which test an action is judged valid by."""

    accepted = "accepted"  # the simulator's input parser finds a reading of it
    listed = "listed"  # it is, verbatim, an entry of the valid-action list


@dataclass(frozen=True)
class ActionValidity:
    """Whether an action is valid in one state, under either test (compares by value, so
    two infos of the same state are equal)."""

    valid_actions: tuple[str, ...]
    parser: ParserTable

    def __call__(self, action: str, test: ValidityTest | str = ValidityTest.accepted) -> bool:
        if ValidityTest(test) is ValidityTest.listed:
            return action in self.valid_actions
        return self.parser.accepts(action)


class ScienceWorldEnv(gymnasium.Env[str, str]):
    """One ScienceWorld world as a Gymnasium env.

    ``task``: a paper id (``"4-2"``) or ScienceWorld name. The variation is ``variation``,
    else the ``index``-th variation of ``split``, else one drawn from ``split`` by the
    seeded generator at each ``reset`` (``options={"variation": v}`` picks one for that
    episode). ``host``: another env (or a session) whose JVM this world shares; the JVM's
    own options (``deterministic``, ``java_opts``) then apply.
    """

    metadata = {"render_modes": ["ansi"]}  # noqa: RUF012 (Gymnasium reads it from the class)

    def __init__(
        self,
        task: str = "4-2",
        variation: int | None = None,
        *,
        split: str = "train",
        index: int | None = None,
        simplifications: str = "easy",
        step_limit: int = 100,
        deterministic: bool = True,
        valid_actions: bool = True,
        resolve_ambiguity: bool = True,
        java_opts: Sequence[str] = DEFAULT_JAVA_OPTS,
        render_mode: str | None = None,
        host: ScienceWorldEnv | ScienceWorldSession | None = None,
    ) -> None:
        self.task: TaskSpec = get_task(task)
        self.simplifications = validate_simplifications(simplifications, self.task)
        if split not in SPLITS:
            raise ConfigError(f"unknown split {split!r}; choose from {', '.join(SPLITS)}")
        if variation is not None and index is not None:
            raise ConfigError("give a variation or a split index, not both")
        if step_limit < 1:
            raise ConfigError(f"step_limit must be ≥ 1, got {step_limit}")
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ConfigError(f"render_mode {render_mode!r}: choose from None or 'ansi'")
        self.split, self.step_limit, self.render_mode = split, step_limit, render_mode
        self.valid_actions, self.resolve_ambiguity = valid_actions, resolve_ambiguity
        self.observation_space = spaces.Text(MAX_OBSERVATION_CHARS, charset=CHARSET)
        self.action_space = spaces.Text(MAX_ACTION_CHARS, min_length=1, charset=CHARSET)
        options = JvmOptions(tuple(java_opts), quiet=True, deterministic=deterministic)
        jvm = host.session if isinstance(host, ScienceWorldEnv) else host
        self.session: ScienceWorldSession = ScienceWorldSession(options, host=jvm)
        try:
            self.variations = self._split_variations()
            self.variation = self._check_variation(variation, index)
        except BaseException:
            self.session.close()
            raise
        self._steps = 0
        self._over = True  # until the first reset
        self._last = ""

    # -- construction ------------------------------------------------------------------

    def _split_variations(self) -> list[int]:
        self.session.load(self.task, 0)
        return self.session.split_variations(self.split)

    def _check_variation(self, variation: int | None, index: int | None) -> int | None:
        if index is not None:
            if not 0 <= index < len(self.variations):
                raise ConfigError(
                    f"task {self.task.task_id} has {len(self.variations)} {self.split} "
                    f"variations: index {index} is out of range 0..{len(self.variations) - 1}"
                )
            return self.variations[index]
        if variation is not None:
            self._require_variation(variation)
        return variation

    def _require_variation(self, variation: int) -> None:
        count = self.session.num_variations(self.task)
        if not 0 <= variation < count:
            raise ConfigError(f"task {self.task.task_id} has variations 0..{count - 1}: "
                              f"{variation} does not exist")  # fmt: skip

    # -- the Gymnasium API -------------------------------------------------------------

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[str, dict[str, Any]]:
        """Load the episode; ``options``: ``variation`` (this episode's), ``gold_path``
        (also put the oracle's action sequence in ``info["gold_actions"]``)."""
        super().reset(seed=seed)
        options = options or {}
        variation = options.get("variation", self.variation)
        if variation is None:
            variation = int(self.np_random.choice(self.variations))
        else:
            self._require_variation(int(variation))
        gold = bool(options.get("gold_path", False))
        # the limits are applied here, so the session's ``done`` means terminated
        look = self.session.load(self.task, int(variation), simplifications=self.simplifications,
                                 step_limit=sys.maxsize, gold_path=gold)  # fmt: skip
        self._steps, self._over, self._last = 0, False, look
        info = self._info(score=0, moves=0)
        info.update(variation=int(variation), task_description=self.session.task_description())
        if gold:
            info["gold_actions"] = self.session.gold_actions()
        return look, info

    def step(self, action: str) -> tuple[str, SupportsFloat, bool, bool, dict[str, Any]]:
        if self._over:
            raise EpisodeOver(
                "the episode is over (terminated or truncated) or was never started: call "
                "reset() before step()"
            )
        record = self.session.step(str(action), resolve_ambiguity=self.resolve_ambiguity)
        self._steps += 1
        terminated = record.done  # the task is done, or a fatal mistake scored −100
        truncated = not terminated and (
            self._steps >= self.step_limit or record.moves > self.step_limit
        )
        self._over, self._last = terminated or truncated, record.observation
        info = self._info(score=record.score, moves=record.moves)
        info["step"] = record
        return record.observation, record.reward, terminated, truncated, info

    def render(self) -> str | None:
        return self._last if self.render_mode == "ansi" else None

    def close(self) -> None:
        self.session.close()

    def _info(self, *, score: int, moves: int) -> dict[str, Any]:
        info: dict[str, Any] = {
            "score": score,
            "moves": moves,
            "look": self.session.look(),
            "inventory": self.session.inventory(),
        }
        if self.valid_actions:
            valid = tuple(self.session.valid_actions())
            info["valid"] = list(valid)
            info["is_valid"] = ActionValidity(valid, self.session.parser_table())
        return info


class ScienceWorldVectorEnv(VectorEnv):
    """``num_envs`` worlds of one task on one JVM, stepped in turn; a world that ends is
    reset on its next step (Gymnasium's next-step autoreset). Each world draws its
    variations from its own generator (seed ``seed + i``). ``kwargs``: those of
    :class:`ScienceWorldEnv` (``host`` puts every world on that JVM)."""

    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP}  # noqa: RUF012 (as above)

    def __init__(self, num_envs: int = 2, **kwargs: Any) -> None:
        if num_envs < 1:
            raise ConfigError(f"num_envs must be ≥ 1, got {num_envs}")
        host = ScienceWorldEnv(**kwargs)  # on its own JVM, or on kwargs' ``host``
        guests = [ScienceWorldEnv(**{**kwargs, "host": host}) for _ in range(num_envs - 1)]
        self.envs = [host, *guests]
        self.num_envs = num_envs
        self.single_observation_space = host.observation_space
        self.single_action_space = host.action_space
        self.observation_space = batch_space(self.single_observation_space, num_envs)
        self.action_space = batch_space(self.single_action_space, num_envs)
        self._needs_reset = np.zeros(num_envs, dtype=bool)

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[tuple[str, ...], dict[str, Any]]:
        seeds = seed if isinstance(seed, list) else [
            None if seed is None else seed + i for i in range(self.num_envs)
        ]  # fmt: skip
        infos: dict[str, Any] = {}
        observations = []
        for i, (env, world_seed) in enumerate(zip(self.envs, seeds, strict=True)):
            observation, info = env.reset(seed=world_seed, options=options)
            observations.append(observation)
            infos = self._add_info(infos, info, i)
        self._needs_reset[:] = False
        return tuple(observations), infos

    def step(
        self, actions: Sequence[str]
    ) -> tuple[tuple[str, ...], np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        rewards = np.zeros(self.num_envs, dtype=np.float64)
        terminated = np.zeros(self.num_envs, dtype=bool)
        truncated = np.zeros(self.num_envs, dtype=bool)
        infos: dict[str, Any] = {}
        observations = []
        for i, (env, action) in enumerate(zip(self.envs, actions, strict=True)):
            if self._needs_reset[i]:
                observation, info = env.reset()
            else:
                observation, reward, terminated[i], truncated[i], info = env.step(action)
                rewards[i] = float(reward)
            observations.append(observation)
            infos = self._add_info(infos, info, i)
        self._needs_reset = terminated | truncated
        return tuple(observations), rewards, terminated, truncated, infos

    def close_extras(self, **kwargs: Any) -> None:
        for env in reversed(self.envs):
            env.close()


def register() -> None:
    """Register ``swiftsage/ScienceWorld-v0`` with Gymnasium (once)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=ENV_ID,
            entry_point="swiftsage.env.gym:ScienceWorldEnv",
            vector_entry_point="swiftsage.env.gym:ScienceWorldVectorEnv",
            nondeterministic=False,
        )


register()
