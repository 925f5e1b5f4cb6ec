"""The LLM backend: ``litellm.completion`` behind our cache, retries and budget.

This module is the single retry owner: litellm's ``num_retries`` and the provider SDK's
``max_retries`` are both set to 0, so one scripted 429 is exactly one extra request. Every
request (retries included) passes the config's client-side rate limits first.
litellm (4–6 s to import) is imported on the first call, never at import time.
"""

from __future__ import annotations

import functools
import logging
import os
import random
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from swiftsage.errors import ConfigError
from swiftsage.hashing import config_hash
from swiftsage.llm.activity import ACTIVITY
from swiftsage.llm.budget import Budget
from swiftsage.llm.cache import CachedResponse, ResponseCache, cache_key
from swiftsage.llm.config import LLMConfig, RateLimitConfig, RetryConfig
from swiftsage.llm.credentials import read_api_key
from swiftsage.llm.errors import CacheMiss, LLMError, LLMTimeout
from swiftsage.llm.limits import RateLimiter
from swiftsage.llm.records import CallRecord, Completion

log = logging.getLogger(__name__)

Message = Mapping[str, str]
_RETRYABLE_STATUS = frozenset({408, 409, 429})
# local servers accept any key, but the OpenAI SDK refuses to send a request without one
_PLACEHOLDER_KEY = "not-needed"
_TOKENS_PER_MESSAGE = 4  # a chat format's per-message overhead, at most (OpenAI's is 3-4)


@functools.cache
def load_litellm() -> Any:
    """Import litellm once, offline (bundled price map) and without its help banners."""
    os.environ.setdefault("LITELLM_LOCAL_MODEL_COST_MAP", "True")
    import litellm

    litellm.suppress_debug_info = True
    logging.getLogger("LiteLLM").setLevel(logging.WARNING)  # one INFO line per call otherwise
    return litellm


def filled_response(
    response: Any,
    model: str,
    text: str,
    prompt_tokens: int,
    completion_tokens: int,
    finish_reason: str = "stop",
) -> Any:
    """A custom provider's ``response`` (a litellm ``ModelResponse``) holding ``text`` and
    its token usage."""
    choice = response.choices[0]
    choice.message.content = text
    choice.finish_reason = finish_reason
    response.model = model
    response.usage = load_litellm().Usage(
        prompt_tokens=prompt_tokens,
        completion_tokens=completion_tokens,
        total_tokens=prompt_tokens + completion_tokens,
    )
    return response


def register_provider(prefix: str, handler: Any) -> None:
    """Serve models named ``<prefix>/...`` with a litellm ``CustomLLM`` handler."""
    litellm = load_litellm()
    others = [item for item in litellm.custom_provider_map if item["provider"] != prefix]
    litellm.custom_provider_map = [*others, {"provider": prefix, "custom_handler": handler}]


def _status(err: Exception) -> int | None:
    status = getattr(err, "status_code", None)
    return status if isinstance(status, int) else None


def _retryable(err: Exception) -> bool:
    litellm = load_litellm()
    if isinstance(err, litellm.Timeout | litellm.APIConnectionError):
        return True
    status = _status(err)
    return status is not None and (status in _RETRYABLE_STATUS or status >= 500)


def token_bound(messages: Sequence[Message], max_tokens: int) -> int:
    """An upper bound on a call's tokens without a tokenizer: a token per prompt character
    (tokens are never shorter than one), the chat format's overhead and ``max_tokens``."""
    chars = sum(len(str(m.get("content") or "")) for m in messages)
    return chars + _TOKENS_PER_MESSAGE * len(messages) + max_tokens


def _retry_after(err: Exception) -> float | None:
    """The server's ``Retry-After`` (seconds), when it sent one."""
    headers = getattr(err, "litellm_response_headers", None) or {}
    value = headers.get("retry-after")
    if value is None:
        return None
    try:
        return float(value)
    except (TypeError, ValueError):
        return None


def _cache_model(cfg: LLMConfig) -> str:
    """The model name cached answers are keyed under: an in-process provider's settings
    (its runtime and weights' type) are part of it, since they change the answers."""
    if cfg.custom_provider is None:
        return cfg.model
    return f"{cfg.model}@{config_hash(cfg.custom_provider)}"


