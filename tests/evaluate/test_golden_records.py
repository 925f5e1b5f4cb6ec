"""Golden evaluation runs: one short real episode per agent through ``recipes.evaluate``,
its records and results compared with ``tests/golden/records/`` byte for byte, once the
wall-clock fields are taken out. SWIFTSAGE_UPDATE_GOLDEN=1 rewrites the golden files."""

from __future__ import annotations

import json
import os
import shutil
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from omegaconf import DictConfig, OmegaConf

from helpers.llm_server import Reply
from helpers.paths import GOLDEN, TRAJECTORIES
from recipes.evaluate import evaluate
from swiftsage.config.identity import run_identity
from swiftsage.config.run import RunConfig
from swiftsage.evaluate.reproduce.provenance import current_versions, provenance_line
from swiftsage.hashing import config_hash

pytestmark = pytest.mark.integration  # real episodes on the simulator

RECORDS = GOLDEN / "records"
UPDATE = os.environ.get("SWIFTSAGE_UPDATE_GOLDEN") == "1"

# wall-clock measurements (an episode's seconds, an LLM call's latency): the only record
# fields that differ between two identical runs; their values are masked, their keys kept
VOLATILE_KEYS = frozenset({"seconds", "latency_s"})
MASK = "WALL_CLOCK"
# where the scripted server listens and where its answers are cached (a fresh port and
# folder each run): in the run identity of agents that call an LLM, so in their folder name
SERVER = "http://127.0.0.1:PORT/v1"
CACHE = "TMP/llm_cache"

# one variation of one short task, a few steps: every agent's run takes seconds
EPISODE = (
    "recipe=evaluate", "eval=smoke", "eval.tasks=[4-2]", "eval.variations_per_task=1",
    "eval.step_limit=6", "eval.plot=false", "env.num_workers=1", "logger=none",
    "progress=false",
)  # fmt: skip

PLAN = "Q1: a non-living thing, e.g. the bowl in the kitchen.\nQ4: go to the kitchen.\nQ5: none."
REFLECTION = "I only moved around. Next time: focus on the bowl in the kitchen first."


def _prompt_of(body: dict[str, Any]) -> str:
    return body["messages"][-1]["content"]


def sage_reply(body: dict[str, Any]) -> Reply:
    """Sage's two calls: a grounding answer (an action buffer) or a plan."""
    prompt = _prompt_of(body)
    if "Advice" in prompt or "Action 1" in prompt:
        return Reply("Action 1: TELEPORT(kitchen)\nAction 2: LOOK(bowl)", prompt_tokens=400)
    return Reply(PLAN, prompt_tokens=900, completion_tokens=30)


def saycan_reply(_: dict[str, Any]) -> Reply:
    return Reply("teleport to kitchen\nlook at bowl\nfocus on bowl", prompt_tokens=1200)


def react_reply(_: dict[str, Any]) -> Reply:
    return Reply("teleport to kitchn", prompt_tokens=2000)


def reflexion_reply(body: dict[str, Any]) -> Reply:
    if "did not complete it" in _prompt_of(body):
        return Reply(REFLECTION, prompt_tokens=3000, completion_tokens=40)
    return Reply("teleport to kitchen", prompt_tokens=1000)


Responder = Callable[[dict[str, Any]], Reply]

# case name → (overrides, the scripted LLM's answers or None, needs the tiny Swift)
CASES: dict[str, tuple[tuple[str, ...], Responder | None, bool]] = {
    "oracle": (("agent=oracle", "eval.step_limit=8"), None, False),  # its 7 steps: done
    "random": (("agent=random",), None, False),
    "swift_only": (("agent=swift_only",), None, True),
    "swiftsage": (("agent=swiftsage",), sage_reply, True),
    "swiftsage_original": (
        ("agent=swiftsage", "switch=original", "prompt=sage_original"),
        sage_reply,
        True,
    ),
    "saycan": (("agent=saycan",), saycan_reply, False),
    "react": (("agent=react",), react_reply, False),
    "reflexion": (("agent=reflexion", "agent.build.max_trials=2"), reflexion_reply, False),
}


def stable(value: Any) -> Any:
    """``value`` with its wall-clock numbers masked, every key kept in its order."""
    if isinstance(value, dict):
        return {k: MASK if k in VOLATILE_KEYS else stable(v) for k, v in value.items()}
    if isinstance(value, list):
        return [stable(v) for v in value]
    return value


def stable_lines(path: Path) -> str:
    """A records file, each line with its wall-clock numbers masked (the line's layout is
    checked first: it is written as ``json.dumps(record, ensure_ascii=False)``)."""
    out = []
    for line in path.read_text().splitlines():
        record = json.loads(line)
        assert json.dumps(record, ensure_ascii=False) == line, "records are written otherwise"
        out.append(json.dumps(stable(record), ensure_ascii=False) + "\n")
    return "".join(out)


def stable_table(path: Path) -> str:
    """``results.md`` with its last line, the machine's package and Java versions, fixed."""
    text = path.read_text()
    made_with = provenance_line(current_versions())
    assert text.count(made_with) == 1, "results.md names the versions it was made with"
    return text.replace(made_with, "Made with VERSIONS.")


def stable_digest(cfg: DictConfig, digest: str) -> str:
    """The run's folder hash; for agents that call the scripted server, the hash of the run
    identity with that server's port and cache folder fixed."""
    if not cfg.agent.uses_llm:
        return digest
    assert digest == config_hash(run_identity(RunConfig.of(cfg)))
    fixed = OmegaConf.merge(cfg, {"llm": {"api_base": SERVER, "cache_dir": CACHE}})
    return config_hash(run_identity(RunConfig.of(fixed)))


def check_golden(name: str, text: str) -> None:
    """Compare with ``tests/golden/records/<name>``; SWIFTSAGE_UPDATE_GOLDEN=1 rewrites it."""
    path = RECORDS / name
    if UPDATE:
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
    assert path.exists(), f"no golden {name}: record it with SWIFTSAGE_UPDATE_GOLDEN=1"
    assert text == path.read_text(), f"{name} changed: what evaluation plays or writes differs"


@pytest.mark.parametrize("case", list(CASES))
def test_records_and_results_match_the_golden_run(case, request, compose_cfg, tmp_path):
    overrides, responder, uses_swift = CASES[case]
    artifacts = [f"paths.artifacts={tmp_path / 'art'}"]
    if uses_swift:
        artifacts = request.getfixturevalue("tiny_stack")
    extra: list[str] = []
    if responder is not None:
        server = request.getfixturevalue("llm_server")
        server.responder = responder
        extra = [
            "llm=vllm", "llm.model=openai/scripted", f"llm.api_base={server.base_url}",
            "llm.retry.max_retries=0", f"llm.cache_dir={tmp_path / 'llm_cache'}",
        ]  # fmt: skip
    cfg = compose_cfg(*artifacts, *EPISODE, *overrides, *extra, f"paths.outputs={tmp_path}/out")
    if not uses_swift and cfg.agent.uses_llm:  # the baselines' demos, from tests/fixtures
        shutil.copytree(TRAJECTORIES, RunConfig.of(cfg).trajectories)
    run = evaluate(cfg, tmp_path / "hydra")
    assert run.summary.errors == 0 and run.summary.finished == 1
    digest = run.folder.name
    [records] = sorted(run.folder.glob("episodes*.jsonl"))
    check_golden(f"{case}.jsonl", stable_lines(records).replace(digest, stable_digest(cfg, digest)))
    check_golden(f"{case}.results.md", stable_table(run.folder / "results.md"))
