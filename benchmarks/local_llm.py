"""The offline SmolLM2 (llm=smollm2_local) on each runtime: load time, decoding speed, and
how often its greedy answers differ from transformers' on Sage's real prompts.

    python benchmarks/local_llm.py [--max-tokens 128] [--tasks 1-1 2-1 4-2 6-2] [--artifacts DIR]

The prompts are Sage's plan and grounding calls on the recorded mid-episode states of
``benchmarks/sage.py`` (recorded once with the simulator under ``<artifacts>/bench/sage``);
the grounding calls carry the plan transformers wrote. Runtimes: ``llm/runtime=transformers``
(the GGUF dequantised to fp32), ``ctranslate2`` at ``float32`` and at ``int8`` (the
default). The first CTranslate2 run of a type converts the GGUF (once, under
``<artifacts>/llm_local``); "load" is the first call's time beyond its answer, conversion
included when it happened in this run. Calls are live (no response cache).
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

from common import compose_run
from sage import TASKS, record, states
from swiftsage.llm import LLM
from swiftsage.sage import Sage
from swiftsage.sage.sage import Plan

RUNTIMES = {
    "transformers fp32": ["llm/runtime=transformers"],
    "ctranslate2 float32": ["llm.custom_provider.runtime.compute_type=float32"],
    "ctranslate2 int8": ["llm.custom_provider.runtime.compute_type=int8"],
}


def llm_for(artifacts: Path, max_tokens: int, overrides: list[str]) -> LLM:
    cfg = compose_run("llm=smollm2_local", f"paths.artifacts={artifacts}", "llm.cache=false",
                      f"llm.max_tokens={max_tokens}", *overrides)  # fmt: skip
    return LLM.from_config(cfg.llm)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--max-tokens", type=int, default=128)
    parser.add_argument("--tasks", nargs="*", default=list(TASKS))
    parser.add_argument("--artifacts", default=os.environ.get("SWIFTSAGE_ARTIFACTS", "artifacts"))
    args = parser.parse_args()
    artifacts = Path(args.artifacts)
    store = record(artifacts / "bench" / "sage", args.tasks)
    episode_states = states(store, args.tasks)
    prompt_cfg = compose_run("llm=smollm2_local").prompt

    reference: list[str] = []
    print(f"{len(episode_states)} states × (plan, ground), at most {args.max_tokens} new tokens\n")
    print("| runtime | load s | tokens | decode tok/s | answers ≠ transformers |")
    print("|---|---:|---:|---:|---:|")
    for name, overrides in RUNTIMES.items():
        llm = llm_for(artifacts, args.max_tokens, overrides)
        sage = Sage.from_config(llm, prompt_cfg, store.root)
        start = time.perf_counter()
        llm.complete([{"role": "user", "content": "Hi"}], max_tokens=1)  # loads the model
        load_s = time.perf_counter() - start
        texts: list[str] = []
        tokens, seconds = 0, 0.0
        for i, state in enumerate(episode_states):
            planned = llm.complete(sage.plan_messages(state))
            plan = Plan(reference[2 * i] if reference else planned.text, planned.usage)
            grounded = llm.complete(sage.ground_messages(state, plan))
            for call in (planned, grounded):
                texts.append(call.text)
                tokens += call.usage.completion_tokens
                seconds += call.usage.latency_s
        if not reference:
            reference = texts
        differ = sum(a != b for a, b in zip(texts, reference, strict=True))
        print(f"| {name} | {load_s:.1f} | {tokens} | {tokens / seconds:.1f} | "
              f"{differ} of {len(texts)} |")  # fmt: skip


if __name__ == "__main__":
    main()
