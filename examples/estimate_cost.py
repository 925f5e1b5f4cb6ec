"""What a paper row costs before running it: LLM tokens and dollars for an experiment.

    python examples/estimate_cost.py                      # every LLM experiment
    python examples/estimate_cost.py swiftsage_gpt4 llm=gpt4o

Tokens per action come from the paper's Table 4 (GPT-4, all 30 tasks); the number of
actions is bracketed: at least the oracle's average trajectory length per task (the
paper's *Len*), at most the step limit in every trial (Reflexion replays a failed episode),
for every episode the protocol plays. Dollars use
litellm's bundled price map for ``llm.model``, with ``COMPLETION_SHARE`` of the tokens
priced as completions. Nothing is run and no key is needed.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

from hydra import compose, initialize_config_dir

from swiftsage.config import register_schemas
from swiftsage.config.run import RunConfig
from swiftsage.llm.backend import load_litellm
from swiftsage.tasks import resolve_tasks

CONF = Path(__file__).resolve().parents[1] / "conf"
# the paper's Table 4: prompt + completion tokens per action, GPT-4, mean over 30 tasks
PAPER_TOKENS_PER_ACTION = {
    "swiftsage": 757.07,
    "saycan": 1855.84,
    "react": 1971.03,
    "reflexion": 2983.46,
}
COMPLETION_SHARE = 0.1  # Sage's and the baselines' answers are short next to their prompts
LLM_EXPERIMENTS = (
    "swiftsage_gpt4",
    "swiftsage_chatgpt",
    "saycan_gpt4",
    "saycan_chatgpt",
    "react_gpt4",
    "react_chatgpt",
    "reflexion_gpt4",
    "reflexion_chatgpt",
)


@dataclass(frozen=True)
class Estimate:
    """An experiment's episodes, actions and LLM spending, low and high."""

    experiment: str
    model: str
    episodes: int
    actions: tuple[int, int]
    tokens: tuple[float, float]
    usd: tuple[float, float] | None  # None: the model has no price in litellm's map


def price_per_token(model: str) -> float | None:
    """litellm's blended price of one token of ``model`` (None when it has none)."""
    prices = load_litellm().model_cost
    entry = prices.get(model) or prices.get(model.partition("/")[2])
    if not entry:
        return None
    prompt, completion = entry["input_cost_per_token"], entry["output_cost_per_token"]
    return (1 - COMPLETION_SHARE) * prompt + COMPLETION_SHARE * completion


def estimate(experiment: str, *overrides: str) -> Estimate:
    """The estimate for ``python run.py +experiment=EXPERIMENT OVERRIDES``."""
    register_schemas()
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("config", [f"+experiment={experiment}", *overrides])
    return estimate_run(experiment, RunConfig.of(cfg))


def estimate_run(experiment: str, cfg: RunConfig) -> Estimate:
    """The estimate for the run ``cfg`` describes."""
    protocol, agent = cfg.eval, cfg.agent
    limit = agent.step_limit or protocol.step_limit
    per_task = protocol.variations_per_task
    tasks = resolve_tasks(protocol.tasks)
    counts = [(t, min(per_task or t.paper_test, t.paper_test)) for t in tasks]
    episodes = sum(n for _, n in counts)
    low = round(sum(n * min(t.oracle_length, limit) for t, n in counts))
    trials = getattr(getattr(agent, "rules", None), "max_trials", 1)
    high = episodes * limit * trials
    per_action = PAPER_TOKENS_PER_ACTION[agent.name]
    tokens = (low * per_action, high * per_action)
    price = price_per_token(cfg.llm.model)
    usd = None if price is None else (tokens[0] * price, tokens[1] * price)
    return Estimate(experiment, cfg.llm.model, episodes, (low, high), tokens, usd)


def table(estimates: list[Estimate]) -> str:
    """A markdown table of the estimates."""
    lines = [
        "| experiment | model | episodes | actions | tokens | cost |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for e in estimates:
        cost = "no price" if e.usd is None else f"${e.usd[0]:,.0f}–{e.usd[1]:,.0f}"
        lines.append(
            f"| `{e.experiment}` | `{e.model}` | {e.episodes} | {e.actions[0]:,}–"
            f"{e.actions[1]:,} | {e.tokens[0] / 1e6:.0f}–{e.tokens[1] / 1e6:.0f} M | {cost} |"
        )
    return "\n".join(lines)


def main(argv: list[str]) -> str:  # pragma: no cover - the command line
    """The table for ``argv`` (an experiment and overrides), or for every LLM experiment."""
    if argv:
        return table([estimate(argv[0], *argv[1:])])
    return table([estimate(name) for name in LLM_EXPERIMENTS])


if __name__ == "__main__":
    print(main(sys.argv[1:]))
