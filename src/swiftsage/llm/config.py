"""The ``llm/`` config group's schema: which model, how to call it, cache and budget."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from omegaconf import MISSING


@dataclass
class RetryConfig:
    """Retries on rate limits (429), server errors (5xx), timeouts and lost connections."""

    max_retries: int = 4  # extra attempts after the first; 0 disables retrying
    backoff_s: float = 1.0  # first wait; doubles on each retry
    max_backoff_s: float = 30.0


@dataclass
class RateLimitConfig:
    """Client-side limits (null: none), kept below the provider's so that many episodes in
    flight do not turn into storms of 429s; a ``Retry-After`` pauses every caller."""

    max_in_flight: int | None = None  # requests at once
    requests_per_min: int | None = None
    tokens_per_min: int | None = None  # prompt + completion, counted at max_tokens when sent


@dataclass
class BudgetConfig:
    """Stop the run once live (uncached) calls have spent this much; null: no limit."""

    max_tokens: int | None = None  # prompt + completion tokens
    max_usd: float | None = None  # needs a priced model (docs/llm.md#budget)


@dataclass
class LLMConfig:
    """One LLM reached through litellm."""

    name: str = MISSING
    model: str = MISSING  # a litellm model string, e.g. gpt-4-0613, openai/<name>, ollama_chat/<m>
    api_base: str | None = None  # an OpenAI-compatible server (vLLM, Ollama, a proxy)
    api_key_env: str | None = None  # the environment variable holding the key; null: none needed
    temperature: float = 0.0
    max_tokens: int = 1024  # completion tokens per call
    context_tokens: int | None = None  # the model's context window, for prompts that cut to it
    timeout_s: float = 120.0
    params: dict[str, Any] = field(default_factory=dict)  # extra litellm.completion arguments
    retry: RetryConfig = field(default_factory=RetryConfig)
    rate_limit: RateLimitConfig = field(default_factory=RateLimitConfig)
    cache: bool = True  # replay identical temperature-0 calls from the on-disk cache
    cache_dir: str = "${paths.artifacts}/llm_cache"
    # replay only: a call the cache cannot answer fails (CacheMiss) instead of going out
    cache_only: bool = False
    budget: BudgetConfig = field(default_factory=BudgetConfig)
    # a litellm custom provider (``_target_`` node) serving ``model``'s provider prefix in-process
    custom_provider: dict[str, Any] | None = None


@dataclass
class CTranslate2RuntimeConfig:
    """``llm/runtime=ctranslate2``: the local GGUF converted once, decoded by CTranslate2."""

    _target_: str = MISSING
    converted_dir: str = "${paths.artifacts}/llm_local"
    compute_type: str = "int8"  # the weights' type; float32 writes transformers' tokens
    threads: int = 0  # CTranslate2 threads per generation (0: every core)


@dataclass
class TransformersRuntimeConfig:
    """``llm/runtime=transformers``: the GGUF dequantised by transformers, ``generate``."""

    _target_: str = MISSING
    threads: int | None = None  # torch threads while generating (null: the process's)
