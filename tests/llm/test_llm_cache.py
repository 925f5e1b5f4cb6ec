"""The response cache and the budget ledger under concurrent processes."""

from __future__ import annotations

import multiprocessing as mp
from pathlib import Path
from typing import Any

import pytest

from swiftsage.llm import Budget, BudgetExceeded, CallRecord, ResponseCache, cache_key
from swiftsage.llm.cache import CachedResponse

WORKERS = 4
KEYS_PER_WORKER = 200


def _cache_worker(folder: str, worker: int, start: Any, results: Any) -> None:
    """Write overlapping keys and read them back; report how many reads matched."""
    cache = ResponseCache(Path(folder))
    start.wait(timeout=60)  # all workers hammer the file at the same time
    matched = 0
    for i in range(KEYS_PER_WORKER):
        key = f"k{(worker * KEYS_PER_WORKER // 2) + i}"
        cache.put(key, "m", CachedResponse(f"text {key}", 1, 2, None))
        hit = cache.get(key)
        matched += hit is not None and hit.text == f"text {key}"
    results.put(matched)


def _ledger_worker(ledger: str, calls: int) -> None:
    budget = Budget(max_tokens=10**9, ledger=Path(ledger))
    record = CallRecord("m", 3, 2, 0.1, 0.001, cached=False, attempts=1)
    for _ in range(calls):
        budget.charge(record)


def test_cache_key_is_stable_and_sensitive():
    messages = [{"role": "user", "content": "hi"}]
    base = cache_key("m", messages, {"temperature": 0, "max_tokens": 5})
    assert base == cache_key("m", messages, {"max_tokens": 5, "temperature": 0})
    assert base != cache_key("m2", messages, {"temperature": 0, "max_tokens": 5})
    assert base != cache_key("m", [{"role": "user", "content": "hi!"}], {"temperature": 0})
    assert base != cache_key("m", messages, {"temperature": 0, "max_tokens": 6})


def test_first_answer_stored_wins(tmp_path):
    cache = ResponseCache(tmp_path)
    cache.put("k", "m", CachedResponse("first", 1, 1, 0.5))
    cache.put("k", "m", CachedResponse("second", 9, 9, None))
    assert cache.get("k") == CachedResponse("first", 1, 1, 0.5)
    assert cache.get("missing") is None and len(cache) == 1


@pytest.mark.integration
def test_concurrent_processes_share_one_cache(tmp_path):
    ctx = mp.get_context("spawn")
    start, results = ctx.Barrier(WORKERS), ctx.Queue()
    workers = [
        ctx.Process(target=_cache_worker, args=(str(tmp_path), w, start, results), daemon=True)
        for w in range(WORKERS)
    ]
    for worker in workers:
        worker.start()
    try:
        matched = [results.get(timeout=90) for _ in workers]
    finally:
        for worker in workers:
            worker.join(timeout=30)
            if worker.is_alive():
                worker.terminate()
    assert [w.exitcode for w in workers] == [0] * WORKERS
    assert matched == [KEYS_PER_WORKER] * WORKERS
    distinct = KEYS_PER_WORKER // 2 * (WORKERS - 1) + KEYS_PER_WORKER
    assert len(ResponseCache(tmp_path)) == distinct


@pytest.mark.integration
def test_a_ledger_budget_is_shared_by_processes_and_survives_restarts(tmp_path):
    ledger = tmp_path / "spend.sqlite"
    with mp.get_context("spawn").Pool(3) as pool:
        pool.starmap(_ledger_worker, [(str(ledger), 10)] * 3)
    resumed = Budget(max_tokens=150, ledger=ledger)
    assert resumed.spent.calls == 30 and resumed.spent.tokens == 150
    assert resumed.spent.usd == pytest.approx(0.03)
    with pytest.raises(BudgetExceeded, match="after 30 live calls"):
        resumed.check()


def test_in_memory_budget_counts_tokens_and_dollars():
    budget = Budget(max_tokens=100, max_usd=1.0)
    budget.charge(CallRecord("m", 40, 10, 0.1, 0.25, cached=False, attempts=1))
    budget.check()
    budget.charge(CallRecord("m", 0, 0, 0.1, 0.75, cached=False, attempts=1))
    with pytest.raises(BudgetExceeded, match=r"\$1.0000 of llm.budget.max_usd=1.0"):
        budget.check()
    assert budget.spent.tokens == 50


def test_a_cache_only_llm_answers_from_the_cache_or_names_the_missing_key(tmp_path, compose_run):
    from swiftsage.llm import LLM
    from swiftsage.llm.errors import CacheMiss

    cfg = compose_run("llm=gpt4", "llm.cache_only=true", f"llm.cache_dir={tmp_path}")
    llm = LLM.from_config(cfg.llm)  # no OPENAI_API_KEY needed: it never calls out
    messages = [{"role": "user", "content": "hi"}]
    with pytest.raises(CacheMiss) as missing:
        llm.complete(messages)
    key = cache_key(llm.model, messages, llm.params)
    assert missing.value.key == key and key in str(missing.value)
    ResponseCache(tmp_path).put(key, llm.model, CachedResponse("hello", 7, 1, None))
    answer = llm.complete(messages)
    assert answer.text == "hello" and answer.usage.cached and answer.usage.cache_key == key
    with pytest.raises(CacheMiss, match="sampled call"):
        llm.complete(messages, temperature=0.5)
