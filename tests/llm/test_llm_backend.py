"""The real litellm client against the scripted local server: HTTP path, usage, cost,
retries, timeouts, the response cache and the budget."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

from helpers.llm_server import Reply
from swiftsage.llm import (
    LLM,
    Budget,
    BudgetExceeded,
    LLMError,
    LLMTimeout,
    ResponseCache,
    RetryConfig,
)
from swiftsage.llm.backend import load_litellm, register_provider

MESSAGES = [
    {"role": "system", "content": "You plan."},
    {"role": "user", "content": "What next?"},
]
FAST_RETRY = RetryConfig(max_retries=2, backoff_s=0.01, max_backoff_s=0.05)


def make_llm(server, model: str = "openai/scripted-model", **kwargs) -> LLM:
    kwargs = {"api_base": server.base_url, "retry": FAST_RETRY, "timeout_s": 5.0, **kwargs}
    return LLM(model, **kwargs)


def test_completion_over_http_records_usage(llm_server):
    llm_server.script(Reply(text="A1: the thermometer", prompt_tokens=123, completion_tokens=45))
    completion = make_llm(llm_server).complete(MESSAGES)
    assert completion.text == "A1: the thermometer"
    usage = completion.usage
    assert (usage.prompt_tokens, usage.completion_tokens, usage.total_tokens) == (123, 45, 168)
    assert usage.attempts == 1 and not usage.cached and usage.latency_s > 0
    assert usage.cost_usd is None  # the scripted model has no price
    sent = llm_server.requests[0]
    assert sent["model"] == "scripted-model"
    assert sent["messages"] == MESSAGES
    assert sent["temperature"] == 0 and sent["max_tokens"] == 1024


def test_call_params_override_the_configured_ones(llm_server):
    make_llm(llm_server, max_tokens=64).complete(MESSAGES, max_tokens=7, stop=["\n\n"])
    sent = llm_server.requests[0]
    assert sent["max_tokens"] == 7 and sent["stop"] == ["\n\n"]


def test_priced_models_get_litellm_cost(llm_server):
    llm_server.script(Reply(prompt_tokens=1000, completion_tokens=200))
    usage = make_llm(llm_server, model="openai/gpt-4o-mini").complete(MESSAGES).usage
    price = load_litellm().model_cost["gpt-4o-mini"]
    expected = 1000 * price["input_cost_per_token"] + 200 * price["output_cost_per_token"]
    assert usage.cost_usd == pytest.approx(expected)
    assert usage.cost_usd > 0


def test_rate_limit_and_server_errors_are_retried_once_each(llm_server):
    llm_server.script(Reply(status=429), Reply(status=500), Reply(text="done"))
    completion = make_llm(llm_server).complete(MESSAGES)
    assert completion.text == "done"
    assert completion.usage.attempts == 3
    assert llm_server.count == 3  # one retry owner: no hidden SDK or litellm retries


def test_retry_after_is_respected(llm_server):
    llm_server.script(Reply(status=429, headers={"Retry-After": "0.4"}), Reply(text="ok"))
    retry = RetryConfig(max_retries=1, backoff_s=0.01, max_backoff_s=2.0)
    start = time.perf_counter()
    make_llm(llm_server, retry=retry).complete(MESSAGES)
    assert time.perf_counter() - start >= 0.4
    assert llm_server.count == 2


def test_gives_up_after_the_configured_retries(llm_server):
    llm_server.script(*[Reply(status=503)] * 3)
    with pytest.raises(LLMError, match=r"3 attempt\(s\) with status 503"):
        make_llm(llm_server).complete(MESSAGES)
    assert llm_server.count == 3


@pytest.mark.parametrize("status", [400, 401, 404])
def test_client_errors_are_not_retried(llm_server, status):
    llm_server.script(Reply(status=status))
    with pytest.raises(LLMError, match=f"status {status}"):
        make_llm(llm_server).complete(MESSAGES)
    assert llm_server.count == 1


def test_a_stalled_server_times_out(llm_server):
    llm_server.script(Reply(delay_s=5), Reply(delay_s=5))
    retry = RetryConfig(max_retries=1, backoff_s=0.01, max_backoff_s=0.05)
    start = time.perf_counter()
    with pytest.raises(LLMTimeout, match=r"llm.timeout_s=0.3s \(2 attempt\(s\)\)"):
        make_llm(llm_server, timeout_s=0.3, retry=retry).complete(MESSAGES)
    assert time.perf_counter() - start < 3
    assert llm_server.count == 2


def test_unreachable_server_is_a_clear_error():
    llm = LLM("openai/x", api_base="http://127.0.0.1:9/v1", retry=RetryConfig(max_retries=0))
    with pytest.raises(LLMError, match=r"127\.0\.0\.1:9"):
        llm.complete(MESSAGES)


def test_second_run_replays_from_the_cache_with_zero_requests(llm_server, tmp_path):
    llm_server.script(Reply(text="plan A", prompt_tokens=50, completion_tokens=9))
    first = make_llm(llm_server, cache=ResponseCache(tmp_path)).complete(MESSAGES)
    # a new process would open the same folder: a fresh cache object and LLM
    second = make_llm(llm_server, cache=ResponseCache(tmp_path)).complete(MESSAGES)
    assert llm_server.count == 1
    assert second.text == first.text == "plan A"
    assert second.usage.cached and second.usage.attempts == 0
    assert (second.usage.prompt_tokens, second.usage.completion_tokens) == (50, 9)


def test_cache_key_covers_messages_and_params(llm_server, tmp_path):
    llm = make_llm(llm_server, cache=ResponseCache(tmp_path))
    llm.complete(MESSAGES)
    llm.complete(MESSAGES, max_tokens=10)
    llm.complete([*MESSAGES[:1], {"role": "user", "content": "And now?"}])
    llm.complete(MESSAGES)
    assert llm_server.count == 3


def test_sampling_calls_are_not_cached(llm_server, tmp_path):
    llm = make_llm(llm_server, cache=ResponseCache(tmp_path), temperature=0.7)
    llm.complete(MESSAGES)
    llm.complete(MESSAGES)
    assert llm_server.count == 2
    assert len(ResponseCache(tmp_path)) == 0


def test_budget_stops_live_calls_but_not_cache_replays(llm_server, tmp_path):
    llm_server.responder = lambda body: Reply(prompt_tokens=20, completion_tokens=10)
    budget = Budget(max_tokens=50)
    llm = make_llm(llm_server, cache=ResponseCache(tmp_path), budget=budget)
    llm.complete(MESSAGES, max_tokens=1)
    llm.complete(MESSAGES, max_tokens=2)  # crosses the limit: completes (already paid for)
    with pytest.raises(BudgetExceeded, match=r"60 tokens of llm.budget.max_tokens=50") as info:
        llm.complete(MESSAGES, max_tokens=3)
    assert info.value.tokens == 60
    assert llm_server.count == 2  # the refused call sent nothing
    assert llm.complete(MESSAGES, max_tokens=1).usage.cached  # replays stay free
    assert budget.spent.calls == 2


def test_dollar_budget_counts_priced_calls(llm_server):
    llm_server.responder = lambda body: Reply(prompt_tokens=100_000, completion_tokens=0)
    budget = Budget(max_usd=0.01)  # gpt-4o-mini: 100k input tokens ≈ $0.015
    llm = make_llm(llm_server, model="openai/gpt-4o-mini", budget=budget)
    llm.complete(MESSAGES)
    with pytest.raises(BudgetExceeded, match=r"max_usd=0\.01"):
        llm.complete(MESSAGES)
    assert budget.spent.usd == pytest.approx(0.015, rel=0.2)


def test_dollar_budget_warns_for_unpriced_models(llm_server, caplog):
    llm = make_llm(llm_server, budget=Budget(max_usd=1.0))
    llm.complete(MESSAGES)
    assert "cannot count" in caplog.text
    assert llm.budget.spent.unpriced_calls == 1


def test_custom_providers_serve_in_process():
    class Echo(load_litellm().CustomLLM):
        def completion(self, model, messages, model_response, **_):
            model_response.choices[0].message.content = messages[-1]["content"].upper()
            model_response.usage = load_litellm().Usage(
                prompt_tokens=3, completion_tokens=2, total_tokens=5
            )
            return model_response

    register_provider("echo-test", Echo())
    completion = LLM("echo-test/any").complete(MESSAGES)
    assert completion.text == "WHAT NEXT?"
    assert completion.usage.total_tokens == 5 and completion.usage.cost_usd is None


@pytest.mark.integration  # a fresh interpreter
def test_importing_the_packages_does_not_import_litellm():
    code = (
        "import sys, swiftsage.llm, swiftsage.sage, swiftsage.config\n"
        "assert 'litellm' not in sys.modules, 'litellm imported eagerly'\n"
    )
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)
