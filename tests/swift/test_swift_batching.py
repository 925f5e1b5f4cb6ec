"""Length-grouped batches and dynamic padding."""

import random

import pytest
import torch

from swiftsage.swift.batching import LABEL_PAD, LengthGroupedBatchSampler, Seq2SeqCollator


@pytest.fixture
def lengths() -> list[int]:
    rng = random.Random(3)
    return [rng.randint(50, 1000) for _ in range(500)]


def padded_tokens(batches: list[list[int]], lengths: list[int]) -> int:
    return sum(len(batch) * max(lengths[i] for i in batch) for batch in batches)


def test_every_example_is_drawn_once_per_epoch(lengths):
    for group in (True, False):
        batches = LengthGroupedBatchSampler(lengths, 16, group_by_length=group).batches()
        assert sorted(i for batch in batches for i in batch) == list(range(len(lengths)))
        assert sorted(len(batch) for batch in batches) == [500 % 16] + [16] * (500 // 16)


def test_grouping_pads_far_less_than_random_batches(lengths):
    grouped = LengthGroupedBatchSampler(lengths, 16, mega_batches=8).batches()
    shuffled = LengthGroupedBatchSampler(lengths, 16, group_by_length=False).batches()
    assert padded_tokens(grouped, lengths) < 0.75 * padded_tokens(shuffled, lengths)


def test_the_longest_batch_comes_first_and_batches_are_shuffled(lengths):
    sampler = LengthGroupedBatchSampler(lengths, 16, mega_batches=8)
    batches = sampler.batches()
    assert max(lengths[i] for i in batches[0]) == max(lengths)
    ordered = sorted(batches[1:], key=lambda b: -max(lengths[i] for i in b))
    assert batches[1:] != ordered


def test_epochs_reshuffle_reproducibly(lengths):
    sampler = LengthGroupedBatchSampler(lengths, 16, seed=5)
    first = sampler.batches()
    assert LengthGroupedBatchSampler(lengths, 16, seed=5).batches() == first
    sampler.set_epoch(1)
    assert sampler.batches() != first


def test_evaluation_batches_follow_length_order(lengths):
    batches = LengthGroupedBatchSampler(lengths, 16, shuffle=False).batches()
    flat = [lengths[i] for batch in batches for i in batch]
    assert flat == sorted(lengths, reverse=True)


def test_ranks_get_disjoint_shards_of_equal_size(lengths):
    shards = [
        LengthGroupedBatchSampler(lengths, 16, rank=r, world_size=3, seed=1).batches()
        for r in range(3)
    ]
    assert len({len(shard) for shard in shards}) == 1
    seen = [i for shard in shards for batch in shard for i in batch]
    assert len(seen) == len(set(seen)) >= len(lengths) - 3 * 16


def test_the_collator_pads_sources_with_pad_and_labels_with_the_ignore_index():
    batch = Seq2SeqCollator(pad_token_id=0)(
        [{"input_ids": [5, 6, 1], "labels": [7, 1]}, {"input_ids": [8, 1], "labels": [9, 9, 1]}]
    )
    assert batch["input_ids"].tolist() == [[5, 6, 1], [8, 1, 0]]
    assert batch["attention_mask"].tolist() == [[1, 1, 1], [1, 1, 0]]
    assert batch["labels"].tolist() == [[7, 1, LABEL_PAD], [9, 9, 1]]
    assert batch["input_ids"].dtype == torch.long
