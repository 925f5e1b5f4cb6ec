"""Swift as a policy: ranked next-action candidates for many episodes in one forward pass."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

import torch
from hydra.utils import instantiate
from transformers import PreTrainedModel, PreTrainedTokenizerBase

from swiftsage.data.config import DataConfig
from swiftsage.data.formats import ExecutedStep
from swiftsage.errors import ConfigError
from swiftsage.swift.artifact import (
    MissingArtifactError,
    check_trained_for,
    corrupt_artifact,
    is_artifact,
    read_meta,
)
from swiftsage.swift.backbone import load_pretrained
from swiftsage.swift.beam_search import beam_search
from swiftsage.swift.config import ModelConfig
from swiftsage.swift.context import ContextBuilder


def pick_device(device: str = "auto") -> torch.device:
    """``auto``: the first GPU when there is one, else the CPU."""
    if device == "auto":
        return torch.device("cuda" if torch.cuda.is_available() else "cpu")
    return torch.device(device)


class SwiftPolicy:
    """Beam search over a seq2seq model; ``propose`` batches contexts across episodes.

    ``context`` builds an episode's input with the data's own formatter and step filter
    (:class:`ContextBuilder`), so live inputs are byte-identical to training inputs.
    """

    def __init__(
        self,
        model: PreTrainedModel,
        tokenizer: PreTrainedTokenizerBase,
        contexts: ContextBuilder,
        *,
        num_beams: int = 5,
        num_return_sequences: int = 5,
        max_new_tokens: int = 16,
        max_source_length: int = 1024,
        batch_size: int = 16,
        device: str = "auto",
    ) -> None:
        self.device = pick_device(device)
        # transformers types PreTrainedModel.to with the unbound signature of Module.to
        self.model = model.to(self.device).eval()  # type: ignore[arg-type]
        self.tokenizer = tokenizer
        self.contexts = contexts
        self.num_beams = num_beams
        self.num_return_sequences = num_return_sequences
        self.max_new_tokens = max_new_tokens
        self.max_source_length = max_source_length
        self.batch_size = batch_size

    @classmethod
    def from_artifact(
        cls,
        path: Path,
        *,
        data_format: str | None = None,
        k: int | None = None,
        **settings: Any,
    ) -> SwiftPolicy:
        """Load an exported Swift; with ``data_format``/``k`` refuse a checkpoint for other data."""
        meta = read_meta(path)
        if data_format is not None or k is not None:
            meta.check_data(data_format or meta.data_format, k if k is not None else meta.k)
        try:
            model, tokenizer = load_pretrained(Path(path))
        except Exception as err:  # safetensors, torch and tokenizers raise their own types
            raise corrupt_artifact(Path(path), err) from err
        contexts = ContextBuilder.create(
            meta.data_format, meta.k, meta.drop_actions, meta.drop_action_prefixes
        )
        settings.setdefault("max_source_length", meta.max_source_length)
        return cls(model, tokenizer, contexts, **settings)

    def context(
        self, task: str, executed: Sequence[ExecutedStep], look: str, inventory: str
    ) -> str:
        """The input for the next action of an episode (see :class:`ContextBuilder`)."""
        return self.contexts(task, executed, look, inventory)

    @torch.inference_mode()
    def propose(self, contexts: Sequence[str], k: int | None = None) -> list[list[str]]:
        """Up to ``k`` distinct, non-empty actions per context, best first.

        Beam search (:func:`beam_search`) keeps ``max(num_beams, k)`` beams and returns them
        all; candidates that decode to the same text or to nothing are dropped, so a context
        may get fewer than ``k``. Contexts are sorted by length and run ``batch_size`` at a
        time. On a CPU each context is encoded on its own: there, attention over padding
        costs more than a batched encoder saves.
        """
        k = k or self.num_return_sequences
        beams = max(self.num_beams, k)
        order = sorted(range(len(contexts)), key=lambda i: len(contexts[i]), reverse=True)
        ranked: list[list[str]] = [[] for _ in contexts]
        for start in range(0, len(order), self.batch_size):
            chunk = order[start : start + self.batch_size]
            inputs = self.tokenizer(
                [contexts[i] for i in chunk],
                padding=True,
                truncation=True,
                max_length=self.max_source_length,
                return_tensors="pt",
            ).to(self.device)
            generations = beam_search(
                self.model,
                inputs["input_ids"],
                inputs["attention_mask"],
                num_beams=beams,
                max_new_tokens=self.max_new_tokens,
                encoder_batch_size=1 if self.device.type == "cpu" else None,
            )
            for index, ids in zip(chunk, generations, strict=True):
                texts = self.tokenizer.batch_decode(ids, skip_special_tokens=True)
                ranked[index] = _distinct(texts, k)
        return ranked


def load_policy(
    model_cfg: ModelConfig, data: DataConfig, artifact: Path, *, device: str = "auto"
) -> SwiftPolicy:
    """The Swift ``model_cfg`` describes: the one trained here (exported to ``artifact``),
    or a released checkpoint (``model.backbone``, built with ``hydra.utils.instantiate``).

    Inference settings come from ``model.generation``; the data format and K must be those
    the checkpoint was trained for.
    """
    generation = asdict(model_cfg.generation)
    if model_cfg.trainable:
        if not is_artifact(artifact):
            raise MissingArtifactError(
                f"no trained Swift for this config at {artifact}; train it with `python run.py "
                f"recipe=train data={data.name} model={model_cfg.name}` (plus this run's "
                "other data/model/trainer overrides)"
            )
        return SwiftPolicy.from_artifact(
            artifact, data_format=data.format, k=data.k, device=device, **generation
        )
    trained_for = model_cfg.trained_for
    if trained_for is None:
        raise ConfigError(
            f"model={model_cfg.name} is not trained here (trainable: false): model.trained_for "
            "must say which data format and K it reads"
        )
    check_trained_for(trained_for.format, trained_for.k, data.format, data.k)
    model, tokenizer = instantiate(model_cfg.backbone).load(None)
    return SwiftPolicy(
        model,
        tokenizer,
        ContextBuilder.from_data_config(data),
        max_source_length=model_cfg.max_source_length,
        device=device,
        **generation,
    )


def _distinct(candidates: Sequence[str], k: int) -> list[str]:
    kept: list[str] = []
    for text in (candidate.strip() for candidate in candidates):
        if text and text not in kept:
            kept.append(text)
    return kept[:k]
