"""What runs Swift's beam search: the interface ``SwiftPolicy`` needs, and the torch engine.

An engine takes tokenised sources and returns every context's ``num_beams`` best
generations (:class:`~swiftsage.swift.beam_search.Beam`: token ids up to and including the
end-of-sequence token, and their log-probability; best first), ranked as
:func:`~swiftsage.swift.beam_search.beam_search` ranks them. The CTranslate2 engine
(:mod:`swiftsage.swift.ct2_engine`) returns the same beams from a converted copy.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import torch
from transformers import PreTrainedModel

from swiftsage.swift.beam_search import Beam, beam_search


def pick_device(device: str = "auto") -> torch.device:
    """``auto``: the first GPU when there is one, else the CPU."""
    if device == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(device)


class BeamEngine(Protocol):
    def search(
        self, sources: Sequence[Sequence[int]], *, num_beams: int, max_new_tokens: int
    ) -> list[list[Beam]]:
        """The ``num_beams`` best generations of each source, best first."""
        ...


class TorchEngine:
    """:func:`beam_search` over a ``transformers`` seq2seq model on ``device``.

    On a CPU each context is encoded on its own: there, attention over padding costs more
    than a batched encoder saves.
    """

    def __init__(self, model: PreTrainedModel, pad_token_id: int, device: str = "auto") -> None:
        self.device = pick_device(device)
        # transformers types PreTrainedModel.to with the unbound signature of Module.to
        self.model = model.to(self.device).eval()  # type: ignore[arg-type]
        self.pad_token_id = pad_token_id

    @torch.inference_mode()
    def search(
        self, sources: Sequence[Sequence[int]], *, num_beams: int, max_new_tokens: int
    ) -> list[list[Beam]]:
        width = max(len(ids) for ids in sources)
        input_ids = torch.full((len(sources), width), self.pad_token_id, dtype=torch.long)
        attention_mask = torch.zeros((len(sources), width), dtype=torch.long)
        for row, ids in enumerate(sources):  # padded on the right, as the tokenizer pads
            input_ids[row, : len(ids)] = torch.tensor(list(ids), dtype=torch.long)
            attention_mask[row, : len(ids)] = 1
        return beam_search(
            self.model,
            input_ids.to(self.device),
            attention_mask.to(self.device),
            num_beams=num_beams,
            max_new_tokens=max_new_tokens,
            encoder_batch_size=1 if self.device.type == "cpu" else None,
        )
