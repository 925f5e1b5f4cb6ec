"""Batches of similar length (less padding) and dynamic padding of tokenised examples."""

from __future__ import annotations

import random
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import torch
from torch.utils.data import Sampler

LABEL_PAD = -100  # ignored by the cross-entropy loss of transformers' seq2seq models


class LengthGroupedBatchSampler(Sampler[list[int]]):
    """Shuffled batches whose examples have similar source lengths.

    With ``group_by_length`` the shuffled indices are cut into mega-batches of
    ``mega_batches`` batches, each sorted by length and cut into batches, and the batches are
    shuffled again; the longest batch always comes first, so a batch size that does not fit
    in memory fails on the first step rather than hours in. Without it, batches are plain
    random draws. Without ``shuffle`` (evaluation), batches follow the length order.

    The sampler shards batches across ``world_size`` ranks itself (equal counts per rank),
    so Lightning's distributed sampler must be off (``use_distributed_sampler=False``).
    """

    def __init__(
        self,
        lengths: Sequence[int],
        batch_size: int,
        *,
        shuffle: bool = True,
        group_by_length: bool = True,
        mega_batches: int = 50,
        seed: int = 0,
        rank: int = 0,
        world_size: int = 1,
    ) -> None:
        if batch_size < 1:
            raise ValueError(f"batch_size must be >= 1, got {batch_size}")
        self.lengths = list(lengths)
        self.batch_size = batch_size
        self.shuffle = shuffle
        self.group_by_length = group_by_length
        self.mega_batches = mega_batches
        self.seed = seed
        self.rank = rank
        self.world_size = world_size
        self.epoch = 0

    def set_epoch(self, epoch: int) -> None:
        """Lightning calls this at each epoch: a new, reproducible shuffle."""
        self.epoch = epoch

    def batches(self) -> list[list[int]]:
        """This rank's batches for the current epoch."""
        rng = random.Random(self.seed * 100_003 + self.epoch)
        order = list(range(len(self.lengths)))
        if self.shuffle:
            rng.shuffle(order)
        if self.group_by_length:
            mega = self.batch_size * self.mega_batches * self.world_size
            span = mega if self.shuffle else max(1, len(order))
            order = [
                i
                for start in range(0, len(order), span)
                for i in sorted(order[start : start + span], key=self._length_desc)
            ]
        batches = [order[i : i + self.batch_size] for i in range(0, len(order), self.batch_size)]
        if self.shuffle and batches:
            rng.shuffle(batches)
            longest = max(range(len(batches)), key=lambda b: self._longest(batches[b]))
            batches.insert(0, batches.pop(longest))
        if self.world_size > 1:
            usable = len(batches) - len(batches) % self.world_size if self.shuffle else len(batches)
            batches = batches[self.rank : usable : self.world_size]
        return batches

    def _length_desc(self, index: int) -> int:
        return -self.lengths[index]

    def _longest(self, batch: list[int]) -> int:
        return max(self.lengths[i] for i in batch)

    def __iter__(self) -> Iterator[list[int]]:
        return iter(self.batches())

    def __len__(self) -> int:
        return len(self.batches())


@dataclass(frozen=True)
class Seq2SeqCollator:
    """Pads a list of tokenised examples to the longest one in the batch."""

    pad_token_id: int

    def __call__(self, rows: Sequence[dict[str, list[int]]]) -> dict[str, torch.Tensor]:
        sources = [row["input_ids"] for row in rows]
        return {
            "input_ids": _pad(sources, self.pad_token_id),
            "attention_mask": _pad([[1] * len(seq) for seq in sources], 0),
            "labels": _pad([row["labels"] for row in rows], LABEL_PAD),
        }


def _pad(sequences: Sequence[Sequence[int]], value: int) -> torch.Tensor:
    width = max(len(seq) for seq in sequences)
    out = torch.full((len(sequences), width), value, dtype=torch.long)
    for row, seq in enumerate(sequences):
        out[row, : len(seq)] = torch.tensor(seq, dtype=torch.long)
    return out
