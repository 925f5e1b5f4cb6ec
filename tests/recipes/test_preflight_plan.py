"""The plan and the preflight: every stage's needs checked before the first one starts,
one line per problem naming the fix; the stages, what is cached and the estimates first."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import torch

from helpers.llm_server import Reply
from helpers.paths import GOLDEN
from recipes.evaluate import evaluate
from recipes.pipeline import pipeline_stages
from recipes.prepare import prepare
from swiftsage.plan import PreflightError, Stage, begin, plan_stages, render_plan
from swiftsage.plan.estimates import PAPER_TOKENS_PER_ACTION
from swiftsage.plan.preflight import check_key_accepted, preflight

RECORDS = GOLDEN / "records"


@pytest.fixture
def places(tmp_path) -> list[str]:
    return [f"paths.outputs={tmp_path / 'outputs'}", f"paths.artifacts={tmp_path / 'artifacts'}"]


def test_the_papers_run_without_key_or_gpu_fails_before_any_stage(compose_run, places, monkeypatch):
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    monkeypatch.setenv("HF_HUB_OFFLINE", "1")
    run = compose_run(
        "+experiment=swiftsage_gpt4", *places, "model.backbone.name_or_path=no/such-model"
    )
    stages = pipeline_stages(run)
    assert stages == [Stage.prepare, Stage.train, Stage.evaluate]
    with pytest.raises(PreflightError) as err:
        preflight(run, stages, call_llms=True)
    problems = err.value.problems
    assert any("OPENAI_API_KEY" in p and "export OPENAI_API_KEY" in p for p in problems)
    assert any(p.startswith("model=flan_t5_large: the model no/such-model") for p in problems)
    gpu = [p for p in problems if p.startswith("trainer.accelerator=gpu")]
    assert len(gpu) == (0 if torch.cuda.is_available() else 1)
    assert all("\n" not in p for p in problems)
    assert not (Path(places[0].split("=")[1]) / "runs").exists()  # nothing started


def test_a_bad_task_id_fails_before_any_model_load_and_leaves_no_run_folder(
    compose_cfg, places, capsys
):
    cfg = compose_cfg("recipe=evaluate", "agent=swift_only", "eval.tasks=[99-9]", *places)
    with pytest.raises(PreflightError, match=r"^eval\.tasks: .*99-9"):
        evaluate(cfg, Path(places[0].split("=")[1]) / "job")
    assert not (Path(places[0].split("=")[1]) / "runs").exists()
    assert "cannot estimate" in capsys.readouterr().out


@pytest.mark.parametrize(("override", "problem"), [
    ("eval.split=tset", "unknown eval.split 'tset'; choose from train, dev, test"),
    ("+data.splits.tset=1", "data.splits: unknown split(s) ['tset']; choose from train, dev, test"),
])  # fmt: skip
def test_an_unknown_split_is_named_by_the_preflight_not_a_crash_of_the_plan(
    compose_run, places, capsys, override, problem
):
    run = compose_run("recipe=pipeline", "agent=oracle", override, *places)
    with pytest.raises(PreflightError) as err:
        begin(run, "pipeline", [Stage.prepare, Stage.evaluate], eval_folder=run.runs / "x")
    assert problem in err.value.problems
    assert "cannot estimate" in capsys.readouterr().out


def test_unknown_splits_and_unwritable_outputs_are_named(compose_run, tmp_path):
    blocked = tmp_path / "a-file"
    blocked.write_text("")
    run = compose_run("eval.split=tset", f"paths.outputs={blocked / 'out'}",
                      f"paths.artifacts={tmp_path / 'a'}", "agent=oracle")  # fmt: skip
    with pytest.raises(PreflightError) as err:
        preflight(run, [Stage.evaluate], call_llms=False)
    problems = err.value.problems
    assert "unknown eval.split 'tset'; choose from train, dev, test" in problems
    assert any(p.startswith(f"cannot write {blocked / 'out'}") and "paths.outputs=" in p
               for p in problems)  # fmt: skip


def test_a_rejected_key_is_found_by_one_token_call(compose_run, llm_server, places, monkeypatch):
    monkeypatch.setenv("OPENAI_API_KEY", "sk-test-rejected-0000")
    run = compose_run("recipe=evaluate", "agent=saycan", "llm=gpt4", *places,
                      f"llm.api_base={llm_server.base_url}")  # fmt: skip
    llm_server.script(Reply("invalid api key", status=401))
    (problem,) = check_key_accepted(run, [Stage.evaluate])
    assert problem.startswith("llm=gpt4: a 1-token test call failed")
    assert "OPENAI_API_KEY" in problem and "preflight.check_keys=false" in problem
    assert "sk-test-rejected" not in problem
    (request,) = llm_server.requests
    assert request["max_tokens"] == 1
    llm_server.script(Reply("OK"))
    assert check_key_accepted(run, [Stage.evaluate]) == []
    # off with one override: no call at all
    base = f"llm.api_base={llm_server.base_url}"
    quiet = compose_run("recipe=evaluate", "agent=saycan", "llm=gpt4", *places, base,
                        "preflight.check_keys=false")  # fmt: skip
    assert not quiet.check_keys
    begin(quiet, "evaluate", [Stage.evaluate], eval_folder=quiet.runs / "x", dry_run=False)
    assert llm_server.count == 2


def test_the_plan_uses_the_papers_figures_then_measured_ones(compose_run, places):
    run = compose_run("recipe=evaluate", "agent=swiftsage", "llm=gpt4", "eval=smoke", *places)
    folder = run.runs / "swiftsage" / "new"
    (plan,) = plan_stages(run, [Stage.evaluate], folder)
    text = render_plan([plan], "evaluate")
    assert not plan.cached and "play 4 of 4 episodes (0 recorded): ≈120 steps (at most" in text
    tokens = 120 * PAPER_TOKENS_PER_ACTION["swiftsage"]
    assert f"≈{tokens:,.0f} tokens, ≈$" in text and "the paper's tokens per action" in text
    assert "no llm.budget.max_usd: this run may cost up to ≈$" in text
    earlier = run.runs / "swiftsage" / "earlier"
    earlier.mkdir(parents=True)
    records = [json.loads(line) for line in (RECORDS / "swiftsage.jsonl").read_text().splitlines()]
    for record in records:
        record["seconds"] = 12.5  # the golden records hold a placeholder
    (earlier / "episodes.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))
    (plan,) = plan_stages(run, [Stage.evaluate], folder)
    text = render_plan([plan], "evaluate")
    assert "measured on 1 earlier episode(s)" in text, text
    assert "calls, ≈" in text and "wall time ≈" in text
    capped = compose_run("recipe=evaluate", "agent=swiftsage", "llm=gpt4", "eval=smoke",
                         "llm.budget.max_usd=5", *places)  # fmt: skip
    assert "no llm.budget" not in render_plan(plan_stages(capped, [Stage.evaluate], folder), "e")


def test_an_agent_without_llm_gets_no_llm_estimate(compose_run, places):
    run = compose_run("recipe=evaluate", "agent=oracle", "eval=smoke", *places)
    text = render_plan(plan_stages(run, [Stage.evaluate], run.runs / "o" / "x"), "evaluate")
    assert "llm=" not in text and "play 4 of 4" in text


def test_a_dry_run_prints_the_plan_and_runs_nothing(compose_cfg, places, capsys):
    cfg = compose_cfg("recipe=prepare", *places)
    assert prepare(cfg, Path(places[0].split("=")[1]) / "job", dry_run=True) is None
    out = capsys.readouterr().out
    assert "plan of recipe=prepare:" in out and "collect ≈2,416 gold episodes" in out
    assert "nothing was run" in out
    assert not (Path(places[1].split("=")[1]) / "data").exists()


def test_the_plan_counts_the_simulators_splits_not_the_papers(compose_run, places):
    # ScienceWorld 1.2.3 has 75 test variations of 4-2, where the paper's Table 2 lists 10
    run = compose_run("recipe=evaluate", "agent=oracle", "eval=test_all", "eval.tasks=[4-2,8-2]",
                      *places)  # fmt: skip
    text = render_plan(plan_stages(run, [Stage.evaluate], run.runs / "o" / "x"), "evaluate")
    assert "play 79 of 79 episodes" in text
