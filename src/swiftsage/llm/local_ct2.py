"""The GGUF chat model on CTranslate2: converted once (``ct2_conversion``), then decoded by
a ``ctranslate2.Generator`` on the CPU.

At ``compute_type=float32`` it writes the same tokens as transformers' ``generate`` on the
dequantised GGUF; ``int8`` (the default) runs 2–3× faster on two cores and may word some
answers differently (``benchmarks/local_llm.py`` counts how often).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from swiftsage.llm.ct2_conversion import conversion_context, convert_gguf
from swiftsage.llm.local_runtime import LoadedChatModel

SAMPLING_TOP_K = 50  # at temperature > 0, as transformers' generate samples by default


@dataclass(frozen=True)
class CT2ChatModel(LoadedChatModel):
    """A ``ctranslate2.Generator`` with the tokenizer saved beside its weights."""

    generator: Any

    def generate(self, prompt: list[int], max_new: int, temperature: float) -> list[int]:
        sampling = (
            {"sampling_topk": SAMPLING_TOP_K, "sampling_temperature": temperature}
            if temperature > 0
            else {"sampling_topk": 1}
        )
        result = self.generator.generate_batch(
            [self.tokenizer.convert_ids_to_tokens(prompt)],
            max_length=max_new,
            beam_size=1,
            include_prompt_in_result=False,
            end_token=[self.tokenizer.eos_token],
            return_end_token=True,
            **sampling,
        )[0]
        return [int(token) for token in result.sequences_ids[0]]


@dataclass(frozen=True)
class CTranslate2Runtime:
    """``llm/runtime=ctranslate2``: convert the GGUF once into ``converted_dir``, then
    decode with CTranslate2."""

    converted_dir: str  # the conversions' root (one folder per GGUF content and type)
    compute_type: str = "int8"  # the stored weights' type: int8, float32, float16, …
    threads: int = 0  # CTranslate2's threads for one generation (0: every core)

    def load(self, folder: Path, file: str) -> CT2ChatModel:
        import ctranslate2
        from transformers import AutoTokenizer

        converted = convert_gguf(folder, file, self.compute_type, Path(self.converted_dir))
        generator = ctranslate2.Generator(
            str(converted), device="cpu", compute_type=self.compute_type,
            intra_threads=self.threads,
        )  # fmt: skip
        tokenizer = AutoTokenizer.from_pretrained(converted)
        return CT2ChatModel(tokenizer, conversion_context(converted), generator)
