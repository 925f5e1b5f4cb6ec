"""The CTranslate2 runtime: the torch search's beams from a converted copy, the copy made
once per compute type and reused, and what it changes of a run's identity."""

import os
import shutil

import pytest
import torch
from datasets import load_from_disk
from hydra.errors import ConfigCompositionException

from swiftsage.config.identity import run_identity
from swiftsage.config.paths import swift_key
from swiftsage.config.run import RunConfig
from swiftsage.swift.backbone import ModelLoadError, load_pretrained
from swiftsage.swift.beam_search import beam_search
from swiftsage.swift.config import ComputeType, CT2Config, SwiftRuntime
from swiftsage.swift.ct2_convert import converted_dir
from swiftsage.swift.ct2_engine import CT2Engine, Finished, stop
from swiftsage.swift.policy import SwiftPolicy, load_policy

BEAMS, NEW_TOKENS = 5, 16
# CTranslate2 and torch sum the same float32 log-probabilities in another order
SCORE_TOLERANCE = 1e-3  # per token: a score is log-probability / length


@pytest.fixture(scope="module")
def trained(trained_tiny_swift):
    cfg, _, result = trained_tiny_swift
    dev = load_from_disk(str(RunConfig.of(cfg).dataset / "dataset"))["dev"]
    return result.path, list(dev["input"])


def ct2_policy(path, compute_type=ComputeType.float32, **settings) -> SwiftPolicy:
    return SwiftPolicy.from_artifact(path, runtime=SwiftRuntime.ctranslate2,
                                     ct2=CT2Config(compute_type, 1), **settings)  # fmt: skip


def test_float32_gives_torchs_candidates_on_every_dev_context(trained):
    path, contexts = trained
    torch_policy = SwiftPolicy.from_artifact(path, device="cpu")
    ct2 = ct2_policy(path)
    assert ct2.propose(contexts) == torch_policy.propose(contexts)
    assert ct2.propose(contexts[:6], k=8) == torch_policy.propose(contexts[:6], k=8)
    for ours, theirs in zip(ct2.rank(contexts[:6]), torch_policy.rank(contexts[:6]), strict=True):
        # exp of a log-probability summed over up to NEW_TOKENS tokens
        assert ours.probabilities == pytest.approx(
            theirs.probabilities, rel=NEW_TOKENS * SCORE_TOLERANCE
        )


def test_float32_beams_and_scores_match_torchs_search(trained):
    path, contexts = trained
    model, tokenizer = load_pretrained(path)
    engine = ct2_policy(path).engine
    assert isinstance(engine, CT2Engine)
    sources = tokenizer(contexts, truncation=True, max_length=128)["input_ids"]
    ours = engine.scored_search(sources, num_beams=BEAMS, max_new_tokens=NEW_TOKENS)
    for ids, beams in zip(sources, ours, strict=True):
        expected = beam_search(model.eval(), torch.tensor([ids]), torch.ones(1, len(ids)),
                               num_beams=BEAMS, max_new_tokens=NEW_TOKENS)[0]  # fmt: skip
        assert [list(h.ids) for h in beams] == [beam.ids for beam in expected]
        for beam in beams:
            labels = torch.tensor([beam.ids])
            with torch.inference_mode():
                logits = model(input_ids=torch.tensor([ids]), labels=labels).logits
            summed = torch.log_softmax(logits[0], -1).gather(1, labels[0, :, None]).sum()
            assert abs(beam.score - float(summed) / len(beam.ids)) < SCORE_TOLERANCE
    assert engine.cut_searches > 0  # the exact stop was needed somewhere


def test_int8_ranks_from_a_quantised_copy(trained):
    path, contexts = trained
    ranked = ct2_policy(path, ComputeType.int8, batch_size=3).propose(contexts[:4])
    assert all(len(candidates) == 5 == len(set(candidates)) for candidates in ranked)


def test_the_copy_is_converted_once_reused_and_redone_with_force_or_new_weights(trained, tmp_path):
    source, _ = trained
    path = tmp_path / "swift" / source.name
    shutil.copytree(source, path)
    out = converted_dir(path, ComputeType.int8)
    assert out == tmp_path / "swift" / f"{source.name}.ctranslate2" / "int8"  # next to it
    ct2_policy(path, ComputeType.int8)
    mark = out / "mark"
    mark.touch()
    ct2_policy(path, ComputeType.int8)
    assert mark.exists()  # reused
    ct2_policy(path, ComputeType.int8, force=True)
    assert not mark.exists()  # converted again
    mark.touch()
    weights = next(path.glob("*.safetensors"))
    os.utime(weights, ns=(weights.stat().st_atime_ns, weights.stat().st_mtime_ns + 10**9))
    ct2_policy(path, ComputeType.int8)
    assert not mark.exists()  # retrained weights under the same key: converted again
    assert sorted(p.name for p in path.iterdir()) == sorted(p.name for p in source.iterdir())


