"""The evaluation runner on the real simulator: oracle, resume, results, plots."""

import os
import signal
import subprocess
import sys
import time

import pytest

from helpers.paths import ROOT
from recipes.evaluate import evaluate
from swiftsage.env import splits
from swiftsage.env.grounding import ground_go_to
from swiftsage.env.view import EnvView
from swiftsage.evaluate.play import evaluation
from swiftsage.evaluate.play.records import EpisodeLog, EpisodeRecord, StepLog, final_score
from swiftsage.evaluate.results.tables import side_by_side, summarize


@pytest.fixture(scope="module")
def oracle_run(compose_cfg, tmp_path_factory):
    out = tmp_path_factory.mktemp("outputs")
    cfg = compose_cfg(
        "recipe=evaluate", "agent=oracle", "eval=smoke", f"paths.outputs={out}", "progress=false"
    )
    return cfg, evaluate(cfg, out / "hydra")


@pytest.mark.integration
def test_the_oracle_scores_100_on_every_episode(oracle_run):
    _, run = oracle_run
    records = list(EpisodeLog(run.folder / "episodes.jsonl"))
    assert len(records) == 4 and {r.task_id for r in records} == {"4-2", "7-1"}
    assert all(r.status == "finished" and r.score == 100 for r in records)
    assert all(s.module == "oracle" and s.executed == s.action for r in records for s in r.steps)
    assert run.results.groups[-1].name == "Overall" and run.results.groups[-1].score == 100
    assert run.plot.exists() and run.plot.stat().st_size > 10_000
    assert "| 4-2 | S | 2 | 100.00 |" in (run.folder / "results.md").read_text()


@pytest.mark.integration
def test_a_rerun_skips_finished_episodes_and_starts_no_simulator(oracle_run, monkeypatch):
    cfg, first = oracle_run
    table = (first.folder / "results.md").read_text()

    def no_simulator(*args, **kwargs):
        raise AssertionError("a rerun of a finished run started a simulator pool")

    for module in (evaluation, splits):
        monkeypatch.setattr(module, "open_pool", no_simulator)
    again = evaluate(cfg, first.folder.parent / "again")
    assert again.folder == first.folder
    assert (again.summary.skipped, again.summary.finished) == (4, 0)
    assert len(list(EpisodeLog(first.folder / "episodes.jsonl"))) == 4
    assert (first.folder / "results.md").read_text() == table


def _run(*overrides, **kwargs):
    return subprocess.Popen(
        [sys.executable, "run.py", *overrides],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kwargs,
    )


@pytest.mark.integration
def test_resume_after_a_kill_gives_the_same_episodes(tmp_path):
    overrides = [
        "recipe=evaluate",
        "agent=random",
        "eval=smoke",
        "eval.variations_per_task=3",
        "env.num_workers=1",
    ]
    reference = _run(*overrides, f"paths.outputs={tmp_path}/ref")
    killed = _run(*overrides, f"paths.outputs={tmp_path}/killed", start_new_session=True)
    log_path = None
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and killed.poll() is None:
        found = list((tmp_path / "killed").glob("runs/random/*/episodes.jsonl"))
        if found and found[0].read_text().count("\n") >= 2:
            log_path = found[0]
            break
        time.sleep(0.05)
    os.killpg(killed.pid, signal.SIGKILL)
    killed.wait()
    assert log_path is not None, "the kill should land mid-run"
    partial = log_path.read_text().count("\n")
    assert 2 <= partial < 6
    resumed = _run(*overrides, f"paths.outputs={tmp_path}/killed")
    assert resumed.wait(timeout=300) == 0, resumed.stderr.read()
    assert reference.wait(timeout=300) == 0, reference.stderr.read()
    [ref_log] = (tmp_path / "ref").glob("runs/random/*/episodes.jsonl")
    assert ref_log.parent.name == log_path.parent.name  # same config hash, same folder name
    ref = [r for r in EpisodeLog(ref_log) if r.status == "finished"]
    got = [r for r in EpisodeLog(log_path) if r.status == "finished"]
    assert sorted(r.key for r in got) == sorted(r.key for r in ref)
    assert len({r.key for r in got}) == len(got) == 6  # nothing lost, nothing twice
    by_key = {r.key: r for r in ref}
    assert all(r.steps == by_key[r.key].steps for r in got)  # seeded agent, deterministic world


