"""SwiftSage with the paper's switch vs the released code's, on the same dev episodes.

    python benchmarks/switch.py [--tasks 4-2 7-1 6-2] [--variations 2] [--steps 40]

Swift is the tiny offline one (data=tiny, model=t5_tiny; prepared and trained first if
missing, under artifacts/). Sage is scripted: the project's test server for
OpenAI-compatible chat completions (``tests/helpers/llm_server.py``) answers every planning call
with one fixed plan and every grounding call with one fixed three-action buffer, so both
presets get the same Sage and only the switch, focus, buffer and stop rules differ
(``switch=paper prompt=sage_paper`` vs ``switch=original prompt=sage_original``). Prompt
tokens are the scripted server's estimate, one per 4 characters of the messages sent.

Printed side by side: Sage calls per episode, the share of executed actions Swift chose,
LLM tokens per action, fatal focuses (episodes whose score fell below 0), the mean episode
score (the last non-negative one), and the episodes' end reasons.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
from collections import Counter
from pathlib import Path

import torch

from common import assemble_agents, tiny_stack
from helpers.llm_server import Reply, ScriptedLLMServer
from swiftsage.env import open_pool
from swiftsage.evaluate.play.evaluation import select_episodes
from swiftsage.evaluate.play.records import EpisodeLog, EpisodeRecord
from swiftsage.evaluate.play.runner import Evaluator

PLAN = (
    "Answer 1: the objects the task names, in the rooms it names.\n"
    "Answer 3: find them, pick them up, focus on the one the task asks for.\n"
    "Answer 4: look around the current room first.\nAnswer 5: none."
)
BUFFER = (
    "Action 1: TELEPORT(kitchen) --> move to kitchen\nAction 2: LOOK(counter)\nAction 3: WAIT()"
)
PRESETS = {
    "paper": ["switch=paper", "prompt=sage_paper"],
    "original": ["switch=original", "prompt=sage_original"],
}


def respond(body: dict) -> Reply:
    """The fixed plan, or the fixed buffer for a prompt that asks for actions."""
    text = "\n".join(str(m["content"]) for m in body["messages"])
    last = str(body["messages"][-1]["content"])
    reply = PLAN if "Action 1" not in last and "Advice" not in last else BUFFER
    if "Selected action" in last:  # the released buffer repair: decline
        reply = "none"
    return Reply(reply, prompt_tokens=len(text) // 4, completion_tokens=len(reply) // 4)


def figures(records: list[EpisodeRecord]) -> dict[str, float | str]:
    steps = [s for r in records for s in r.steps]
    sage_calls = sum(s.info.get("sage_calls", 1) for s in steps if s.info.get("sage_call"))
    tokens = sum(r.tokens for r in records)
    reasons = Counter(r.end_reason or "simulator done" for r in records)
    return {
        "episodes": len(records),
        "steps per episode": len(steps) / len(records),
        "Sage calls per episode": sage_calls / len(records),
        "Swift's share of actions": sum(s.module == "swift" for s in steps) / max(len(steps), 1),
        "tokens per action": tokens / max(len(steps), 1),
        "fatal focuses": sum(any(s.score < 0 for s in r.steps) for r in records),
        "mean score": statistics.mean(r.score for r in records),
        "end reasons": ", ".join(f"{k} {v}" for k, v in sorted(reasons.items())),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", nargs="+", default=["4-2", "7-1", "6-2"])
    parser.add_argument("--variations", type=int, default=2)
    parser.add_argument("--steps", type=int, default=40)
    args = parser.parse_args()
    torch.set_num_threads(1)  # the JVMs need the other core
    results = {}
    with ScriptedLLMServer(respond) as server:
        for name, preset in PRESETS.items():
            cfg = tiny_stack(
                "agent=swiftsage", "eval=dev", f"eval.tasks=[{','.join(args.tasks)}]",
                f"eval.step_limit={args.steps}", f"eval.variations_per_task={args.variations}",
                "llm=vllm", "llm.model=openai/scripted", f"llm.api_base={server.base_url}",
                "llm.cache=false", "llm.retry.max_retries=0", *preset,
            )  # fmt: skip
            make_agent, policy = assemble_agents(cfg)
            settings = cfg.eval.settings_for(cfg.env, cfg.agent)
            with tempfile.TemporaryDirectory() as tmp, open_pool(cfg.env) as pool:
                episodes = select_episodes(cfg.eval, cfg.env)
                log = EpisodeLog(Path(tmp) / "episodes.jsonl")
                evaluator = Evaluator(
                    pool, make_agent, agent_name=name, config_hash=name, episode_log=log,
                    settings=settings, policy=policy, progress=False,
                )  # fmt: skip
                evaluator.run(episodes)
                results[name] = figures(list(log))
    print(f"SwiftSage on dev episodes of {', '.join(args.tasks)} ({args.variations} per task, "
          f"at most {args.steps} steps; t5_tiny Swift, scripted Sage)\n")  # fmt: skip
    print(f"| figure | {' | '.join(PRESETS)} |\n|---|{'---|' * len(PRESETS)}")
    for key in results["paper"]:
        cells = [results[name][key] for name in PRESETS]
        shown = [f"{c:.2f}" if isinstance(c, float) else str(c) for c in cells]
        print(f"| {key} | {' | '.join(shown)} |")


if __name__ == "__main__":
    main()
