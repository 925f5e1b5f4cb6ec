"""The ``model/`` config group's schema: Swift's network, its training, beam search and runtime.

The values and their meaning are in ``conf/model/`` (``flan_t5_large`` and ``t5_tiny``;
the others start from ``flan_t5_large``); a misspelt key or a value of the wrong type
fails when the config is composed.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import StrEnum
from typing import Any

from omegaconf import MISSING


@dataclass
class TrainedFor:
    """The data a released checkpoint reads: its format and history window K."""

    format: str = MISSING
    k: int = MISSING


@dataclass
class TrainConfig:
    batch_size: int = MISSING
    effective_batch_size: int = MISSING
    eval_batch_size: int = MISSING
    val_every_n_steps: int = MISSING
    group_by_length: bool = MISSING
    num_workers: int = MISSING
    num_threads: int | None = MISSING
    seed: int = MISSING


@dataclass
class GenerationConfig:
    num_beams: int = MISSING
    num_return_sequences: int = MISSING
    max_new_tokens: int = MISSING
    batch_size: int = MISSING


class SwiftRuntime(StrEnum):
    """The engine that runs ``SwiftPolicy.propose``'s beam search."""

    torch = "torch"  # the transformers model, in PyTorch
    ctranslate2 = "ctranslate2"  # a CTranslate2 copy converted from it (inference only)


class ComputeType(StrEnum):
    """CTranslate2's weight and compute types (``default``: as converted, float32)."""

    default = "default"
    int8 = "int8"
    int8_float16 = "int8_float16"
    float16 = "float16"
    float32 = "float32"


@dataclass
class CT2Config:
    """The CTranslate2 runtime: the converted model's type and the threads it computes with."""

    compute_type: ComputeType = MISSING
    intra_threads: int = MISSING  # 0: CTranslate2's choice


@dataclass
class ModelConfig:
    """Swift: its network, whether it is trained here, training and beam search.

    ``backbone``, ``optimizer`` and ``scheduler`` are ``_target_`` nodes for
    ``hydra.utils.instantiate``; the values and their meaning are in ``conf/model/``.
    """

    name: str = MISSING
    backbone: Any = MISSING  # ``load(dataset_dir)`` gives the network and its tokenizer
    trainable: bool = MISSING
    trained_for: TrainedFor | None = MISSING
    max_source_length: int = MISSING
    max_target_length: int = MISSING
    optimizer: Any = MISSING  # ``_partial_``: given the parameters
    scheduler: Any = MISSING  # ``_partial_``: given the optimizer; null: none
    train: TrainConfig = MISSING
    generation: GenerationConfig = MISSING
    runtime: SwiftRuntime = MISSING
    ct2: CT2Config = MISSING
