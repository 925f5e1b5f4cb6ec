"""Effective LLM concurrency of an evaluation: ReAct and SwiftSage at 1, 2, 4 and 8
episodes in flight against the scripted local server answering after a fixed latency.

    python benchmarks/llm_concurrency.py [--latency 1.0] [--episodes-per-task 8] [--steps 10]
                                         [--in-flight 1 2 4 8] [--agents react swiftsage]
                                         [--local-model] [--no-memory]

Every setting plays the same episodes three times in one JVM: to warm it up, with the
server answering at once, and after ``--latency`` seconds. Effective concurrency = calls x
latency / (the wall time the latency added): 1.0 is one call at a time, the ideal is the
number of episodes in flight.
Episodes in flight are worlds of one JVM (``env.worlds_per_jvm``). The projection scales
the measured calls per step to the paper's test10 run (270 episodes of ``--paper-steps``
steps) at a hosted model's latency (``--hosted-latency``). Also printed: the JVM's memory
per world, and with ``--local-model`` how the in-process SmolLM2 serves concurrent calls.
Uses the tiny offline setup (data=tiny, model=t5_tiny; prepared and trained if missing).
"""

from __future__ import annotations

import argparse
import tempfile
import time
import zlib
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import torch

from common import TINY, assemble_agents, compose_run, tiny_stack
from helpers.llm_server import Reply, ScriptedLLMServer
from swiftsage.config.run import RunConfig
from swiftsage.env import EnvConfig, open_pool
from swiftsage.evaluate.play.evaluation import select_episodes
from swiftsage.evaluate.play.records import EpisodeLog
from swiftsage.evaluate.play.runner import Evaluator

TASKS = "[4-2,7-1]"  # tasks of data=tiny: ReAct has demonstrations for them
PAPER_EPISODES = 270
# actions that never end an episode, so every episode runs to the step limit
REACT_ACTIONS = ("look around", "inventory", "teleport to kitchen", "teleport to hallway")
PLAN = "A1: look around the rooms. A2: none. A3: none. A4: the kitchen. A5: look around."
GROUND = "Action 1: LOOK(around)\nAction 2: TELEPORT(kitchen)\nAction 3: LOOK(around)"


def answer(latency: float):
    """Server answers: a function of the prompt alone, after ``latency`` seconds."""

    def respond(body: dict) -> Reply:
        prompt = body["messages"][-1]["content"]
        if "Action 1:" in prompt:  # Sage's grounding prompt
            text = GROUND
        elif "A1:" in prompt or "Q1" in prompt:  # Sage's planning prompt
            text = PLAN
        else:
            text = REACT_ACTIONS[zlib.crc32(prompt.encode()) % len(REACT_ACTIONS)]
        return Reply(text, prompt_tokens=1500, completion_tokens=20, delay_s=latency)

    return respond


@dataclass(frozen=True)
class Run:
    seconds: float
    calls: int
    steps: int


def play(cfg: RunConfig, parts, pool, episodes, server: ScriptedLLMServer, latency: float,
         tmp: Path) -> Run:  # fmt: skip
    """One evaluation of ``episodes`` in ``pool`` (a fresh records file each time)."""
    make_agent, policy = parts
    server.responder = answer(latency)
    calls = server.count
    log = EpisodeLog(tmp / f"{time.monotonic_ns()}.jsonl")
    settings = cfg.eval.settings_for(cfg.env, cfg.agent, policy)
    evaluator = Evaluator(pool, make_agent, agent_name=cfg.agent.name, config_hash="bench",
                          episode_log=log, settings=settings, policy=policy,
                          progress=False)  # fmt: skip
    summary = evaluator.run(episodes)
    if summary.errors or summary.finished != len(episodes):
        raise RuntimeError(f"{summary.errors} episode(s) failed: see {log.path}")
    return Run(summary.seconds, server.count - calls, summary.steps)


def concurrency(base: list[str], args: argparse.Namespace) -> None:
    print(f"server latency {args.latency:.2f} s; {args.episodes_per_task} test variations of "
          f"{TASKS}, up to {args.steps} steps each; one JVM, warmed up\n")  # fmt: skip
    print("| agent | in flight | calls | steps | wall, no latency | wall | effective "
          "concurrency | / in flight | projected test10 |")  # fmt: skip
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for agent in args.agents:
        with ScriptedLLMServer() as server, tempfile.TemporaryDirectory() as tmp:
            cfg = compose_run(*base, f"agent={agent}", f"llm.api_base={server.base_url}")
            parts = assemble_agents(cfg)
            for in_flight in args.in_flight:
                with open_pool(cfg.env, workers=1, worlds_per_jvm=in_flight) as pool:
                    episodes = select_episodes(cfg.eval, cfg.env)
                    play(cfg, parts, pool, episodes, server, 0.0, Path(tmp))  # JIT warm-up
                    quick = play(cfg, parts, pool, episodes, server, 0.0, Path(tmp))
                    slow = play(cfg, parts, pool, episodes, server, args.latency, Path(tmp))
                _report(agent, in_flight, quick, slow, args)
    print(f"\nprojected test10: {PAPER_EPISODES} episodes x {args.paper_steps} steps x the "
          f"measured calls per step x {args.hosted_latency:.0f} s per call / effective "
          "concurrency (simulator time not included)")  # fmt: skip


