"""Swift's beam search on CTranslate2, returning the beams the torch engine returns.

CTranslate2 ranks and keeps beams as :func:`~swiftsage.swift.beam_search.beam_search`
does (``2 * num_beams`` candidates per step, of which only the top ``num_beams`` can
finish; scores divided by ``length ** length_penalty``), but it stops otherwise: after a
number of finished hypotheses, where the torch search stops a context as soon as its best
open beam can no longer beat its ``num_beams``-th finished one. So the engine lets
CTranslate2 run every context to ``max_new_tokens`` keeping every finished hypothesis,
then finds where the torch search would have stopped (:func:`stop`). The finished
hypotheses give a lower bound of the best open beam's score after each step (every later
one descends from an open beam, and a descendant never scores higher); where that bound
cannot settle the answer, a second search cut at that step gives the open beams' exact
scores. The result is the torch search's beams up to the numerics of the compute type.
"""

from __future__ import annotations

import json
from collections import defaultdict
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import ctranslate2

from swiftsage.swift.beam_search import Beam
from swiftsage.swift.config import CT2Config
from swiftsage.swift.ct2_convert import VOCABULARY_FILE, Decoding, read_decoding


@dataclass(frozen=True)
class Finished:
    """A hypothesis CTranslate2 finished: its token ids (EOS included, when it ended on
    one), its score divided by ``length ** length_penalty``, and that length."""

    ids: tuple[int, ...]
    score: float
    length: int


@dataclass(frozen=True)
class Stop:
    """Where the torch search stops a context: its beams, or the step whose open beams'
    best score must be known to tell (``check``)."""

    beams: list[Finished] | None = None
    check: int = 0


def best(finished: Sequence[Finished], steps: int, num_beams: int) -> list[Finished]:
    """The ``num_beams`` best hypotheses finished within ``steps`` steps, best first."""
    done = [h for h in finished if h.length <= steps]
    return sorted(done, key=lambda h: -h.score)[:num_beams]


def stop(
    finished: Sequence[Finished],
    *,
    num_beams: int,
    max_new_tokens: int,
    length_penalty: float,
    open_best: Mapping[int, float | None] | None = None,
) -> Stop:
    """The torch search's beams given every hypothesis a full-length search finished.

    The torch search stops after step ``t`` once ``num_beams`` hypotheses have finished
    and the worst of the best ``num_beams`` scores at least the best open beam's summed
    log-probability divided by ``t ** length_penalty``. ``open_best`` holds that summed
    log-probability for the steps already looked up (``None``: every top candidate of the
    step ended, so no open beam can beat them); a step that would need another look-up
    is returned as ``check``.
    """
    known = open_best or {}
    final = best(finished, max_new_tokens, num_beams)
    for t in range(1, max_new_tokens):
        kept = best(finished, t, num_beams)
        if len(kept) < num_beams:
            continue
        worst, length = kept[-1].score, t**length_penalty
        if t in known:
            score = known[t]
            if score is None or worst >= score / length:
                return Stop(beams=kept)
            continue
        # every hypothesis finished after step t descends from a beam open after it
        lower = max(h.score * h.length**length_penalty for h in finished if h.length > t)
        if worst <= lower / length:
            continue  # an open beam scored more than that bound: the search goes on
        if [h.ids for h in kept] == [h.ids for h in final]:
            return Stop(beams=final)  # stopping here or any later gives the same beams
        return Stop(check=t)
    return Stop(beams=final)


class CT2Engine:
    """Beam search on a converted Swift (:func:`~swiftsage.swift.ct2_convert.ensure_converted`)."""

    def __init__(self, converted: Path, settings: CT2Config, device: str = "auto") -> None:
        if device == "auto":
            device = "cuda" if ctranslate2.get_cuda_device_count() > 0 else "cpu"
        self.translator = ctranslate2.Translator(
            str(converted),
            device=device,
            compute_type=str(settings.compute_type),  # default: as converted
            intra_threads=settings.intra_threads,
        )
        self.device = device
        self.vocabulary: list[str] = json.loads((Path(converted) / VOCABULARY_FILE).read_text())
        self.ids = {token: index for index, token in enumerate(self.vocabulary)}
        self.decoding: Decoding = read_decoding(converted)
        self.contexts = self.cut_searches = 0  # contexts searched, and searched again cut short

    def search(
        self, sources: Sequence[Sequence[int]], *, num_beams: int, max_new_tokens: int
    ) -> list[list[Beam]]:
        beams = self.scored_search(sources, num_beams=num_beams, max_new_tokens=max_new_tokens)
        penalty = self.decoding.length_penalty
        return [[Beam(list(h.ids), h.score * h.length**penalty) for h in ranked]
                for ranked in beams]  # fmt: skip

    def scored_search(
        self, sources: Sequence[Sequence[int]], *, num_beams: int, max_new_tokens: int
    ) -> list[list[Finished]]:
        """:meth:`search`'s beams with their scores."""
        tokens = [[self.vocabulary[i] for i in ids] for ids in sources]
        finished = self._finished(tokens, num_beams, max_new_tokens)
        known: list[dict[int, float | None]] = [{} for _ in sources]

        def torch_stop(i: int) -> Stop:
            return stop(
                finished[i],
                num_beams=num_beams,
                max_new_tokens=max_new_tokens,
                length_penalty=self.decoding.length_penalty,
                open_best=known[i],
            )

        stops = [torch_stop(i) for i in range(len(sources))]
        self.contexts += len(sources)
        while pending := [i for i, s in enumerate(stops) if s.beams is None]:
            by_step: dict[int, list[int]] = defaultdict(list)
            for i in pending:
                by_step[stops[i].check].append(i)
            for step, rows in by_step.items():  # one search cut at that step for its contexts
                cut = self._finished([tokens[i] for i in rows], num_beams, step)
                self.cut_searches += len(rows)
                for i, hypotheses in zip(rows, cut, strict=True):
                    known[i][step] = self._open_best(hypotheses, step)
                    stops[i] = torch_stop(i)
        return [s.beams or [] for s in stops]

    def _finished(
        self, tokens: list[list[str]], num_beams: int, max_new_tokens: int
    ) -> list[list[Finished]]:
        """Every hypothesis a search of ``max_new_tokens`` steps finishes, per source."""
        results = self.translator.translate_batch(
            tokens,
            beam_size=num_beams,
            num_hypotheses=num_beams * max_new_tokens,  # all of them
            patience=max_new_tokens + 1,  # never stop before the last step
            length_penalty=self.decoding.length_penalty,
            max_decoding_length=max_new_tokens,
            min_decoding_length=1,
            end_token=self.decoding.eos_token_ids,
            return_end_token=True,
            return_scores=True,
            max_input_length=0,  # the policy has truncated the sources already
        )
        return [
            [
                Finished(tuple(self.ids[token] for token in hypothesis), score, len(hypothesis))
                for hypothesis, score in zip(result.hypotheses, result.scores, strict=True)
            ]
            for result in results
        ]

    def _open_best(self, hypotheses: list[Finished], step: int) -> float | None:
        """The best summed log-probability among the beams still open after ``step``: in a
        search cut at ``step``, the hypotheses of that length that did not end on EOS."""
        eos = set(self.decoding.eos_token_ids)
        open_scores = [
            h.score * h.length**self.decoding.length_penalty
            for h in hypotheses
            if h.length == step and h.ids[-1] not in eos
        ]
        return max(open_scores, default=None)
