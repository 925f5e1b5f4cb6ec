"""Episodes in flight on the real simulator with ReAct's LLM calls overlapping at the
scripted server: several worlds per JVM, step order, outages, kill -9, and shards."""

from __future__ import annotations

import os
import shutil
import signal
import subprocess
import sys
import zlib
from pathlib import Path

import pytest

from helpers.llm_server import Reply
from helpers.paths import ROOT, TRAJECTORIES
from recipes.evaluate import evaluate
from swiftsage.config.run import RunConfig
from swiftsage.errors import ConfigError
from swiftsage.evaluate.play.records import RunRecords
from swiftsage.evaluate.play.shards import Shard, shard_lock
from swiftsage.evaluate.results.report import render_report

ACTIONS = ("teleport to kitchen", "look around", "pick up thermometer", "teleport to hallway",
           "open cupboard", "focus on thermometer")  # fmt: skip


def answer(body: dict) -> Reply:
    """The same prompt always gets the same action: a function of the request alone."""
    prompt = body["messages"][-1]["content"]
    return Reply(ACTIONS[zlib.crc32(prompt.encode()) % len(ACTIONS)], prompt_tokens=900)


def react_overrides(server, out: Path, *extra: str) -> list[str]:
    return [
        "recipe=evaluate", "agent=react", "eval=smoke", "eval.tasks=[2-1]",
        "eval.variations_per_task=4", "eval.step_limit=3", "eval.plot=false", "logger=none",
        "llm=vllm", "llm.model=openai/scripted", f"llm.api_base={server.base_url}",
        "llm.retry.max_retries=0", "llm.cache=false", f"paths.outputs={out}/out",
        f"paths.artifacts={out}/art", "progress=false", *extra,
    ]  # fmt: skip


def with_demos(cfg, out: Path):
    """ReAct's demonstrations: the train trajectories of task 2-1 in ``tests/fixtures``."""
    store = RunConfig.of(cfg).trajectories
    if not store.exists():
        shutil.copytree(TRAJECTORIES, store)
    return cfg


def react_run(compose_cfg, server, out: Path, *extra: str):
    cfg = with_demos(compose_cfg(*react_overrides(server, out, *extra)), out)
    return evaluate(cfg, out / "hydra")


def steps_by_episode(folder: Path) -> dict:
    """Each finished episode's steps (all but the calls' latencies), by (task, variation):
    runs against different server ports have different config hashes."""
    return {
        r.key[:2]: [
            (s.action, s.executed, s.observation, s.score, s.module, s.info,
             [(c["prompt_tokens"], c["completion_tokens"]) for c in s.llm_calls])
            for s in r.steps
        ]
        for r in RunRecords(folder).finished().values()
    }  # fmt: skip


@pytest.fixture(scope="module")
def serial(compose_cfg, tmp_path_factory):
    """The reference: one episode in flight, so one call at a time."""
    from helpers.llm_server import ScriptedLLMServer

    with ScriptedLLMServer(answer) as server:
        run = react_run(compose_cfg, server, tmp_path_factory.mktemp("serial"),
                        "env.num_workers=1")  # fmt: skip
        assert server.max_in_flight == 1
    return run


@pytest.mark.integration
def test_four_worlds_on_one_jvm_overlap_four_calls_and_keep_each_episode(
    compose_cfg, llm_server, tmp_path, serial
):
    llm_server.responder = answer
    llm_server.expect_overlap(4)  # only returns if four episodes wait on the LLM at once
    run = react_run(compose_cfg, llm_server, tmp_path, "env.num_workers=1",
                    "env.worlds_per_jvm=4")  # fmt: skip
    assert llm_server.overlapped.is_set() and llm_server.max_in_flight == 4  # never beyond
    assert run.summary.finished == 4 and run.summary.errors == 0
    # every episode took the serial run's steps, in order, in its own world
    assert steps_by_episode(run.folder) == steps_by_episode(serial.folder)


@pytest.mark.integration
def test_the_llms_max_in_flight_caps_the_episodes_calls(compose_cfg, llm_server, tmp_path, serial):
    llm_server.responder = answer
    llm_server.expect_overlap(2)
    run = react_run(compose_cfg, llm_server, tmp_path, "env.num_workers=1",
                    "env.worlds_per_jvm=4", "llm.rate_limit.max_in_flight=2")  # fmt: skip
    assert llm_server.overlapped.is_set() and llm_server.max_in_flight == 2
    assert steps_by_episode(run.folder) == steps_by_episode(serial.folder)


@pytest.mark.integration
def test_an_outage_with_calls_in_flight_records_retryable_errors_only(
    compose_cfg, llm_server, tmp_path, serial
):
    llm_server.responder = lambda body: Reply(status=503)
    llm_server.expect_overlap(4)  # the outage meets four calls in flight
    down = react_run(compose_cfg, llm_server, tmp_path, "env.num_workers=1",
                     "env.worlds_per_jvm=4")  # fmt: skip
    assert llm_server.overlapped.is_set()
    assert (down.summary.finished, down.summary.errors) == (0, 4)
    records = list(RunRecords(down.folder))
    assert len(records) == 4 and all("status 503" in r.error for r in records)
    llm_server.responder = answer
    back = react_run(compose_cfg, llm_server, tmp_path, "env.num_workers=1",
                     "env.worlds_per_jvm=4")  # fmt: skip
    assert (back.summary.finished, back.summary.skipped) == (4, 0)
    assert steps_by_episode(back.folder) == steps_by_episode(serial.folder)