class LLM:
    """``complete(messages, **params) -> Completion``: text plus a :class:`CallRecord`.

    ``params`` override the configured ones for one call (``temperature``, ``max_tokens``
    and any other ``litellm.completion`` argument; with ``n`` > 1 every choice's text is in
    ``Completion.texts``). At temperature 0 a ``cache`` replays identical one-answer calls;
    a ``budget`` refuses live calls once it is spent; ``rate_limit`` keeps requests under
    the provider's limits. Thread-safe: one object serves every episode.
    """

    def __init__(
        self,
        model: str,
        *,
        api_base: str | None = None,
        api_key: str | None = None,
        temperature: float = 0.0,
        max_tokens: int = 1024,
        timeout_s: float = 120.0,
        params: Mapping[str, Any] | None = None,
        retry: RetryConfig | None = None,
        rate_limit: RateLimitConfig | None = None,
        cache: ResponseCache | None = None,
        budget: Budget | None = None,
        cache_only: bool = False,
        cache_model: str | None = None,
    ) -> None:
        if max_tokens < 1 or timeout_s <= 0 or temperature < 0:
            raise ConfigError(
                f"llm: max_tokens ({max_tokens}) must be ≥ 1, timeout_s ({timeout_s}) > 0 "
                f"and temperature ({temperature}) ≥ 0"
            )
        rate_limit = rate_limit or RateLimitConfig()
        bad = {k: v for k, v in vars(rate_limit).items() if v is not None and v < 1}
        if bad:
            raise ConfigError(f"llm.rate_limit: {bad} must be ≥ 1 (or null: no limit)")
        self.model = model
        self.api_base = api_base
        self._api_key = api_key or (_PLACEHOLDER_KEY if api_base else None)
        self.params = {"temperature": temperature, "max_tokens": max_tokens, **(params or {})}
        self.timeout_s = timeout_s
        self.retry = retry or RetryConfig()
        self.limiter = RateLimiter(rate_limit)
        self.cache = cache
        self.budget = budget
        self.cache_only = cache_only
        self.cache_model = cache_model or model  # the name cached answers are keyed under

    @classmethod
    def from_config(cls, cfg: LLMConfig, *, budget_ledger: Path | None = None) -> LLM:
        """The ``llm/`` option's LLM; fails here (before any episode) on a missing key. Its
        ``custom_provider`` is a ``_target_`` node, built with ``hydra.utils.instantiate``."""
        from hydra.utils import instantiate

        cache_only = cfg.cache_only
        if cache_only and not cfg.cache:
            raise ConfigError(f"llm={cfg.name}: llm.cache_only needs llm.cache=true")
        # a cache-only LLM never calls its provider: no key, no in-process model
        key = None if cache_only else read_api_key(cfg.name, cfg.model, cfg.api_key_env)
        if cfg.custom_provider is not None and not cache_only:
            prefix, sep, _ = cfg.model.partition("/")
            if not sep:
                raise ConfigError(
                    f"llm={cfg.name}: a custom provider serves models named '<provider>/<name>'"
                    f", got model {cfg.model!r}"
                )
            register_provider(prefix, instantiate(cfg.custom_provider))
        budget = None
        if cfg.budget.max_tokens is not None or cfg.budget.max_usd is not None:
            budget = Budget(cfg.budget.max_tokens, cfg.budget.max_usd, budget_ledger)
        return cls(
            cfg.model,
            api_base=cfg.api_base,
            api_key=key,
            temperature=cfg.temperature,
            max_tokens=cfg.max_tokens,
            timeout_s=cfg.timeout_s,
            params=dict(cfg.params),
            retry=cfg.retry,
            rate_limit=cfg.rate_limit,
            cache=ResponseCache(Path(cfg.cache_dir)) if cfg.cache else None,
            budget=budget,
            cache_only=cache_only,
            cache_model=_cache_model(cfg),
        )

    def __repr__(self) -> str:  # never shows the key
        return f"LLM(model={self.model!r}, api_base={self.api_base!r})"

    def count_tokens(self, text: str) -> int:
        """Tokens of ``text`` for this model (litellm's tokenizer for it; offline)."""
        return int(load_litellm().token_counter(model=self.model, text=text))

    def complete(self, messages: Sequence[Message], **params: Any) -> Completion:
        """One chat completion (from the cache when possible)."""
        sent = [dict(m) for m in messages]
        params = {**self.params, **params}
        key = None
        if self.cache is not None and params.get("temperature", 0) == 0 and params.get("n", 1) == 1:
            key = cache_key(self.cache_model, sent, params)
            start = time.perf_counter()
            hit = self.cache.get(key)
            if hit is not None:
                replay = CallRecord(
                    self.model,
                    hit.prompt_tokens,
                    hit.completion_tokens,
                    time.perf_counter() - start,
                    hit.cost_usd,
                    cached=True,
                    attempts=0,
                    cache_key=key,
                )
                return Completion(hit.text, replay)
        if self.cache_only:
            raise CacheMiss(self.model, key)
        bound = token_bound(sent, int(params.get("max_tokens") or self.params["max_tokens"]))
        budget = self.budget
        reservation = None
        if budget is not None:
            reservation = budget.admit(bound, self._price_bound(sent, params))
        record: CallRecord | None = None
        ACTIVITY.started()
        try:
            start = time.perf_counter()
            response, attempts = self._call_with_retries(sent, params, bound)
            usage = getattr(response, "usage", None)
            record = CallRecord(
                self.model,
                int(getattr(usage, "prompt_tokens", 0) or 0),
                int(getattr(usage, "completion_tokens", 0) or 0),
                time.perf_counter() - start,
                self._cost(response),
                cached=False,
                attempts=attempts,
                cache_key=key,
            )
        finally:
            ACTIVITY.finished(record)
            if budget is not None and reservation is not None:
                budget.settle(reservation, record)
        if not response.choices:
            raise LLMError(f"{self.model} answered with no choices")
        text = response.choices[0].message.content or ""
        texts = tuple(choice.message.content or "" for choice in response.choices)
        log.debug(
            "llm %s: %d+%d tokens in %.2fs (%d attempts)",
            self.model,
            record.prompt_tokens,
            record.completion_tokens,
            record.latency_s,
            attempts,
        )
        if key is not None and self.cache is not None:
            stored = CachedResponse(
                text, record.prompt_tokens, record.completion_tokens, record.cost_usd
            )
            self.cache.put(key, self.model, stored)
        return Completion(text, record, texts if len(texts) > 1 else ())

    def _call_with_retries(
        self, messages: list[dict], params: dict[str, Any], bound: int
    ) -> tuple[Any, int]:
        litellm = load_litellm()
        attempts = self.retry.max_retries + 1
        for attempt in range(1, attempts + 1):
            sent = self.limiter.acquire(bound)
            try:
                response = litellm.completion(
                    model=self.model,
                    messages=messages,
                    api_base=self.api_base,
                    api_key=self._api_key,
                    timeout=self.timeout_s,
                    num_retries=0,
                    max_retries=0,
                    **params,
                )
            except Exception as err:
                self.limiter.release(sent, None)
                if not _retryable(err) or attempt == attempts:
                    raise self._failure(err, attempt) from err
                delay = self._delay(attempt, err)
                log.warning(
                    "llm %s: %s (attempt %d of %d); retrying in %.1fs",
                    self.model,
                    type(err).__name__,
                    attempt,
                    attempts,
                    delay,
                )
                if _retry_after(err) is not None:
                    self.limiter.pause(delay)  # every caller (this one too) holds off
                else:
                    time.sleep(delay)
                continue
            self.limiter.release(sent, getattr(response.usage, "total_tokens", None)
                                 if getattr(response, "usage", None) else None)  # fmt: skip
            return response, attempt
        raise AssertionError("unreachable")

    def _delay(self, attempt: int, err: Exception) -> float:
        """Exponential backoff with jitter, at least the server's ``Retry-After``."""
        delay = self.retry.backoff_s * 2 ** (attempt - 1) * random.uniform(0.8, 1.2)
        retry_after = _retry_after(err)
        if retry_after is not None:
            delay = max(delay, retry_after)
        return min(delay, self.retry.max_backoff_s)

    def _failure(self, err: Exception, attempt: int) -> Exception:
        litellm = load_litellm()
        status = _status(err)
        if status is None and not isinstance(err, litellm.APIConnectionError):
            return err  # not an API failure but a bug: let it surface as it is
        where = f" at {self.api_base}" if self.api_base else ""
        detail = str(err).splitlines()[0] if str(err) else type(err).__name__
        if isinstance(err, litellm.Timeout):
            return LLMTimeout(
                f"{self.model}{where} did not answer within llm.timeout_s={self.timeout_s}s "
                f"({attempt} attempt(s)): {detail}"
            )
        return LLMError(
            f"{self.model}{where} failed after {attempt} attempt(s)"
            f"{f' with status {status}' if status else ''}: {detail}"
        )

    def _price_bound(self, messages: Sequence[Message], params: dict[str, Any]) -> float:
        """An upper bound on the call's price (0 for unpriced models: nothing to count)."""
        prompt = token_bound(messages, 0)
        completion = int(params.get("max_tokens") or self.params["max_tokens"])
        try:
            costs = load_litellm().cost_per_token(
                model=self.model, prompt_tokens=prompt, completion_tokens=completion
            )
        except Exception:
            return 0.0
        return float(sum(costs))

    def _cost(self, response: Any) -> float | None:
        """litellm's price of the call; ``None`` for models absent from its price map."""
        try:
            return float(load_litellm().completion_cost(completion_response=response))
        except Exception:
            return None
