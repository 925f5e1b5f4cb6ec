"""Swift's batched beam search returns what ``transformers``' own beam search returns."""

import pytest
import torch
from datasets import load_from_disk
from transformers.integrations.sdpa_attention import sdpa_attention_forward

from swiftsage.config.run import RunConfig
from swiftsage.swift.backbone import load_pretrained
from swiftsage.swift.beam_search import Beam, beam_search, grouped_cross_attention

BEAMS, NEW_TOKENS = 5, 16


@pytest.fixture(scope="module")
def model_and_inputs(trained_tiny_swift):
    cfg, _, result = trained_tiny_swift
    model, tokenizer = load_pretrained(result.path)
    dev = load_from_disk(str(RunConfig.of(cfg).dataset / "dataset"))["dev"]
    contexts = sorted(dev["input"], key=len)[::3][:8]  # short to long: padding in a batch
    return model.eval(), tokenizer, contexts


def reference(model, tokenizer, context: str) -> list[list[int]]:
    """``model.generate``'s beams for one context: new tokens up to the first EOS."""
    inputs = tokenizer([context], truncation=True, max_length=128, return_tensors="pt")
    output = model.generate(
        **inputs,
        num_beams=BEAMS,
        num_return_sequences=BEAMS,
        max_new_tokens=NEW_TOKENS,
        min_new_tokens=1,
        do_sample=False,
    )
    eos = tokenizer.eos_token_id
    beams = [row.tolist()[1:] for row in output]  # after the decoder's start token
    return [ids[: ids.index(eos) + 1] if eos in ids else ids for ids in beams]


def searched(model, tokenizer, contexts: list[str], encoder_batch_size=None) -> list[list[Beam]]:
    inputs = tokenizer(contexts, padding=True, truncation=True, max_length=128, return_tensors="pt")
    return beam_search(
        model,
        inputs["input_ids"],
        inputs["attention_mask"],
        num_beams=BEAMS,
        max_new_tokens=NEW_TOKENS,
        encoder_batch_size=encoder_batch_size,
    )


def ours(model, tokenizer, contexts: list[str], encoder_batch_size=None) -> list[list[list[int]]]:
    found = searched(model, tokenizer, contexts, encoder_batch_size)
    return [[beam.ids for beam in beams] for beams in found]


def test_each_context_gets_the_beams_of_transformers_generate(model_and_inputs):
    model, tokenizer, contexts = model_and_inputs
    expected = [reference(model, tokenizer, context) for context in contexts]
    assert [ours(model, tokenizer, [context])[0] for context in contexts] == expected
    batched = ours(model, tokenizer, contexts)
    assert batched == expected  # padded together, with beams retiring at different steps
    assert ours(model, tokenizer, contexts, encoder_batch_size=1) == expected
    assert any(len(ids) < NEW_TOKENS for beams in batched for ids in beams)
    assert all(ids and len(ids) <= NEW_TOKENS for beams in batched for ids in beams)


def test_each_beam_carries_the_summed_log_probability_of_its_tokens(model_and_inputs):
    model, tokenizer, contexts = model_and_inputs
    for context, beams in zip(contexts, searched(model, tokenizer, contexts), strict=True):
        inputs = tokenizer([context], truncation=True, max_length=128, return_tensors="pt")
        for beam in beams:
            labels = torch.tensor([beam.ids])
            with torch.inference_mode():
                logits = model(**inputs, labels=labels).logits
            summed = torch.log_softmax(logits[0], -1).gather(1, labels[0, :, None]).sum()
            assert beam.log_probability == pytest.approx(float(summed), abs=1e-4)


def test_beams_of_a_context_share_its_keys_and_values():
    torch.manual_seed(0)
    module = torch.nn.Module()
    module.is_causal = False
    contexts, beams, heads, length, dim = 3, 4, 2, 7, 8
    query = torch.randn(contexts * beams, heads, 1, dim)
    key, value = torch.randn(2, contexts, heads, length, dim)
    mask = torch.ones(contexts, 1, 1, length, dtype=torch.bool)
    mask[0, ..., 5:] = False
    bias = torch.randn(1, heads, 1, length)

    grouped, _ = grouped_cross_attention(module, query, key, value, mask, position_bias=bias)
    repeat = {"repeats": beams, "dim": 0}
    plain, _ = sdpa_attention_forward(
        module,
        query,
        key.repeat_interleave(**repeat),
        value.repeat_interleave(**repeat),
        mask.repeat_interleave(**repeat),
        position_bias=bias,
    )
    assert grouped.shape == plain.shape == (contexts * beams, 1, heads, dim)
    torch.testing.assert_close(grouped, plain)
