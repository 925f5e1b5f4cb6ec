"""The trained Swift artifact: ``<artifacts>/swift/<hash>/``, a ``save_pretrained`` folder.

Besides the model and tokenizer it holds ``swiftsage.json`` (:class:`SwiftMeta`: the data
format, K and step filter it was trained for, the best dev loss and step) and the resolved
config (secrets removed). The folder name hashes everything that shapes the trained
weights (``swiftsage.config.paths.swift_key``).
"""

from __future__ import annotations

import json
import logging
import shutil
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from swiftsage.errors import ConfigError, SwiftsageError

if TYPE_CHECKING:  # transformers costs seconds to import: runs without Swift never do
    from transformers import PreTrainedModel, PreTrainedTokenizerBase

META_FILE = "swiftsage.json"
log = logging.getLogger(__name__)


class MissingArtifactError(SwiftsageError):
    """A trained Swift artifact that a run needs does not exist (or is incomplete)."""


class CorruptArtifactError(SwiftsageError):
    """A trained Swift artifact exists but its files cannot be read (truncated, corrupt)."""


def corrupt_artifact(path: Path, err: BaseException) -> CorruptArtifactError:
    """The one-line error for an artifact at ``path`` that failed to load with ``err``."""
    reason = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
    return CorruptArtifactError(
        f"the trained Swift at {path} cannot be read ({type(err).__name__}: {reason}); it is "
        "truncated or corrupt: train it again with `python run.py recipe=train force=true` "
        "(or add force=true to this pipeline run) with this run's data/model/trainer overrides"
    )


@dataclass(frozen=True)
class SwiftMeta:
    """What a Swift checkpoint was trained for, and how training went."""

    data_format: str
    k: int
    drop_actions: list[str]
    drop_action_prefixes: list[str]
    max_source_length: int
    model: str = ""
    dataset: str = ""
    config_hash: str = ""
    best_step: int | None = None
    best_val_loss: float | None = None
    global_step: int = 0
    lengths: list[dict[str, Any]] = field(default_factory=list)

    def check_data(self, data_format: str, k: int) -> None:
        check_trained_for(self.data_format, self.k, data_format, k)


def check_trained_for(trained_format: str, trained_k: int, data_format: str, k: int) -> None:
    """Refuse to feed a checkpoint inputs of another format or window than it was trained on."""
    if (str(data_format), int(k)) != (str(trained_format), int(trained_k)):
        raise ConfigError(
            f"the Swift checkpoint was trained on data.format={trained_format} with "
            f"data.k={trained_k}, but the config asks for data.format={data_format} with "
            f"data.k={k}: use data.format={trained_format} data.k={trained_k}, or train a "
            "checkpoint for this data"
        )


def export_artifact(
    model: PreTrainedModel,
    tokenizer: PreTrainedTokenizerBase,
    meta: SwiftMeta,
    out: Path,
    config_yaml: str,
) -> Path:
    """Write model, tokenizer, metadata and config to ``out.tmp``, then rename it to ``out``."""
    tmp = out.with_name(out.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    model.save_pretrained(str(tmp))
    tokenizer.save_pretrained(str(tmp))
    (tmp / "config.yaml").write_text(config_yaml)
    (tmp / META_FILE).write_text(json.dumps(asdict(meta), indent=1))
    shutil.rmtree(out, ignore_errors=True)
    tmp.rename(out)
    return out


def is_artifact(path: Path) -> bool:
    return (Path(path) / META_FILE).is_file()


@dataclass(frozen=True)
class TrainResult:
    """Where the trained Swift is and what it reached (``path`` is None after a dev run)."""

    path: Path | None
    meta: SwiftMeta | None
    trained: bool  # False when an existing artifact was reused


def reuse_trained(out: Path, *, force: bool = False) -> TrainResult | None:
    """The Swift already exported to ``out``, unless ``force`` asks to train it again
    (decided without loading torch or Lightning)."""
    if force or not is_artifact(out):
        return None
    log.info("reusing the trained Swift at %s (force=true retrains)", out)
    return TrainResult(out, read_meta(out), trained=False)


def read_meta(path: Path) -> SwiftMeta:
    """The metadata of the artifact at ``path``."""
    meta = Path(path) / META_FILE
    if not meta.is_file():
        raise MissingArtifactError(
            f"{path} is not a trained Swift artifact (no {META_FILE}); train one with "
            "`python run.py recipe=train ...`"
        )
    try:
        return SwiftMeta(**json.loads(meta.read_text()))
    except (ValueError, TypeError) as err:
        raise corrupt_artifact(Path(path), err) from err
