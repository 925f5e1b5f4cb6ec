"""Where Swift's seq2seq network and tokenizer come from: the HF hub, or built from scratch.

A backbone is the ``model.backbone`` config node: ``load(dataset_dir)`` returns a
``transformers`` seq2seq model and its tokenizer. :class:`Pretrained` loads any
``AutoModelForSeq2SeqLM`` (Flan-T5, the released Swift checkpoint); :class:`ScratchT5`
builds a small, randomly initialised T5 and trains its tokenizer on the dataset's text, so
it needs no network at all.
"""

from __future__ import annotations

import logging
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import torch
from datasets import load_from_disk
from transformers import (
    AutoModelForSeq2SeqLM,
    AutoTokenizer,
    PreTrainedModel,
    PreTrainedTokenizerBase,
    T5Config,
    T5ForConditionalGeneration,
)

from swiftsage.errors import SwiftsageError
from swiftsage.hashing import config_hash
from swiftsage.swift.tokenizer import load_tokenizer, train_t5_tokenizer

log = logging.getLogger(__name__)

OFFLINE_ALTERNATIVE = "model=t5_tiny"


class ModelLoadError(SwiftsageError):
    """A model or tokenizer could not be loaded (no network, wrong name, missing files)."""


class Backbone(Protocol):
    def load(self, dataset_dir: Path | None) -> tuple[PreTrainedModel, PreTrainedTokenizerBase]:
        """The network and its tokenizer (``dataset_dir``: the prepared data, if any)."""
        ...


@dataclass(frozen=True)
class Pretrained:
    """A checkpoint from the Hugging Face hub (or its local cache, or a local folder)."""

    name_or_path: str
    revision: str | None = None

    def load(
        self, dataset_dir: Path | None = None
    ) -> tuple[PreTrainedModel, PreTrainedTokenizerBase]:
        return load_pretrained(self.name_or_path, revision=self.revision)

    def load_tokenizer(self) -> PreTrainedTokenizerBase:
        return load_pretrained_tokenizer(self.name_or_path, revision=self.revision)

    def unavailable(self) -> str | None:
        """Why :meth:`load` would fail here without loading anything (offline and not in
        the local cache), or ``None``."""
        from huggingface_hub import try_to_load_from_cache

        offline = os.environ.get("HF_HUB_OFFLINE", "") not in ("", "0", "false", "False")
        if Path(self.name_or_path).is_dir() or not offline:
            return None
        cached = try_to_load_from_cache(self.name_or_path, "config.json", revision=self.revision)
        if isinstance(cached, str):
            return None
        return (
            f"the model {self.name_or_path} is not in the local Hugging Face cache and the hub "
            f"is off (HF_HUB_OFFLINE=1): `hf download {self.name_or_path}` where it is "
            f"reachable, or use {OFFLINE_ALTERNATIVE}"
        )


def load_pretrained(
    name_or_path: str | Path, *, revision: str | None = None
) -> tuple[PreTrainedModel, PreTrainedTokenizerBase]:
    """Model and tokenizer from ``name_or_path``, or a :class:`ModelLoadError` saying why not."""
    tokenizer = load_pretrained_tokenizer(name_or_path, revision=revision)
    try:
        model = AutoModelForSeq2SeqLM.from_pretrained(str(name_or_path), revision=revision)
    except (OSError, ValueError) as err:
        raise _load_error(name_or_path, err) from err
    return model, tokenizer


def load_pretrained_tokenizer(
    name_or_path: str | Path, *, revision: str | None = None
) -> PreTrainedTokenizerBase:
    """The tokenizer alone (a converted copy of the model needs no torch weights)."""
    try:
        return AutoTokenizer.from_pretrained(str(name_or_path), revision=revision)
    except (OSError, ValueError) as err:
        raise _load_error(name_or_path, err) from err


def _load_error(name_or_path: str | Path, err: Exception) -> ModelLoadError:
    offline = os.environ.get("HF_HUB_OFFLINE", "") not in ("", "0", "false", "False")
    where = (
        "the Hugging Face hub is switched off here (HF_HUB_OFFLINE=1) and the model is not "
        "in the local cache"
        if offline
        else "it is neither a local folder nor reachable on the Hugging Face hub"
    )
    reason = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
    return ModelLoadError(
        f"cannot load the model {str(name_or_path)!r}: {where} ({reason}). Download it "
        f"where the hub is reachable (`hf download {name_or_path}`) and copy the cache, "
        f"or use {OFFLINE_ALTERNATIVE}, which is built from scratch and needs no download"
    )


@dataclass(frozen=True)
class ScratchT5:
    """A small T5 initialised at random, with a tokenizer trained on the dataset's text.

    The tokenizer is cached next to the dataset (``<dataset>/tokenizers/<hash>``), so every
    run on the same data with the same ``vocab_size`` shares it.
    """

    vocab_size: int = 2000
    d_model: int = 128
    d_ff: int = 256
    d_kv: int = 32
    num_heads: int = 4
    num_layers: int = 2
    num_decoder_layers: int = 2
    feed_forward_proj: str = "relu"  # flan-t5: "gated-gelu"
    dropout_rate: float = 0.0
    seed: int = 0

    def unavailable(self) -> str | None:
        """Nothing to download: built from scratch."""
        return None

    def load(self, dataset_dir: Path | None) -> tuple[PreTrainedModel, PreTrainedTokenizerBase]:
        if dataset_dir is None:
            raise ModelLoadError(
                "the from-scratch T5 trains its tokenizer on a prepared dataset; none was given"
            )
        tokenizer = self.tokenizer(dataset_dir)
        # the typed fields omit what T5Config forwards to PreTrainedConfig (decoder_start_token_id)
        config = T5Config(  # type: ignore[call-arg]
            vocab_size=len(tokenizer),
            d_model=self.d_model,
            d_ff=self.d_ff,
            d_kv=self.d_kv,
            num_heads=self.num_heads,
            num_layers=self.num_layers,
            num_decoder_layers=self.num_decoder_layers,
            feed_forward_proj=self.feed_forward_proj,
            dropout_rate=self.dropout_rate,
            pad_token_id=tokenizer.pad_token_id,
            eos_token_id=tokenizer.eos_token_id,
            decoder_start_token_id=tokenizer.pad_token_id,
        )
        with torch.random.fork_rng():
            torch.manual_seed(self.seed)
            model = T5ForConditionalGeneration(config)
        return model, tokenizer

    def tokenizer(self, dataset_dir: Path) -> PreTrainedTokenizerBase:
        """The dataset's tokenizer, trained on its train split the first time it is asked for."""
        key = {"vocab_size": self.vocab_size, "kind": "t5-unigram"}
        path = Path(dataset_dir) / "tokenizers" / config_hash(key)
        if path.exists():
            return load_tokenizer(path)
        log.info("training a %d-piece tokenizer on %s", self.vocab_size, dataset_dir)
        train = load_from_disk(str(Path(dataset_dir) / "dataset"))["train"]
        texts = list(train["input"]) + list(train["target"])
        return train_t5_tokenizer(texts, path, vocab_size=self.vocab_size)
