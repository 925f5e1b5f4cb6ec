"""Swift as a policy: ranked next-action candidates for many episodes in one forward pass."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict
from pathlib import Path
from typing import Any

from hydra.utils import instantiate
from transformers import PreTrainedModel, PreTrainedTokenizerBase

from swiftsage.data.config import DataConfig
from swiftsage.data.formats import ExecutedStep
from swiftsage.errors import ConfigError
from swiftsage.hashing import config_hash
from swiftsage.swift.artifact import (
    MissingArtifactError,
    check_trained_for,
    corrupt_artifact,
    is_artifact,
    read_meta,
)
from swiftsage.swift.backbone import Pretrained, load_pretrained, load_pretrained_tokenizer
from swiftsage.swift.beam_search import Beam
from swiftsage.swift.candidates import Candidates
from swiftsage.swift.config import CT2Config, ModelConfig, SwiftRuntime
from swiftsage.swift.context import ContextBuilder
from swiftsage.swift.ct2_convert import (
    Loader,
    artifact_fingerprint,
    converted_dir,
    ensure_converted,
)
from swiftsage.swift.ct2_engine import CT2Engine
from swiftsage.swift.engine import BeamEngine, TorchEngine


class SwiftPolicy:
    """Beam search by an engine; ``propose`` batches contexts across episodes.

    ``context`` builds an episode's input with the data's own formatter and step filter
    (:class:`ContextBuilder`), so live inputs are byte-identical to training inputs. The
    engine (:class:`TorchEngine`, or the CTranslate2 one) only runs the beam search: the
    candidates, their order and the dropping of duplicates are decided here.
    """

    def __init__(
        self,
        engine: BeamEngine,
        tokenizer: PreTrainedTokenizerBase,
        contexts: ContextBuilder,
        *,
        num_beams: int = 5,
        num_return_sequences: int = 5,
        max_new_tokens: int = 16,
        max_source_length: int = 1024,
        batch_size: int = 16,
    ) -> None:
        self.engine = engine
        self.tokenizer = tokenizer
        self.contexts = contexts
        self.num_beams = num_beams
        self.num_return_sequences = num_return_sequences
        self.max_new_tokens = max_new_tokens
        self.max_source_length = max_source_length
        self.batch_size = batch_size

    @classmethod
    def on_torch(
        cls,
        model: PreTrainedModel,
        tokenizer: PreTrainedTokenizerBase,
        contexts: ContextBuilder,
        *,
        device: str = "auto",
        **settings: Any,
    ) -> SwiftPolicy:
        """The policy of a ``transformers`` model, searched in PyTorch on ``device``."""
        return cls(TorchEngine(model, tokenizer.pad_token_id, device), tokenizer, contexts,
                   **settings)  # fmt: skip

    @classmethod
    def from_artifact(
        cls,
        path: Path,
        *,
        data_format: str | None = None,
        k: int | None = None,
        runtime: SwiftRuntime = SwiftRuntime.torch,
        ct2: CT2Config | None = None,
        force: bool = False,
        device: str = "auto",
        **settings: Any,
    ) -> SwiftPolicy:
        """Load an exported Swift; with ``data_format``/``k`` refuse a checkpoint for other data.

        With ``runtime=ctranslate2`` it runs on the artifact's CTranslate2 copy (``ct2``
        says which), converted the first time and again with ``force``.
        """
        meta = read_meta(path)
        if data_format is not None or k is not None:
            meta.check_data(data_format or meta.data_format, k if k is not None else meta.k)
        contexts = ContextBuilder.create(
            meta.data_format, meta.k, meta.drop_actions, meta.drop_action_prefixes
        )
        settings.setdefault("max_source_length", meta.max_source_length)
        if runtime is SwiftRuntime.torch:
            try:
                model, tokenizer = load_pretrained(Path(path))
            except Exception as err:  # safetensors, torch and tokenizers raise their own types
                raise corrupt_artifact(Path(path), err) from err
            return cls.on_torch(model, tokenizer, contexts, device=device, **settings)
        source = {"artifact": Path(path).name, "files": artifact_fingerprint(Path(path))}
        tokenizer = load_pretrained_tokenizer(Path(path))
        engine = _ct2_engine(Path(path), source, lambda: load_pretrained(Path(path)),
                             _require(ct2), force, device)  # fmt: skip
        return cls(engine, tokenizer, contexts, **settings)

    def context(
        self, task: str, executed: Sequence[ExecutedStep], look: str, inventory: str
    ) -> str:
        """The input for the next action of an episode (see :class:`ContextBuilder`)."""
        return self.contexts(task, executed, look, inventory)

    def propose(self, contexts: Sequence[str], k: int | None = None) -> list[list[str]]:
        """Up to ``k`` distinct, non-empty actions per context, best first (:meth:`rank`)."""
        return [list(ranked) for ranked in self.rank(contexts, k)]

    def rank(self, contexts: Sequence[str], k: int | None = None) -> list[Candidates]:
        """Up to ``k`` distinct, non-empty actions per context, best first, each with the
        probability its beam has under Swift.

        Beam search keeps ``max(num_beams, k)`` beams and returns them all; candidates
        that decode to the same text or to nothing are dropped, so a context may get fewer
        than ``k``. Contexts are sorted by length and run ``batch_size`` at a time.
        """
        k = k or self.num_return_sequences
        beams = max(self.num_beams, k)
        order = sorted(range(len(contexts)), key=lambda i: len(contexts[i]), reverse=True)
        ranked: list[Candidates] = [Candidates() for _ in contexts]
        for start in range(0, len(order), self.batch_size):
            chunk = order[start : start + self.batch_size]
            sources = self.tokenizer(
                [contexts[i] for i in chunk], truncation=True, max_length=self.max_source_length
            )["input_ids"]
            generations = self.engine.search(
                sources, num_beams=beams, max_new_tokens=self.max_new_tokens
            )
            for index, found in zip(chunk, generations, strict=True):
                ranked[index] = self._distinct(found, k)
        return ranked

    def _distinct(self, beams: Sequence[Beam], k: int) -> Candidates:
        """The first ``k`` beams whose decoded text is not empty and not seen before."""
        texts = self.tokenizer.batch_decode([b.ids for b in beams], skip_special_tokens=True)
        kept: dict[str, float] = {}
        for text, beam in zip((t.strip() for t in texts), beams, strict=True):
            if text and text not in kept:
                kept[text] = math.exp(beam.log_probability)
        actions = list(kept)[:k]
        return Candidates(actions, (kept[a] for a in actions))


def load_policy(
    model_cfg: ModelConfig,
    data: DataConfig,
    artifact: Path,
    *,
    device: str = "auto",
    force: bool = False,
) -> SwiftPolicy:
    """The Swift ``model_cfg`` describes: the one trained here (exported to ``artifact``),
    or a released checkpoint (``model.backbone``, built with ``hydra.utils.instantiate``).

    Inference settings come from ``model.generation``, the engine from ``model.runtime``
    (a CTranslate2 copy is converted on first use, and again with ``force``); the data
    format and K must be those the checkpoint was trained for.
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
            artifact, data_format=data.format, k=data.k, runtime=model_cfg.runtime,
            ct2=model_cfg.ct2, force=force, device=device, **generation,
        )  # fmt: skip
    trained_for = model_cfg.trained_for
    if trained_for is None:
        raise ConfigError(
            f"model={model_cfg.name} is not trained here (trainable: false): model.trained_for "
            "must say which data format and K it reads"
        )
    check_trained_for(trained_for.format, trained_for.k, data.format, data.k)
    backbone = instantiate(model_cfg.backbone)
    contexts = ContextBuilder.from_data_config(data)
    generation["max_source_length"] = model_cfg.max_source_length
    if model_cfg.runtime is SwiftRuntime.torch:
        model, tokenizer = backbone.load(None)
        return SwiftPolicy.on_torch(model, tokenizer, contexts, device=device, **generation)
    if not isinstance(backbone, Pretrained):
        raise ConfigError(
            f"model.runtime=ctranslate2 converts a released checkpoint given as "
            f"{Pretrained.__module__}.Pretrained; model={model_cfg.name} has another "
            "model.backbone: use model.runtime=torch"
        )
    # the released checkpoint's copy is named by the checkpoint, not by this run's data
    source = {"released": backbone.name_or_path, "revision": backbone.revision}
    named = Path(artifact).parent / f"released-{config_hash(source)}"
    tokenizer = backbone.load_tokenizer()
    engine = _ct2_engine(named, source, backbone.load, model_cfg.ct2, force, device)
    return SwiftPolicy(engine, tokenizer, contexts, **generation)


def _ct2_engine(
    named: Path, source: dict[str, Any], load: Loader, ct2: CT2Config, force: bool, device: str
) -> BeamEngine:
    """The CTranslate2 engine of the checkpoint ``source`` describes, its copy next to
    ``named`` (converted with ``load``'s model when missing, stale or ``force``d)."""
    out = converted_dir(named, ct2.compute_type)
    ensure_converted(out, ct2.compute_type, source, load, force=force)
    return CT2Engine(out, ct2, device)


def _require(ct2: CT2Config | None) -> CT2Config:
    if ct2 is None:
        raise ConfigError("runtime=ctranslate2 needs model.ct2 (compute_type, intra_threads)")
    return ct2
