"""Many calls in flight through the real litellm client against the scripted server:
client-side rate limits (on a virtual clock), Retry-After for every caller, the budget's
one-call overshoot, and the progress counters."""

from __future__ import annotations

import threading
from concurrent.futures import ThreadPoolExecutor

import pytest

from helpers.llm_server import Reply
from swiftsage.errors import ConfigError
from swiftsage.llm import LLM, Budget, BudgetExceeded, RetryConfig
from swiftsage.llm.activity import ACTIVITY
from swiftsage.llm.backend import token_bound
from swiftsage.llm.config import RateLimitConfig
from swiftsage.llm.limits import WINDOW_S, RateLimiter

MESSAGES = [{"role": "user", "content": "What next?"}]


class VirtualClock:
    """Time that passes only when a caller waits: a wait moves it to the wait's end."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._now = 0.0

    def now(self) -> float:
        with self._lock:
            return self._now

    def sleep(self, seconds: float) -> None:
        with self._lock:
            self._now += max(seconds, 0.0)


def make_llm(server, *, retry=None, **kwargs) -> LLM:
    retry = retry or RetryConfig(max_retries=0)
    return LLM("openai/scripted", api_base=server.base_url, retry=retry, timeout_s=30, **kwargs)


def burst(llm: LLM, calls: int, **params) -> list:
    """``calls`` completions started at once; each result or the exception it raised."""

    def one(_: int):
        try:
            return llm.complete(MESSAGES, **params)
        except Exception as err:  # collected for the assertions
            return err

    with ThreadPoolExecutor(calls) as pool:
        return list(pool.map(one, range(calls)))


class RecordingLimiter(RateLimiter):
    """Notes the (virtual) time at which it let each request go."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        self.sent_at: list[float] = []

    def acquire(self, tokens: int):
        sent = super().acquire(tokens)
        with self._cond:
            self.sent_at.append(sent.at)
        return sent


def on_virtual_time(llm: LLM, config: RateLimitConfig) -> VirtualClock:
    clock = VirtualClock()
    llm.limiter = RecordingLimiter(config, clock=clock.now, sleep=clock.sleep)
    return clock


def window_counts(times: list[float]) -> int:
    """The most requests sent within any one minute."""
    times = sorted(times)
    return max(sum(1 for t in times if start <= t < start + WINDOW_S) for start in times)


def test_calls_overlap_up_to_max_in_flight_and_never_beyond(llm_server):
    llm = make_llm(llm_server, rate_limit=RateLimitConfig(max_in_flight=3))
    llm_server.expect_overlap(3)
    results = burst(llm, 9)
    assert all(r.text == "ok" for r in results)
    assert llm_server.overlapped.is_set() and llm_server.max_in_flight == 3


def test_requests_per_minute_hold_under_a_burst(llm_server):
    llm = make_llm(llm_server, rate_limit=RateLimitConfig(requests_per_min=3))
    on_virtual_time(llm, llm.limiter.config)
    assert all(r.text == "ok" for r in burst(llm, 8))
    assert llm_server.count == len(llm.limiter.sent_at) == 8
    assert window_counts(llm.limiter.sent_at) == 3


def test_tokens_per_minute_count_the_bound_then_the_usage(llm_server):
    bound = token_bound(MESSAGES, 100)
    llm = make_llm(llm_server, max_tokens=100,
                   rate_limit=RateLimitConfig(tokens_per_min=2 * bound))  # fmt: skip
    on_virtual_time(llm, llm.limiter.config)
    llm_server.responder = lambda body: Reply(prompt_tokens=bound - 5, completion_tokens=5)
    assert all(r.text == "ok" for r in burst(llm, 6))
    assert llm_server.count == 6
    assert window_counts(llm.limiter.sent_at) == 2  # two requests' bound fit in a minute


def test_retry_after_holds_every_caller(llm_server):
    llm = make_llm(llm_server, retry=RetryConfig(max_retries=1, backoff_s=0.0, max_backoff_s=60))
    clock = on_virtual_time(llm, RateLimitConfig())
    llm_server.script(Reply(status=429, headers={"Retry-After": "30"}))
    arrivals = []
    llm_server.responder = lambda body: arrivals.append(clock.now()) or Reply()
    first = llm.complete(MESSAGES)  # a 429 pauses the limiter for Retry-After, then retries
    assert first.usage.attempts == 2 and arrivals == [30.0]
    # a pause holds every caller, not only the one that met the 429
    llm.limiter.pause(20)
    assert all(r.text == "ok" for r in burst(llm, 4))
    assert len(arrivals) == 5 and min(arrivals[1:]) >= 50


def test_budget_overshoots_by_at_most_one_call_with_many_in_flight(llm_server):
    bound = token_bound(MESSAGES, 100)
    per_call = bound - 10  # what the server reports: under the bound, as real usage is
    llm_server.responder = lambda body: Reply(prompt_tokens=per_call - 50, completion_tokens=50)
    llm_server.expect_overlap(4)  # the calls really overlap: admission does not serialise
    budget = Budget(max_tokens=10 * bound)
    llm = make_llm(llm_server, max_tokens=100, budget=budget)
    results = burst(llm, 24)
    refused = [r for r in results if isinstance(r, BudgetExceeded)]
    assert llm_server.overlapped.is_set()
    assert refused and all(not isinstance(r, Exception) or r in refused for r in results)
    assert budget.max_tokens <= budget.spent.tokens < budget.max_tokens + per_call
    assert llm_server.count == budget.spent.calls == len(results) - len(refused)


def test_progress_counters_see_calls_in_flight(llm_server):
    llm = make_llm(llm_server)
    before = ACTIVITY.snapshot()
    llm_server.hold()
    thread = threading.Thread(target=llm.complete, args=(MESSAGES,))
    thread.start()
    assert llm_server.wait_in_flight(1)
    assert ACTIVITY.snapshot().in_flight == before.in_flight + 1
    llm_server.release()
    thread.join()
    after = ACTIVITY.snapshot()
    assert after.in_flight == before.in_flight and after.calls == before.calls + 1
    assert after.tokens == before.tokens + 15


@pytest.mark.parametrize("field", ["max_in_flight", "requests_per_min", "tokens_per_min"])
def test_rate_limits_must_be_positive(llm_server, field):
    with pytest.raises(ConfigError, match=rf"llm.rate_limit: \{{'{field}': 0\}}"):
        make_llm(llm_server, rate_limit=RateLimitConfig(**{field: 0}))