def _step(score, module="swift", tokens=0, buffer=None):
    calls = ({"prompt_tokens": tokens, "completion_tokens": 0},) if tokens else ()
    info = {"sage_call": True, "buffer": buffer} if buffer else {}
    return StepLog("a", "a", "o", score, 0, module, calls, info)


def _record(task, variation, steps, status="finished"):
    return EpisodeRecord(
        task, variation, "x", "h", status, final_score([s.score for s in steps]), tuple(steps)
    )


def test_results_match_a_hand_computed_table():
    records = [
        _record("4-2", 0, [_step(50), _step(100)]),  # 2 actions, score 100
        _record("4-2", 1, [_step(25, "sage", 300, buffer=3), _step(25), _step(25), _step(-100)]),
        _record("1-1", 0, [_step(10, "sage", 900, buffer=5)]),
        _record("1-1", 1, [], status="error"),
    ]
    results = summarize(records, "x", "swiftsage_gpt4")
    short, long_ = results.tasks[1], results.tasks[0]
    assert (long_.name, short.name) == ("1-1", "4-2")
    assert short.score == pytest.approx(62.5)  # (100 + 25) / 2: the −100 is undone
    assert short.actions == 3 and short.tokens_per_action == pytest.approx(300 / 6)
    assert short.score_per_action == pytest.approx(62.5 / 3)
    assert short.sage_calls == 0.5 and short.buffer_length == 3
    assert short.paper == 100.0 and long_.paper == 97.04
    assert long_.score == 10 and long_.tokens_per_action == 900
    groups = {g.name: g for g in results.groups}
    assert list(groups) == ["Short", "Long", "Overall"]
    assert groups["Overall"].score == pytest.approx((62.5 + 10) / 2)
    assert groups["Overall"].paper == pytest.approx((100.0 + 97.04) / 2)
    assert results.errors == 1
    table = side_by_side({"a": results, "b": summarize(records[:1], "b", None)})
    assert "| 4-2 | 62.50 | 100.00 |" in table and "| 1-1 | 10.00 |  |" in table


def test_final_score_is_the_last_non_negative_one():
    assert final_score([0, 25, 50, -100]) == 50
    assert final_score([]) == 0 and final_score([-100]) == 0


def _view(valid):
    return EnvView("t", "o", "l", "i", 0, False, 0, valid)


def test_go_to_becomes_teleport_when_only_that_is_valid():
    assert ground_go_to("go to kitchen", _view(("teleport to kitchen",))) == "teleport to kitchen"
    both = _view(("go to kitchen", "teleport to kitchen"))
    assert ground_go_to("go to kitchen", both) == "go to kitchen"
    assert ground_go_to("go to kitchen", _view(None)) == "go to kitchen"
    assert ground_go_to("open door", _view(("teleport to kitchen",))) == "open door"


@pytest.mark.integration
def test_wandb_runs_offline_and_never_sees_a_key(compose_cfg, tmp_path, monkeypatch):
    secret = "sk-test-0123456789abcdef"
    monkeypatch.setenv("OPENAI_API_KEY", secret)
    monkeypatch.setenv("WANDB_MODE", "offline")
    cfg = compose_cfg(
        "recipe=evaluate",
        "agent=oracle",
        "eval=smoke",
        "eval.tasks=[7-1]",
        "logger=wandb",
        f"paths.outputs={tmp_path}",
        "progress=false",
        "+llm.params.api_key=${oc.env:OPENAI_API_KEY}",
    )
    run = evaluate(cfg, tmp_path / "hydra")
    [offline] = run.folder.glob("wandb/offline-run-*/run-*.wandb")
    assert offline.stat().st_size > 0
    saved = [p for p in run.folder.rglob("*") if p.is_file()]
    assert all(secret.encode() not in p.read_bytes() for p in saved)
    assert "***" in (run.folder / "config.yaml").read_text()
