"""Errors raised by the LLM backend; all are user-facing :class:`SwiftsageError` s."""

from __future__ import annotations

from swiftsage.errors import SwiftsageError


class LLMError(SwiftsageError, RuntimeError):
    """A call failed for good (after any retries), or the provider refused it."""


class LLMTimeout(LLMError):
    """The provider did not answer within ``llm.timeout_s`` on any attempt."""


class MissingCredentials(SwiftsageError, RuntimeError):
    """The configured API-key environment variable is not set."""


class BudgetExceeded(SwiftsageError, RuntimeError):
    """The run's token or dollar budget is spent; no further live call is made.

    Catch it to stop cleanly: everything recorded before it stays valid, and a rerun
    with a larger budget resumes (cached calls are replayed for free).
    """

    def __init__(self, message: str, *, tokens: int, usd: float) -> None:
        super().__init__(message)
        self.tokens = tokens
        self.usd = usd


class CacheMiss(LLMError):
    """``llm.cache_only``: the cache holds no response for a call (no live call is made)."""

    def __init__(self, model: str, key: str | None) -> None:
        why = f"key {key}" if key else "a sampled call (temperature > 0) is never cached"
        super().__init__(f"no cached response for {model} ({why}); llm.cache_only=true")
        self.model = model
        self.key = key
