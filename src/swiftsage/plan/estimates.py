"""What an evaluation will cost: figures measured by earlier runs of the same agent, or the
paper's published tokens per action when there are none, priced by litellm's cost map."""

from __future__ import annotations

import statistics
from dataclasses import dataclass
from pathlib import Path

from swiftsage.evaluate.play.records import RunRecords
from swiftsage.llm.backend import load_litellm

# tokens per action (prompt + completion) over all tasks, SwiftSage paper, appendix table
# "tab:cost" (Overall row): SayCan 1,855.84, ReAct 1,971.03, Reflexion 2,983.46, SwiftSage 757.07
PAPER_TOKENS_PER_ACTION = {
    "saycan": 1855.84,
    "react": 1971.03,
    "reflexion": 2983.46,
    "swiftsage": 757.07,
}
# the completion share of a call's tokens when no earlier run measured it
ASSUMED_COMPLETION_SHARE = 0.1


@dataclass(frozen=True)
class PerStep:
    """Per-episode and per-step figures of an agent, and where they come from."""

    source: str  # "measured on N episodes" or "the paper's tokens per action"
    steps_per_episode: float | None = None
    seconds_per_episode: float | None = None
    tokens_per_step: float | None = None
    calls_per_step: float | None = None
    completion_share: float = ASSUMED_COMPLETION_SHARE


def measured(runs: Path, agent: str) -> PerStep | None:
    """Means over every finished episode of ``agent``'s earlier runs under ``runs``."""
    episodes = [
        r
        for folder in sorted((Path(runs) / agent).glob("*"))
        for r in RunRecords(folder).finished().values()
    ]
    steps = sum(len(r.steps) for r in episodes)
    if not episodes or not steps:
        return None
    calls = [c for r in episodes for s in r.steps for c in s.llm_calls]
    # (a placeholder string in the golden records, 0.0 in records older than the field)
    numbers: list[object] = [r.seconds for r in episodes]
    seconds = [float(s) for s in numbers if isinstance(s, int | float) and s > 0]
    tokens = sum(r.tokens for r in episodes)
    completion = sum(int(c.get("completion_tokens", 0)) for c in calls)
    return PerStep(
        source=f"measured on {len(episodes)} earlier episode(s)",
        steps_per_episode=steps / len(episodes),
        seconds_per_episode=statistics.mean(seconds) if seconds else None,
        tokens_per_step=tokens / steps,
        calls_per_step=len(calls) / steps,
        completion_share=completion / tokens if tokens else ASSUMED_COMPLETION_SHARE,
    )


def per_step(runs: Path, agent: str, uses_llm: bool) -> PerStep:
    """The measured figures, else the paper's tokens per action (or nothing known)."""
    found = measured(runs, agent)
    if found is not None:
        return found
    if uses_llm and agent in PAPER_TOKENS_PER_ACTION:
        return PerStep(
            "the paper's tokens per action", tokens_per_step=PAPER_TOKENS_PER_ACTION[agent]
        )
    return PerStep("no earlier run measured yet")


def price_usd(model: str, tokens: float, completion_share: float) -> float | None:
    """litellm's price of ``tokens`` for ``model`` (``None``: not in its cost map)."""
    completion = int(tokens * completion_share)
    try:
        prompt_cost, completion_cost = load_litellm().cost_per_token(
            model=model, prompt_tokens=int(tokens) - completion, completion_tokens=completion
        )
    except Exception:  # litellm raises a bare Exception for models it cannot price
        return None
    total = float(prompt_cost + completion_cost)
    return total if total > 0 else None


def is_paid(model: str, api_key_env: str | None) -> bool:
    """Whether calls to ``model`` cost money: it needs a key and litellm prices it."""
    return api_key_env is not None and price_usd(model, 1000, 0.5) is not None
