"""Whole-word phrase matching, for the observations that tell an action failed."""

from __future__ import annotations

import re
from collections.abc import Sequence


class PhraseMatcher:
    """Finds any of ``phrases`` as whole words, case-insensitively; no phrases, no match."""

    def __init__(self, phrases: Sequence[str]) -> None:
        longest_first = sorted(phrases, key=len, reverse=True)
        alternatives = "|".join(re.escape(phrase) for phrase in longest_first)
        self._pattern = (
            re.compile(rf"(?<!\w)(?:{alternatives})(?!\w)", re.IGNORECASE) if phrases else None
        )

    def __call__(self, text: str) -> bool:
        return self._pattern is not None and self._pattern.search(text) is not None
