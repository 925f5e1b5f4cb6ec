"""The GGUF chat model converted once to CTranslate2, content-addressed under a folder.

The folder's name hashes the GGUF file's bytes, the CTranslate2 version and the weights'
type, so a conversion is reused by every later run and redone only when one of them
changes. The converter reads the network transformers dequantised from the GGUF (its
``quantization_config`` dropped first: CTranslate2 refuses a model that declares one) and
the tokenizer, saved beside the weights with its chat template.

The converter runs a full garbage collection after each layer. In a process that already
holds many objects (transformers, litellm, Hydra, the simulators' gateways) each of those
passes walks all of them: 14 of the converter's 16 s for SmolLM2-135M on two cores. The
objects alive before the conversion are therefore frozen out of the collections while it
runs (``gc.freeze``) and thawed after; the converted files are the same.
"""

from __future__ import annotations

import gc
import hashlib
import json
import logging
import os
import shutil
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from swiftsage.hashing import config_hash
from swiftsage.llm.local_torch import read_gguf

log = logging.getLogger(__name__)

META = "conversion.json"  # written last: a folder without it is an unfinished conversion
_CHUNK = 1 << 20


def file_sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as stream:
        while chunk := stream.read(_CHUNK):
            digest.update(chunk)
    return digest.hexdigest()


def conversion_folder(root: Path, gguf: Path, quantization: str) -> Path:
    """Where ``gguf`` converted with ``quantization`` weights lives under ``root``."""
    import ctranslate2

    source = {"gguf_sha256": file_sha256(gguf), "ctranslate2": ctranslate2.__version__,
              "quantization": quantization}  # fmt: skip
    return root / f"{gguf.stem}-{quantization}-{config_hash(source)}"


@contextmanager
def _older_objects_uncollected() -> Iterator[None]:
    """Collections inside the block skip every object that was alive when it began."""
    gc.freeze()
    try:
        yield
    finally:
        gc.unfreeze()


def _converter(config_dir: Path, network: Any, tokenizer: Any) -> Any:
    """A ``TransformersConverter`` fed the already loaded network and tokenizer."""
    from ctranslate2.converters import TransformersConverter

    class LoadedConverter(TransformersConverter):
        def load_model(self, *_: Any, **__: Any) -> Any:
            return network

        def load_tokenizer(self, *_: Any, **__: Any) -> Any:
            return tokenizer

    return LoadedConverter(str(config_dir))


def convert_gguf(folder: Path, file: str, quantization: str, root: Path) -> Path:
    """The CTranslate2 folder for ``folder/file``: reused, or converted now (once)."""
    target = conversion_folder(root, folder / file, quantization)
    if (target / META).is_file():
        return target
    start = time.perf_counter()
    log.info("converting %s to CTranslate2 (%s, once) into %s", file, quantization, target)
    work = target.with_name(f"{target.name}.tmp-{os.getpid()}")
    shutil.rmtree(work, ignore_errors=True)
    with _older_objects_uncollected():
        tokenizer, network = read_gguf(folder, file)
        context = int(getattr(network.config, "max_position_embeddings", 0) or 0)
        del network.config.quantization_config  # the dequantised weights are plain fp32
        network.config.save_pretrained(work / "source")  # the converter reads it here
        _converter(work / "source", network, tokenizer).convert(
            str(work / "model"), quantization=quantization
        )
        tokenizer.save_pretrained(work / "model")
    meta = {"gguf": file, "quantization": quantization, "context_tokens": context or None}
    (work / "model" / META).write_text(json.dumps(meta, indent=1) + "\n")
    if (target / META).is_file():  # another process finished first: keep its folder
        shutil.rmtree(work)
        return target
    shutil.rmtree(target, ignore_errors=True)
    (work / "model").rename(target)
    shutil.rmtree(work)
    log.info("converted in %.0f s", time.perf_counter() - start)
    return target


def conversion_context(folder: Path) -> int | None:
    """The context window recorded with a conversion."""
    return json.loads((folder / META).read_text())["context_tokens"]
