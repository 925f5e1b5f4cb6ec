"""What Swift proposes for one context: its ranked actions, with their probabilities."""

from __future__ import annotations

from collections.abc import Iterable


class Candidates(tuple[str, ...]):
    """Swift's distinct actions for one context, best first, with the probability Swift's
    beam search gave each (empty when they are not known: recorded candidates replayed
    from a run that did not keep them)."""

    probabilities: tuple[float, ...]

    def __new__(
        cls, actions: Iterable[str] = (), probabilities: Iterable[float] = ()
    ) -> Candidates:
        ranked = super().__new__(cls, actions)
        ranked.probabilities = tuple(probabilities)
        if ranked.probabilities and len(ranked.probabilities) != len(ranked):
            raise ValueError(
                f"{len(ranked)} candidates but {len(ranked.probabilities)} probabilities"
            )
        return ranked

    def probability(self, action: str) -> float | None:
        """Swift's probability of ``action`` (one of the candidates), if known."""
        if not self.probabilities or action not in self:
            return None
        return self.probabilities[self.index(action)]
