"""The tutorials' code (``examples/``, shown by ``docs/tutorials/``) does what the pages say."""

from __future__ import annotations

import re
import shlex

import pytest
from hydra import compose, initialize_config_dir

from examples import estimate_cost
from helpers.doc_lines import compose_line
from helpers.llm_server import Reply
from helpers.paths import ROOT
from recipes.evaluate import evaluate
from swiftsage.config.identity import run_identity
from swiftsage.config.run import RunConfig
from swiftsage.evaluate.play.evaluation import protocol_card
from swiftsage.evaluate.play.records import EpisodeLog
from swiftsage.llm import LLM
from swiftsage.tasks import TASKS

PAGES = ROOT / "docs" / "tutorials"
EXAMPLES = f"hydra.searchpath=[file://{ROOT}/examples/conf]"


def _page_commands(page: str, needle: str) -> list[list[str]]:
    """The words of each ``python run.py`` line on a tutorial page that contains ``needle``."""
    lines = (PAGES / page).read_text().splitlines()
    shown = [line for line in lines if line.startswith("python run.py")]
    found = [shlex.split(line) for line in shown if needle in line]
    assert found, f"{page} shows no command with {needle!r}"
    return found


# -- add an agent -------------------------------------------------------------------------


@pytest.mark.integration
def test_the_keyword_agent_plays_the_smoke_episodes(compose_cfg, tmp_path):
    shown = _page_commands("add-agent.md", "agent=keyword")[0]
    assert shown[2:] == [
        "recipe=evaluate", "hydra.searchpath=[file://examples/conf]", "agent=keyword", "eval=smoke"
    ]  # fmt: skip
    cfg = compose_cfg("recipe=evaluate", EXAMPLES, "agent=keyword", "eval=smoke",
                      "eval.step_limit=6", f"paths.outputs={tmp_path}", "progress=false",
                      "env.num_workers=1", "logger=none")  # fmt: skip
    run = evaluate(cfg, tmp_path / "hydra")
    records = list(EpisodeLog(run.folder / "episodes.jsonl"))
    assert run.folder.parent.name == "keyword"
    assert len(records) == 4 and {r.task_id for r in records} == {"4-2", "7-1"}
    assert all(r.status == "finished" and 0 < len(r.steps) <= 6 for r in records)
    for record in records:
        actions = [s.action for s in record.steps]
        assert all(s.module == "keyword" and "shared_words" in s.info for s in record.steps)
        # never one of its last 3 actions
        assert all(a not in actions[max(0, i - 3) : i] for i, a in enumerate(actions))
    assert (run.folder / "results.md").exists() and (run.folder / "explorer.html").exists()


# -- add an LLM provider or a local server -----------------------------------------------


def test_a_local_server_option_reaches_an_openai_compatible_server(
    compose_cfg, llm_server, tmp_path
):
    llm_server.script(Reply(text="Action 1: TELEPORT(kitchen)", prompt_tokens=12))
    cfg = compose_cfg(EXAMPLES, "llm=local_server", f"llm.api_base={llm_server.base_url}",
                      f"paths.artifacts={tmp_path}")  # fmt: skip
    llm = LLM.from_config(RunConfig.of(cfg).llm)
    answer = llm.complete([{"role": "user", "content": "Q1: what do you need?"}])
    assert answer.text == "Action 1: TELEPORT(kitchen)" and answer.usage.prompt_tokens == 12
    assert llm_server.requests[-1]["model"] == "my-model"  # openai/<served name>


def test_a_custom_provider_answers_in_process_and_is_cached(compose_cfg, tmp_path):
    cfg = compose_cfg(EXAMPLES, "llm=canned", f"paths.artifacts={tmp_path}")
    llm = LLM.from_config(RunConfig.of(cfg).llm)
    plan = llm.complete([{"role": "user", "content": "Answer Q1 to Q5."}])
    assert plan.text.startswith("Q1: a thermometer") and not plan.usage.cached
    assert plan.usage.prompt_tokens == 4  # the provider's own count
    again = llm.complete([{"role": "user", "content": "Answer Q1 to Q5."}])
    assert again.text == plan.text and again.usage.cached
    other = llm.complete([{"role": "user", "content": "What next?"}])
    assert other.text == "Action 1: TELEPORT(kitchen) --> You teleport to the kitchen."


# -- add a protocol ----------------------------------------------------------------------


