"""A CTranslate2 copy of a Swift checkpoint: converted once per compute type, then reused.

The copy of ``<artifacts>/swift/<key>`` lives next to it, in
``<artifacts>/swift/<key>.ctranslate2/<compute_type>`` (the released checkpoint's under a
key of its name and revision), so the artifact's own folder and its checksum stay as
training wrote them. ``ctranslate2.json`` in the copy records what it was converted from
(the source's files, sizes and modification times, or the released name), the
CTranslate2 version and the decoding settings the engine needs; a copy whose record no
longer matches is converted again, as is every copy under ``force=true``.
"""

from __future__ import annotations

import json
import logging
import shutil
import tempfile
from collections.abc import Callable, Mapping
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import ctranslate2
from ctranslate2.converters import TransformersConverter
from transformers import PreTrainedModel, PreTrainedTokenizerBase

from swiftsage.swift.config import ComputeType

log = logging.getLogger(__name__)

RECORD_FILE = "ctranslate2.json"
VOCABULARY_FILE = "shared_vocabulary.json"

Loader = Callable[[], tuple[PreTrainedModel, PreTrainedTokenizerBase]]


@dataclass(frozen=True)
class Decoding:
    """What beam search reads from the model's generation config."""

    eos_token_ids: list[int]
    length_penalty: float


def converted_dir(source: Path, compute_type: ComputeType) -> Path:
    """Where the ``compute_type`` copy of the checkpoint in (or named by) ``source`` lives."""
    return source.with_name(source.name + ".ctranslate2") / str(compute_type)


def artifact_fingerprint(artifact: Path) -> dict[str, Any]:
    """The files of an exported Swift, with their sizes and modification times: a retrained
    artifact (same key, new weights) no longer matches its copy's record."""
    files = sorted(p for p in Path(artifact).iterdir() if p.is_file())
    return {p.name: [p.stat().st_size, p.stat().st_mtime_ns] for p in files}


def ensure_converted(
    out: Path,
    compute_type: ComputeType,
    source: Mapping[str, Any],
    load: Loader,
    *,
    force: bool = False,
) -> Path:
    """The copy at ``out`` of the checkpoint ``source`` describes; converted with the model
    and tokenizer ``load`` gives when it is missing, stale, or ``force`` is set."""
    record = {"source": dict(source), "ctranslate2": ctranslate2.__version__,
              "compute_type": str(compute_type)}  # fmt: skip
    if not force and _matches(out, record):
        return out
    model, tokenizer = load()
    log.info("converting Swift to CTranslate2 (%s) in %s", compute_type, out)
    tmp = out.with_name(out.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    convert(model, tokenizer, tmp, compute_type)
    generation = model.generation_config
    eos = generation.eos_token_id
    decoding = Decoding(
        eos_token_ids=[eos] if isinstance(eos, int) else list(eos or []),
        length_penalty=1.0 if generation.length_penalty is None else generation.length_penalty,
    )
    (tmp / RECORD_FILE).write_text(json.dumps({**record, "decoding": asdict(decoding)}, indent=1))
    shutil.rmtree(out, ignore_errors=True)
    tmp.rename(out)
    return out


def read_decoding(converted: Path) -> Decoding:
    """The decoding settings recorded with a converted copy."""
    return Decoding(**json.loads((Path(converted) / RECORD_FILE).read_text())["decoding"])


def convert(
    model: PreTrainedModel, tokenizer: PreTrainedTokenizerBase, out: Path,
    compute_type: ComputeType,
) -> Path:  # fmt: skip
    """Write the CTranslate2 model of ``model`` (in memory) and ``tokenizer`` to ``out``.

    ``default`` keeps the weights' own type; any other compute type stores the weights
    quantised to it. Embedding rows beyond the tokenizer (T5 pads its vocabulary to a
    multiple of 128) get names of their own, so that no padding row shadows a real token.
    """
    with tempfile.TemporaryDirectory() as config_dir:
        model.config.save_pretrained(config_dir)  # the converter reads the architecture here
        converter = _InMemory(config_dir, model, tokenizer)
        quantization = None if compute_type is ComputeType.default else str(compute_type)
        converter.convert(str(out), quantization=quantization, force=True)
    _unique_vocabulary(Path(out) / VOCABULARY_FILE)
    return Path(out)


class _InMemory(TransformersConverter):
    """The transformers converter, reading the model and tokenizer already in memory."""

    def __init__(
        self, config_dir: str, model: PreTrainedModel, tokenizer: PreTrainedTokenizerBase
    ) -> None:
        super().__init__(config_dir)
        self._model, self._tokenizer = model, tokenizer

    def load_model(self, model_class: Any, model_name_or_path: str, **kwargs: Any) -> Any:
        return self._model

    def load_tokenizer(self, tokenizer_class: Any, model_name_or_path: str, **kwargs: Any) -> Any:
        return self._tokenizer


def _unique_vocabulary(path: Path) -> None:
    tokens = json.loads(path.read_text())
    seen: set[str] = set()
    for index, token in enumerate(tokens):
        if token in seen:
            tokens[index] = f"<unused_{index}>"
        seen.add(tokens[index])
    path.write_text(json.dumps(tokens))


def _matches(out: Path, record: Mapping[str, Any]) -> bool:
    path = out / RECORD_FILE
    if not path.is_file():
        return False
    saved = json.loads(path.read_text())
    return all(saved.get(key) == value for key, value in record.items())
