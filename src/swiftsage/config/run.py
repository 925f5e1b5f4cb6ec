"""A run's config as typed objects: each group converted once into its schema object.

Recipes read the root config through :meth:`RunConfig.of` and hand the library the
objects it needs; the library never sees the root config. A config saved with a run
(``config.yaml``, a bundle's) converts the same way.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Any, TypeVar

from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from swiftsage.agents.config import AGENT_SCHEMAS, AgentConfig, SwitchConfig
from swiftsage.agents.factory import PromptOption, RunParts
from swiftsage.baselines.config import ReActPromptConfig, SayCanPromptConfig
from swiftsage.config.added import ADDED_KEYS, added_value
from swiftsage.config.checks import check_prompt
from swiftsage.config.overrides import unknown_keys
from swiftsage.config.paths import dataset_dir, runs_dir, swift_dir, trajectory_store_dir
from swiftsage.data.config import DataConfig
from swiftsage.env.config import EnvConfig
from swiftsage.errors import ConfigError
from swiftsage.evaluate.config import EvalConfig, ExplorerConfig
from swiftsage.llm.config import LLMConfig
from swiftsage.llm.credentials import redact_secrets
from swiftsage.mappings import to_dict
from swiftsage.sage.config import PromptConfig
from swiftsage.swift.config import ModelConfig

T = TypeVar("T")
PROMPT_SCHEMAS: tuple[type, ...] = (PromptConfig, SayCanPromptConfig, ReActPromptConfig)


def _fill_added(node: DictConfig) -> None:
    """Set every missing :data:`ADDED_KEYS` field of the structured ``node``, recursively."""
    for key in map(str, node):
        if OmegaConf.is_missing(node, key):
            if key in ADDED_KEYS:
                OmegaConf.update(node, key, added_value(key, node), merge=True)
        elif isinstance(node[key], DictConfig):
            _fill_added(node[key])


def typed(node: DictConfig, schemas: Sequence[type[T]], group: str) -> T:
    """``node`` as its schema object. A composed node already has its schema; a saved
    (plain) one is merged into the one of ``schemas`` whose fields are its keys (those of
    :data:`ADDED_KEYS` it may lack)."""
    composed = OmegaConf.get_type(node)
    if composed is not None and composed in schemas:
        unknown = unknown_keys(node, composed, group)  # e.g. added with `+`
        if unknown:
            raise ConfigError(
                f"unknown key(s) {', '.join(unknown)}: {group}'s schema "
                f"{composed.__name__} has no such setting"
            )
        return OmegaConf.to_object(node)  # type: ignore[return-value]
    keys = set(node)
    for schema in schemas:
        fields_of = {f.name for f in fields(schema)}  # type: ignore[arg-type]
        if not keys <= fields_of or not fields_of - keys <= ADDED_KEYS.keys():
            continue
        try:
            merged = OmegaConf.merge(OmegaConf.structured(schema), node)
            assert isinstance(merged, DictConfig)
            _fill_added(merged)
            return OmegaConf.to_object(merged)  # type: ignore[return-value]
        except OmegaConfBaseException:
            continue
    names = ", ".join(s.__name__ for s in schemas)
    raise ConfigError(f"{group}: the saved settings {sorted(keys)} fit none of {names}")


def _container(node: DictConfig | None) -> dict[str, Any]:
    if node is None:
        return {}
    return to_dict(node, resolve=True)


@dataclass(frozen=True)
class RunConfig:
    """The groups of a root config as schema objects, and where its artifacts live."""

    artifacts: Path
    outputs: Path
    force: bool
    progress: bool
    check_keys: bool  # preflight: one 1-token call per paid LLM before the first stage
    env: EnvConfig
    data: DataConfig
    model: ModelConfig
    trainer: dict[str, Any]  # a ``lightning.Trainer`` ``_target_`` node
    logger: dict[str, Any]  # a Lightning logger ``_target_`` node, empty for logger=none
    llm: LLMConfig
    prompt: PromptOption
    agent: AgentConfig
    eval: EvalConfig
    switch: SwitchConfig
    explorer: ExplorerConfig
    saved: dict[str, Any]  # the whole config (Hydra's own node aside), resolved, no secrets

    @classmethod
    def of(cls, cfg: DictConfig) -> RunConfig:
        """Convert every group of ``cfg`` (composed, or saved with a run), then check the
        groups against each other."""
        run = cls(
            artifacts=Path(cfg.paths.artifacts),
            outputs=Path(cfg.paths.outputs),
            force=bool(cfg.force),
            progress=bool(cfg.progress),
            check_keys=bool(cfg.get("preflight", {}).get("check_keys", True)),
            env=typed(cfg.env, [EnvConfig], "env"),
            data=typed(cfg.data, [DataConfig], "data"),
            model=typed(cfg.model, [ModelConfig], "model"),
            trainer=_container(cfg.trainer),
            logger=_container(cfg.get("logger")),
            llm=typed(cfg.llm, [LLMConfig], "llm"),
            prompt=typed(cfg.prompt, PROMPT_SCHEMAS, "prompt"),
            agent=typed(cfg.agent, list(AGENT_SCHEMAS.values()), "agent"),
            eval=typed(cfg.eval, [EvalConfig], "eval"),
            switch=typed(cfg.switch, [SwitchConfig], "switch"),
            explorer=typed(cfg.explorer, [ExplorerConfig], "explorer"),
            saved=redact_secrets(OmegaConf.masked_copy(cfg, [str(k) for k in cfg if k != "hydra"])),
        )
        check_prompt(run.agent, run.prompt)
        return run

    @property
    def trajectories(self) -> Path:
        """The gold replays of ``data``'s settings (the oracle store demonstrations use)."""
        return trajectory_store_dir(self.artifacts, self.data, self.env)

    @property
    def dataset(self) -> Path:
        """The prepared Swift dataset ``data`` describes."""
        return dataset_dir(self.artifacts, self.data, self.env)

    @property
    def swift(self) -> Path:
        """Where the Swift that ``model`` and ``trainer`` train on the dataset is exported."""
        return swift_dir(self.artifacts, self.model, self.trainer, self.dataset)

    @property
    def runs(self) -> Path:
        """``<outputs>/runs``: every evaluation run."""
        return runs_dir(self.outputs)

    def parts(self) -> RunParts:
        """The run-wide objects the agent's constructor may take (built on first use)."""
        return RunParts(self.agent, self.llm, self.prompt, self.switch, self.trajectories)
