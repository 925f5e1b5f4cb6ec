"""Beam search over many contexts at once, for seq2seq models with an encoder-decoder cache.

It ranks hypotheses as ``transformers``' beam search does (sum of log-probabilities divided
by ``length ** length_penalty``, ``2 * num_beams`` candidates per step of which only the top
``num_beams`` can finish, the same stopping heuristic) and returns the same generations, but
does much less work per step:

- the first step runs once per context rather than once per beam;
- a context's encoder states and cross-attention keys/values are stored once and shared by
  all its beams (:func:`grouped_cross_attention`), so they are never copied or reordered;
- a context whose best open beam can no longer beat its finished ones leaves the batch,
  so one long generation does not keep the whole batch decoding.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import torch
from torch.nn.functional import pad
from transformers import AttentionInterface, DynamicCache, EncoderDecoderCache, PreTrainedModel
from transformers.integrations.sdpa_attention import sdpa_attention_forward
from transformers.masking_utils import AttentionMaskInterface, sdpa_mask
from transformers.modeling_outputs import BaseModelOutput

GROUPED_ATTENTION = "swiftsage_beam_groups"


def grouped_cross_attention(
    module: torch.nn.Module,
    query: torch.Tensor,
    key: torch.Tensor,
    value: torch.Tensor,
    attention_mask: torch.Tensor | None,
    **kwargs: Any,
) -> tuple[torch.Tensor, None]:
    """SDPA attention in which ``query`` may hold several beams per row of ``key``/``value``.

    With as many query rows as key rows this is plain SDPA. With ``beams`` times as many
    (consecutive beams of one context), the beams become the query length of one attention
    over their context's keys: the same result without repeating the keys per beam.
    """
    contexts, rows = key.shape[0], query.shape[0]
    if rows == contexts:
        return sdpa_attention_forward(module, query, key, value, attention_mask, **kwargs)
    _, heads, _, head_dim = query.shape  # (contexts * beams, heads, 1, head_dim)
    beams = rows // contexts
    grouped = query.view(contexts, beams, heads, head_dim).transpose(1, 2)
    output, _ = sdpa_attention_forward(module, grouped, key, value, attention_mask, **kwargs)
    return output.reshape(rows, 1, heads, head_dim), None  # (rows, query length, heads, dim)


AttentionInterface.register(GROUPED_ATTENTION, grouped_cross_attention)
AttentionMaskInterface.register(GROUPED_ATTENTION, sdpa_mask)


@dataclass(frozen=True)
class Beam:
    """A finished generation: its token ids (up to and including the end-of-sequence token,
    when it ended on one) and the summed log-probability of those tokens."""

    ids: list[int]
    log_probability: float


@torch.inference_mode()
def beam_search(
    model: PreTrainedModel,
    input_ids: torch.Tensor,
    attention_mask: torch.Tensor,
    *,
    num_beams: int,
    max_new_tokens: int,
    min_new_tokens: int = 1,
    encoder_batch_size: int | None = None,
) -> list[list[Beam]]:
    """The ``num_beams`` best generations of every context, best first.

    Uses the model's ``decoder_start_token_id``, ``eos_token_id`` and ``length_penalty``;
    a generation ends with its end-of-sequence token unless it reached ``max_new_tokens``.
    ``encoder_batch_size`` contexts are encoded at a time (default: all); on a CPU,
    encoding one at a time avoids computing attention over the padding. ``model`` is
    switched to :func:`grouped_cross_attention`, which is plain SDPA wherever queries and
    keys have as many rows, so training and ``generate`` are unaffected.
    """
    if model.config._attn_implementation != GROUPED_ATTENTION:
        model.set_attn_implementation(GROUPED_ATTENTION)
    generation = model.generation_config
    length_penalty = 1.0 if generation.length_penalty is None else generation.length_penalty
    device = input_ids.device
    eos_ids = torch.tensor(_as_list(generation.eos_token_id), device=device)
    count = input_ids.shape[0]

    states = _encode(model, input_ids, attention_mask, encoder_batch_size or count)
    mask = attention_mask
    cache = EncoderDecoderCache(DynamicCache(), DynamicCache())
    active = torch.arange(count, device=device)  # contexts still decoding, in row order
    sequences = torch.full((count, 1), model.config.decoder_start_token_id, device=device)
    scores = torch.zeros(count, 1, device=device)  # open beams' summed log-probabilities
    best = torch.full((count, num_beams), -torch.inf, device=device)  # finished, best first
    best_tokens = torch.zeros(count, num_beams, max_new_tokens, dtype=torch.long, device=device)
    generations: list[list[Beam]] = [[] for _ in range(count)]

    for step in range(max_new_tokens):
        logits = model(
            encoder_outputs=BaseModelOutput(last_hidden_state=states),
            attention_mask=mask,
            decoder_input_ids=sequences[:, -1:],
            cache=cache,
            use_cache=True,
        ).logits[:, -1]
        log_probs = torch.log_softmax(logits.float(), dim=-1)
        if step < min_new_tokens:
            log_probs[:, eos_ids] = -torch.inf
        width, vocab = scores.shape[1], log_probs.shape[-1]
        totals = (scores.unsqueeze(-1) + log_probs.view(len(active), width, vocab)).flatten(1)
        top_scores, top_index = totals.topk(2 * num_beams, dim=1)
        rows = top_index // vocab + width * torch.arange(len(active), device=device)[:, None]
        candidates = torch.cat([sequences[rows], (top_index % vocab).unsqueeze(-1)], dim=-1)
        ends = torch.isin(candidates[..., -1], eos_ids) | (step == max_new_tokens - 1)
        length = (step + 1) ** length_penalty

        # of the top num_beams candidates, those that ended join the finished if they rank
        ended = top_scores[:, :num_beams].masked_fill(~ends[:, :num_beams], -torch.inf)
        best = _keep_best(best, best_tokens, ended / length, candidates[:, :num_beams, 1:])
        # the best num_beams candidates still open carry on
        scores, keep = top_scores.masked_fill(ends, -torch.inf).topk(num_beams, dim=1)
        rows = rows.gather(1, keep)
        sequences = candidates.gather(1, keep.unsqueeze(-1).expand(-1, -1, step + 2))
        improvable = best[:, -1] < scores[:, 0] / length
        if step == max_new_tokens - 1:
            improvable[:] = False
        staying = improvable.nonzero().squeeze(1)
        if len(staying) < len(active):
            done = ~improvable
            _collect(generations, active[done], best_tokens[done], best[done], eos_ids,
                     length_penalty)  # fmt: skip
            if len(staying) == 0:
                break
            active, states, mask = active[staying], states[staying], mask[staying]
            best, best_tokens = best[staying], best_tokens[staying]
            cache.cross_attention_cache.batch_select_indices(staying)
            scores, rows, sequences = scores[staying], rows[staying], sequences[staying]
        # transformers annotates torch.LongTensor; any int64 Tensor is what it indexes with
        cache.self_attention_cache.reorder_cache(rows.flatten())  # type: ignore[arg-type]
        sequences = sequences.flatten(0, 1)
    return generations


def _keep_best(
    best: torch.Tensor, best_tokens: torch.Tensor, scores: torch.Tensor, tokens: torch.Tensor
) -> torch.Tensor:
    """Merge new finished hypotheses into the best ones; updates ``best_tokens`` in place.

    ``best``: (contexts, beams) scores, best first; ``best_tokens``: their token ids, padded
    to ``max_new_tokens``; ``scores``/``tokens``: the candidates, ``-inf`` if not finished.
    """
    merged, kept = torch.cat([best, scores], dim=1).topk(best.shape[1], dim=1)
    length = tokens.shape[-1]
    merged_tokens = torch.cat([best_tokens[:, :, :length], tokens], dim=1)
    best_tokens[:, :, :length] = merged_tokens.gather(1, kept[..., None].expand(-1, -1, length))
    return merged


def _collect(
    generations: list[list[Beam]],
    contexts: torch.Tensor,
    tokens: torch.Tensor,
    scores: torch.Tensor,
    eos_ids: torch.Tensor,
    length_penalty: float,
) -> None:
    """Store the finished generations of ``contexts``, each cut after its first EOS, with
    its summed log-probability (its ``score`` was divided by ``length ** length_penalty``)."""
    is_eos = torch.isin(tokens, eos_ids)
    lengths = torch.where(is_eos.any(-1), is_eos.int().argmax(-1) + 1, tokens.shape[-1])
    for context, ranked, ranked_lengths, ranked_scores in zip(
        contexts.tolist(), tokens.tolist(), lengths.tolist(), scores.tolist(), strict=True
    ):
        generations[context] = [
            Beam(ids[:n], score * n**length_penalty)
            for ids, n, score in zip(ranked, ranked_lengths, ranked_scores, strict=True)
        ]


def _encode(
    model: PreTrainedModel, input_ids: torch.Tensor, attention_mask: torch.Tensor, batch: int
) -> torch.Tensor:
    """Encoder states of all contexts, ``batch`` at a time, padded to the inputs' length."""
    encoder, length = model.get_encoder(), input_ids.shape[1]
    chunks = []
    for start in range(0, input_ids.shape[0], batch):
        ids, mask = input_ids[start : start + batch], attention_mask[start : start + batch]
        width = int(mask.sum(dim=1).max())  # drop the columns that are padding in every row
        states = encoder(input_ids=ids[:, :width], attention_mask=mask[:, :width])
        chunks.append(pad(states.last_hidden_state, (0, 0, 0, length - width)))
    return torch.cat(chunks)


def _as_list(token_ids: int | list[int] | None) -> list[int]:
    if token_ids is None:
        raise ValueError("beam search needs the model's eos_token_id (its generation_config)")
    return [token_ids] if isinstance(token_ids, int) else list(token_ids)