def test_through_the_config_the_run_loads_its_ctranslate2_copy(compose_run, tiny_stack, trained):
    _, contexts = trained
    run = compose_run(*tiny_stack, "model.runtime=ctranslate2", "model.ct2.compute_type=float32")
    policy = load_policy(run.model, run.data, run.swift)
    assert isinstance(policy.engine, CT2Engine)
    assert converted_dir(run.swift, ComputeType.float32).is_dir()
    assert len(policy.propose(contexts[:1])[0]) == 5


def test_the_released_checkpoint_fails_offline_clearly_under_ctranslate2(compose_run, tmp_path):
    cfg = compose_run("model=swift_sw", "model.runtime=ctranslate2", f"paths.artifacts={tmp_path}")
    with pytest.raises(ModelLoadError, match=r"yuchenlin/swift_sw.*model=t5_tiny"):
        load_policy(cfg.model, cfg.data, cfg.swift)
    assert not (tmp_path / "swift").exists()  # nothing half-converted


def finished(*hypotheses: tuple[int, float]) -> list[Finished]:
    """Hypotheses ``(length, summed log-probability)``, each with ids of its own."""
    return [Finished((n, length), raw / length, length)
            for n, (length, raw) in enumerate(hypotheses)]  # fmt: skip


SETTINGS = {"num_beams": 2, "max_new_tokens": 4, "length_penalty": 1.0}
# two finish at step 2; a better one (normalised) at step 4, when torch may have stopped
AMBIGUOUS = finished((2, -1.0), (2, -1.2), (4, -1.4), (4, -3.0))


def test_stop_keeps_the_full_search_when_later_hypotheses_do_not_rank():
    hypotheses = finished((2, -0.2), (2, -0.4), (4, -3.0), (4, -3.2))
    beams = stop(hypotheses, **SETTINGS).beams
    assert beams is not None and [h.length for h in beams] == [2, 2]


def test_stop_asks_for_the_open_beams_where_the_bound_cannot_tell():
    assert stop(AMBIGUOUS, **SETTINGS).check == 2
    # the best open beam after step 2 summed -1.3: -0.65 cannot beat -0.6, torch stops there
    stopped = stop(AMBIGUOUS, **SETTINGS, open_best={2: -1.3}).beams
    assert stopped is not None and [h.score for h in stopped] == pytest.approx([-0.5, -0.6])
    assert stop(AMBIGUOUS, **SETTINGS, open_best={2: None}).beams == stopped
    # it summed -1.0: -0.5 beats -0.6, torch goes on to the step-4 hypothesis
    going_on = stop(AMBIGUOUS, **SETTINGS, open_best={2: -1.0}).beams
    assert going_on is not None and [h.score for h in going_on] == pytest.approx([-0.35, -0.5])


def test_stop_needs_num_beams_finished_before_it_can_stop():
    hypotheses = finished((1, -0.1), (4, -2.0), (4, -2.4))
    beams = stop(hypotheses, **SETTINGS).beams
    assert beams is not None and [h.length for h in beams] == [1, 4]


EVALUATE = ("recipe=evaluate", "agent=swift_only", "data=tiny", "model=t5_tiny")


def test_a_torch_run_keeps_its_identity_and_a_ctranslate2_run_gets_its_own(compose_cfg):
    torch_cfg = compose_cfg(*EVALUATE)
    identity = run_identity(RunConfig.of(torch_cfg))
    assert not {"runtime", "ct2"} & set(identity["swift"]["model"])
    int8 = run_identity(RunConfig.of(compose_cfg(*EVALUATE, "model.runtime=ctranslate2",
                                    "model.ct2.compute_type=int8")))  # fmt: skip
    assert int8["swift"]["model"]["runtime"] == {"engine": "ctranslate2", "compute_type": "int8"}
    assert {**int8["swift"]["model"], "runtime": None} == {**identity["swift"]["model"],
                                                          "runtime": None}  # fmt: skip
    threads = compose_cfg(*EVALUATE, "model.runtime=ctranslate2", "model.ct2.compute_type=int8",
                          "model.ct2.intra_threads=2")  # fmt: skip
    assert run_identity(RunConfig.of(threads)) == int8
    float32 = compose_cfg(*EVALUATE, "model.runtime=ctranslate2", "model.ct2.compute_type=float32")
    assert run_identity(RunConfig.of(float32)) != int8
    # the trained weights are the same: the runtime is no part of the artifact's key
    keys = {
        str(swift_key(r.model, r.trainer, r.dataset))
        for r in map(RunConfig.of, (torch_cfg, float32))
    }
    assert len(keys) == 1


@pytest.mark.parametrize("override", ["model.runtime=onnx", "model.ct2.compute_type=int4"])
def test_an_unknown_runtime_or_compute_type_fails_when_composed(compose_cfg, override):
    with pytest.raises(ConfigCompositionException) as err:
        compose_cfg(*EVALUATE, override)
    assert override.split("=")[0].split(".")[-1] in f"{err.value} {err.value.__cause__}"
