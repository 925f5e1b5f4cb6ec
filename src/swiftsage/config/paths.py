"""Where a config's artifacts and runs live, each folder named by a hash of what made it.

``<artifacts>/trajectories/<hash>``: gold replays (the simulator and its settings);
``<artifacts>/data/<hash>``: a prepared Swift dataset (every setting that shapes its
examples); ``<artifacts>/swift/<hash>``: a trained Swift (what shapes its weights);
``<outputs>/runs/<agent>/<hash>``: an evaluation run (its identity, from the recipe). The
same config always names the same folder, so every stage reuses what an earlier run made.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict
from importlib.metadata import version
from pathlib import Path
from typing import Any

from swiftsage.config.added import without_added
from swiftsage.data.config import DataConfig
from swiftsage.env.config import EnvConfig
from swiftsage.env.session import DETERMINISTIC_RULES
from swiftsage.hashing import config_hash
from swiftsage.swift.config import ModelConfig
from swiftsage.tasks import resolve_tasks

# model.* settings that do not change the trained weights
_UNHASHED_MODEL_KEYS = ("name", "generation", "runtime", "ct2")
_UNHASHED_TRAIN_KEYS = ("batch_size", "eval_batch_size", "num_workers", "num_threads")
_HASHED_TRAINER_KEYS = ("max_steps", "gradient_clip_val", "gradient_clip_algorithm")


def trajectory_store_dir(artifacts: Path, data: DataConfig, env: EnvConfig) -> Path:
    """Gold replays depend only on the simulator and its settings: shared across datasets."""
    key = {
        "scienceworld": version("scienceworld"),
        "determinism": DETERMINISTIC_RULES if env.deterministic else None,
        "simplifications": data.simplifications,
        "step_limit": data.collect_step_limit,
    }
    return Path(artifacts) / "trajectories" / config_hash(key)


def dataset_dir(artifacts: Path, data: DataConfig, env: EnvConfig) -> Path:
    """The prepared dataset ``data`` describes, the hash covering everything that shapes
    its examples."""
    key = without_added(asdict(data))
    key.pop("name")
    key["tasks"] = [t.task_id for t in resolve_tasks(data.tasks)]
    key["trajectories"] = trajectory_store_dir(artifacts, data, env).name
    return Path(artifacts) / "data" / config_hash(key)


def swift_key(model: ModelConfig, trainer: Mapping[str, Any], dataset: Path) -> dict[str, Any]:
    """What names a trained Swift: its dataset, the model config without inference
    settings, the optimisation settings; never per-device batch size, workers, precision
    or logger."""
    settings = asdict(model)
    for key in _UNHASHED_MODEL_KEYS:
        settings.pop(key, None)
    for key in _UNHASHED_TRAIN_KEYS:
        settings["train"].pop(key, None)
    return {
        "data": Path(dataset).name,
        "model": settings,
        "trainer": {key: trainer.get(key) for key in _HASHED_TRAINER_KEYS},
    }


def swift_dir(artifacts: Path, model: ModelConfig, trainer: Mapping[str, Any],
              dataset: Path) -> Path:  # fmt: skip
    """Where the Swift that ``model`` and ``trainer`` train on ``dataset`` is exported."""
    return Path(artifacts) / "swift" / config_hash(swift_key(model, trainer, dataset))


def runs_dir(outputs: Path) -> Path:
    """``<outputs>/runs``: every evaluation run, one folder per agent."""
    return Path(outputs) / "runs"


def run_folder(outputs: Path, agent: str, identity: Mapping[str, Any]) -> tuple[Path, str]:
    """``<outputs>/runs/<agent>/<hash>`` and the hash: the same run, the same folder."""
    digest = config_hash(identity)
    return runs_dir(outputs) / agent / digest, digest