def _report(agent: str, in_flight: int, quick: Run, slow: Run, args: argparse.Namespace) -> None:
    added = slow.seconds - quick.seconds
    effective = slow.calls * args.latency / added if added > 0 else float("inf")
    per_step = slow.calls / max(slow.steps, 1)
    paper_calls = PAPER_EPISODES * args.paper_steps * per_step
    hours = paper_calls * args.hosted_latency / min(effective, in_flight) / 3600
    print(f"| {agent} | {in_flight} | {slow.calls} | {slow.steps} | {quick.seconds:.1f} s "
          f"| {slow.seconds:.1f} s | {effective:.2f} | {effective / in_flight:.2f} | "
          f"{hours:.1f} h |", flush=True)  # fmt: skip


def _rss_of_jvm(env: EnvConfig, worlds: int, steps: int) -> float:
    """MiB resident in one JVM hosting ``worlds`` worlds after ``steps`` random steps each."""
    import random

    import psutil

    from swiftsage.env import ScienceWorldSession, jvm_options
    from swiftsage.tasks import get_task

    host = ScienceWorldSession(jvm_options(env))
    sessions = [host, *(ScienceWorldSession(host=host) for _ in range(worlds - 1))]
    tasks = ("5-1", "1-1", "4-4", "6-1", "2-3", "8-1", "9-1", "10-1")
    rng = random.Random(0)
    try:
        for i, session in enumerate(sessions):
            session.load(get_task(tasks[i % len(tasks)]), i, simplifications="easy")
        for _ in range(steps):
            for session in sessions:
                session.step(rng.choice(session.valid_actions()))
        return psutil.Process(host._gateway.java_process.pid).memory_info().rss / 2**20
    finally:
        for session in reversed(sessions):
            session.close()


def memory(env: EnvConfig, args: argparse.Namespace) -> None:
    print(f"\nJVM memory ({' '.join(env.java_opts[:1])}) after {args.memory_steps} random steps "
          "in every world:")  # fmt: skip
    base = None
    for worlds in (1, 4, 8):
        rss = _rss_of_jvm(env, worlds, args.memory_steps)
        base = base or rss
        extra = f", {(rss - base) / (worlds - 1):.0f} MiB per extra world" if worlds > 1 else ""
        print(f"  {worlds} world(s): {rss:.0f} MiB resident{extra}")


def local_model() -> None:
    """Wall time of 4 calls to the in-process SmolLM2, one by one and all at once."""
    from swiftsage.llm import LLM

    cfg = compose_run("llm=smollm2_local", "llm.cache=false", "llm.max_tokens=24")
    llm = LLM.from_config(cfg.llm)
    prompts = [[{"role": "user", "content": f"Name a room of a house ({i})."}] for i in range(4)]
    llm.complete(prompts[0])  # loads the model
    start = time.perf_counter()
    for prompt in prompts:
        llm.complete(prompt)
    one_by_one = time.perf_counter() - start
    start = time.perf_counter()
    with ThreadPoolExecutor(len(prompts)) as pool:
        list(pool.map(llm.complete, prompts))
    together = time.perf_counter() - start
    print(f"\nlocal SmolLM2 (CPU, serialised): {len(prompts)} calls one by one "
          f"{one_by_one:.2f} s, the same {len(prompts)} calls at once {together:.2f} s "
          f"({together / one_by_one:.2f}x)")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--latency", type=float, default=1.0)
    parser.add_argument("--episodes-per-task", type=int, default=8)
    parser.add_argument("--steps", type=int, default=10)
    parser.add_argument("--in-flight", type=int, nargs="+", default=[1, 2, 4, 8])
    parser.add_argument("--agents", nargs="+", default=["react", "swiftsage"])
    parser.add_argument("--paper-steps", type=int, default=100)
    parser.add_argument("--hosted-latency", type=float, default=5.0)
    parser.add_argument("--memory-steps", type=int, default=30)
    parser.add_argument("--local-model", action="store_true")
    parser.add_argument("--no-memory", action="store_true")
    args = parser.parse_args()
    torch.set_num_threads(1)  # the JVM needs the other core
    settings = [
        "recipe=evaluate", "eval=smoke", f"eval.tasks={TASKS}",
        f"eval.variations_per_task={args.episodes_per_task}", f"eval.step_limit={args.steps}",
        "eval.plot=false", "llm=vllm", "llm.timeout_s=600", "llm.model=openai/scripted",
        "llm.cache=false", "llm.retry.max_retries=0",
    ]  # fmt: skip
    tiny = tiny_stack(*settings, "agent=swiftsage")
    concurrency([*TINY, *settings], args)
    if not args.no_memory:
        memory(tiny.env, args)
    if args.local_model:
        local_model()


if __name__ == "__main__":
    main()
