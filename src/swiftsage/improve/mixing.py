"""A round's training data: the oracle dataset mixed with every harvested example so far.

The round's dataset lives in ``<artifacts>/improve/<hash>/`` (the hash covers the oracle
dataset, the harvested examples and the mix), laid out as a prepared dataset
(``dataset/`` with ``train`` and ``dev``), so Swift's ordinary training reads it. Its
``train`` split holds the oracle examples ``mix.oracle`` times and the harvested ones
``mix.harvested`` times (a fractional part is a seeded sample); ``dev`` is the oracle's,
so every round selects its checkpoint on the same examples. Every row says where it came
from (``module``: ``oracle`` or the agent module that chose the step; ``round``;
``episode``); ``harvest.jsonl`` lists the harvested examples once each.
"""

from __future__ import annotations

import random
import shutil
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from datasets import Dataset, DatasetDict, load_from_disk

from swiftsage import jsonl
from swiftsage.errors import ConfigError
from swiftsage.hashing import config_hash
from swiftsage.improve.config import MixConfig
from swiftsage.improve.harvest import EXAMPLE_COLUMNS

HARVEST_FILE = "harvest.jsonl"


@dataclass(frozen=True)
class MixedData:
    """Where a round's dataset is and how its training split was made up."""

    path: Path
    oracle: int  # oracle examples in the training split (with repeats)
    harvested: int  # harvested examples in the training split (with repeats)
    distinct_harvested: int


def oracle_rows(dataset: Path, split: str) -> list[dict[str, Any]]:
    """The oracle dataset's ``split`` with the provenance columns filled in."""
    rows = load_from_disk(str(dataset / "dataset"))[split].to_list()
    return [{**row, "module": "oracle", "round": 0, "episode": ""} for row in rows]


def oracle_pairs(dataset: Path) -> set[tuple[str, str]]:
    """The oracle's training ``(input, target)`` pairs, which harvests never repeat."""
    train = load_from_disk(str(dataset / "dataset"))["train"]
    return set(zip(train["input"], train["target"], strict=True))


def weighted(rows: Sequence[dict[str, Any]], weight: float, rng: random.Random) -> list[dict]:
    """``rows`` ``int(weight)`` times, plus a seeded sample for the fractional part."""
    if weight < 0:
        raise ConfigError(f"improve.mix weights must be >= 0, got {weight}")
    whole, part = int(weight), weight - int(weight)
    extra = rng.sample(list(rows), round(part * len(rows))) if part else []
    return [*rows] * whole + extra


def mix_dataset(artifacts: Path, oracle: Path, harvested: Sequence[dict[str, Any]],
                mix: MixConfig) -> MixedData:  # fmt: skip
    """Write (or reuse) the round's dataset of ``oracle`` mixed with ``harvested``."""
    key = {
        "oracle": oracle.name,
        "harvested": config_hash([[row[c] for c in EXAMPLE_COLUMNS] for row in harvested]),
        "mix": {"oracle": mix.oracle, "harvested": mix.harvested, "seed": mix.seed},
    }
    out = Path(artifacts) / "improve" / config_hash(key)
    rng = random.Random(mix.seed)
    train = weighted(oracle_rows(oracle, "train"), mix.oracle, rng)
    extra = weighted(harvested, mix.harvested, rng)
    mixed = MixedData(out, len(train), len(extra), len(harvested))
    if (out / "dataset").exists():
        return mixed
    rows = train + extra
    rng.shuffle(rows)
    splits = DatasetDict({
        "train": Dataset.from_dict({c: [r[c] for r in rows] for c in EXAMPLE_COLUMNS}),
        "dev": Dataset.from_list(oracle_rows(oracle, "dev")).select_columns(list(EXAMPLE_COLUMNS)),
    })  # fmt: skip
    tmp = out.with_name(out.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    splits.save_to_disk(str(tmp / "dataset"))
    for row in harvested:
        jsonl.append_line(tmp / HARVEST_FILE, row, sync=False)
    shutil.rmtree(out, ignore_errors=True)
    tmp.rename(out)
    return mixed