def test_the_test_mini_protocol_and_its_card(compose_cfg):
    protocol = RunConfig.of(compose_cfg(EXAMPLES, "eval=test_mini")).eval
    assert (protocol.variations_per_task, protocol.step_limit, protocol.split) == (3, 100, "test")
    episodes = [(t.task_id, v) for t in TASKS for v in range(min(3, t.paper_test))]
    card = protocol_card(protocol, episodes)
    assert card.startswith("**Protocol `test_mini`** (the released SwiftSage baselines'")
    assert "90 test episodes over 30 tasks (the first 3 variations per task)" in card
    assert "a step limit of 100 for every task (counting agent actions and simulator moves)" in card
    # the page quotes the card as results.md prints it
    quoted = " ".join(
        line[2:] for line in (PAGES / "add-protocol.md").read_text().splitlines()
        if line.startswith("> ")
    )  # fmt: skip
    assert quoted.rstrip("…").rstrip() in card


# -- run a sweep on SLURM ----------------------------------------------------------------


def _jobs(words: list[str]) -> list[str]:
    """Each job of a multirun line (one swept key per line here), as a ``run.py`` line."""
    swept = [w for w in words if "," in w.partition("=")[2] and "[" not in w]
    assert len(swept) == 1, swept
    key, _, values = swept[0].partition("=")
    fixed = [w for w in words if w not in ("-m", swept[0])]
    return [shlex.join([*fixed, f"{key}={value}"]) for value in values.split(",")]


def _hydra_node(overrides: list[str]):
    with initialize_config_dir(config_dir=str(ROOT / "conf"), version_base="1.3"):
        return compose("config", overrides=overrides, return_hydra_config=True).hydra


def test_the_sharded_slurm_sweep_writes_one_run_folder(compose_cfg):
    (words,) = _page_commands("slurm-sweep.md", "eval.shard=")
    jobs = _jobs(words)
    assert len(jobs) == 8
    launcher = _hydra_node([w for w in words[2:] if w.startswith("hydra")]).launcher
    assert launcher._target_.endswith("SlurmLauncher")
    settings = (launcher.partition, launcher.timeout_min, launcher.array_parallelism)
    assert settings == ("cpu", 1440, 8)
    configs = [compose_line(job, compose_cfg) for job in jobs]
    assert sorted(c.eval.shard for c in configs) == [f"{i}/8" for i in range(8)]
    assert all(c.env.worlds_per_jvm == 8 and c.agent.name == "react" for c in configs)
    identities = [run_identity(RunConfig.of(c)) for c in configs]
    assert all(identity == identities[0] for identity in identities)  # one run folder


def test_the_ablation_sweep_is_one_job_per_window(compose_cfg):
    (words,) = _page_commands("slurm-sweep.md", "data.k=")
    configs = [compose_line(job, compose_cfg) for job in _jobs(words)]
    assert [c.data.k for c in configs] == [1, 5, 10]
    assert len({str(run_identity(RunConfig.of(c))) for c in configs}) == 3  # three runs


# -- reproduce a paper row ---------------------------------------------------------------


def _estimate(compose_cfg, experiment: str, *overrides: str) -> estimate_cost.Estimate:
    return estimate_cost.estimate_run(
        experiment, RunConfig.of(compose_cfg(f"+experiment={experiment}", *overrides))
    )


def test_the_cost_estimate_follows_the_experiment_and_the_price_map(compose_cfg):
    row = _estimate(compose_cfg, "swiftsage_gpt4")
    assert (row.model, row.episodes) == ("gpt-4-0613", 270)
    oracle_actions = round(sum(min(10, t.paper_test) * t.oracle_length for t in TASKS))
    assert row.actions == (oracle_actions, 270 * 300)  # SwiftSage's step limit: 300
    price = estimate_cost.price_per_token("gpt-4-0613")
    assert price == pytest.approx(0.9 * 30e-6 + 0.1 * 60e-6)
    assert row.usd == pytest.approx((oracle_actions * 757.07 * price, 81_000 * 757.07 * price))
    baseline = _estimate(compose_cfg, "react_gpt4")
    assert baseline.actions[1] == 270 * 100  # the released baselines' 100 steps
    cheaper = _estimate(compose_cfg, "swiftsage_gpt4", "llm=gpt35")
    assert cheaper.usd is not None and cheaper.usd[1] < row.usd[1] / 20


def test_the_reproduce_page_quotes_the_estimates(compose_cfg):
    page = (PAGES / "reproduce-row.md").read_text()
    for experiment in ("swiftsage_gpt4", "saycan_gpt4", "react_gpt4"):
        table = estimate_cost.table([_estimate(compose_cfg, experiment)])
        cost = table.splitlines()[-1].rsplit("|", 2)[1].strip()
        shown = re.search(rf"`\+experiment={experiment}` \|.*\| (\$[\d,–]+) \|", page)
        assert shown and shown.group(1) == cost, (experiment, cost)