def _start(overrides: list[str], **kwargs) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "run.py", *overrides], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            **kwargs)  # fmt: skip


@pytest.mark.integration
def test_kill_during_many_calls_in_flight_then_resume_loses_and_repeats_nothing(
    compose_cfg, llm_server, tmp_path, serial
):
    llm_server.responder = answer
    overrides = react_overrides(llm_server, tmp_path, "env.num_workers=1", "env.worlds_per_jvm=3")
    with_demos(compose_cfg(*overrides), tmp_path)
    llm_server.hold(passed=5)  # some steps, then every call waits at the server
    killed = _start(overrides, start_new_session=True)
    try:
        assert llm_server.wait_in_flight(3), "three episodes should be waiting on the LLM"
    finally:
        os.killpg(killed.pid, signal.SIGKILL)
        killed.wait()
        llm_server.release()
    resumed = _start(overrides)
    assert resumed.wait(timeout=300) == 0, resumed.stderr.read()
    [folder] = (tmp_path / "out").glob("runs/react/*")
    records = list(RunRecords(folder))
    assert len(records) == len({r.key for r in records}) == 4  # nothing lost, nothing twice
    assert steps_by_episode(folder) == steps_by_episode(serial.folder)


# -- shards ------------------------------------------------------------------------------------


def random_overrides(out: Path, *extra: str) -> list[str]:
    return ["recipe=evaluate", "agent=random", "eval=smoke", "eval.step_limit=8",
            "env.num_workers=1", "logger=none", f"paths.outputs={out}", *extra]  # fmt: skip


@pytest.mark.integration
def test_two_shard_processes_play_exactly_the_unsharded_runs_episodes(compose_cfg, tmp_path):
    whole = evaluate(compose_cfg(*random_overrides(tmp_path / "whole"), "progress=false"),
                     tmp_path / "h")  # fmt: skip
    shards = [_start(random_overrides(tmp_path / "sharded", f"eval.shard={i}/2")) for i in (0, 1)]
    for shard in shards:
        assert shard.wait(timeout=300) == 0, shard.stderr.read()
    [folder] = (tmp_path / "sharded").glob("runs/random/*")
    assert folder.name == whole.folder.name  # the shards share the unsharded run's folder
    files = sorted(p.name for p in RunRecords(folder).paths)
    assert files == ["episodes.shard-0-of-2.jsonl", "episodes.shard-1-of-2.jsonl"]
    assert steps_by_episode(folder) == steps_by_episode(whole.folder)
    assert len(list(RunRecords(folder))) == 4  # each episode played once, by one shard

    # results, report and a rerun all see the shards as one run
    def report(run: Path) -> str:  # the same but for the folder it names
        return render_report([run]).replace(str(run), "<run>")

    assert report(folder) == report(whole.folder)
    again = evaluate(compose_cfg(*random_overrides(tmp_path / "sharded"), "progress=false"),
                     tmp_path / "h2")  # fmt: skip
    assert (again.summary.skipped, again.summary.finished) == (4, 0)
    assert again.table == whole.table


@pytest.mark.integration
def test_a_shard_already_being_played_is_refused(compose_cfg, tmp_path):
    cfg = compose_cfg(*random_overrides(tmp_path), "eval.shard=1/2", "progress=false")
    first = evaluate(cfg, tmp_path / "h")  # the folder now exists
    held = shard_lock(first.folder / Shard(1, 2).log_name, Shard(1, 2))
    refused = pytest.raises(ConfigError, match=r"shard 1/2 of the run .* is being played by pid")
    with held, refused:
        evaluate(cfg, tmp_path / "h")
    assert evaluate(cfg, tmp_path / "h").summary.skipped == 2  # free again once released


@pytest.mark.parametrize("spec", ["2/2", "1of2", "-1/2", "0/0", "a/b"])
def test_a_bad_shard_spec_fails_before_anything_runs(compose_cfg, tmp_path, spec):
    cfg = compose_cfg(*random_overrides(tmp_path), f"eval.shard={spec}")
    with pytest.raises(ConfigError, match=r"eval\.shard"):
        evaluate(cfg, tmp_path / "h")
    assert not (tmp_path / "runs").exists()


def test_shards_split_the_episodes_round_robin():
    episodes = list(range(10))
    parts = [Shard(i, 3).select(episodes) for i in range(3)]
    assert parts == [[0, 3, 6, 9], [1, 4, 7], [2, 5, 8]]
    assert Shard.parse(None) == Shard() and Shard.parse(" 2/3 ") == Shard(2, 3)
