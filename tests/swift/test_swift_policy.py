"""Save → load → propose: batched beam search over a trained t5_tiny, and loading errors."""

import math

import pytest
from datasets import load_from_disk

from swiftsage.config.run import RunConfig
from swiftsage.errors import ConfigError
from swiftsage.swift.artifact import MissingArtifactError
from swiftsage.swift.backbone import ModelLoadError
from swiftsage.swift.engine import TorchEngine
from swiftsage.swift.policy import SwiftPolicy, load_policy


@pytest.fixture(scope="module")
def trained(trained_tiny_swift):
    cfg, _, result = trained_tiny_swift
    run = RunConfig.of(cfg)
    dev = load_from_disk(str(run.dataset / "dataset"))["dev"]
    return run, result.path, list(dev["input"])


def test_propose_returns_k_distinct_non_empty_candidates_per_context(trained):
    _, path, contexts = trained
    policy = SwiftPolicy.from_artifact(path, data_format="v4", k=10)
    assert isinstance(policy.engine, TorchEngine) and policy.engine.device.type == "cpu"
    ranked = policy.propose(contexts[:4])
    assert len(ranked) == 4
    for candidates in ranked:
        assert len(candidates) == 5 == len(set(candidates))
        assert all(candidate.strip() for candidate in candidates)
    assert all(len(c) <= 3 for c in policy.propose(contexts[:2], k=3))
    assert len(policy.propose(contexts[:1], k=8)[0]) == 8  # beams widen to k


def test_rank_gives_each_candidate_its_beams_probability(trained):
    _, path, contexts = trained
    policy = SwiftPolicy.from_artifact(path)
    ranked = policy.rank(contexts[:4])
    assert [list(c) for c in ranked] == policy.propose(contexts[:4])
    sources = policy.tokenizer(contexts[:4], truncation=True, max_length=128)["input_ids"]
    beams = policy.engine.search(sources, num_beams=5, max_new_tokens=policy.max_new_tokens)
    for candidates, found in zip(ranked, beams, strict=True):
        assert len(candidates.probabilities) == len(candidates)
        assert all(0 < p <= 1 for p in candidates.probabilities)
        first = policy.tokenizer.decode(found[0].ids, skip_special_tokens=True).strip()
        assert candidates.probability(first) == pytest.approx(math.exp(found[0].log_probability))
        assert candidates.probability("not a candidate") is None


def test_batching_keeps_each_context_its_own_answer(trained):
    _, path, contexts = trained
    policy = SwiftPolicy.from_artifact(path, batch_size=3)
    mixed = sorted(contexts, key=len)[::7]  # different lengths: padding and reordering
    batched = policy.propose(mixed)
    alone = [policy.propose([context])[0] for context in mixed]
    assert [b[0] for b in batched] == [a[0] for a in alone]


def test_the_config_finds_the_trained_artifact(trained):
    cfg, _, contexts = trained
    policy = load_policy(cfg.model, cfg.data, cfg.swift)
    assert policy.num_beams == cfg.model.generation.num_beams
    assert policy.max_source_length == cfg.model.max_source_length == 128
    assert len(policy.propose(contexts[:1])[0]) == 5


def test_a_checkpoint_refuses_data_of_another_format_or_k(trained):
    _, path, _ = trained
    with pytest.raises(ConfigError, match=r"data\.k=10.*data\.k=5"):
        SwiftPolicy.from_artifact(path, data_format="v4", k=5)
    with pytest.raises(ConfigError, match=r"data\.format=v4"):
        SwiftPolicy.from_artifact(path, data_format="readable", k=10)


def test_an_untrained_config_says_how_to_train_it(compose_run, tmp_path):
    cfg = compose_run("data=tiny", "model=t5_tiny", f"paths.artifacts={tmp_path}")
    with pytest.raises(
        MissingArtifactError, match=r"python run\.py recipe=train data=tiny model=t5_tiny"
    ):
        load_policy(cfg.model, cfg.data, cfg.swift)


def test_the_released_checkpoint_checks_the_data_then_fails_offline_clearly(compose_run, tmp_path):
    cfg = compose_run("model=swift_sw", "data.k=5", f"paths.artifacts={tmp_path}")
    with pytest.raises(ConfigError, match=r"data\.k=10"):
        load_policy(cfg.model, cfg.data, cfg.swift)
    cfg = compose_run("model=swift_sw", f"paths.artifacts={tmp_path}")
    with pytest.raises(ModelLoadError, match=r"yuchenlin/swift_sw.*model=t5_tiny"):
        load_policy(cfg.model, cfg.data, cfg.swift)
