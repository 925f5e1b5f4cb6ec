"""What one LLM call returns and records: the text and its usage."""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any


@dataclass(frozen=True)
class CallRecord:
    """Usage of one call, for the episode trace and the cost tables.

    ``cost_usd`` is litellm's price for the call, or ``None`` when the model is not in
    litellm's price map (local models). A ``cached`` call was replayed from the response
    cache: its tokens and cost are those of the original call, and it spent nothing.
    """

    model: str
    prompt_tokens: int
    completion_tokens: int
    latency_s: float
    cost_usd: float | None
    cached: bool
    attempts: int  # HTTP attempts made (0 for a cache hit)
    cache_key: str | None = None  # the response cache's key (temperature-0 calls, cache on)

    @property
    def total_tokens(self) -> int:
        return self.prompt_tokens + self.completion_tokens

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


@dataclass(frozen=True)
class Completion:
    """The assistant's text and the call's record; ``texts``: every choice's text when the
    call asked for several (``n``)."""

    text: str
    usage: CallRecord
    texts: tuple[str, ...] = ()
