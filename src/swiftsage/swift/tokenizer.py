"""A T5-style SentencePiece tokenizer trained offline on the prepared dataset's text.

No PyPI package ships T5's SentencePiece model, so the from-scratch ``t5_tiny`` model gets
its own: a Unigram model trained on the dataset's inputs and targets plus general English
(CPython's ``pydoc_data.topics``), without which a vocabulary learnt from the narrow
ScienceWorld text degenerates to single characters. It keeps T5's special ids (pad 0,
eos 1, unk 2) and T5's ``<extra_id_*>`` sentinels, which the v4 inputs use as labels.
"""

from __future__ import annotations

import shutil
from collections.abc import Iterable, Iterator
from pathlib import Path
from pydoc_data.topics import topics

import sentencepiece as spm
from transformers import PreTrainedTokenizerBase, T5Tokenizer

EXTRA_IDS = 100  # T5's number of <extra_id_*> sentinels


def english_lines() -> Iterator[str]:
    """General English text that ships with CPython (the ``help()`` topics)."""
    for text in topics.values():
        yield from (line.strip() for line in text.splitlines() if line.strip())


def train_t5_tokenizer(
    texts: Iterable[str], out_dir: Path, *, vocab_size: int
) -> PreTrainedTokenizerBase:
    """Train a SentencePiece Unigram on ``texts`` + English, save it to ``out_dir``, load it.

    ``vocab_size`` counts the SentencePiece pieces; T5's 100 sentinels come on top. The
    folder is written under a temporary name and renamed, so it is either complete or absent.
    """
    tmp = out_dir.with_name(out_dir.name + ".tmp")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    spm.SentencePieceTrainer.train(
        sentence_iterator=_corpus(texts),
        model_prefix=str(tmp / "spiece"),
        vocab_size=vocab_size,
        model_type="unigram",
        pad_id=0,
        eos_id=1,
        unk_id=2,
        bos_id=-1,
        character_coverage=1.0,
        hard_vocab_limit=False,
        max_sentence_length=1 << 16,
        minloglevel=2,
    )
    # transformers 5.x builds an all-<unk> tokenizer from T5Tokenizer(vocab_file=...);
    # from_pretrained on the folder converts the SentencePiece model correctly.
    tokenizer = T5Tokenizer.from_pretrained(str(tmp), extra_ids=EXTRA_IDS)
    tokenizer.save_pretrained(str(tmp))
    shutil.rmtree(out_dir, ignore_errors=True)
    tmp.rename(out_dir)
    return load_tokenizer(out_dir)


def load_tokenizer(path: Path) -> PreTrainedTokenizerBase:
    """A tokenizer saved by :func:`train_t5_tokenizer`.

    A folder without ``spiece.model`` is refused: transformers would silently build a
    tokenizer that maps every word to ``<unk>``.
    """
    if not (Path(path) / "spiece.model").is_file():
        raise FileNotFoundError(f"no SentencePiece model (spiece.model) in {path}")
    return T5Tokenizer.from_pretrained(str(path))


def _corpus(texts: Iterable[str]) -> Iterator[str]:
    yield from texts
    yield from english_lines()
