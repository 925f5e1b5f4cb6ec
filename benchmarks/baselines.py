"""Prompt tokens per action: SayCan, ReAct, Reflexion and SwiftSage on the same states.

    python benchmarks/baselines.py [--tasks 1-1 2-1 4-2 6-2] [--artifacts DIR]

The states are those of ``benchmarks/sage.py``: for each task, the first dev variation's
gold path (``easy`` simplifications) cut at 40 % of its steps, with two train variations
of the task as the demonstration source; recorded once with the simulator under
``<artifacts>/bench/sage`` and shared with that benchmark. No LLM is called: every prompt
is rendered by the agents' own code from the ``prompt/`` options and counted with GPT-4's
tokenizer (cl100k, through litellm), so the figures are the paper's "tokens per action"
without the completions.

- SayCan, ReAct: one call per action (a ReAct thought would add a call).
- Reflexion: the step prompt averaged over 4 trials, trial ``k`` showing ``k - 1``
  reflections, plus the 3 reflection prompts spread over the 4 trials' actions (a trial as
  long as the state's gold path). A stand-in reflection is the task text cut to
  ``prompt.reflection_chars``, i.e. as long as a reflection may be.
- SwiftSage: Sage's plan and ground prompts (ground with an empty plan: the plan's own
  tokens come on top), per action for a buffer of 5 actions (the paper: "about 5"), and
  Swift's actions cost nothing, so the paper's 757 (all actions) sits below this figure.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
from dataclasses import dataclass
from pathlib import Path

from swiftsage.agents.base import EpisodeInfo
from swiftsage.agents.react import ReActAgent
from swiftsage.agents.reflexion import ReflexionAgent
from swiftsage.agents.saycan import SayCanAgent
from swiftsage.baselines.demos import demos_from_config
from swiftsage.config.run import RunConfig
from swiftsage.data.trajectories import Trajectory
from swiftsage.env.view import EnvView
from swiftsage.jsonl import read_lines
from swiftsage.llm.backend import load_litellm
from swiftsage.sage import Sage, SageState, build_memory
from swiftsage.tasks import get_task

sys.path.insert(0, str(Path(__file__).parent))
from common import compose_run
from sage import TASKS, record, states  # benchmarks/sage.py

PAPER = {"SayCan": 1855.84, "ReAct": 1971.03, "Reflexion": 2983.46, "SwiftSage": 757.07}
TRIALS = 4
BUFFER = 5


def tokens(messages: list[dict]) -> int:
    return load_litellm().token_counter(model="gpt-4", messages=messages)


def view_of(state: SageState) -> EnvView:
    score = state.steps[-1].score if state.steps else 0
    return EnvView(state.task_description, "", state.look, state.inventory, score, False,
                   len(state.steps), None)  # fmt: skip


def replay(agent, state: SageState) -> EnvView:
    """Put ``agent`` in ``state``: reset on the task, then the recorded steps as executed."""
    task = get_task(state.task_id)
    agent.reset(EpisodeInfo(task, 0, state.task_description, 0), view_of(state))
    for step in state.steps:
        agent.log.executed(step.action, step.observation, step.score)
    return view_of(state)


@dataclass(frozen=True)
class Row:
    task: str
    steps: int
    saycan: int
    react: int
    reflexion: float
    reflect: int
    plan: int
    ground: int

    @property
    def swiftsage(self) -> float:
        return (self.plan + self.ground) / BUFFER


def measure(cfg: dict[str, RunConfig], store: Path, state: SageState, gold_steps: int) -> Row:
    saycan_prompt = cfg["saycan"].prompt
    saycan = SayCanAgent(None, saycan_prompt, None, demos_from_config(store, saycan_prompt))
    react_prompt = cfg["react"].prompt
    react = ReActAgent(None, react_prompt, demos_from_config(store, react_prompt))
    reflexion_prompt = cfg["reflexion"].prompt
    reflexion = ReflexionAgent(None, reflexion_prompt, demos_from_config(store, reflexion_prompt))
    view = replay(saycan, state)
    saycan_tokens = tokens(saycan.messages(view))
    react_tokens = tokens(react.messages(replay(react, state)))
    view = replay(reflexion, state)
    stand_in = " ".join(state.task_description.split())[: reflexion_prompt.reflection_chars]
    per_trial, reflect = [], 0
    for trial in range(TRIALS):
        reflexion.reflections = [stand_in] * trial
        per_trial.append(tokens(reflexion.messages(view)))
        if trial < TRIALS - 1:
            reflexion.trials_done = trial + 1
            reflect = tokens(reflexion.reflect_messages(state.steps[-1].score))
    reflexion_tpa = statistics.mean(per_trial) + (TRIALS - 1) * reflect / (TRIALS * gold_steps)
    sage = Sage.from_config(None, cfg["swiftsage"].prompt, store)
    memory = build_memory(state, sage.memory_cfg)
    demos = sage.demos.for_task(state.task_id) if sage.demos else ()
    return Row(
        state.task_id, len(state.steps), saycan_tokens, react_tokens, reflexion_tpa, reflect,
        tokens(sage.prompts.plan(memory)), tokens(sage.prompts.ground(memory, "", demos)),
    )  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tasks", nargs="*", default=list(TASKS))
    parser.add_argument("--artifacts", default=os.environ.get("SWIFTSAGE_ARTIFACTS", "artifacts"))
    args = parser.parse_args()
    store = record(Path(args.artifacts) / "bench" / "sage", args.tasks)
    cfg = {name: compose_run(f"agent={name}") for name in ("saycan", "react", "reflexion")}
    cfg["swiftsage"] = compose_run("agent=swiftsage")
    print(
        "\n| task | step | SayCan | ReAct | Reflexion (4 trials) | reflection call "
        "| Sage plan + ground | SwiftSage, Sage actions |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    rows = []
    for state in states(store, args.tasks):
        gold = Trajectory.from_dict(next(read_lines(store.shard("dev", state.task_id))))
        row = measure(cfg, store.root, state, len(gold.steps))
        rows.append(row)
        print(
            f"| {row.task} | {row.steps} | {row.saycan:,} | {row.react:,} | {row.reflexion:,.0f} "
            f"| {row.reflect:,} | {row.plan:,} + {row.ground:,} | {row.swiftsage:,.0f} |"
        )
    ours = {
        "SayCan": statistics.mean(r.saycan for r in rows),
        "ReAct": statistics.mean(r.react for r in rows),
        "Reflexion": statistics.mean(r.reflexion for r in rows),
        "SwiftSage": statistics.mean(r.swiftsage for r in rows),
    }
    print("\nprompt tokens per action (GPT-4 tokenizer), mean over the states; paper (Table 4,")
    print("prompt + completion, all 30 tasks):")
    for name, value in ours.items():
        print(f"  {name:<10} {value:>7,.0f}   paper {PAPER[name]:>8,.2f}")


if __name__ == "__main__":
    main()
