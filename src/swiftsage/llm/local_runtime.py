"""What an in-process chat runtime gives :class:`swiftsage.llm.local.GGUFChatModel`.

A runtime (``llm/runtime/``: ``ctranslate2`` or ``transformers``) turns the GGUF file into a
:class:`LoadedChatModel`: the tokenizer with its chat template, the context window, and
greedy (or sampled) decoding of token ids.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol


@dataclass(frozen=True)
class LoadedChatModel(ABC):
    """A loaded model: ``generate`` returns the new token ids, the end token included when
    the model wrote it."""

    tokenizer: Any  # a transformers tokenizer; ``apply_chat_template`` builds the prompt
    context_tokens: int | None  # prompt + new tokens the model accepts; None: unknown

    @abstractmethod
    def generate(self, prompt: list[int], max_new: int, temperature: float) -> list[int]:
        """At most ``max_new`` tokens after ``prompt``; greedy at temperature 0."""


class ChatRuntime(Protocol):
    """Loads ``folder/file`` (a GGUF) for generation; hashable, so that a process loads
    each (file, settings) once."""

    def __hash__(self) -> int: ...

    def load(self, folder: Path, file: str) -> LoadedChatModel: ...
