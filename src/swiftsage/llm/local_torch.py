"""The GGUF chat model in transformers: its tokenizer and network, dequantised to fp32.

``from_pretrained(folder, gguf_file=...)`` dequantises every tensor (about 25 s for
SmolLM2-135M on two cores); :class:`TransformersRuntime` then decodes with ``generate``.
It is the reference that the CTranslate2 runtime (``local_ct2``) is checked against.
"""

from __future__ import annotations

import io
from collections.abc import Iterator
from contextlib import contextmanager, redirect_stderr
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swiftsage.llm.local_runtime import LoadedChatModel


def read_gguf(folder: Path, file: str) -> tuple[Any, Any]:
    """The tokenizer (chat template included) and the fp32 network of ``folder/file``."""
    from transformers import AutoModelForCausalLM, AutoTokenizer

    # transformers draws its own bar over the GGUF's tensors: inside an evaluation's bar it
    # would nest, so its output is dropped while the model loads
    with redirect_stderr(io.StringIO()):
        tokenizer = AutoTokenizer.from_pretrained(folder, gguf_file=file)
        model = AutoModelForCausalLM.from_pretrained(folder, gguf_file=file)
    return tokenizer, model.eval()


@contextmanager
def torch_threads(threads: int | None) -> Iterator[None]:
    """Run with ``threads`` torch threads, then restore the process's setting.

    The simulators wait while Sage thinks, so generation may use every core even when the
    rest of the process keeps torch to one thread next to them.
    """
    import torch

    previous = torch.get_num_threads()
    if threads:
        torch.set_num_threads(threads)
    try:
        yield
    finally:
        torch.set_num_threads(previous)


@dataclass(frozen=True)
class TorchChatModel(LoadedChatModel):
    """A transformers causal LM with its tokenizer."""

    network: Any
    threads: int | None

    def generate(self, prompt: list[int], max_new: int, temperature: float) -> list[int]:
        import torch

        sampling = {"do_sample": True, "temperature": temperature} if temperature > 0 else {}
        with torch.inference_mode(), torch_threads(self.threads):
            output = self.network.generate(
                torch.tensor([prompt]),
                attention_mask=torch.ones(1, len(prompt), dtype=torch.long),
                max_new_tokens=max_new,
                pad_token_id=self.tokenizer.eos_token_id,
                **({"do_sample": False, "temperature": None, "top_p": None} | sampling),
            )
        return [int(token) for token in output[0, len(prompt) :]]


@dataclass(frozen=True)
class TransformersRuntime:
    """``llm/runtime=transformers``: decode the dequantised GGUF with ``generate``."""

    threads: int | None = None  # torch threads while generating (None: the process's)

    def load(self, folder: Path, file: str) -> TorchChatModel:
        tokenizer, network = read_gguf(folder, file)
        context = int(getattr(network.config, "max_position_embeddings", 0) or 0)
        return TorchChatModel(tokenizer, context or None, network, self.threads)
