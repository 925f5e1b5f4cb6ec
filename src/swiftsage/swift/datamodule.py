"""The prepared Swift dataset as tokenised, length-grouped, dynamically padded batches."""

from __future__ import annotations

import hashlib
import json
import logging
import shutil
from dataclasses import dataclass
from pathlib import Path

from datasets import DatasetDict, load_from_disk
from lightning import LightningDataModule
from torch.utils.data import DataLoader
from transformers import PreTrainedTokenizerBase

from swiftsage.hashing import config_hash
from swiftsage.swift.batching import LengthGroupedBatchSampler, Seq2SeqCollator

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class SplitLengths:
    """Token counts of one split before truncation, and how many examples were cut."""

    split: str
    examples: int
    sources_truncated: int
    targets_truncated: int
    longest_source: int
    longest_target: int
    mean_source: float

    def describe(self, max_source_length: int, max_target_length: int) -> str:
        return (
            f"{self.split}: {self.examples:,} examples, source tokens mean "
            f"{self.mean_source:.0f} / max {self.longest_source} "
            f"({self.sources_truncated:,} cut to {max_source_length}), target tokens max "
            f"{self.longest_target} ({self.targets_truncated:,} cut to {max_target_length})"
        )


def tokenizer_fingerprint(tokenizer: PreTrainedTokenizerBase) -> str:
    """A hash of everything that decides how ``tokenizer`` splits text.

    The backend's padding and truncation state is left out: it changes with every call.
    """
    backend = getattr(tokenizer, "backend_tokenizer", None)
    if backend is None:
        text = repr(sorted(tokenizer.get_vocab().items()))
    else:
        spec = json.loads(backend.to_str())
        spec.pop("truncation", None)
        spec.pop("padding", None)
        text = json.dumps(spec, sort_keys=True)
    return hashlib.sha256(text.encode("utf-8")).hexdigest()[:16]


class SwiftDataModule(LightningDataModule):
    """Train/dev batches of the dataset prepared in ``dataset_dir`` (``<artifacts>/data/<hash>``).

    Tokenised splits are cached under ``dataset_dir/tokenized/<hash>`` (the hash covers the
    tokenizer and the length limits), written under a temporary name and renamed. Sources
    longer than ``max_source_length`` and targets longer than ``max_target_length`` tokens
    are truncated and counted (:attr:`lengths`).
    """

    def __init__(
        self,
        dataset_dir: Path,
        tokenizer: PreTrainedTokenizerBase,
        *,
        batch_size: int,
        eval_batch_size: int,
        max_source_length: int,
        max_target_length: int,
        group_by_length: bool = True,
        num_workers: int = 0,
        seed: int = 0,
    ) -> None:
        super().__init__()
        self.dataset_dir = Path(dataset_dir)
        self.tokenizer = tokenizer
        self.batch_size = batch_size
        self.eval_batch_size = eval_batch_size
        self.max_source_length = max_source_length
        self.max_target_length = max_target_length
        self.group_by_length = group_by_length
        self.num_workers = num_workers
        self.seed = seed
        self.splits: DatasetDict | None = None
        key = {
            "tokenizer": tokenizer_fingerprint(tokenizer),
            "max_source_length": max_source_length,
            "max_target_length": max_target_length,
        }
        self.cache_dir = self.dataset_dir / "tokenized" / config_hash(key)

    def prepare_data(self) -> None:
        """Tokenise every split once (Lightning runs this on one process per machine)."""
        if self.cache_dir.exists():
            return
        raw = load_from_disk(str(self.dataset_dir / "dataset"))
        tokenised = DatasetDict(
            {
                split: rows.map(
                    self._tokenise,
                    batched=True,
                    remove_columns=rows.column_names,
                    keep_in_memory=True,  # no cache files inside the prepared dataset
                    new_fingerprint=f"{self.cache_dir.name}-{split}",  # skips hashing self
                )
                for split, rows in raw.items()
            }
        )
        tmp = self.cache_dir.with_name(self.cache_dir.name + ".tmp")
        shutil.rmtree(tmp, ignore_errors=True)
        tokenised.save_to_disk(str(tmp))
        tmp.rename(self.cache_dir)

    def _tokenise(self, batch: dict[str, list]) -> dict[str, list]:
        full_sources = self.tokenizer(batch["input"])["input_ids"]
        full_targets = self.tokenizer(batch["target"])["input_ids"]
        sources = self.tokenizer(
            batch["input"], truncation=True, max_length=self.max_source_length
        )["input_ids"]
        targets = self.tokenizer(
            batch["target"], truncation=True, max_length=self.max_target_length
        )["input_ids"]
        return {
            "input_ids": sources,
            "labels": targets,
            "source_tokens": [len(ids) for ids in full_sources],
            "target_tokens": [len(ids) for ids in full_targets],
        }

    def setup(self, stage: str | None = None) -> None:
        if self.splits is None:
            self.prepare_data()
            self.splits = load_from_disk(str(self.cache_dir))
            for lengths in self.lengths:
                log.info(lengths.describe(self.max_source_length, self.max_target_length))

    @property
    def lengths(self) -> list[SplitLengths]:
        """Per split: token counts and how many sources/targets were truncated."""
        assert self.splits is not None, "call setup() first"
        out = []
        for split, rows in self.splits.items():
            sources, targets = rows["source_tokens"], rows["target_tokens"]
            out.append(
                SplitLengths(
                    split=split,
                    examples=len(rows),
                    sources_truncated=sum(n > self.max_source_length for n in sources),
                    targets_truncated=sum(n > self.max_target_length for n in targets),
                    longest_source=max(sources, default=0),
                    longest_target=max(targets, default=0),
                    mean_source=sum(sources) / max(1, len(sources)),
                )
            )
        return out

    def train_dataloader(self) -> DataLoader:
        return self._loader("train", self.batch_size, shuffle=True)

    def val_dataloader(self) -> DataLoader:
        return self._loader("dev", self.eval_batch_size, shuffle=False)

    def _loader(self, split: str, batch_size: int, *, shuffle: bool) -> DataLoader:
        assert self.splits is not None, "call setup() first"
        rows = self.splits[split].select_columns(["input_ids", "labels"])
        lengths = [min(n, self.max_source_length) for n in self.splits[split]["source_tokens"]]
        trainer = self.trainer
        sampler = LengthGroupedBatchSampler(
            lengths,
            batch_size,
            shuffle=shuffle,
            group_by_length=self.group_by_length or not shuffle,
            seed=self.seed,
            rank=trainer.global_rank if trainer is not None else 0,
            world_size=trainer.world_size if trainer is not None else 1,
        )
        return DataLoader(
            rows,
            batch_sampler=sampler,
            collate_fn=Seq2SeqCollator(self.tokenizer.pad_token_id),
            num_workers=self.num_workers,
            persistent_workers=self.num_workers > 0,
        )
